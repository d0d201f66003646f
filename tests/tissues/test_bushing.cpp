// 6-DOF linear bushing: the global stiffness at the reference pose equals seed 002 eq. 8,
// K = T k Tᵀ with T = diag(R_WF, R_WF), measured by central differences of the wrench; at a
// large deflection the wrench equals −∇V (finite differences of the potential), and the
// wrenches on the two bodies balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

#include "mjm/core/body_state.hpp"
#include "test_util.hpp"
#include "tissues/linear_bushing.hpp"
#include "tissues/nonlinear_bushing.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

Mat6 LocalStiffness() {
  Mat6 k = Mat6::Zero();
  k.diagonal() << 2000, 5000, 800, 30, 12, 45;
  k(0, 4) = k(4, 0) = 40;  // translation–rotation coupling [N/rad]
  k(1, 2) = k(2, 1) = 300;
  return k;
}

const Quat kQ_AF(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));

// Ground A with the bushing frame F at p_AF rotated by q_AF; body B free with its COM and
// origin at the bushing point, initially coincident with F.
Model BushingModel(const Mat6& k, const Mat6& c) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  const Vec3 p_AF(0.1, 0.2, -0.05);
  m.bodies.push_back(FreeBody("bone", 0.5, Vec3(1e-3, 2e-3, 2.5e-3), p_AF));
  m.bodies[1].q_WB0 = kQ_AF;
  m.elements.push_back(std::make_unique<LinearBushing>("disc", m, 0, p_AF, kQ_AF, 1, Vec3::Zero(),
                                                       Quat::Identity(), k, c));
  m.Finalize();
  return m;
}

// Wrench on body 1 (force, torque about its COM, world) after displacing it by δx and
// rotating it by δφ (world), from state x.
Vec6 WrenchAfter(const Model& m, Data& d, const Eigen::VectorXd& x, const Vec3& dx,
                 const Vec3& dphi, double* V = nullptr) {
  Eigen::VectorXd y = x;
  const auto s = StateOf(y, m.bodies[1]);
  s.p_WBcm() += dx;
  const Quat q = s.q_WB();
  s.set_q_WB(QuatFromRotationVector(dphi) * q);
  Eigen::VectorXd ydot(y.size());
  Evaluate(m, d, 0, y, ydot);
  if (V) *V = d.element_energy[0].potential;
  Vec6 w;
  w << d.wrench[1].f_W[kTissue], d.wrench[1].t_W[kTissue];
  return w;
}

}  // namespace

TEST(LinearBushing, GlobalStiffnessIsTkTransposedSeed002Eq8) {
  const Mat6 k = LocalStiffness();
  const Model m = BushingModel(k, Mat6::Zero());
  Data d(m);
  InitializeState(m, d);
  Mat6 K_fd;
  const double h = 1e-7;
  for (int j = 0; j < 6; ++j) {
    Vec3 dx = Vec3::Zero(), dphi = Vec3::Zero();
    (j < 3 ? dx : dphi)[j % 3] = h;
    const Vec6 wp = WrenchAfter(m, d, d.x, dx, dphi);
    const Vec6 wm = WrenchAfter(m, d, d.x, -dx, -dphi);
    K_fd.col(j) = -(wp - wm) / (2 * h);
  }
  Mat6 T = Mat6::Zero();
  T.topLeftCorner<3, 3>() = T.bottomRightCorner<3, 3>() = kQ_AF.toRotationMatrix();
  const Mat6 K = T * k * T.transpose();
  EXPECT_LT((K_fd - K).cwiseAbs().maxCoeff(), 1e-5 * K.cwiseAbs().maxCoeff())
      << "finite differences:\n"
      << K_fd << "\nT k T^T:\n"
      << K;
}

TEST(LinearBushing, WrenchIsMinusGradientOfPotentialAtLargeDeflection) {
  const Mat6 k = LocalStiffness();
  const Model m = BushingModel(k, Mat6::Zero());
  Data d(m);
  InitializeState(m, d);
  // a large deflection: 20 mm and 0.9 rad
  Eigen::VectorXd x = d.x;
  double V0;
  WrenchAfter(m, d, x, Vec3(0.02, -0.01, 0.015), Vec3(0.5, -0.6, 0.4), &V0);
  {
    const auto s = StateOf(x, m.bodies[1]);
    s.p_WBcm() += Vec3(0.02, -0.01, 0.015);
    s.set_q_WB(QuatFromRotationVector(Vec3(0.5, -0.6, 0.4)) * s.q_WB());
  }
  const Vec6 w = WrenchAfter(m, d, x, Vec3::Zero(), Vec3::Zero());
  const Vec3 f_ground = d.wrench[0].f_W[kTissue];
  const Vec3 t_ground = d.wrench[0].t_W[kTissue];
  const double h = 1e-6;
  Vec6 grad;
  for (int j = 0; j < 6; ++j) {
    Vec3 dx = Vec3::Zero(), dphi = Vec3::Zero();
    (j < 3 ? dx : dphi)[j % 3] = h;
    double Vp, Vm;
    WrenchAfter(m, d, x, dx, dphi, &Vp);
    WrenchAfter(m, d, x, -dx, -dphi, &Vm);
    grad[j] = (Vp - Vm) / (2 * h);
  }
  EXPECT_LT((w + grad).norm(), 1e-6 * grad.norm())
      << "wrench " << w.transpose() << "\n-gradV " << -grad.transpose();
  // Newton's third law: forces opposite, moments about a common point balance.
  EXPECT_LT((f_ground + w.head<3>()).norm(), 1e-9);
  const Vec3 p_ground = d.kin[0].p_WBcm, p_bone = d.kin[1].p_WBcm;
  const Vec3 moment_total = t_ground + w.tail<3>() + (p_bone - p_ground).cross(Vec3(w.head<3>()));
  EXPECT_LT(moment_total.norm(), 1e-9);
}

TEST(LinearBushing, RejectsAsymmetricOrIndefiniteMatrices) {
  Model m;
  m.bodies.push_back(FixedBody("a"));
  m.bodies.push_back(FreeBody("b", 1, Vec3(1, 1, 1)));
  Mat6 k = Mat6::Identity();
  k(0, 1) = 1;
  EXPECT_THROW(LinearBushing("x", m, 0, Vec3::Zero(), Quat::Identity(), 1, Vec3::Zero(),
                             Quat::Identity(), k, Mat6::Zero()),
               std::invalid_argument);
  k = Mat6::Identity();
  k(2, 2) = -1;
  EXPECT_THROW(LinearBushing("x", m, 0, Vec3::Zero(), Quat::Identity(), 1, Vec3::Zero(),
                             Quat::Identity(), k, Mat6::Zero()),
               std::invalid_argument);
}

// A nonlinear bushing's relaxation branch (a standard linear solid) against the closed form of
// its linear ODE: a free mass on a linear law k0 along x with a branch k_m, τ in parallel,
// launched at v0: z = [x, v, q], ż = A z, z(t) = exp(A t) z0 (Eigen's matrix exponential, not
// the integrator). Its dissipated energy is ∫ k_m (x − q)²/τ dt, so the mass's energy decays.
TEST(NonlinearBushing, RelaxationBranchIsAStandardLinearSolid) {
  const double mass = 2.0, k0 = 1000.0, km = 3000.0, tau = 0.02, v0 = 0.5;  // kg, N/m, N/m, s, m/s
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("bone", mass, Vec3(1e-3, 1e-3, 1e-3)));
  m.bodies[1].v_WBo0 = Vec3(v0, 0, 0);
  std::array<ForceLawPtr, 6> laws;
  laws[0] = MakePolynomialLaw({k0});
  Vec6 k_m = Vec6::Zero();
  k_m[0] = km;
  m.elements.push_back(std::make_unique<NonlinearBushing>(
      "disc",
      BushingFrames(m, 0, Vec3::Zero(), Quat::Identity(), 1, Vec3::Zero(), Quat::Identity()), laws,
      Mat6::Zero(), Mat6::Zero(), k_m, tau));
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.rtol = 1e-10;
  m.settings.atol = 1e-13;
  m.settings.dt = 1e-4;
  m.settings.t_end = 0.2;
  m.settings.output_dt = 1e-3;
  m.Finalize();
  ASSERT_EQ(m.num_element_states, 1);
  Data d(m);
  Recorder rec([](const Model& mm, const Data& data) {
    return std::vector<double>{data.kin[1].p_WBcm[0],  // x of the COM, q
                               data.x[mm.num_body_states + mm.element_state_offset[0]]};
  });
  ASSERT_EQ(Simulate(m, d, rec, {}).status, "completed");
  Eigen::Matrix3d A;
  A << 0, 1, 0, -(k0 + km) / mass, 0, km / mass, 1 / tau, 0, -1 / tau;
  double max_err = 0, max_x = 0;
  for (size_t i = 0; i < rec.t.size(); ++i) {
    const Eigen::Vector3d z = (A * rec.t[i]).exp() * Eigen::Vector3d(0, v0, 0);
    max_err = std::max({max_err, std::abs(rec.rows[i][0] - z[0]), std::abs(rec.rows[i][1] - z[2])});
    max_x = std::max(max_x, std::abs(z[0]));
  }
  EXPECT_LT(max_err, 1e-8 * max_x) << "largest |x| " << max_x;
  // the branch has relaxed part of the way: q follows x with a lag, and energy has gone
  EXPECT_GT(max_x, 0.005);
  EXPECT_LT(std::abs(rec.rows.back()[0]), 0.5 * max_x);
}
