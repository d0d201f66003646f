// Stability guard: the estimate against the exact critical step of a single oscillator (and
// against simulation just below/above it), and a conservative bound on a chain whose true
// highest frequency comes from an eigen-decomposition.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "mjm/core/integrator.hpp"
#include "mjm/core/stability.hpp"
#include "test_util.hpp"
#include "tissues/spring_dashpot.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

constexpr double kL0 = 1000.0;  // [m]

Model SingleOscillator(double k, double c, IntegratorKind integ) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  // a long spring (L0 = 1 km) keeps the point-to-point geometry linear while the
  // amplitude grows from 1 cm to 100 m
  m.bodies.push_back(FreeBody("mass", 1.0, Vec3(1, 1, 1), Vec3(kL0 + 0.01, 0, 0)));
  m.elements.push_back(
      std::make_unique<SpringDashpot>("s", m, 0, Vec3::Zero(), 1, Vec3::Zero(), k, c, kL0));
  m.settings.integrator = integ;
  m.Finalize();
  return m;
}

// Largest |x − L0| over n symplectic-Euler steps of size h.
double MaxAmplitude(Model& m, double h, int n) {
  Data d(m);
  InitializeState(m, d);
  double amax = 0;
  for (int i = 0; i < n && std::isfinite(amax); ++i) {
    StepSymplecticEuler(m, d, h);
    amax = std::max(amax, std::abs(d.x[0] - kL0));
  }
  return amax;
}

}  // namespace

TEST(StabilityGuard, SingleSpringEqualsTwoOverOmega) {
  Model m = SingleOscillator(100.0, 0.0, IntegratorKind::kSymplecticEuler);
  const StabilityEstimate e = EstimateCriticalStep(m, IntegratorKind::kSymplecticEuler);
  EXPECT_NEAR(e.dt_critical, 2.0 / 10.0, 1e-12);
  EXPECT_EQ(e.body, "mass");
  EXPECT_EQ(e.element, "s");
  // The estimate is the real boundary: bounded just below it, exponential growth just above.
  EXPECT_LT(MaxAmplitude(m, 0.99 * e.dt_critical, 5000), 100 * 0.01);
  EXPECT_GT(MaxAmplitude(m, 1.01 * e.dt_critical, 5000), 1e4 * 0.01);
}

TEST(StabilityGuard, DampingShrinksTheCriticalStepAsJuryCriterionPredicts) {
  const double zeta = 0.5;
  Model m = SingleOscillator(100.0, 2 * zeta * 10.0, IntegratorKind::kSymplecticEuler);
  const StabilityEstimate e = EstimateCriticalStep(m, IntegratorKind::kSymplecticEuler);
  EXPECT_NEAR(e.dt_critical, 2.0 / 10.0 * (std::sqrt(1 + zeta * zeta) - zeta), 1e-12);
  EXPECT_LT(MaxAmplitude(m, 0.99 * e.dt_critical, 5000), 100 * 0.01);
  EXPECT_GT(MaxAmplitude(m, 1.01 * e.dt_critical, 5000), 1e4 * 0.01);
}

TEST(StabilityGuard, ChainEstimateIsConservativeButClose) {
  // N masses in a line, the first tied to ground; springs of varying stiffness and masses.
  const int N = 8;
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  std::vector<double> mass(N), k(N);
  for (int i = 0; i < N; ++i) {
    mass[i] = 0.5 + 0.25 * (i % 3);
    k[i] = 1000.0 * (1 + (i % 4));
    m.bodies.push_back(
        FreeBody("b" + std::to_string(i), mass[i], Vec3(1, 1, 1), Vec3(i + 1.0, 0, 0)));
  }
  for (int i = 0; i < N; ++i)
    m.elements.push_back(std::make_unique<SpringDashpot>(
        "s" + std::to_string(i), m, i, Vec3::Zero(), i + 1, Vec3::Zero(), k[i], 0.0, 1.0));
  m.settings.integrator = IntegratorKind::kSymplecticEuler;
  m.Finalize();
  // True ω_max² = largest eigenvalue of M^-1/2 K M^-1/2 (axial motion).
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i) {
    K(i, i) += k[i];
    if (i > 0) {
      K(i - 1, i - 1) += k[i];
      K(i - 1, i) -= k[i];
      K(i, i - 1) -= k[i];
    }
  }
  Eigen::MatrixXd Ms = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i) Ms(i, i) = 1 / std::sqrt(mass[i]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Ms * K * Ms);
  const double dt_true = 2.0 / std::sqrt(es.eigenvalues().maxCoeff());
  const StabilityEstimate e = EstimateCriticalStep(m, IntegratorKind::kSymplecticEuler);
  EXPECT_LE(e.dt_critical, dt_true);
  EXPECT_GE(e.dt_critical, 0.5 * dt_true);
}

TEST(StabilityGuard, Rk4LimitIsLarger) {
  Model m = SingleOscillator(100.0, 0.0, IntegratorKind::kRk4);
  const StabilityEstimate e = EstimateCriticalStep(m, IntegratorKind::kRk4);
  EXPECT_NEAR(e.dt_critical, 2.785 / 10.0, 1e-12);
}
