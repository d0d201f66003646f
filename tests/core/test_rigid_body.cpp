// Torque-free asymmetric rigid body: conservation of angular momentum and kinetic energy,
// and the Dzhanibekov (intermediate-axis) flip period against the closed-form solution of
// Euler's equations in Jacobi elliptic functions (Landau & Lifshitz, Mechanics, §37).
#include <gtest/gtest.h>

#include <cmath>

#include "mjm/core/integrator.hpp"
#include "test_util.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

const Vec3 kI(1.0, 2.0, 3.0);       // principal moments I1 < I2 < I3 [kg m²]
const Vec3 kW0_B(0.05, 2.0, 0.05);  // spin near the intermediate axis [rad/s]

Model TorqueFreeModel(IntegratorKind integ, double dt, double t_end) {
  Model m;
  m.bodies.push_back(FreeBody("tumbler", 1.0, kI));
  m.bodies[0].w_WB0 = kW0_B;  // initial orientation identity: world = body
  m.settings.integrator = integ;
  m.settings.dt = dt;
  m.settings.t_end = t_end;
  m.settings.output_dt = 1e-3;
  m.settings.rtol = 1e-11;
  m.settings.atol = 1e-12;
  m.Finalize();
  return m;
}

// Full period of ω₂(t) from Landau & Lifshitz §37 (T = 4K(k)/λ).
double ElliptiPeriod() {
  double I1 = kI[0], I2 = kI[1], I3 = kI[2];
  const Vec3 Lb = kI.cwiseProduct(kW0_B);
  const double L2 = Lb.squaredNorm();
  const double E = 0.5 * kW0_B.dot(Lb);
  if (L2 < 2 * E * I2) std::swap(I1, I3);  // the formula with axes 1 and 3 exchanged
  const double k2 = (I2 - I1) * (2 * E * I3 - L2) / ((I3 - I2) * (L2 - 2 * E * I1));
  const double lambda = std::sqrt((I3 - I2) * (L2 - 2 * E * I1) / (I1 * I2 * I3));
  return 4 * std::comp_ellint_1(std::sqrt(k2)) / lambda;
}

struct SpinRun {
  std::vector<double> t, w2, L_dev, T_dev;
};

SpinRun SimulateSpin(IntegratorKind integ, double dt, double t_end) {
  const Model m = TorqueFreeModel(integ, dt, t_end);
  Data d(m);
  const Vec3 L0 = kI.cwiseProduct(kW0_B);
  const double T0 = 0.5 * kW0_B.dot(L0);
  Recorder rec([&](const Model&, const Data& data) {
    const BodyKinematics& k = data.kin[0];
    const Vec3 wB = k.R_WB.transpose() * k.w_WB;
    const Vec3 L_W = k.R_WB * kI.cwiseProduct(wB);
    const double T = 0.5 * wB.dot(kI.cwiseProduct(wB));
    return std::vector<double>{wB.y(), (L_W - L0).norm() / L0.norm(), std::abs(T - T0) / T0};
  });
  const RunResult r = mjm::Simulate(m, d, rec, {});
  EXPECT_EQ(r.status, "completed") << r.message;
  SpinRun out;
  out.t = rec.t;
  out.w2 = rec.Column(0);
  auto Ld = rec.Column(1), Td = rec.Column(2);
  out.L_dev = Ld;
  out.T_dev = Td;
  return out;
}

double MaxOf(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

}  // namespace

TEST(TorqueFreeBody, Rk4ConservesMomentumAndEnergy) {
  const SpinRun r = SimulateSpin(IntegratorKind::kRk4, 1e-3, 10.0);
  // RK4 at h = 1 ms, |ω| h = 2e-3: local error ~ (ωh)^5; over 10 s stays far below 1e-8.
  EXPECT_LT(MaxOf(r.L_dev), 1e-8);
  EXPECT_LT(MaxOf(r.T_dev), 1e-8);
}

TEST(TorqueFreeBody, DormandPrinceConservesMomentumAndEnergy) {
  const SpinRun r = SimulateSpin(IntegratorKind::kDormandPrince, 1e-3, 10.0);
  // rtol 1e-11: drift bounded by a few hundred times the tolerance over the run.
  EXPECT_LT(MaxOf(r.L_dev), 1e-8);
  EXPECT_LT(MaxOf(r.T_dev), 1e-8);
}

TEST(TorqueFreeBody, DzhanibekovFlipPeriodMatchesEllipticIntegral) {
  const double T = ElliptiPeriod();
  ASSERT_GT(T, 1.0);
  ASSERT_LT(T, 20.0);
  const SpinRun r = SimulateSpin(IntegratorKind::kDormandPrince, 1e-3, 3.2 * T);
  const auto z = UpwardZeroCrossings(r.t, r.w2);
  ASSERT_GE(z.size(), 2u);
  const double measured = (z.back() - z.front()) / (z.size() - 1);
  // Sampling at 1 ms with linear interpolation of zero crossings: error ≪ 1e-4 relative.
  EXPECT_NEAR(measured, T, 1e-4 * T) << "flips: " << z.size();
}
