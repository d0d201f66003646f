// Mass–spring–damper on a spring-dashpot element against the closed-form response, for
// under-, critically and over-damped cases; frequency and damping ratio measured from the
// simulated signal.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"
#include "tissues/spring_dashpot.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

constexpr double kM = 1.0, kK = 100.0, kL0 = 1.0, kX0 = 0.1;  // ω = 10 rad/s
const double kOmega = std::sqrt(kK / kM);

Model Oscillator(double zeta, IntegratorKind integ, double dt, double t_end, double out_dt) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("mass", kM, Vec3(1, 1, 1), Vec3(kL0 + kX0, 0, 0)));
  const double c = 2 * zeta * std::sqrt(kK * kM);
  m.elements.push_back(
      std::make_unique<SpringDashpot>("spring", m, 0, Vec3::Zero(), 1, Vec3::Zero(), kK, c, kL0));
  m.settings.integrator = integ;
  m.settings.dt = dt;
  m.settings.t_end = t_end;
  m.settings.output_dt = out_dt;
  m.settings.rtol = 1e-12;
  m.settings.atol = 1e-14;
  m.Finalize();
  return m;
}

// x(t) − L0 of ẍ + 2ζωẋ + ω²x = 0 from x0, v0 = 0.
double Analytic(double zeta, double t) {
  const double w = kOmega;
  if (zeta < 1) {
    const double wd = w * std::sqrt(1 - zeta * zeta);
    return std::exp(-zeta * w * t) *
           (kX0 * std::cos(wd * t) + zeta * w * kX0 / wd * std::sin(wd * t));
  }
  if (zeta == 1) return (kX0 + w * kX0 * t) * std::exp(-w * t);
  const double s = std::sqrt(zeta * zeta - 1);
  const double r1 = -w * (zeta - s), r2 = -w * (zeta + s);
  const double B = -r1 * kX0 / (r2 - r1), A = kX0 - B;
  return A * std::exp(r1 * t) + B * std::exp(r2 * t);
}

std::pair<std::vector<double>, std::vector<double>> RunOscillator(double zeta, double t_end) {
  const Model m = Oscillator(zeta, IntegratorKind::kDormandPrince, 1e-3, t_end, 1e-3);
  Data d(m);
  Recorder rec([](const Model&, const Data& data) {
    return std::vector<double>{data.kin[1].p_WBcm.x() - kL0};
  });
  const RunResult r = Simulate(m, d, rec, {});
  EXPECT_EQ(r.status, "completed");
  return {rec.t, rec.Column(0)};
}

}  // namespace

class DampedOscillator : public ::testing::TestWithParam<double> {};

TEST_P(DampedOscillator, MatchesClosedForm) {
  const double zeta = GetParam();
  auto [t, x] = RunOscillator(zeta, 3.0);
  double err = 0;
  for (size_t i = 0; i < t.size(); ++i) err = std::max(err, std::abs(x[i] - Analytic(zeta, t[i])));
  // dopri5 at rtol 1e-12: 1e-7 m on a 0.1 m amplitude leaves room for sampling round-off only
  EXPECT_LT(err, 1e-7) << "zeta " << zeta;
}

INSTANTIATE_TEST_SUITE_P(UnderCriticalOver, DampedOscillator,
                         ::testing::Values(0.05, 0.3, 1.0, 2.0));

TEST(DampedOscillatorSignal, FrequencyAndDampingRatioFromTheSignal) {
  const double zeta = 0.05;
  auto [t, x] = RunOscillator(zeta, 6.0);
  // damped frequency from upward zero crossings
  const auto z = UpwardZeroCrossings(t, x);
  ASSERT_GE(z.size(), 5u);
  const double Td = (z.back() - z.front()) / (z.size() - 1);
  const double wd_expected = kOmega * std::sqrt(1 - zeta * zeta);
  EXPECT_NEAR(2 * kPi / Td, wd_expected, 1e-4 * wd_expected);
  // damping ratio from the logarithmic decrement between successive maxima
  std::vector<double> peaks;
  for (size_t i = 1; i + 1 < x.size(); ++i)
    if (x[i] > x[i - 1] && x[i] >= x[i + 1]) peaks.push_back(x[i]);
  ASSERT_GE(peaks.size(), 5u);
  const double n = peaks.size() - 1;
  const double delta = std::log(peaks.front() / peaks.back()) / n;
  const double zeta_measured = delta / std::sqrt(4 * kPi * kPi + delta * delta);
  // peaks sampled at 1 ms: the sampled maximum is within (ω_d·0.5 ms)²/2 ≈ 1e-5 of the true one
  EXPECT_NEAR(zeta_measured, zeta, 2e-4);
}

// A profiled run counts each rejected adaptive step at the state with the largest scaled
// error, summed by what owns it (RunResult::profile.rejected_steps): of two undamped
// oscillators, ω = 1000 and 10 rad/s, started with a step of 1 ms (ω h = 1 for the fast one),
// every rejection is the fast body's — dopri5's error estimate scales as (ω h)⁵, 10¹⁰ times
// smaller for the slow one at any step — and without profiling nothing is counted.
TEST(AdaptiveSteps, RejectionsAreCountedWhereTheErrorIsLargest) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("fast", 1.0, Vec3(1, 1, 1), Vec3(kL0 + kX0, 0, 0)));
  m.bodies.push_back(FreeBody("slow", 1.0, Vec3(1, 1, 1), Vec3(0, kL0 + kX0, 0)));
  m.elements.push_back(std::make_unique<SpringDashpot>("fast_spring", m, 0, Vec3::Zero(), 1,
                                                       Vec3::Zero(), 1e6, 0.0, kL0));
  m.elements.push_back(std::make_unique<SpringDashpot>("slow_spring", m, 0, Vec3::Zero(), 2,
                                                       Vec3::Zero(), kK, 0.0, kL0));
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.dt = 1e-3;
  m.settings.t_end = 0.05;
  m.settings.output_dt = 1e-2;
  m.settings.rtol = 1e-8;
  m.settings.atol = 1e-10;
  m.Finalize();
  for (const int every : {1, 0}) {
    Data d(m);
    Recorder rec([](const Model&, const Data&) { return std::vector<double>{}; });
    RunControl control;
    control.profile_every = every;
    const RunResult r = Simulate(m, d, rec, control);
    ASSERT_EQ(r.status, "completed") << r.message;
    if (every == 0) {
      EXPECT_TRUE(r.profile.rejected_steps.empty());
      continue;
    }
    ASSERT_EQ(r.profile.rejected_steps.size(), 1u);
    EXPECT_EQ(r.profile.rejected_steps[0].first, "fast");
    EXPECT_GT(r.profile.rejected_steps[0].second, 0);
    std::printf("[measured] rejected steps, all the fast body's: %ld of %ld steps\n",
                r.profile.rejected_steps[0].second, r.steps);
  }
}
