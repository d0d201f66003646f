// Time functions against closed forms, finite differences and Simpson quadrature.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <functional>

#include "mjm/core/spatial.hpp"
#include "mjm/core/time_function.hpp"

using namespace mjm;

namespace {

// Checks D1, D2 by central differences and Int1, Int2 by quadrature at the given times.
void CheckConsistency(const TimeFunction& f, const std::vector<double>& times, double tol) {
  for (double t : times) {
    const double h = 1e-5;
    // central differences: truncation error ~ h² f''' / 6, relative to the derivative's size
    const double d1 = f.D1(t), d2 = f.D2(t);
    EXPECT_NEAR(d1, (f.Value(t + h) - f.Value(t - h)) / (2 * h), tol * std::max(1.0, std::abs(d1)))
        << f.Describe() << " t=" << t;
    EXPECT_NEAR(d2, (f.D1(t + h) - f.D1(t - h)) / (2 * h), tol * std::max(1.0, std::abs(d2)))
        << f.Describe() << " t=" << t;
    EXPECT_NEAR(f.Int1(t), mjm::test::Simpson([&](double s) { return f.Value(s); }, 0, t), tol)
        << f.Describe() << " t=" << t;
    EXPECT_NEAR(f.Int2(t), mjm::test::Simpson([&](double s) { return f.Int1(s); }, 0, t), tol)
        << f.Describe() << " t=" << t;
  }
}

}  // namespace

TEST(TimeFunction, ConstantRampSmoothStep) {
  auto c = MakeConstant(2.5);
  EXPECT_DOUBLE_EQ(c->Value(7), 2.5);
  EXPECT_DOUBLE_EQ(c->Int1(2), 5.0);
  EXPECT_DOUBLE_EQ(c->Int2(2), 5.0);  // 2.5 t²/2

  auto r = MakeRamp(1, 3, 2, 6);
  EXPECT_DOUBLE_EQ(r->Value(0.5), 2);
  EXPECT_DOUBLE_EQ(r->Value(2), 4);
  EXPECT_DOUBLE_EQ(r->Value(5), 6);
  // ∫₀⁵ = 2·1 + (2+6)/2·2 + 6·2 = 22
  EXPECT_NEAR(r->Int1(5), 22, 1e-12);

  auto s = MakeSmoothStep(0.2, 0.7, -1, 3);
  EXPECT_DOUBLE_EQ(s->Value(0.1), -1);
  EXPECT_NEAR(s->Value(0.45), 1.0, 1e-12);  // midpoint
  EXPECT_DOUBLE_EQ(s->Value(0.9), 3);
  EXPECT_NEAR(s->D1(0.2), 0, 1e-12);
  EXPECT_NEAR(s->D1(0.7), 0, 1e-12);
  CheckConsistency(*s, {0.1, 0.3, 0.45, 0.69, 1.3}, 1e-6);
}

TEST(TimeFunction, SineAndHalfSine) {
  Sine s(2.0, 1.5, 0.3, 0.7);
  CheckConsistency(s, {0.05, 0.4, 1.1, 2.3}, 1e-6);

  const double A = -15 * kStandardGravity, t0 = 0.05, T = 0.1;
  HalfSinePulse p(A, t0, T);
  CheckConsistency(p, {0.02, 0.07, 0.1, 0.149, 0.3}, 1e-5);
  // velocity change of the pulse: 2 A T / π
  EXPECT_NEAR(p.Int1(1.0), 2 * A * T / kPi, 1e-12);
  EXPECT_DOUBLE_EQ(p.Value(0.1), A);  // peak at mid-pulse
}

TEST(TimeFunction, TableLinearAndCubic) {
  const std::vector<double> t = {0, 0.5, 1.0, 2.0, 3.0};
  std::vector<double> y;
  for (double x : t) y.push_back(std::sin(x));
  auto lin = MakeTable(t, y, Interpolation::kLinear, "lin");
  EXPECT_NEAR(lin->Value(0.25), 0.5 * std::sin(0.5), 1e-15);
  EXPECT_NEAR(lin->Value(2.0), std::sin(2.0), 1e-15);
  EXPECT_NEAR(lin->Value(9.0), std::sin(3.0), 1e-15);  // held after the table
  // ∫ of the linear interpolant = trapezoid rule on the table
  double trap = 0;
  for (size_t i = 1; i < t.size(); ++i) trap += 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]);
  EXPECT_NEAR(lin->Int1(3.0), trap, 1e-14);

  auto cub = MakeTable(t, y, Interpolation::kCubic, "cub");
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(cub->Value(t[i]), y[i], 1e-14);
  // natural spline: zero curvature at both ends, C¹ and C² at the knots
  EXPECT_NEAR(cub->D2(0.0), 0.0, 1e-12);
  EXPECT_NEAR(cub->D2(3.0 - 1e-12), 0.0, 1e-9);
  for (double k : {0.5, 1.0, 2.0}) {
    EXPECT_NEAR(cub->D1(k - 1e-9), cub->D1(k + 1e-9), 1e-6);
    EXPECT_NEAR(cub->D2(k - 1e-9), cub->D2(k + 1e-9), 1e-6);
  }
  EXPECT_NEAR(cub->Value(1.5), std::sin(1.5), 0.02);  // interpolates a smooth signal well
  CheckConsistency(*cub, {0.3, 1.2, 2.7}, 1e-6);
}

TEST(TimeFunction, TableStartingAfterZeroIntegratesTheHeldValue) {
  auto f = MakeTable({1.0, 2.0}, {3.0, 5.0}, Interpolation::kLinear, "late");
  EXPECT_NEAR(f->Int1(1.0), 3.0, 1e-14);  // f = 3 on [0, 1]
  EXPECT_NEAR(f->Int1(2.0), 3.0 + 4.0, 1e-14);
  CheckConsistency(*f, {0.5, 1.5, 2.5}, 1e-6);
}

TEST(TimeFunction, BadTablesAreRejected) {
  EXPECT_THROW(MakeTable({0, 1}, {1}, Interpolation::kLinear, ""), std::invalid_argument);
  EXPECT_THROW(MakeTable({0, 0}, {1, 2}, Interpolation::kLinear, ""), std::invalid_argument);
  EXPECT_THROW(MakeTable({0, NAN}, {1, 2}, Interpolation::kLinear, ""), std::invalid_argument);
  EXPECT_THROW(MakeTable({0}, {1}, Interpolation::kLinear, ""), std::invalid_argument);
}
