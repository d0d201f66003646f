// Case-file errors: the exact one-line message, with line and column, for each kind of
// mistake a user makes; and a valid file compiling to the expected model.
#include <gtest/gtest.h>

#include "mjm/case/case_spec.hpp"

using namespace mjm;

namespace {

const std::string kBase =
    "settings:\n"                  // 1
    "  t_end: 1 s\n"               // 2
    "  integrator: rk4\n"          // 3
    "  dt: 1 ms\n"                 // 4
    "bodies:\n"                    // 5
    "  - name: ground\n"           // 6
    "    type: fixed\n"            // 7
    "  - name: bob\n"              // 8
    "    mass: 1 kg\n"             // 9
    "    inertia: [1, 1, 1]\n"     // 10
    "    position: [1, 0, 0]\n"    // 11
    "tissues:\n"                   // 12
    "  - name: spring\n"           // 13
    "    type: spring_dashpot\n"   // 14
    "    body1: ground\n"          // 15
    "    body2: bob\n"             // 16
    "    stiffness: 100 N/m\n";    // 17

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
  EXPECT_EQ(ErrorOf(Replace(kBase, "stiffness: 100", "stifness: 100")),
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
  EXPECT_EQ(ErrorOf(Replace(kBase, "integrator: rk4", "integrator: rk5")),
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

TEST(CaseParser, EmptyFile) { EXPECT_EQ(ErrorOf(""), "case.yaml: the case file is empty"); }
