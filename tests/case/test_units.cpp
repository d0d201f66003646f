// Unit strings against hand-converted SI values (seed 002's lbf/in conversion included).
#include <gtest/gtest.h>

#include <cmath>

#include "mjm/case/units.hpp"

using namespace mjm;

namespace {
ParsedQuantity Q(const std::string& s) {
  std::string err;
  auto q = ParseQuantity(s, err);
  EXPECT_TRUE(q.has_value()) << s << ": " << err;
  return q.value_or(ParsedQuantity{NAN, {}});
}
std::string Err(const std::string& s) {
  std::string err;
  EXPECT_FALSE(ParseQuantity(s, err).has_value()) << s;
  return err;
}
}  // namespace

TEST(Units, ExamplesFromTheIssue) {
  EXPECT_DOUBLE_EQ(Q("269 mm").value, 0.269);
  EXPECT_EQ(Q("269 mm").dimension, dim::kLength);
  EXPECT_DOUBLE_EQ(Q("0.0375 N/mm").value, 37.5);
  EXPECT_EQ(Q("0.0375 N/mm").dimension, dim::kStiffness);
  EXPECT_NEAR(Q("11.75 N*mm/rad").value, 0.01175, 1e-15);
  EXPECT_EQ(Q("11.75 N*mm/rad").dimension, dim::kTorque);
  EXPECT_DOUBLE_EQ(Q("15 g").value, 15 * 9.80665);
  EXPECT_EQ(Q("15 g").dimension, dim::kAcceleration);
  EXPECT_NEAR(Q("20 deg").value, 20 * 3.14159265358979323846 / 180, 1e-15);
  EXPECT_EQ(Q("20 deg").dimension, dim::kNone);
  EXPECT_DOUBLE_EQ(Q("1140 kg/m^3").value, 1140);
  EXPECT_EQ(Q("1140 kg/m^3").dimension, dim::kDensity);
}

TEST(Units, Seed002LigamentValuesConvertExactly) {
  // 100 lbf/in = 100 × 4.4482216152605 N / 0.0254 m = 17 512.69 N/m (the seed rounds to 20 kN/m)
  EXPECT_NEAR(Q("100 lbf/in").value, 17512.6835246, 1e-6);
  EXPECT_NEAR(Q("20 lbf*s/in").value, 3502.53670492, 1e-6);
  EXPECT_EQ(Q("20 lbf*s/in").dimension, dim::kDamping);
}

TEST(Units, SpellingsAndCompositions) {
  EXPECT_DOUBLE_EQ(Q("2 kN*s/m").value, 2000);
  EXPECT_DOUBLE_EQ(Q("3 N m").value, 3);  // a blank multiplies
  EXPECT_EQ(Q("3 N m").dimension, dim::kTorque);
  EXPECT_DOUBLE_EQ(Q("3 N\xC2\xB7m").value, 3);  // middle dot
  EXPECT_DOUBLE_EQ(Q("5 kg*m^2").value, 5);
  EXPECT_EQ(Q("5 kg*m^2").dimension, dim::kInertia);
  EXPECT_DOUBLE_EQ(Q("250 gram").value, 0.25);
  EXPECT_DOUBLE_EQ(Q("1.5 MPa").value, 1.5e6);
  EXPECT_DOUBLE_EQ(Q("4 m/s^2").value, 4);
  EXPECT_DOUBLE_EQ(Q("30 1/s").value, 30);
  EXPECT_EQ(Q("30 1/s").dimension, dim::kFrequency);
  EXPECT_DOUBLE_EQ(Q("7").value, 7);
  EXPECT_FALSE(Q("7").has_unit);
  EXPECT_DOUBLE_EQ(Q("-1e-3 m").value, -1e-3);
}

TEST(Units, ErrorsSayWhatIsWrong) {
  EXPECT_EQ(Err("abc"), "'abc' is not a number (with an optional unit, e.g. \"269 mm\")");
  EXPECT_NE(Err("3 furlong").find("unknown unit 'furlong'"), std::string::npos);
  EXPECT_EQ(Err("3 N/"), "unit 'N/' ends with an operator");
  EXPECT_EQ(Err("3 m^x"), "unit 'm^x': '^' must be followed by an integer");
  EXPECT_EQ(Err("nan m"), "'nan m' is not a finite number");
  EXPECT_EQ(Err("inf"), "'inf' is not a finite number");
}
