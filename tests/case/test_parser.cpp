// Case-file errors: the exact one-line message, with line and column, for each kind of
// mistake a user makes; and a valid file compiling to the expected model.
#include <gtest/gtest.h>

#include "mjm/case/case_spec.hpp"
#include "mjm/io/csv.hpp"

using namespace mjm;

namespace {

const std::string kBase =
    "settings:\n"                 // 1
    "  t_end: 1 s\n"              // 2
    "  integrator: rk4\n"         // 3
    "  dt: 1 ms\n"                // 4
    "bodies:\n"                   // 5
    "  - name: ground\n"          // 6
    "    type: fixed\n"           // 7
    "  - name: bob\n"             // 8
    "    mass: 1 kg\n"            // 9
    "    inertia: [1, 1, 1]\n"    // 10
    "    position: [1, 0, 0]\n"   // 11
    "tissues:\n"                  // 12
    "  - name: spring\n"          // 13
    "    type: spring_dashpot\n"  // 14
    "    body1: ground\n"         // 15
    "    body2: bob\n"            // 16
    "    stiffness: 100 N/m\n";   // 17

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

// Message of the error parsing + compiling text raises ("" when none).
std::string ErrorOf(const std::string& text) {
  try {
    Compile(ParseCaseString(text, "case.yaml", "."));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseParser, ValidBaseCompiles) {
  const Model m = Compile(ParseCaseString(kBase, "case.yaml", "."));
  ASSERT_EQ(m.bodies.size(), 2u);
  EXPECT_EQ(m.bodies[1].mass, 1.0);
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.settings.dt, 1e-3);
  EXPECT_EQ(m.num_states, 13 + 2);
}

TEST(CaseParser, TypoedKey) {
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "stiffness: 100", "stifness: 100")),
      "case.yaml:17:5: tissues[0] 'spring': unknown key 'stifness' (did you mean 'stiffness'?)");
}

TEST(CaseParser, BadUnit) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "100 N/m", "100 N/mmm")),
            "case.yaml:17:16: tissues[0] 'spring': 'stiffness': unknown unit 'mmm' in 'N/mmm' "
            "(known: m mm cm in, kg gram lb, s ms, N kN lbf, Pa kPa MPa GPa, J W Hz, rad deg, g = "
            "standard gravity)");
}

TEST(CaseParser, DimensionMismatchNamesBoth) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "100 N/m", "100 mm")),
            "case.yaml:17:16: tissues[0] 'spring': 'stiffness' expects a stiffness (N/m), but "
            "'100 mm' is a length (m, mm)");
}

TEST(CaseParser, MissingRequiredKey) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "    stiffness: 100 N/m\n", "")),
            "case.yaml:13:5: tissues[0] 'spring': missing required key 'stiffness'");
}

TEST(CaseParser, DanglingBodyName) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "body2: bob", "body2: bobb")),
            "case.yaml:16:12: tissues[0] 'spring': 'body2' names body 'bobb', which does not exist "
            "(bodies: ground bob)");
}

TEST(CaseParser, NegativeMass) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "mass: 1 kg", "mass: -1 kg")),
            "case.yaml:9:11: bodies[1] 'bob': mass must be positive, got -1 kg");
}

TEST(CaseParser, InertiaTriangleInequality) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "inertia: [1, 1, 1]", "inertia: [1, 1, 3]")),
            "case.yaml:10:14: bodies[1] 'bob': principal moments 1, 1, 3 kg*m^2 violate the "
            "triangle inequality (largest > sum of the other two): no rigid body has this inertia");
}

TEST(CaseParser, InertiaNotPositiveDefinite) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "inertia: [1, 1, 1]", "inertia: [1, 1, 1, 2, 0, 0]")),
            "case.yaml:10:14: bodies[1] 'bob': inertia tensor is not positive definite "
            "(principal moments -1, 1, 3 kg*m^2)");
}

TEST(CaseParser, DuplicateBodyName) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "  - name: bob\n", "  - name: ground\n")),
            "case.yaml:8:5: bodies[1] 'ground': duplicate body name 'ground' (first used by "
            "bodies[0] 'ground')");
}

TEST(CaseParser, MalformedYaml) {
  const std::string e = ErrorOf(Replace(kBase, "inertia: [1, 1, 1]", "inertia: [1, 1, 1"));
  EXPECT_EQ(e.rfind("case.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(CaseParser, WrongTypeAndChoice) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "mass: 1 kg", "mass: [1]")),
            "case.yaml:9:11: bodies[1] 'bob': 'mass' must be a mass (kg, gram), got a list");
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "integrator: rk4", "integrator: rk5")),
      "case.yaml:3:15: settings: 'integrator' is 'rk5'; expected one of: symplectic_euler rk4 "
      "dopri5");
}

TEST(CaseParser, NonFiniteNumber) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "100 N/m", ".nan N/m")),
            "case.yaml:17:16: tissues[0] 'spring': 'stiffness': '.nan N/m' is not a number (with "
            "an optional unit, e.g. \"269 mm\")");
  EXPECT_EQ(ErrorOf(Replace(kBase, "100 N/m", "inf N/m")),
            "case.yaml:17:16: tissues[0] 'spring': 'stiffness': 'inf N/m' is not a finite number");
}

TEST(CaseParser, EmptyFile) {
  EXPECT_EQ(ErrorOf(""), "case.yaml: the case file is empty");
}

namespace {
const std::string kPrescribed =
    "settings: {t_end: 50 ms, integrator: rk4, dt: 0.1 ms}\n"                         // 1
    "bodies:\n"                                                                       // 2
    "  - name: T1\n"                                                                  // 3
    "    type: prescribed\n"                                                          // 4
    "    motion:\n"                                                                   // 5
    "      x:\n"                                                                      // 6
    "        acceleration:\n"                                                         // 7
    "          type: table\n"                                                         // 8
    "          file: pulse.csv\n"                                                     // 9
    "          time_column: time_ms\n"                                                // 10
    "          value_column: accel_g\n"                                               // 11
    "          time_unit: ms\n"                                                       // 12
    "          value_unit: g\n"                                                       // 13
    "      ry: {position: {type: half_sine, amplitude: 10 deg, duration: 20 ms}}\n";  // 14
}

TEST(CaseParser, PrescribedMotionFromAMeasuredTable) {
  const Model m = Compile(ParseCaseString(kPrescribed, "case.yaml", MJM_TEST_DATA));
  const Body& b = m.bodies.at(0);
  ASSERT_TRUE(b.motion[0].f);
  EXPECT_EQ(b.motion[0].kind, PrescribedKind::kAcceleration);
  // 15 ms is halfway between −2 g and −4 g
  EXPECT_NEAR(b.motion[0].f->Value(0.015), -3 * 9.80665, 1e-12);
  EXPECT_NEAR(b.motion[0].f->Value(0.1), 0.0, 1e-12);  // held after the table
  // velocity change = trapezoid rule on the table: −(1 + 3 + 2) g · 10 ms
  EXPECT_NEAR(b.motion[0].f->Int1(0.05), -0.06 * 9.80665, 1e-12);
  EXPECT_NEAR(b.motion[4].f->Value(0.01), 10 * 3.14159265358979323846 / 180, 1e-12);
  EXPECT_FALSE(b.motion[1].f);  // not given: held
}

std::string ErrorIn(const std::string& text, const std::string& dir) {
  try {
    Compile(ParseCaseString(text, "case.yaml", dir));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseParser, TableErrorsPointAtTheCaseOrTheCsv) {
  EXPECT_EQ(
      ErrorIn(Replace(kPrescribed, "value_column: accel_g", "value_column: accel"), MJM_TEST_DATA),
      "case.yaml:11:25: bodies[0] 'T1': 'motion.x.acceleration.value_column': pulse.csv has "
      "no column 'accel' (columns: time_ms accel_g other)");
  EXPECT_EQ(ErrorIn(Replace(kPrescribed, "value_unit: g", "value_unit: mm"), MJM_TEST_DATA),
            "case.yaml:13:23: bodies[0] 'T1': 'motion.x.acceleration.value_unit' must be an "
            "acceleration (m/s^2, g), got a length (m, mm)");
  EXPECT_EQ(ErrorIn(kPrescribed, "/nonexistent"),
            "pulse.csv: cannot open the CSV file '/nonexistent/pulse.csv'");
  EXPECT_EQ(ErrorIn(Replace(kPrescribed, "      x:", "      q:"), MJM_TEST_DATA),
            "case.yaml:6:7: bodies[0] 'T1': unknown key 'q' (did you mean 'x'?)");
}

std::string CsvError(const std::string& text) {
  try {
    ParseCsv(text, "f.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, BadCellsNameFileRowAndColumn) {
  EXPECT_EQ(CsvError("a,b\n1,2\n3,x\n"), "f.csv:3:2: column 'b': 'x' is not a number");
  EXPECT_EQ(CsvError("a,b\n1,2\n3,nan\n"), "f.csv:3:2: column 'b': 'nan' is not finite");
  EXPECT_EQ(CsvError("a,b\n1,2,3\n"), "f.csv:2:1: row has 3 cells, the header has 2");
  EXPECT_EQ(CsvError("# only a comment\n"), "f.csv: empty CSV file (no header row)");
  EXPECT_EQ(CsvError("a,b\n"), "f.csv: CSV file has a header but no data rows");
  EXPECT_EQ(CsvError("a,b\n1,2\n"), "");
}
