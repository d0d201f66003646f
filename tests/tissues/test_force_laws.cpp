// Force laws against hand-computed values, their own energy (Simpson quadrature of the force)
// and stiffness (central differences), and continuity at the region transitions.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <functional>

#include "tissues/force_law.hpp"

using namespace mjm;

namespace {

void CheckEnergyAndStiffness(const ForceLaw& law, const std::vector<double>& xs, double tol) {
  for (double x : xs) {
    const double V = mjm::test::Simpson([&](double s) { return law.Force(s); }, 0, x, 4000);
    EXPECT_NEAR(law.Energy(x), V, tol * std::max(1.0, std::abs(V))) << law.Describe() << " x=" << x;
    const double h = 1e-7 * std::max(1.0, std::abs(x));
    const double k = (law.Force(x + h) - law.Force(x - h)) / (2 * h);
    EXPECT_NEAR(law.Stiffness(x), k, 1e-5 * std::max(1.0, std::abs(k)))
        << law.Describe() << " x=" << x;
  }
}

}  // namespace

TEST(ForceLaws, BlankevoortHandValuesAndTransition) {
  // k = 5000 N per unit strain, ε_l = 0.03 (Blankevoort 1991)
  auto law = MakeBlankevoortLaw(5000, 0.03);
  EXPECT_DOUBLE_EQ(law->Force(-0.01), 0.0);
  EXPECT_DOUBLE_EQ(law->Force(0.0), 0.0);
  EXPECT_NEAR(law->Force(0.03), 37.5, 1e-12);   // k ε²/(4 ε_l)
  EXPECT_NEAR(law->Force(0.06), 150.0, 1e-12);  // = k (2ε_l − ε_l): value continuous
  EXPECT_NEAR(law->Force(0.10), 350.0, 1e-12);  // k (ε − ε_l)
  EXPECT_NEAR(law->Stiffness(0.06 - 1e-12), law->Stiffness(0.06 + 1e-12),
              1e-6);  // slope continuous
  EXPECT_NEAR(law->Stiffness(0.07), 5000.0, 1e-9);
  CheckEnergyAndStiffness(*law, {0.01, 0.03, 0.059, 0.061, 0.15}, 1e-10);
  EXPECT_DOUBLE_EQ(law->Energy(-0.2), 0.0);
}

TEST(ForceLaws, MattucciAllHandValuesAndRegions) {
  auto law = MakeMattucciLaw(MattucciCervical("ALL"));
  // toe at d = 1 mm: C3 (exp(C4) − 1) 1^m = 1839710 × 1.790016e-5
  EXPECT_NEAR(law->Force(1.0e-3), 1839710 * std::expm1(1.79e-5), 1e-9);
  EXPECT_NEAR(law->Force(1.0e-3), 32.931, 1e-3);
  // linear at 2.2 mm: 116 + 140.4 (2.2 − 1.79)
  EXPECT_NEAR(law->Force(2.2e-3), 173.564, 1e-9);
  // post-linear at 3.5 mm: 0.47·3.5³ − 48.37·3.5² + 390.97·3.5 − 468.41
  EXPECT_NEAR(law->Force(3.5e-3), 327.60375, 1e-9);
  EXPECT_DOUBLE_EQ(law->Force(-1e-3), 0.0);
  // points off the region boundaries (the published constants are not C¹ there)
  CheckEnergyAndStiffness(*law, {0.5e-3, 1.7e-3, 2.0e-3, 2.65e-3, 3.9e-3, 5e-3}, 1e-7);
  // energy across the boundaries is still the integral of the force
  EXPECT_NEAR(
      law->Energy(3.0e-3),
      1e-3 *
          [&] {
            double V = 0;
            const int n = 30000;
            for (int i = 0; i < n; ++i) V += law->Force((i + 0.5) * 3e-3 / n) * 3.0 / n;  // N·mm
            return V;
          }(),
      1e-6);
}

TEST(ForceLaws, MattucciPublishedConstantsAreContinuousToTheirRounding) {
  // The paper's constants are rounded to 3–4 digits: the regions meet within 2 % in force.
  for (const char* name : {"ALL", "PLL", "LF", "CL", "ISL"}) {
    const MattucciParams p = MattucciCervical(name);
    auto law = MakeMattucciLaw(p);
    const double at_toe_below = law->Force(p.d_toe * 1e-3 * (1 - 1e-9));
    EXPECT_NEAR(at_toe_below, p.F_D, 0.02 * p.F_D) << name << " toe → linear";
    const double lin_end = p.F_D + p.C5 * (p.d_lin - p.d_toe);
    const double cubic = ((p.A * p.d_lin + p.B) * p.d_lin + p.C) * p.d_lin + p.D;
    EXPECT_NEAR(cubic, lin_end, 0.02 * lin_end) << name << " linear → post-linear";
  }
}

// Past the measured curve the force holds at the curve's maximum (force_law.hpp): never
// softening, zero stiffness, energy growing by F_max per unit deflection. The maximum by hand:
// ISL's cubic 0.32 d³ − 8.06 d² + 64.90 d − 104.41 peaks where 0.96 d² − 16.12 d + 64.90 = 0,
// d = (16.12 − √(16.12² − 4·0.96·64.90)) / 1.92 = 6.6971 mm < d_fail 6.93 mm; ALL's slope at
// d_fail 4.12 mm is 3·0.47·4.12² − 2·48.37·4.12 + 390.97 = 16.3 N/mm > 0, so it holds F(4.12).
TEST(ForceLaws, MattucciHoldsItsMaximumBeyondTheMeasuredCurve) {
  const auto cubic = [](const MattucciParams& p, double d) {
    return ((p.A * d + p.B) * d + p.C) * d + p.D;
  };
  const MattucciParams isl = MattucciCervical("ISL"), all = MattucciCervical("ALL");
  const double d_isl = (16.12 - std::sqrt(16.12 * 16.12 - 4 * 0.96 * 64.90)) / 1.92;
  EXPECT_NEAR(d_isl, 6.6971, 1e-4);
  const std::pair<MattucciParams, double> peaks[] = {{isl, d_isl}, {all, all.d_fail}};
  for (const auto& [p, d_peak] : peaks) {
    auto law = MakeMattucciLaw(p);
    const double F_max = cubic(p, d_peak);
    for (double d : {d_peak + 0.01, p.d_fail + 0.5, 3 * p.d_fail}) {
      EXPECT_NEAR(law->Force(d * 1e-3), F_max, 1e-9) << p.name << " at " << d << " mm";
      EXPECT_EQ(law->Stiffness(d * 1e-3), 0.0) << p.name;
    }
    EXPECT_NEAR(law->Energy(3 * p.d_fail * 1e-3) - law->Energy((p.d_fail + 0.5) * 1e-3),
                1e-3 * F_max * (2 * p.d_fail - 0.5), 1e-9)
        << p.name;
    // energy against a midpoint quadrature of the force, through the peak and beyond
    const double d_end = 2 * p.d_fail;  // [mm]
    double V = 0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) V += law->Force((i + 0.5) * d_end * 1e-3 / n) * d_end / n;
    EXPECT_NEAR(law->Energy(d_end * 1e-3), 1e-3 * V, 1e-6) << p.name;
    CheckEnergyAndStiffness(*law, {(d_peak - 0.2) * 1e-3, (d_peak + 0.3) * 1e-3}, 1e-7);
  }
  // no ligament softens past its linear region: the force never falls with deflection there
  for (const char* name : {"ALL", "PLL", "LF", "CL", "ISL"}) {
    const MattucciParams p = MattucciCervical(name);
    auto law = MakeMattucciLaw(p);
    double prev = law->Force(p.d_lin * 1e-3 * (1 + 1e-9));
    for (int i = 1; i <= 2000; ++i) {
      const double d = p.d_lin + i * (3 * p.d_fail - p.d_lin) / 2000;  // [mm]
      const double f = law->Force(d * 1e-3);
      EXPECT_GE(f, prev - 1e-9) << name << " at " << d << " mm";
      EXPECT_GE(law->Stiffness(d * 1e-3), 0.0) << name << " at " << d << " mm";
      prev = f;
    }
  }
}

TEST(ForceLaws, TabulatedMonotoneCubicAndExtrapolation) {
  const std::vector<double> x = {-0.2, 0.0, 0.1, 0.2, 0.4};
  const std::vector<double> f = {-5.0, 0.0, 0.5, 3.0, 10.0};
  auto law = MakeTabulatedLaw(x, f, "t");
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(law->Force(x[i]), f[i], 1e-12);
  // monotone data → monotone curve (Fritsch–Carlson), checked on a fine grid
  double prev = law->Force(-0.3);
  for (int i = 1; i <= 1000; ++i) {
    const double v = law->Force(-0.3 + 0.8 * i / 1000);
    EXPECT_GE(v, prev - 1e-12);
    prev = v;
  }
  // linear beyond the ends with the end slopes
  EXPECT_NEAR(law->Force(0.5) - law->Force(0.45), 0.05 * law->Stiffness(0.4), 1e-9);
  EXPECT_NEAR(law->Energy(0.0), 0.0, 1e-15);
  CheckEnergyAndStiffness(*law, {-0.3, -0.1, 0.05, 0.15, 0.3, 0.6}, 1e-9);
  EXPECT_THROW(MakeTabulatedLaw({0, 0}, {0, 1}, "bad"), std::invalid_argument);
}

TEST(ForceLaws, TabulatedWithGivenExtrapolationSlopes) {
  // the same table continued past its ends with given slopes (a measured stiffness beyond the
  // data): inside the table the curve is unchanged; beyond, f = f_end + slope (x - x_end)
  // exactly, continuous at the ends, and the energy is still the force's integral
  const std::vector<double> x = {-0.2, 0.0, 0.1, 0.2, 0.4};
  const std::vector<double> f = {-5.0, 0.0, 0.5, 3.0, 10.0};
  auto plain = MakeTabulatedLaw(x, f, "t");
  auto law = MakeTabulatedLaw(x, f, "t", 7.0, 59.0);
  for (double s : {-0.2, -0.1, 0.05, 0.15, 0.3, 0.4}) EXPECT_EQ(law->Force(s), plain->Force(s));
  EXPECT_NEAR(law->Force(0.5), 10.0 + 59.0 * 0.1, 1e-12);
  EXPECT_NEAR(law->Force(-0.3), -5.0 - 7.0 * 0.1, 1e-12);
  EXPECT_EQ(law->Stiffness(0.7), 59.0);
  EXPECT_EQ(law->Stiffness(-0.7), 7.0);
  EXPECT_NEAR(law->Force(0.4 + 1e-12), law->Force(0.4 - 1e-12), 1e-9);
  // the energy: the table's inside (quadrature), its analytic integral beyond the kinks (a
  // quadrature across a kink is not accurate to 1e-9)
  CheckEnergyAndStiffness(*law, {-0.19, -0.1, 0.05, 0.3, 0.39}, 1e-9);
  EXPECT_EQ(law->Energy(0.4), plain->Energy(0.4));
  EXPECT_EQ(law->Energy(-0.2), plain->Energy(-0.2));
  for (double s : {0.05, 0.5})
    EXPECT_NEAR(law->Energy(0.4 + s), law->Energy(0.4) + 10.0 * s + 59.0 * s * s / 2, 1e-12);
  for (double s : {-0.05, -0.3})
    EXPECT_NEAR(law->Energy(-0.2 + s), law->Energy(-0.2) - 5.0 * s + 7.0 * s * s / 2, 1e-12);
  // NaN keeps the end slope on that side
  auto upper_only = MakeTabulatedLaw(x, f, "t", std::nan(""), 59.0);
  EXPECT_EQ(upper_only->Stiffness(-0.7), plain->Stiffness(-0.7));
  EXPECT_THROW(MakeTabulatedLaw(x, f, "t", 0.0, HUGE_VAL), std::invalid_argument);
}

TEST(ForceLaws, PolynomialAndLinear) {
  auto p = MakePolynomialLaw({2.0, -1.0, 3.0});  // 2x − x² + 3x³
  EXPECT_NEAR(p->Force(0.5), 1.0 - 0.25 + 0.375, 1e-15);
  CheckEnergyAndStiffness(*p, {-0.7, 0.3, 1.2}, 1e-10);
  auto l = MakeLinearTensionLaw(100);
  EXPECT_DOUBLE_EQ(l->Force(-1), 0);
  EXPECT_DOUBLE_EQ(l->Force(0.02), 2);
  EXPECT_DOUBLE_EQ(l->Energy(0.02), 0.02);
}
