// Case-file errors: the exact one-line message, with line and column, for each kind of
// mistake a user makes; and a valid file compiling to the expected model.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "geometry/mesh_io.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_value.hpp"
#include "mjm/case/tissue_types.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/io/csv.hpp"
#include "tissues/muscle.hpp"
#include "tissues/nonlinear_bushing.hpp"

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
            "case.yaml:9:17: bodies[0] 'T1': 'motion.x.acceleration.file': no such file "
            "'pulse.csv' (tried /nonexistent/pulse.csv)");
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

namespace {
const std::string kTissues =
    "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms}\n"                            // 1
    "bodies:\n"                                                                             // 2
    "  - {name: femur, type: fixed}\n"                                                      // 3
    "  - {name: tibia, mass: 1 kg, inertia: [1e-2, 1e-2, 1e-2], position: [0, 0, -0.1]}\n"  // 4
    "tissues:\n"                                                                            // 5
    "  - name: ACL\n"                                                                       // 6
    "    type: ligament\n"                                                                  // 7
    "    path:\n"                                                                           // 8
    "      - {body: femur, point: \"0 0 -10 mm\"}\n"                                        // 9
    "      - {body: tibia, point: \"0 5 20 mm\"}\n"                                         // 10
    "      - {body: tibia, point: \"0 5 10 mm\"}\n"                                         // 11
    "    wrap:\n"                                                                           // 12
    "      - {type: ellipsoid, body: femur, center: \"0 0 -20 mm\", radii: \"10 20 5 mm\", "
    "segment: 0}\n"                                                               // 13
    "    law: {type: blankevoort, stiffness: 5000 N, transition_strain: 0.03}\n"  // 14
    "    reference_force: 20 N\n"                                                 // 15
    "    damping: 10 N*s/m\n"                                                     // 16
    "  - name: disc\n"                                                            // 17
    "    type: nonlinear_bushing\n"                                               // 18
    "    body1: femur\n"                                                          // 19
    "    body2: tibia\n"                                                          // 20
    "    axes:\n"                                                                 // 21
    "      z: {type: polynomial, coefficients: [\"100 N/mm\", \"0 N/mm^2\", \"1e6 N/mm^3\"]}\n"  // 22
    "      ry: {type: table, points: [[\"-10 deg\", \"-2 N*m\"], [0, 0], [\"10 deg\", \"2 "
    "N*m\"]]}\n"                                                      // 23
    "  - name: stop\n"                                                // 24
    "    type: joint_limit\n"                                         // 25
    "    body1: femur\n"                                              // 26
    "    body2: tibia\n"                                              // 27
    "    axis: [0, 1, 0]\n"                                           // 28
    "    lower: -5 deg\n"                                             // 29
    "    upper: 120 deg\n"                                            // 30
    "    k_lower: 1 N*m\n"                                            // 31
    "    rate_lower: 20\n"                                            // 32
    "    k_upper: 1 N*m\n"                                            // 33
    "    rate_upper: 20\n"                                            // 34
    "  - name: quads\n"                                               // 35
    "    type: muscle\n"                                              // 36
    "    body1: femur\n"                                              // 37
    "    point1: \"0 20 100 mm\"\n"                                   // 38
    "    body2: tibia\n"                                              // 39
    "    point2: \"0 20 50 mm\"\n"                                    // 40
    "    max_force: 1000 N\n"                                         // 41
    "    optimal_length: 80 mm\n"                                     // 42
    "    tendon_slack: 70 mm\n"                                       // 43
    "    excitation: {type: ramp, start: 0, end: 50 ms, to: 0.5}\n";  // 44
}

TEST(CaseParser, EveryTissueTypeCompiles) {
  const Model m = Compile(ParseCaseString(kTissues, "case.yaml", "."));
  ASSERT_EQ(m.elements.size(), 4u);
  EXPECT_EQ(m.elements[0]->type(), "ligament");
  EXPECT_EQ(m.elements[1]->type(), "nonlinear_bushing");
  EXPECT_EQ(m.elements[2]->type(), "joint_limit");
  EXPECT_EQ(m.elements[3]->type(), "muscle");
  // the slack length was calibrated so that the ligament carries 20 N at the initial pose
  Data d(m);
  InitializeState(m, d);
  EXPECT_NEAR(d.element_out[m.element_output_offset[0] + 5], 20.0, 1e-6);  // elastic force
}

TEST(CaseParser, TissueErrorsNameTheElementAndPlace) {
  EXPECT_EQ(
      ErrorOf(Replace(kTissues, "type: blankevoort", "type: blankevort")),
      "case.yaml:14:17: tissues[0] 'ACL': 'law.type' is 'blankevort'; expected one of: linear "
      "polynomial table blankevoort mattucci");
  EXPECT_EQ(
      ErrorOf(Replace(kTissues, "stiffness: 5000 N,", "stiffness: 5000 N/m,")),
      "case.yaml:14:41: tissues[0] 'ACL': 'law.stiffness' expects a force (N), but '5000 N/m' "
      "is a stiffness (N/m)");
  EXPECT_EQ(ErrorOf(Replace(kTissues, "    reference_force: 20 N\n",
                            "    reference_force: 20 N\n    slack_length: 30 mm\n")),
            "case.yaml:6:5: tissues[0] 'ACL': give one of slack_length, reference_strain, "
            "reference_force");
  EXPECT_EQ(ErrorOf(Replace(kTissues, "radii: \"10 20 5 mm\"", "radius: 10 mm")),
            "case.yaml:13:70: tissues[0] 'ACL': an ellipsoid takes 'radii' (three semi-axes)");
  EXPECT_EQ(ErrorOf(Replace(kTissues, "body: tibia, point: \"0 5 20 mm\"",
                            "body: tibiaa, point: \"0 5 20 mm\"")),
            "case.yaml:10:16: tissues[0] 'ACL': 'path[1].body' names body 'tibiaa', which does not "
            "exist (bodies: femur tibia)");
  EXPECT_EQ(ErrorOf(Replace(kTissues, "\"1e6 N/mm^3\"", "\"1e6 N/mm^2\"")),
            "case.yaml:22:68: tissues[1] 'disc': 'axes.z.coefficients[2]' expects a quantity in "
            "kg*m^-2*s^-2, but '1e6 N/mm^2' is a quantity in kg*m^-1*s^-2");
  EXPECT_EQ(ErrorOf(Replace(kTissues, "upper: 120 deg", "upper: -10 deg")),
            "case.yaml:24:5: tissues[2] 'stop': theta_hi must exceed theta_lo");
  EXPECT_EQ(ErrorOf(Replace(kTissues, "max_force: 1000 N", "max_force: -1000 N")),
            "case.yaml:41:16: tissues[3] 'quads': 'max_force' must be positive, got '-1000 N'");
  EXPECT_EQ(
      ErrorOf(Replace(kTissues, "reference_force: 20 N", "reference_force: 2e9 N")),
      "case.yaml:6:5: tissues[0] 'ACL': reference force is not reached by the law at any slack "
      "length");
}

TEST(CaseParser, MuscleParametersFromTableC) {
  std::string text = Replace(
      kTissues, "    max_force: 1000 N\n    optimal_length: 80 mm\n    tendon_slack: 70 mm\n",
      "    parameters: {file: yamaguchi1990_table_c.csv, muscle: pronator teres}\n");
  const Model m =
      Compile(ParseCaseString(text, "case.yaml", std::string(MJM_SOURCE_DIR) + "/cases/data"));
  const auto& mus = dynamic_cast<const HillMuscle&>(*m.elements[3]);
  // seed 004 Table C, pronator teres: φ0 127.71 N, x0 7.0 cm, x0^T 6.0 cm
  EXPECT_DOUBLE_EQ(mus.params().max_force, 127.71);
  EXPECT_DOUBLE_EQ(mus.params().optimal_length, 0.07);
  EXPECT_DOUBLE_EQ(mus.params().tendon_slack, 0.06);
  EXPECT_GT(mus.params().pe_area, 0);  // the row's PCSA: seed 003's parallel element
  // with Thelen's parallel element the row's area is not a second one
  const Model mt =
      Compile(ParseCaseString(Replace(text, "muscle: pronator teres}\n",
                                      "muscle: pronator teres}\n    passive_strain: 0.5\n"),
                              "case.yaml", std::string(MJM_SOURCE_DIR) + "/cases/data"));
  const auto& th = dynamic_cast<const HillMuscle&>(*mt.elements[3]);
  EXPECT_EQ(th.params().pe_area, 0);
  EXPECT_EQ(th.params().pe_strain, 0.5);
  EXPECT_DOUBLE_EQ(th.params().max_force, 127.71);
  EXPECT_EQ(ErrorIn(Replace(text, "muscle: pronator teres", "muscle: pronator tres"),
                    std::string(MJM_SOURCE_DIR) + "/cases/data"),
            "case.yaml:41:59: tissues[3] 'quads': muscle 'pronator tres' is not in "
            "yamaguchi1990_table_c.csv");
}

namespace {
const std::string kMeshBody =
    "settings: {t_end: 0.1 s, integrator: rk4, dt: 0.1 ms}\n"  // 1
    "bodies:\n"                                                // 2
    "  - name: ulna\n"                                         // 3
    "    geometry:\n"                                          // 4
    "      mesh: geometry/ulna.stl\n"                          // 5
    "      unit: mm\n"                                         // 6
    "      density: 1850 kg/m^3\n";                            // 7
}

TEST(CaseParser, BodyMassPropertiesFromItsMesh) {
  const Model m =
      Compile(ParseCaseString(kMeshBody, "case.yaml", std::string(MJM_SOURCE_DIR) + "/cases"));
  const Body& b = m.bodies[0];
  ASSERT_TRUE(b.mesh);
  EXPECT_GT(b.mesh->faces.size(), 1000u);
  // the shipped synthetic ulna: 44.02 cm³ (mjm mesh props cases/geometry/ulna.stl --unit mm),
  // so about 81.4 g at 1850 kg/m³
  EXPECT_NEAR(b.mass, 1850 * 44.0199e-6, 1e-4);
  EXPECT_NEAR(b.p_BoBcm_B.z(), 0.179, 0.002);  // the heavy olecranon end pulls the COM proximal
  EXPECT_GT(b.I_Bcm_B(0, 0), 50 * b.I_Bcm_B(2, 2));  // a long thin bone
  EXPECT_EQ(ErrorIn(kMeshBody + "    mass: 1 kg\n", std::string(MJM_SOURCE_DIR) + "/cases"),
            "case.yaml:5:7: bodies[0] 'ulna': mass, com and inertia come from the geometry when "
            "'density' is given; remove them or the geometry's density");
  EXPECT_EQ(
      ErrorIn(Replace(kMeshBody, "ulna.stl", "ulnar.stl"), std::string(MJM_SOURCE_DIR) + "/cases"),
      "case.yaml:5:13: bodies[0] 'ulna': 'geometry.mesh': no such file 'geometry/ulnar.stl' "
      "(tried " +
          std::string(MJM_SOURCE_DIR) + "/cases/geometry/ulnar.stl)");
  EXPECT_EQ(
      ErrorIn(Replace(kMeshBody, "unit: mm", "unit: kg"), std::string(MJM_SOURCE_DIR) + "/cases"),
      "case.yaml:6:13: bodies[0] 'ulna': 'geometry.unit' must be a length unit (m, mm, …)");
}

// geometry.mass: the surface as a uniform solid of a given mass (a bone of a cited mass). On a
// 20 x 40 x 60 mm box (exact for the divergence theorem): the mass as given, the centre of mass
// at the box's centre, the inertia m (b² + c²) / 12 about each axis.
TEST(CaseParser, BodyMassPropertiesFromItsMeshAtAGivenMass) {
  const std::string dir = ::testing::TempDir();
  TriMesh box;
  const double a = 0.02, b = 0.04, c = 0.06;  // [m]
  for (int i = 0; i < 8; ++i)
    box.vertices.push_back(Vec3(i & 1 ? a : 0, i & 2 ? b : 0, i & 4 ? c : 0) + Vec3(0.01, 0, 0));
  box.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
               {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  geometry::WriteMesh(box, dir + "/box_mass.stl", 1e-3);  // written in mm
  const std::string text =
      "settings: {t_end: 0.1 s, integrator: rk4, dt: 0.1 ms}\n"  // 1
      "bodies:\n"                                                // 2
      "  - name: box\n"                                          // 3
      "    geometry:\n"                                          // 4
      "      mesh: box_mass.stl\n"                               // 5
      "      unit: mm\n"                                         // 6
      "      mass: 0.3 kg\n";                                    // 7
  const Model m = Compile(ParseCaseString(text, "case.yaml", dir));
  const Body& body = m.bodies[0];
  EXPECT_DOUBLE_EQ(body.mass, 0.3);
  EXPECT_LT((body.p_BoBcm_B - Vec3(0.02, 0.02, 0.03)).norm(), 1e-12);
  const double k = 0.3 / 12;
  EXPECT_NEAR(body.I_Bcm_B(0, 0), k * (b * b + c * c), 1e-12);
  EXPECT_NEAR(body.I_Bcm_B(1, 1), k * (a * a + c * c), 1e-12);
  EXPECT_NEAR(body.I_Bcm_B(2, 2), k * (a * a + b * b), 1e-12);
  EXPECT_NEAR(body.I_Bcm_B(0, 1), 0.0, 1e-15);
  // the same as the density m / V
  const Model d = Compile(ParseCaseString(
      Replace(text, "mass: 0.3 kg", "density: " + std::to_string(0.3 / (a * b * c)) + " kg/m^3"),
      "case.yaml", dir));
  EXPECT_NEAR(d.bodies[0].mass, 0.3, 1e-6);
  EXPECT_LT((d.bodies[0].I_Bcm_B - body.I_Bcm_B).norm(), 1e-6 * body.I_Bcm_B.norm());
  EXPECT_EQ(ErrorIn(text + "      density: 1000 kg/m^3\n", dir),
            "case.yaml:7:13: bodies[0] 'box': 'geometry' takes 'density' or 'mass' (the solid's "
            "mass), not both");
  EXPECT_EQ(ErrorIn(text + "    inertia: [1, 1, 1]\n", dir),
            "case.yaml:5:7: bodies[0] 'box': mass, com and inertia come from the geometry when "
            "'mass' is given; remove them or the geometry's mass");
  EXPECT_EQ(ErrorIn(Replace(text, "mass: 0.3 kg", "mass: -1 kg"), dir),
            "case.yaml:7:13: bodies[0] 'box': 'geometry.mass' must be positive, got '-1 kg'");
}

TEST(CaseParser, SlackLengthAtANamedReferencePose) {
  // the ligament is unloaded (strain 0) with the tibia 10 mm further down than at the start
  std::string text = Replace(kTissues, "    reference_force: 20 N\n",
                             "    reference_strain: 0\n    reference_pose: extended\n");
  text += "poses:\n  extended:\n    tibia: {position: [0, 0, -0.11]}\n";
  const Model m = Compile(ParseCaseString(text, "case.yaml", "."));
  const auto& lig = dynamic_cast<const Ligament&>(*m.elements[0]);
  std::vector<Vec3> p;
  std::vector<Quat> q;
  for (const Body& b : m.bodies) p.push_back(b.p_WBo0), q.push_back(b.q_WB0);
  p[1] = Vec3(0, 0, -0.11);
  EXPECT_NEAR(lig.slack_length(), lig.path().LengthAtPose(m, p, q), 1e-15);
  EXPECT_GT(lig.slack_length(), lig.path().InitialLength(m));  // slack at the start
  EXPECT_EQ(
      ErrorOf(Replace(text, "reference_pose: extended", "reference_pose: flexed")),
      "case.yaml:16:21: tissues[0] 'ACL': 'reference_pose' names pose 'flexed', which is not in "
      "'poses' (poses: extended)");
}

TEST(CaseParser, ContactPairsNeedMeshesAndALaw) {
  const std::string base =
      "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms}\n"                // 1
      "bodies:\n"                                                                 // 2
      "  - {name: base, type: fixed, geometry: {mesh: geometry/ball_r40.stl}}\n"  // 3
      "  - {name: ball, geometry: {mesh: geometry/ball_r20.stl, density: 1000 kg/m^3}, position: "
      "[0, 0, 0.0595]}\n"                                   // 4
      "  - {name: bare, mass: 1 kg, inertia: [1, 1, 1]}\n"  // 5
      "contacts:\n"                                         // 6
      "  - {name: c, body1: ball, body2: base, law: elastic_foundation, youngs_modulus: 5 MPa, "
      "thickness: 2 mm}\n";  // 7
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases";
  const Model m = Compile(ParseCaseString(base, "case.yaml", dir));
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.elements[0]->type(), "contact");
  Data d(m);
  InitializeState(m, d);
  EXPECT_GT(d.element_out[3], 0.0);  // 0.5 mm overlap at the start: a contact force
  EXPECT_EQ(ErrorIn(Replace(base, "body2: base", "body2: bare"), dir),
            "case.yaml:7:35: contacts[0] 'c': body 'bare' has no mesh: a contact pair needs "
            "'geometry: {mesh: …}' on "
            "both bodies");
  EXPECT_EQ(ErrorIn(Replace(base, ", thickness: 2 mm", ""), dir),
            "case.yaml:7:5: contacts[0] 'c': missing required key 'thickness'");
  EXPECT_EQ(ErrorIn(Replace(base, "youngs_modulus: 5 MPa", "youngs_modulus: 5 mm"), dir),
            "case.yaml:7:82: contacts[0] 'c': 'youngs_modulus' expects a quantity in kg*m^-1*s^-2, "
            "but '5 mm' "
            "is a length (m, mm)");
  // the coherence margin: 1 % of the smaller surface's box diagonal (the 20 mm ball: 40 mm
  // across, 0.4 √3 mm), given, or off; never negative
  const auto margin = [&](const std::string& text) {
    const Model mm = Compile(ParseCaseString(text, "case.yaml", dir));
    return static_cast<const contact::MeshContact&>(*mm.elements[0]).coherence_margin();
  };
  EXPECT_NEAR(margin(base), 0.4e-3 * std::sqrt(3.0), 2e-5);
  EXPECT_DOUBLE_EQ(
      margin(Replace(base, "thickness: 2 mm", "thickness: 2 mm, coherence_margin: 0.25 mm")),
      0.25e-3);
  EXPECT_EQ(margin(Replace(base, "thickness: 2 mm", "thickness: 2 mm, coherence_margin: 0")), 0.0);
  EXPECT_EQ(
      ErrorIn(Replace(base, "thickness: 2 mm", "thickness: 2 mm, coherence_margin: -1 mm"), dir),
      "case.yaml:7:124: contacts[0] 'c': 'coherence_margin' must be >= 0 (0: off)");
}

TEST(CaseParser, ContactLayersPerSurfaceAndPerVertex) {
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases";
  const std::string base =
      "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms}\n"                // 1
      "bodies:\n"                                                                 // 2
      "  - {name: base, type: fixed, geometry: {mesh: geometry/ball_r40.stl}}\n"  // 3
      "  - {name: ball, type: fixed, geometry: {mesh: geometry/ball_r20.stl}, position: "
      "[0, 0, 0.0595]}\n"  // 4
      "contacts:\n"        // 5
      "  - {name: c, body1: ball, body2: base, law: elastic_foundation, youngs_modulus: 5 MPa, "
      "LAYERS}\n";  // 6
  auto force = [&](const std::string& layers) {
    const Model m = Compile(ParseCaseString(Replace(base, "LAYERS", layers), "case.yaml", dir));
    Data d(m);
    InitializeState(m, d);
    return d.element_out[3];
  };
  const double combined = force("thickness: 2 mm");
  EXPECT_GT(combined, 0);
  EXPECT_NEAR(force("thickness1: 1.2 mm, thickness2: 0.8 mm"), combined, 1e-12 * combined);
  // a per-vertex file for the ball: one row per vertex of ball_r20.stl, in mm
  const Model probe =
      Compile(ParseCaseString(Replace(base, "LAYERS", "thickness: 2 mm"), "case.yaml", dir));
  const size_t n = probe.bodies[1].mesh->vertices.size();
  const std::string csv = (std::filesystem::temp_directory_path() /
                           ("mjm_layer_" + std::to_string(::getpid()) + ".csv"))
                              .string();
  auto write = [&](size_t rows, double value) {
    std::ofstream f(csv);
    f << "thickness_mm\n";
    for (size_t i = 0; i < rows; ++i) f << value << "\n";
  };
  write(n, 1.2);
  EXPECT_NEAR(force("thickness1: {file: " + csv + ", unit: mm}, thickness2: 0.8 mm"), combined,
              1e-12 * combined);
  write(3, 1.2);
  EXPECT_EQ(ErrorIn(Replace(base, "LAYERS", "thickness1: {file: " + csv + ", unit: mm}"), dir),
            "case.yaml:6:5: contacts[0] 'c': the per-vertex layer thickness of body1 has 3 values "
            "for a mesh of " +
                std::to_string(n) + " vertices");
  write(n, -1);
  EXPECT_NE(ErrorIn(Replace(base, "LAYERS", "thickness1: {file: " + csv + "}"), dir)
                .find("row 1 is a negative thickness"),
            std::string::npos);
  std::filesystem::remove(csv);
  EXPECT_EQ(ErrorIn(Replace(base, "LAYERS", "thickness1: {file: t.csv, units: mm}"), dir),
            "case.yaml:6:115: contacts[0] 'c': unknown key 'units' (did you mean 'unit'?)");
  EXPECT_EQ(ErrorIn(Replace(Replace(base, "LAYERS", "radius: 20 mm, thickness: 2 mm"),
                            "law: elastic_foundation, youngs_modulus",
                            "law: hunt_crossley, youngs_modulus"),
                    dir),
            "case.yaml:6:110: contacts[0] 'c': 'thickness' is for the elastic-foundation laws");
}

TEST(CaseParser, PenaltyJointsAndTheirErrors) {
  const std::string base =
      "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms}\n"  // 1
      "bodies:\n"                                                   // 2
      "  - {name: a, type: fixed}\n"                                // 3
      "  - {name: b, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3]}\n"    // 4
      "tissues:\n"                                                  // 5
      "  - {name: j, type: joint, kind: revolute, body1: a, axis1: [0, 0, 1], body2: b, axis2: "
      "[0, 0, 1], stiffness: 1e5 N/m, rotational_stiffness: 100 N*m/rad}\n";  // 6
  const Model m = Compile(ParseCaseString(base, "case.yaml", "."));
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.elements[0]->type(), "joint");
  EXPECT_EQ(ErrorIn(Replace(base, "kind: revolute", "kind: spherical"), "."),
            "case.yaml:6:62: tissues[0] 'j': 'axis1' is not used by a spherical joint");
  EXPECT_EQ(ErrorIn(Replace(base, "kind: revolute", "kind: hinge"), "."),
            "case.yaml:6:34: tissues[0] 'j': 'kind' is 'hinge'; expected one of: spherical "
            "revolute universal");
  EXPECT_EQ(ErrorIn(Replace(base, ", rotational_stiffness: 100 N*m/rad", ""), "."),
            "case.yaml:6:5: tissues[0] 'j': missing required key 'rotational_stiffness'");
}

// A mesh placed in its body frame (scale, then rotate, then shift); a contact region; a static
// analysis: the keys land in the model, and their bad values are one line each.
TEST(CaseParser, MeshPlacementContactRegionAndStaticSection) {
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases";
  const std::string base =
      "settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}\n"                    // 1
      "static: {steps: 4, translation_tol: 1 um, rotation_tol: 0.01 deg}\n"    // 2
      "bodies:\n"                                                              // 3
      "  - name: bone\n"                                                       // 4
      "    mass: 1 kg\n"                                                       // 5
      "    inertia: [1e-3, 1e-3, 1e-3]\n"                                      // 6
      "    geometry: {mesh: geometry/ulna.stl, unit: mm, scale: [1, 1, 2],\n"  // 7
      "               orientation: {axis: [1, 0, 0], angle: -90 deg}, position: [0, -1 m, 0]}\n"
      "  - {name: other, type: fixed, geometry: {mesh: geometry/radius.stl, unit: mm}}\n"
      "contacts:\n"                                                               // 10
      "  - {name: c, body1: bone, body2: other, law: penalty, stiffness: 1e9,\n"  // 11
      "     region: {min: [0, 0, 0], max: [1 mm, 1 mm, 1 mm]}}\n";                // 12
  const CaseSpec spec = ParseCaseString(base, "case.yaml", dir);
  EXPECT_TRUE(spec.statics.present);
  EXPECT_EQ(spec.statics.steps, 4);
  EXPECT_DOUBLE_EQ(spec.statics.translation_tol, 1e-6);
  EXPECT_TRUE(spec.contacts[0].law.region.active);
  EXPECT_EQ(spec.contacts[0].law.region.fade, 0.0);  // a hard edge unless asked
  EXPECT_DOUBLE_EQ(
      ParseCaseString(Replace(base, "1 mm, 1 mm]}", "1 mm, 1 mm], fade: 0.5 mm}"), "case.yaml", dir)
          .contacts[0]
          .law.region.fade,
      0.5e-3);
  const Model m = Compile(spec);
  // against the file as it is: doubled along z, z turned onto y and y onto −z, 1 m down
  const Model raw = Compile(ParseCaseString(
      Replace(base,
              "scale: [1, 1, 2],\n               orientation: {axis: [1, 0, 0], angle: -90 "
              "deg}, position: [0, -1 m, 0]",
              ""),
      "case.yaml", dir));
  const auto& v0 = raw.bodies[0].mesh->vertices;
  const auto& v1 = m.bodies[0].mesh->vertices;
  ASSERT_EQ(v0.size(), v1.size());
  for (size_t i = 0; i < v0.size(); i += 97)
    EXPECT_LT((v1[i] - Vec3(v0[i].x(), 2 * v0[i].z() - 1, -v0[i].y())).norm(), 1e-12);
  EXPECT_EQ(ErrorIn(Replace(base, "scale: [1, 1, 2]", "scale: [1, 0, 2]"), dir),
            "case.yaml:7:58: bodies[0] 'bone': 'geometry.scale' needs three positive factors");
  EXPECT_EQ(ErrorIn(Replace(base, "max: [1 mm, 1 mm, 1 mm]", "max: [1 mm, 0, 1 mm]"), dir),
            "case.yaml:12:14: contacts[0] 'c': 'region' needs max > min in every coordinate");
  EXPECT_EQ(ErrorIn(Replace(base, "1 mm, 1 mm]}", "1 mm, 1 mm], fade: -1 mm}"), dir),
            "case.yaml:12:62: contacts[0] 'c': 'region.fade' must be a length >= 0, got '-1 mm'");
  EXPECT_EQ(
      ErrorIn(Replace(base, "1 mm, 1 mm]}", "1 mm, 1 mm], fade: 2 s}"), dir),
      "case.yaml:12:62: contacts[0] 'c': 'region.fade' expects a length (m, mm), but '2 s' is "
      "a time (s, ms)");
  EXPECT_EQ(ErrorIn(Replace(base, "steps: 4", "steps: 2.5"), dir),
            "case.yaml:2:17: static: 'steps' must be a whole number >= 1");
  EXPECT_EQ(ErrorIn(Replace(base, "translation_tol: 1 um, ", ""), dir),
            "case.yaml:2:9: static: missing required key 'translation_tol'");
}

// A contact pair that starts deeper than its layer is refused with where and how deep; a small
// overlap is the contact's to resolve. The 20 mm ball on the 40 mm ball (centres 60 mm apart when
// touching) of cases/examples/ball_contact.yaml, its 2 mm elastic-foundation layer.
TEST(CaseParser, ContactStartingDeeperThanItsLayerIsRefused) {
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases/examples";
  const std::string base =
      "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms}\n"                   // 1
      "bodies:\n"                                                                    // 2
      "  - {name: base, type: fixed, geometry: {mesh: ../geometry/ball_r40.stl}}\n"  // 3
      "  - {name: ball, geometry: {mesh: ../geometry/ball_r20.stl, density: 1850 kg/m^3},\n"
      "     position: [0, 0, Z]}\n"                                   // 5
      "contacts:\n"                                                   // 6
      "  - {name: cartilage, body1: ball, body2: base, law: LAW}\n";  // 7
  const std::string ef = "elastic_foundation, youngs_modulus: 5 MPa, thickness: 2 mm";
  const std::string deep = ErrorIn(Replace(Replace(base, "Z", "57 mm"), "LAW", ef), dir);
  const std::string head = "case.yaml:7:5: contacts[0] 'cartilage': the surfaces start ";
  ASSERT_EQ(deep.rfind(head, 0), 0u) << deep;
  // the deepest vertex: 3 mm less the facets' chord (the STLs' ~2 mm edges)
  const double depth_mm = std::stod(deep.substr(head.size()));
  EXPECT_GT(depth_mm, 2.7);
  EXPECT_LE(depth_mm, 3.0);
  // where: on the axis, between the bottom of the ball (37 mm) and the top of the base (40 mm)
  const size_t at = deep.find("around (");
  ASSERT_NE(at, std::string::npos) << deep;
  double x = 0, y = 0, z = 0;
  ASSERT_EQ(std::sscanf(deep.c_str() + at, "around (%lf, %lf, %lf)", &x, &y, &z), 3) << deep;
  EXPECT_LT(std::hypot(x, y), 0.5);
  EXPECT_GT(z, 37.0);
  EXPECT_LT(z, 40.0);
  EXPECT_NE(deep.find("mm in the world, deeper than its layer (2 mm)"), std::string::npos) << deep;
  EXPECT_NO_THROW(Compile(
      ParseCaseString(Replace(Replace(base, "Z", "59.5 mm"), "LAW", ef), "case.yaml", dir)));
  // a penalty law has no layer: a tenth of the smaller surface (the 40 mm ball: 3.99 mm across its
  // tessellation) is deep
  const std::string penalty = "penalty, stiffness: 1e10 Pa/m";
  EXPECT_NO_THROW(Compile(
      ParseCaseString(Replace(Replace(base, "Z", "57 mm"), "LAW", penalty), "case.yaml", dir)));
  const std::string deeper = ErrorIn(Replace(Replace(base, "Z", "55 mm"), "LAW", penalty), dir);
  EXPECT_NE(deeper.find("deeper than a tenth of the smaller surface (3.99 mm)"), std::string::npos)
      << deeper;
}

TEST(CaseParser, MeshInWrongUnitsOrSelfIntersectingIsRefused) {
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases";
  const std::string base =
      "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms}\n"  // 1
      "bodies:\n"                                                   // 2
      "  - {name: bone, type: fixed, geometry: {mesh: MESH}}\n";    // 3
  // cases/geometry/ulna.stl is in mm: read as metres it is 269 m long
  EXPECT_EQ(ErrorIn(Replace(base, "MESH", "geometry/ulna.stl"), dir),
            "case.yaml:3:41: bodies[0] 'bone': geometry: geometry/ulna.stl: is 270 m across in "
            "the case's units: is 'geometry.unit' right? (mm: unit: mm)");
  EXPECT_NO_THROW(Compile(
      ParseCaseString(Replace(base, "MESH", "geometry/ulna.stl, unit: mm"), "case.yaml", dir)));
  // two overlapping boxes in one closed, consistently oriented mesh intersect each other
  TriMesh two;
  for (double off : {0.0, 0.005}) {
    const int o = static_cast<int>(two.vertices.size());
    for (int i = 0; i < 8; ++i)
      two.vertices.push_back(Vec3(i & 1 ? 0.01 : 0, i & 2 ? 0.01 : 0, i & 4 ? 0.01 : 0) +
                             Vec3::Constant(off));
    const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f) two.faces.push_back({o + t[0], o + t[1], o + t[2]});
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("mjm_two_boxes_" + std::to_string(::getpid()) + ".off"))
                               .string();
  geometry::WriteMesh(two, path);
  const std::string err = ErrorIn(Replace(base, "MESH", path), dir);
  std::filesystem::remove(path);
  EXPECT_NE(err.find("intersects itself"), std::string::npos) << err;
  EXPECT_EQ(err.rfind("case.yaml:3:41: bodies[0] 'bone': geometry: ", 0), 0u) << err;
}

// A tabulated law read from two columns of a CSV (what mjm calibrate --update writes).
TEST(CaseParser, TableLawFromACsvFileAndItsErrors) {
  const std::string dir = testing::TempDir() + "/law_file_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/law.csv")
      << "# a calibrated law\nrotation_deg,moment_Nm\n-5,-1\n0,0\n5,1\n";
  const std::string lig =
      "    type: nonlinear_bushing\n"
      "    axes:\n"
      "      ry: {type: table, file: law.csv, x_column: rotation_deg, f_column: moment_Nm, "
      "x_unit: deg, f_unit: N*m}\n";
  const std::string ok =
      Replace(Replace(kBase, "    type: spring_dashpot\n", lig), "    stiffness: 100 N/m\n", "");
  EXPECT_EQ(ErrorIn(ok, dir), "");
  EXPECT_EQ(ErrorIn(Replace(ok, "f_column: moment_Nm", "f_column: M"), dir),
            "case.yaml:16:74: tissues[0] 'spring': 'axes.ry.f_column': law.csv has no column 'M' "
            "(columns: rotation_deg moment_Nm)");
  EXPECT_EQ(
      ErrorIn(Replace(ok, "f_unit: N*m", "f_unit: N"), dir),
      "case.yaml:16:106: tissues[0] 'spring': 'axes.ry.f_unit' must be a torque or rotational "
      "stiffness (N*m, N*m/rad), got a force (N)");
  // a measured stiffness past the table's last point: 1.03 N*m/deg = 1.03 * 180/pi N*m/rad
  const std::string sloped = Replace(ok, "f_unit: N*m}", "f_unit: N*m, slope_above: 1.03 N*m/deg}");
  const CaseSpec spec = ParseCaseString(sloped, "case.yaml", dir);
  const ForceLawSpec& ry = spec.tissues.at(0).Params<NonlinearBushingSpec>().axis_laws[4];
  EXPECT_NEAR(ry.slope_above, 1.03 * 180 / M_PI, 1e-12);
  EXPECT_TRUE(std::isnan(ry.slope_below));
  // and the compiled law continues so: 1 N*m at the last point (5 deg), 1.03 N*m per degree on
  const Model m = Compile(spec);
  const auto* b = dynamic_cast<const NonlinearBushing*>(m.elements.at(0).get());
  ASSERT_NE(b, nullptr);
  EXPECT_NEAR(b->law(4)->Force(10 * M_PI / 180), 1.0 + 1.03 * 5, 1e-9);
  EXPECT_EQ(ErrorIn(Replace(sloped, "slope_above: 1.03 N*m/deg", "slope_above: 1.03 N"), dir),
            "case.yaml:16:124: tissues[0] 'spring': 'axes.ry.slope_above' expects a torque or "
            "rotational stiffness (N*m, N*m/rad), but '1.03 N' is a force (N)");
}

// A nonlinear bushing's relaxation branches: read into the element's states, and each refusal
// one line at its place.
TEST(CaseParser, BushingRelaxationAndItsErrors) {
  const std::string disc =
      "    type: nonlinear_bushing\n"
      "    axes: {ry: {type: linear, stiffness: 2 N*m/rad}}\n"
      "    relaxation: {stiffness: [0, 0, 0, 0, 5 N*m/rad, 0], time: 80 ms}\n";
  const std::string ok =
      Replace(Replace(kBase, "    type: spring_dashpot\n", disc), "    stiffness: 100 N/m\n", "");
  EXPECT_EQ(ErrorIn(ok, "."), "");
  const CaseSpec spec = ParseCaseString(ok, "case.yaml", ".");
  const auto& b = spec.tissues.at(0).Params<NonlinearBushingSpec>();
  EXPECT_EQ(b.relaxation_stiffness[4], 5.0);
  EXPECT_EQ(b.relaxation_stiffness.sum(), 5.0);
  EXPECT_NEAR(b.relaxation_time, 0.08, 1e-15);
  EXPECT_EQ(Compile(spec).num_element_states, 1);  // one branch, one state
  // typed values for sweeps and fits: the spec's own fields
  CaseSpec typed = spec;
  auto& tb = typed.tissues.at(0).Params<NonlinearBushingSpec>();
  EXPECT_EQ(FindSpecValue(typed, "tissues.spring.relaxation.time").value, &tb.relaxation_time);
  EXPECT_EQ(FindSpecValue(typed, "tissues.spring.relaxation.stiffness.4").value,
            &tb.relaxation_stiffness[4]);
  EXPECT_EQ(ErrorIn(Replace(ok, ", time: 80 ms", ""), "."),
            "case.yaml:16:17: tissues[0] 'spring'.relaxation: missing required key 'time'");
  EXPECT_EQ(ErrorIn(Replace(ok, "time: 80 ms", "time: -1 s"), "."),
            "case.yaml:16:63: tissues[0] 'spring'.relaxation: 'time' must be positive, got '-1 s'");
  EXPECT_EQ(ErrorIn(Replace(ok, "5 N*m/rad, 0]", "-5 N*m/rad, 0]"), "."),
            "case.yaml:16:29: tissues[0] 'spring'.relaxation: 'stiffness' entries must be >= 0");
  EXPECT_EQ(ErrorIn(Replace(ok, "[0, 0, 0, 0, 5 N*m/rad, 0]",
                            "{matrix: [[1, 0, 0, 0, 0, 0], [0, 1, "
                            "0, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0.5, 0], [0, 0, 0, "
                            "0.5, 1, 0], [0, 0, 0, 0, 0, 1]]}"),
                    "."),
            "case.yaml:16:29: tissues[0] 'spring'.relaxation: 'stiffness' takes 6 diagonal "
            "entries, one branch per axis");
  EXPECT_EQ(ErrorIn(Replace(ok, "time: 80 ms", "time: 80 ms, tau: 1 s"), "."),
            "case.yaml:16:70: tissues[0] 'spring'.relaxation: unknown key 'tau' (allowed: "
            "stiffness time)");
}

// An inline table of [time, value] pairs, each with its unit, and its errors.
TEST(CaseParser, InlineTablePoints) {
  const std::string load =
      "loads:\n"
      "  - name: push\n"
      "    type: force\n"
      "    body: bob\n"
      "    direction: [1, 0, 0]\n"
      "    magnitude: {type: table, points: [[0 s, 0 N], [10 ms, 2 N], [30 ms, 0.5 kN]]}\n";
  const Model m = Compile(ParseCaseString(kBase + load, "case.yaml", "."));
  const TimeFunction& f = *m.loads.at(0).magnitude;
  EXPECT_DOUBLE_EQ(f.Value(0.005), 1.0);             // halfway up the first segment
  EXPECT_DOUBLE_EQ(f.Value(0.02), 0.5 * (2 + 500));  // halfway along the second
  EXPECT_EQ(ErrorOf(kBase + Replace(load, "[10 ms, 2 N]", "[10 ms, 2 N*m]")),
            "case.yaml:23:59: loads[0] 'push': 'magnitude.points[1][1]' expects a force (N), but "
            "'2 N*m' is a torque or rotational stiffness (N*m, N*m/rad)");
  EXPECT_EQ(ErrorOf(kBase + Replace(load, "[10 ms, 2 N]", "[10 ms]")),
            "case.yaml:23:51: loads[0] 'push': 'magnitude.points[1]' must be a [time, value] pair");
  EXPECT_EQ(ErrorOf(kBase + Replace(load, "points:", "file: f.csv, points:")),
            "case.yaml:23:51: loads[0] 'push': 'magnitude.points' replaces 'file' and its columns "
            "and units");
}

// optimal_length: initial — seed 003's resting length, the attachments' distance at the
// initial pose less the tendon slack.
namespace {
// A muscle from the ground at (0, 0.2, 0) m to bob's origin, with the given optimal length and
// keys after its tendon slack of 5 cm.
std::string MuscleToBob(const std::string& optimal_length, const std::string& more = "") {
  return "  - name: m\n"
         "    type: muscle\n"
         "    body1: ground\n"
         "    point1: [0, 0.2 m, 0]\n"
         "    body2: bob\n"
         "    max_force: 100 N\n"
         "    optimal_length: " +
         optimal_length +
         "\n"
         "    tendon_slack: 5 cm\n" +
         more;
}
}  // namespace

TEST(CaseParser, MuscleOptimalLengthFromTheInitialPose) {
  const std::string muscle = MuscleToBob("initial");
  const Model m = Compile(ParseCaseString(kBase + muscle, "case.yaml", "."));
  const auto* hm = dynamic_cast<const HillMuscle*>(m.elements.at(1).get());
  ASSERT_NE(hm, nullptr);
  // bob's origin at (1, 0, 0), the origin point at (0, 0.2, 0): L = √(1 + 0.04)
  EXPECT_NEAR(hm->params().optimal_length, std::sqrt(1.04) - 0.05, 1e-12);
  EXPECT_EQ(ErrorOf(kBase + Replace(muscle, "tendon_slack: 5 cm", "tendon_slack: 2 m")),
            "case.yaml:18:5: tissues[1] 'm': optimal_length 'initial': the initial path length is "
            "not longer than tendon_slack");
}

// Thelen 2003's parallel element from its keys (k 4 by default), and given with seed 003's:
// one line naming both.
TEST(CaseParser, MuscleThelenParallelElementAndItsExclusivity) {
  const std::string muscle = MuscleToBob("0.5 m", "    passive_strain: 0.5\n");
  const Model m = Compile(ParseCaseString(kBase + muscle, "case.yaml", "."));
  const auto* hm = dynamic_cast<const HillMuscle*>(m.elements.at(1).get());
  ASSERT_NE(hm, nullptr);
  EXPECT_EQ(hm->params().pe_strain, 0.5);
  EXPECT_EQ(hm->params().pe_shape, 4);
  EXPECT_EQ(hm->params().pe_area, 0);
  EXPECT_EQ(ErrorOf(kBase + MuscleToBob("0.5 m", "    passive_strain: 0.5\n    pe_area: 5 cm^2\n")),
            "case.yaml:26:21: tissues[1] 'm': 'passive_strain' (Thelen 2003's parallel element) "
            "and 'pe_area' (seed 003's) are exclusive: give one");
}

// A muscle's stretch reflex: its keys read into the parameters (stages default 8, the reference
// at the initial pose), the chain's states and the two outputs; and its bad inputs, one line each.
TEST(CaseParser, MuscleStretchReflexAndItsErrors) {
  const std::string muscle = MuscleToBob(
      "0.5 m",
      "    reflex: {length_gain: 3, velocity_gain: 40 ms, threshold: 0.01, delay: 25 ms}\n");
  const Model m = Compile(ParseCaseString(kBase + muscle, "case.yaml", "."));
  const auto* hm = dynamic_cast<const HillMuscle*>(m.elements.at(1).get());
  ASSERT_NE(hm, nullptr);
  const MuscleParams& p = hm->params();
  EXPECT_EQ(p.reflex_length_gain, 3);
  EXPECT_NEAR(p.reflex_velocity_gain, 0.040, 1e-15);
  EXPECT_EQ(p.reflex_threshold, 0.01);
  EXPECT_NEAR(p.reflex_delay, 0.025, 1e-15);
  EXPECT_EQ(p.reflex_stages, 8);
  EXPECT_EQ(hm->NumStates(), 1 + 8);
  EXPECT_NEAR(hm->reflex_reference(), std::sqrt(1.04) - 0.05, 1e-12);  // fibre at the pose given
  EXPECT_EQ(hm->OutputNames().back(), "reflex");
  auto with = [&](const std::string& reflex) {
    return ErrorOf(kBase + Replace(muscle,
                                   "{length_gain: 3, velocity_gain: 40 ms, threshold: 0.01, "
                                   "delay: 25 ms}",
                                   reflex));
  };
  EXPECT_EQ(with("{length_gain: 3}"),
            "case.yaml:26:13: tissues[1] 'm'.reflex: missing required key 'delay'");
  EXPECT_EQ(with("{delay: 25 ms}"),
            "case.yaml:26:13: tissues[1] 'm'.reflex: a reflex needs 'length_gain', "
            "'velocity_gain' or 'vestibular'");
  EXPECT_EQ(with("{length_gain: 3, delay: 25 ms, stages: 2.5}"),
            "case.yaml:26:52: tissues[1] 'm'.reflex: 'stages' must be a whole number from 1 to 64");
  EXPECT_EQ(with("{length_gain: -1, delay: 25 ms}"),
            "case.yaml:26:27: tissues[1] 'm'.reflex: 'length_gain' must be >= 0");
  EXPECT_EQ(with("{length_gain: 3, delay: 25 mm}"),
            "case.yaml:26:37: tissues[1] 'm'.reflex: 'delay' expects a time (s, ms), but '25 mm' "
            "is a length (m, mm)");
  // the vestibular term: its body resolved, its keys checked
  const Model mv = Compile(ParseCaseString(
      kBase + MuscleToBob("0.5 m",
                          "    reflex: {delay: 25 ms, vestibular: {body: bob, gain: 0.5, "
                          "threshold: 1 m/s^2, delay: 20 ms}}\n"),
      "case.yaml", "."));
  const auto* hv = dynamic_cast<const HillMuscle*>(mv.elements.at(1).get());
  ASSERT_NE(hv, nullptr);
  EXPECT_EQ(hv->params().vestibular_body, 1);
  EXPECT_EQ(hv->params().vestibular_threshold, 1.0);
  EXPECT_NEAR(hv->params().vestibular_delay, 0.020, 1e-15);
  EXPECT_EQ(hv->NumStates(), 1 + 8 + 3 + 8);
  EXPECT_EQ(hv->OutputNames().back(), "vestibular");
  EXPECT_EQ(with("{delay: 25 ms, vestibular: {body: bobb, gain: 0.5, delay: 20 ms}}"),
            "case.yaml:26:47: tissues[1] 'm': 'reflex.vestibular.body' names body 'bobb', which "
            "does not exist (bodies: ground bob)");
  EXPECT_EQ(with("{delay: 25 ms, vestibular: {body: bob, gain: 0.5}}"),
            "case.yaml:26:40: tissues[1] 'm'.reflex.vestibular: missing required key 'delay'");
  EXPECT_EQ(with("{length_gain: 3, dealy: 25 ms}"),
            "case.yaml:26:30: tissues[1] 'm'.reflex: unknown key 'dealy' (did you mean 'delay'?)");
}

namespace {

// geometry.digitise: the mesh is digitised (the simulated arm's defaults unless given) and the
// surface reconstructed from the cloud when the case compiles: cases/geometry/ball_r20.stl comes
// back a 20 mm ball (its vertices within the source's facets and the arm's noise of the sphere);
// the keys are checked like every other. Also the contact's `surfaces` and static.helical_axes.
TEST(CaseParser, DigitisedGeometryBoneSurfacesAndHelicalAxes) {
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases/examples";
  const std::string base =
      "settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}\n"                          // 1
      "static: {helical_axes: [{name: h, body: ball, reference: {from: [0, 0, 0], "  // 2
      "to: [0, 0, 1 mm]}}]}\n"                                                       // 2
      "bodies:\n"                                                                    // 3
      "  - {name: base, type: fixed, geometry: {mesh: ../geometry/ball_r40.stl}}\n"  // 4
      "  - {name: ball, mass: 1 kg, inertia: [1e-4, 1e-4, 1e-4], position: [0, 0, 70 mm],\n"
      "     geometry: {mesh: ../geometry/ball_r20.stl, digitise: {points: 4000, seed: 3}}}\n"
      "contacts:\n"  // 7
      "  - {name: c, body1: ball, body2: base, law: elastic_foundation, youngs_modulus: 5 MPa,\n"
      "     thickness1: 1 mm, thickness2: 1 mm, surfaces: bone}\n";  // 9
  const CaseSpec spec = ParseCaseString(base, "case.yaml", dir);
  ASSERT_TRUE(spec.bodies[1].geometry->digitise);
  EXPECT_EQ(spec.bodies[1].geometry->digitise->points, 4000);
  EXPECT_EQ(spec.bodies[1].geometry->digitise->seed, 3u);
  EXPECT_DOUBLE_EQ(spec.bodies[1].geometry->digitise->noise, 0.05e-3);  // the arm's default
  EXPECT_TRUE(spec.contacts[0].law.layers_on_bone);
  ASSERT_EQ(spec.statics.helical_axes.size(), 1u);
  EXPECT_EQ(spec.statics.helical_axes[0].body.name, "ball");
  EXPECT_TRUE(spec.statics.helical_axes[0].relative_to.name.empty());
  const Model m = Compile(spec);
  // the accuracy targets for the chain (mean 0.05 mm, 95th percentile 0.15 mm), here of
  // the vertices off the 20 mm sphere: the STL's facets (~2 mm edges, sagitta 0.03 mm) and the
  // arm's noise (0.05 mm)
  std::vector<double> off;
  for (const Vec3& v : m.bodies[1].mesh->vertices) off.push_back(std::abs(v.norm() - 0.02));
  ASSERT_GT(off.size(), 500u);
  std::sort(off.begin(), off.end());
  double mean = 0;
  for (double d : off) mean += d / off.size();
  EXPECT_LT(mean, 0.05e-3);
  EXPECT_LT(off[off.size() * 95 / 100], 0.15e-3);
  std::printf("[measured] digitised ball: mean %.3g mm, p95 %.3g mm off the sphere\n", mean * 1e3,
              off[off.size() * 95 / 100] * 1e3);
  EXPECT_EQ(ErrorIn(Replace(base, "points: 4000", "points: 0"), dir),
            "case.yaml:6:68: bodies[1] 'ball': 'geometry.digitise.points' must be a whole number "
            ">= 1");
  EXPECT_EQ(ErrorIn(Replace(base, "seed: 3", "sed: 3"), dir).substr(0, 40),
            "case.yaml:6:74: bodies[1] 'ball': unknow");
  EXPECT_EQ(ErrorIn(Replace(base, "mesh: ../geometry/ball_r20.stl, digitise",
                            "points: ../geometry/ball_r20.stl, digitise"),
                    dir),
            "case.yaml:6:61: bodies[1] 'ball': 'geometry.digitise' digitises a mesh: give "
            "'mesh', not 'points'");
  EXPECT_EQ(ErrorIn(Replace(base, "thickness1: 1 mm, thickness2: 1 mm", "thickness: 2 mm"), dir),
            "case.yaml:9:33: contacts[0] 'c': 'surfaces: bone' needs the cartilage each bone "
            "carries: thickness1, thickness2");
  EXPECT_EQ(ErrorIn(Replace(base, "surfaces: bone", "surfaces: bones"), dir).substr(0, 55),
            "case.yaml:9:52: contacts[0] 'c': 'surfaces' is 'bones';");
  EXPECT_EQ(ErrorIn(Replace(base, "to: [0, 0, 1 mm]", "to: [0, 0, 0]"), dir),
            "case.yaml:2:58: static.helical_axes[0]: 'reference' needs two different points");
}

// geometry.fine: boxes in the body frame where the reconstructed surface keeps its finest edge.
// A 20 mm ball digitised with 16 000 points (spacing 0.47 mm, the arm's 0.05 mm noise) is
// remeshed at about 1 mm where only its curvature speaks (1/20 mm: a 1.8 mm chord stays within
// half the noise, 0.02 mm, of the arc; the levels are √2 apart) and at the finest, 1.5
// spacings, inside the box (measured: 0.64 mm against 0.98 mm). The geometry is turned upside down
// in the body (orientation 180° about x): the box below the body's origin refines the file's top.
TEST(CaseParser, FineBoxesKeepTheFinestEdgeInTheBodyFrame) {
  const std::string dir = std::string(MJM_SOURCE_DIR) + "/cases/examples";
  const std::string base =
      "settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}\n"                            // 1
      "bodies:\n"                                                                      // 2
      "  - name: ball\n"                                                               // 3
      "    mass: 1 kg\n"                                                               // 4
      "    inertia: [1e-4, 1e-4, 1e-4]\n"                                              // 5
      "    geometry:\n"                                                                // 6
      "      mesh: ../geometry/ball_r20.stl\n"                                         // 7
      "      digitise: {points: 16000, seed: 3}\n"                                     // 8
      "      orientation: {axis: [1, 0, 0], angle: 180 deg}\n"                         // 9
      "      fine: [{min: [-30 mm, -30 mm, -30 mm], max: [30 mm, 30 mm, -12 mm]}]\n";  // 10
  auto mean_edge = [](const TriMesh& m, double sign) {  // faces beyond z = ±12 mm
    double sum = 0;
    int n = 0;
    for (const auto& f : m.faces) {
      const Vec3 c = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3;
      if (sign * c.z() < 0.012) continue;
      for (int k = 0; k < 3; ++k) sum += (m.vertices[f[(k + 1) % 3]] - m.vertices[f[k]]).norm();
      n += 3;
    }
    return sum / n;
  };
  const Model m = Compile(ParseCaseString(base, "case.yaml", dir));
  const TriMesh& fine = *m.bodies[0].mesh;
  const double below = mean_edge(fine, -1), above = mean_edge(fine, 1);
  std::printf("[measured] ball: mean edge %.3g mm in the box, %.3g mm opposite\n", below * 1e3,
              above * 1e3);
  EXPECT_LT(below, 0.8 * above);
  // without the box both caps are as curved, and as coarse
  const Model plain = Compile(ParseCaseString(
      Replace(base, "      fine: [{min: [-30 mm, -30 mm, -30 mm], max: [30 mm, 30 mm, -12 mm]}]\n",
              ""),
      "case.yaml", dir));
  EXPECT_NEAR(mean_edge(*plain.bodies[0].mesh, -1), mean_edge(*plain.bodies[0].mesh, 1),
              0.1 * above);
  EXPECT_NEAR(mean_edge(*plain.bodies[0].mesh, 1), above, 0.1 * above);
  EXPECT_EQ(
      ErrorIn(Replace(base, "max: [30 mm, 30 mm, -12 mm]", "max: [30 mm, 30 mm, -31 mm]"), dir),
      "case.yaml:10:14: bodies[0] 'ball': 'geometry.fine[0]' needs max > min in every "
      "coordinate");
  EXPECT_EQ(
      ErrorIn(Replace(base, "      digitise: {points: 16000, seed: 3}\n", ""), dir),  // one line up
      "case.yaml:9:13: bodies[0] 'ball': 'geometry.fine' refines a reconstructed surface: "
      "give 'points' or 'digitise'");
}

}  // namespace

namespace {

// initial_equilibrium: two blocks hung in series from a fixed ceiling by bushings (z stiffness
// k1, k2; stiff elsewhere), under gravity. By hand the upper bushing carries both weights and
// the lower one the lower block's: z1 = −(m1 + m2) g / k1, z2 = z1 − m2 g / k2 from the pose given,
// which is where the compiled model now starts, at rest.
TEST(CaseParser, InitialEquilibriumIsTheHandComputedOne) {
  const std::string base =
      "settings: {t_end: 0.5 s, integrator: rk4, dt: 0.1 ms}\n"  // 1
      "gravity: [0, 0, -9.81]\n"                                 // 2
      "initial_equilibrium: {force_tol: 1e-7 N}\n"               // 3
      "bodies:\n"                                                // 4
      "  - {name: ceiling, type: fixed}\n"                       // 5
      "  - {name: upper, mass: 2 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0, 0, -0.1]}\n"
      "  - {name: lower, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0, 0, -0.2]}\n"
      "tissues:\n"  // 8
      "  - {name: k1, type: bushing, body1: ceiling, body2: upper, frame1: {position: [0, 0, "
      "-0.1]},\n"
      "     stiffness: [1e6, 1e6, 2000, 1e3, 1e3, 1e3]}\n"
      "  - {name: k2, type: bushing, body1: upper, body2: lower, frame1: {position: [0, 0, "
      "-0.1]},\n"
      "     stiffness: [1e6, 1e6, 1000, 1e3, 1e3, 1e3]}\n";
  const Model m = Compile(ParseCaseString(base, "case.yaml", "."));
  const double g = 9.81, z1 = -0.1 - 3 * g / 2000, z2 = z1 - 0.1 - 1 * g / 1000;
  ASSERT_TRUE(m.initial_equilibrium.solved);
  // Newton to 1e-7 N against 1000 N/m: 1e-10 m
  EXPECT_NEAR(m.bodies[1].p_WBo0.z(), z1, 1e-9);
  EXPECT_NEAR(m.bodies[2].p_WBo0.z(), z2, 1e-9);
  EXPECT_NEAR(m.bodies[1].p_WBo0.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.initial_equilibrium.moved, 3 * g / 2000 + g / 1000, 1e-9);
  EXPECT_LT(m.initial_equilibrium.turned, 1e-9);
  EXPECT_LT(m.initial_equilibrium.residual_force, 1e-7);
  EXPECT_EQ(m.bodies[2].v_WBo0.norm(), 0.0);
  // without it the pose is the one given
  EXPECT_EQ(Compile(ParseCaseString(Replace(base, "initial_equilibrium: {force_tol: 1e-7 N}\n", ""),
                                    "case.yaml", "."))
                .bodies[2]
                .p_WBo0.z(),
            -0.2);
  // a body nothing holds has no equilibrium; a static analysis is all equilibria
  const std::string none = ErrorIn(Replace(base, "     stiffness: [1e6, 1e6, 1000, 1e3, 1e3, 1e3]}",
                                           "     stiffness: [0, 0, 0, 0, 0, 0]}"),
                                   ".");
  EXPECT_EQ(none.rfind("case.yaml:3:22: initial_equilibrium: no static equilibrium at t = 0 from "
                       "the pose given: largest residual ",
                       0),
            0u)
      << none;
  EXPECT_NE(none.find("(a free body that nothing holds, or a load beyond what its tissues carry?)"),
            std::string::npos)
      << none;
  EXPECT_EQ(ErrorIn("static: {steps: 2}\n" + base, "."),
            "case.yaml:4:22: initial_equilibrium: a static analysis is all equilibria: "
            "'initial_equilibrium' is for time runs");
}

}  // namespace
