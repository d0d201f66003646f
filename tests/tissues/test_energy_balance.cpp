// Energy balance for every element type: kinetic + potential + dissipated − work in stays
// constant (to integrator accuracy) with damping, external loads, gravity and a driven body.
// Also force = −dV/dL for the spring-dashpot.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "test_util.hpp"
#include "tissues/joint_friction.hpp"
#include "tissues/joint_limit.hpp"
#include "tissues/ligament.hpp"
#include "tissues/linear_bushing.hpp"
#include "tissues/nonlinear_bushing.hpp"
#include "tissues/spring_dashpot.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

Model TwoBodyChain(bool bushing) {
  Model m;
  Body torso = FixedBody("torso");
  torso.kind = BodyKind::kPrescribed;
  torso.motion[0] = {PrescribedKind::kAcceleration,
                     std::make_shared<HalfSinePulse>(-50.0, 0.05, 0.1)};
  torso.motion[4] = {PrescribedKind::kPosition, std::make_shared<Sine>(0.1, 2.0, 0.0, 0.0)};
  m.bodies.push_back(torso);
  Body b1 = FreeBody("b1", 0.8, Vec3(2e-3, 3e-3, 4e-3), Vec3(0.0, 0.0, 0.1));
  b1.p_BoBcm_B = Vec3(0.01, 0.0, 0.02);
  b1.w_WB0 = Vec3(0.5, -1.0, 2.0);
  m.bodies.push_back(b1);
  m.bodies.push_back(FreeBody("b2", 1.5, Vec3(5e-3, 6e-3, 7e-3), Vec3(0.02, 0.01, 0.22)));
  if (bushing) {
    Mat6 k = Mat6::Zero(), c = Mat6::Zero();
    k.diagonal() << 4e3, 3e3, 8e3, 20, 30, 25;
    k(0, 4) = k(4, 0) = 10;
    c.diagonal() << 5, 5, 5, 0.02, 0.02, 0.02;
    const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
    m.elements.push_back(std::make_unique<LinearBushing>("j1", m, 0, Vec3(0, 0, 0.05), q, 1,
                                                         Vec3(0, 0, -0.05), q, k, c));
    m.elements.push_back(
        std::make_unique<LinearBushing>("j2", m, 1, Vec3(0, 0, 0.06), Quat::Identity(), 2,
                                        Vec3(-0.02, -0.01, -0.06), Quat::Identity(), k, c));
  } else {
    for (int i = 0; i < 3; ++i) {
      const Vec3 off(0.03 * std::cos(2.1 * i), 0.03 * std::sin(2.1 * i), 0);
      m.elements.push_back(std::make_unique<SpringDashpot>("a" + std::to_string(i), m, 0, off, 1,
                                                           off, 3e3, 4.0, 0.1));
      m.elements.push_back(std::make_unique<SpringDashpot>("b" + std::to_string(i), m, 1, off, 2,
                                                           off, 2e3, 3.0, 0.12));
    }
  }
  Load push;
  push.name = "push";
  push.body = 2;
  push.p_BoP_B = Vec3(0.01, 0, 0);
  push.direction = Vec3(0, 1, 0);
  push.direction_in_body = true;
  push.magnitude = std::make_shared<Sine>(3.0, 5.0, 0.0, 0.0);
  m.loads.push_back(push);
  m.gravity = Vec3(0, 0, -kStandardGravity);
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.rtol = 1e-10;
  m.settings.atol = 1e-12;
  m.settings.dt = 1e-4;
  m.settings.t_end = 0.5;
  m.settings.output_dt = 1e-3;
  m.Finalize();
  return m;
}

// Checks the balance and returns the largest |value| of every tissues.csv channel.
std::vector<double> CheckBalance(const Model& m) {
  Data d(m);
  std::vector<double> peak(m.num_element_outputs, 0.0);
  double e0 = NAN, max_dev = 0, max_scale = 0, min_diss_rate = 0;
  Recorder rec([&](const Model& mm, const Data& data) {
    const EnergyState e = CurrentEnergy(mm, data);
    if (std::isnan(e0)) e0 = e.Balance();
    max_dev = std::max(max_dev, std::abs(e.Balance() - e0));
    max_scale = std::max(max_scale, e.kinetic + std::abs(e.potential) + std::abs(e.work_in));
    min_diss_rate = std::min(min_diss_rate, data.xdot[mm.dissipation_state]);
    for (size_t i = 0; i < peak.size(); ++i)
      peak[i] = std::max(peak[i], std::abs(data.element_out[i]));
    return std::vector<double>{};
  });
  const RunResult r = Simulate(m, d, rec, {});
  EXPECT_EQ(r.status, "completed") << r.message;
  EXPECT_GT(r.energy.dissipated, 0);
  EXPECT_GT(std::abs(r.energy.work_in), 0);
  EXPECT_LT(max_dev, 1e-7 * max_scale) << "scale " << max_scale;
  EXPECT_GE(min_diss_rate, 0.0);  // dissipated power never negative
  return peak;
}

}  // namespace

TEST(EnergyBalance, SpringDashpotsWithDrivenBaseLoadsAndGravity) {
  CheckBalance(TwoBodyChain(false));
}

TEST(EnergyBalance, BushingsWithDrivenBaseLoadsAndGravity) {
  CheckBalance(TwoBodyChain(true));
}

TEST(EnergyBalance, NonlinearBushingJointLimitFrictionAndWrappedDampedLigament) {
  Model m = TwoBodyChain(false);
  m.elements.clear();
  // nonlinear bushing torso–b1: tabulated flexion curve, cubic polynomial elsewhere
  std::array<ForceLawPtr, 6> laws;
  for (int i = 0; i < 3; ++i) laws[i] = MakePolynomialLaw({3e3, 0.0, 4e7});
  laws[3] = MakePolynomialLaw({15.0, 0.0, 300.0});
  laws[4] = MakeTabulatedLaw({-0.3, -0.1, 0.0, 0.1, 0.3}, {-30, -2, 0, 1.5, 20}, "flex");
  laws[5] = MakePolynomialLaw({20.0, 5.0});
  Mat6 c = Mat6::Zero();
  c.diagonal() << 5, 5, 5, 0.02, 0.02, 0.02;
  m.elements.push_back(
      std::make_unique<NonlinearBushing>("disc",
                                         BushingFrames(m, 0, Vec3(0, 0, 0.05), Quat::Identity(), 1,
                                                       Vec3(0, 0, -0.05), Quat::Identity()),
                                         laws, Mat6::Zero(), c));
  // joint limit b1–b2 about y, limits close to the start so it engages
  m.elements.push_back(std::make_unique<JointLimit>(
      "limit",
      BushingFrames(m, 1, Vec3(0, 0, 0.06), Quat::Identity(), 2, Vec3(-0.02, -0.01, -0.06),
                    Quat::Identity()),
      Vec3::UnitY(), JointLimitParams{0.5, 30.0, 0.5, 30.0, -0.05, 0.05, 0.01}));
  m.elements.push_back(std::make_unique<LinearBushing>(
      "hold", m, 1, Vec3(0, 0, 0.06), Quat::Identity(), 2, Vec3(-0.02, -0.01, -0.06),
      Quat::Identity(),
      [] {
        Mat6 k = Mat6::Zero();
        k.diagonal() << 5e3, 5e3, 5e3, 0, 0, 0;
        return k;
      }(),
      Mat6::Zero()));
  // a damped Blankevoort ligament from the torso over a cylinder on b1 to b2
  WrapObstacle w;
  w.kind = WrapObstacle::Kind::kCylinder;
  w.body = 1;
  w.p_BoC_B = Vec3(0.035, 0.0, 0.0);  // the straight line passes through the axis
  w.axis_B = Vec3::UnitY();
  w.radius = 0.012;
  w.segment = 0;
  TissuePath path(m, {{0, Vec3(0.03, 0, 0.06)}, {2, Vec3(0.03, 0, 0.0)}}, {w});
  const double L_init = path.InitialLength(m);
  m.elements.push_back(
      std::make_unique<Ligament>("lig", std::move(path), MakeBlankevoortLaw(2000, 0.03),
                                 LawVariable::kStrain, 0.97 * L_init, 3.0, std::nullopt));
  // dry friction b1–b2 about x (regularised Coulomb): it only dissipates
  m.elements.push_back(
      std::make_unique<JointFriction>("friction",
                                      BushingFrames(m, 1, Vec3(0, 0, 0.06), Quat::Identity(), 2,
                                                    Vec3(-0.02, -0.01, -0.06), Quat::Identity()),
                                      Vec3::UnitX(), JointFrictionParams{0.02, 0.5, 0.001}));
  m.Finalize();
  const std::vector<double> peak = CheckBalance(m);
  // the interesting regimes were visited: the limit torque engaged, the ligament wrapped
  const int limit_torque = m.element_output_offset[1] + 1;
  const int lig_force = m.element_output_offset[3] + 4,
            lig_wrapped = m.element_output_offset[3] + 9;
  EXPECT_GT(peak[limit_torque], 0.05);
  EXPECT_GT(peak[lig_force], 0.1);
  EXPECT_EQ(peak[lig_wrapped], 1.0);
  EXPECT_GT(peak[m.element_output_offset[4] + 1], 0.01);  // friction slipped (|τ| near 0.02)
}

// The relaxation branches' stored energy ½ k_m (u − q)² and their dashpots' k_m (u − q)²/τ
// enter the balance like every other element's.
TEST(EnergyBalance, NonlinearBushingWithRelaxationBranches) {
  Model m = TwoBodyChain(false);
  m.elements.clear();
  std::array<ForceLawPtr, 6> laws;
  for (int i = 0; i < 3; ++i) laws[i] = MakePolynomialLaw({3e3, 0.0, 4e7});
  for (int i = 3; i < 6; ++i) laws[i] = MakePolynomialLaw({15.0, 0.0, 300.0});
  Vec6 k_m;
  k_m << 2e3, 0, 1e3, 10, 25, 0;  // branches on four axes [N/m, N·m/rad]
  for (int e = 0; e < 2; ++e)
    m.elements.push_back(std::make_unique<NonlinearBushing>(
        "disc" + std::to_string(e),
        BushingFrames(m, e, Vec3(0, 0, e ? 0.06 : 0.05), Quat::Identity(), e + 1,
                      e ? Vec3(-0.02, -0.01, -0.06) : Vec3(0, 0, -0.05), Quat::Identity()),
        laws, Mat6::Zero(), Mat6::Zero(), k_m, e ? 0.05 : 0.01));
  m.Finalize();
  ASSERT_EQ(m.num_element_states, 8);
  CheckBalance(m);  // the only dissipation is the branches': its total must be > 0
}

TEST(SpringDashpot, ForceIsMinusDerivativeOfPotential) {
  Model m;
  m.bodies.push_back(FixedBody("a"));
  m.bodies.push_back(FreeBody("b", 1, Vec3(1, 1, 1), Vec3(0.3, 0.4, 0.0)));  // L = 0.5
  m.elements.push_back(
      std::make_unique<SpringDashpot>("s", m, 0, Vec3::Zero(), 1, Vec3::Zero(), 250.0, 0.0, 0.4));
  m.Finalize();
  Data d(m);
  InitializeState(m, d);
  const Vec3 f = d.wrench[1].f_W[kTissue];
  EXPECT_NEAR(d.element_out[0], 0.5, 1e-15);          // length
  EXPECT_NEAR(d.element_out[2], 250.0 * 0.1, 1e-12);  // tension k (L − L0)
  const double h = 1e-7;
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd y = d.x, ydot(d.x.size());
    y[j] += h;
    Evaluate(m, d, 0, y, ydot);
    const double Vp = d.element_energy[0].potential;
    y[j] -= 2 * h;
    Evaluate(m, d, 0, y, ydot);
    const double Vm = d.element_energy[0].potential;
    EXPECT_NEAR(f[j], -(Vp - Vm) / (2 * h), 1e-6);
  }
}

TEST(SpringDashpot, RejectsBadParameters) {
  Model m;
  m.bodies.push_back(FixedBody("a"));
  m.bodies.push_back(FreeBody("b", 1, Vec3(1, 1, 1)));
  EXPECT_THROW(SpringDashpot("s", m, 0, Vec3::Zero(), 1, Vec3::Zero(), -1.0, 0.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(SpringDashpot("s", m, 0, Vec3::Zero(), 1, Vec3::Zero(), 1.0, -2.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(SpringDashpot("s", m, 0, Vec3::Zero(), 0, Vec3::Zero(), 1.0, 0.0, 1.0),
               std::invalid_argument);
}
