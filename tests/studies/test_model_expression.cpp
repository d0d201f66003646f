// The model side of a measured channel (ModelExpression), read once for `mjm compare`'s
// reference files and `mjm diagnose`'s measured files: its values against the closed form of
// the expression, the twist against the rotation that made the quaternions, and every refusal
// as one line with its place.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "mjm/core/input_error.hpp"
#include "mjm/studies/model_expression.hpp"

using namespace mjm;

namespace {

ModelExpression Read(const std::string& yaml, const std::vector<std::string>& extra = {}) {
  const SpecReader r("m.yaml");
  return ReadModelExpression(r, YAML::Load(yaml)["model"], extra);
}

std::string Error(const std::string& yaml, const std::vector<std::string>& extra = {}) {
  try {
    Read(yaml, extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// scale · (column + Σ plus − minus), less its first sample, against the closed form.
TEST(ModelExpression, SumsScalesAndZeroesAsWritten) {
  const ModelExpression e =
      Read("model: {column: a, plus: [b, c], minus: d, scale: 2, zero_start: true}");
  ASSERT_EQ(e.Columns(), (std::vector<std::string>{"a", "d", "b", "c"}));
  EXPECT_EQ(e.place, "m.yaml:1:8");
  const std::vector<double> a = {1, 2, 4}, d = {0.5, 0.5, 1}, b = {10, 20, 30}, c = {-1, 0, 2};
  const std::vector<double> y = e.Evaluate({&a, &d, &b, &c}, 1e-3);
  for (size_t i = 0; i < a.size(); ++i) {
    const double want = 2e-3 * ((a[i] + b[i] + c[i] - d[i]) - (a[0] + b[0] + c[0] - d[0]));
    EXPECT_NEAR(y[i], want, 1e-15) << i;
  }
  // a column name alone is the expression of that column
  const ModelExpression bare = Read("model: head.x");
  EXPECT_EQ(bare.Columns(), std::vector<std::string>{"head.x"});
  EXPECT_EQ(bare.Evaluate({&a}), a);
}

// Two bodies turning about y by θ and θ/2 (θ to 3.5 rad, past ±π where atan2 wraps): the
// twist difference is θ/2, unwrapped.
TEST(ModelExpression, TwistIsTheRotationBetweenTwoBodiesUnwrapped) {
  const ModelExpression e = Read("model: {column: head, minus: t1, twist: y}");
  ASSERT_EQ(e.Columns(), (std::vector<std::string>{"head.qw", "head.qy", "t1.qw", "t1.qy"}));
  std::vector<double> hw, hy, tw, ty, theta;
  for (int k = 0; k <= 70; ++k) {
    const double th = 0.05 * k;
    theta.push_back(th);
    hw.push_back(std::cos(th / 2)), hy.push_back(std::sin(th / 2));
    tw.push_back(std::cos(th / 4)), ty.push_back(std::sin(th / 4));
  }
  // the quaternion's sign flips (q and −q are one rotation) where the head passes 2π's half
  for (size_t k = 40; k < hw.size(); ++k) hw[k] = -hw[k], hy[k] = -hy[k];
  const std::vector<double> y = e.Evaluate({&hw, &hy, &tw, &ty});
  for (size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], theta[k] / 2, 1e-12) << k;
}

// The refusals: one line, the place of the offending node, what is wanted.
TEST(ModelExpression, BadExpressionsAreOneLineWithThePlace) {
  EXPECT_EQ(Error("model: {column: a, twist: w}"),
            "m.yaml:1:27: 'twist' is x, y or z (the world axis; 'column' and 'minus' name bodies)");
  EXPECT_EQ(Error("model: {column: a, plus: b}"),
            "m.yaml:1:26: 'plus' is a list of model columns added to 'column'");
  EXPECT_EQ(Error("model: {column: a, plus: []}"),
            "m.yaml:1:26: 'plus' is a list of model columns added to 'column'");
  EXPECT_EQ(Error("model: {column: a, plus: [[b]]}"),
            "m.yaml:1:27: 'plus' is a list of model columns added to 'column'");
  EXPECT_EQ(Error("model: {column: a, twist: y, plus: [b]}"),
            "m.yaml:1:36: 'plus' adds columns; it does not go with 'twist'");
  EXPECT_EQ(Error("model: {minus: a}"), "m.yaml:1:8: missing 'column'");
  EXPECT_EQ(Error("model: [a]"),
            "m.yaml:1:8: 'model' is a column name or {column, plus, minus, twist, scale, "
            "zero_start}");
  // the caller's own keys are allowed where it names them, and only there
  EXPECT_EQ(Read("model: {column: a, time_shift: 1 ms}", {"time_shift"}).column, "a");
  EXPECT_NE(Error("model: {column: a, time_shift: 1 ms}")
                .find("m.yaml:1:20: unknown key "
                      "'time_shift'"),
            std::string::npos);
}
