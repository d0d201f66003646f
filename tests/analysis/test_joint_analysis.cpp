// Joint analyses: the linearised stiffness of a pre-tensioned spring against its closed form
// (material + geometric stiffness), the centre of stiffness of one spring and of a symmetric
// pair, the muscle-based joint stiffness R = BᵀK_M B + Γ against the analytic moment arm of a
// straight muscle and against differentiated joint torques, and laxity tests against a linear
// spring and against the Nightingale (2007) C4–C5 corridor after calibration.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "mjm/analysis/joint_analysis.hpp"
#include "mjm/analysis/laxity.hpp"
#include "mjm/core/body_state.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/data_path.hpp"
#include "test_util.hpp"
#include "tissues/linear_bushing.hpp"
#include "tissues/muscle.hpp"
#include "tissues/nonlinear_bushing.hpp"
#include "tissues/spring_dashpot.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

// ground (0) and a free body (1) at p_B; a spring from P on ground to Q on the body.
Model SpringModel(const Vec3& P, const Vec3& p_B, const Vec3& q_B, double k, double L0) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("bone", 1.0, Vec3(1e-3, 2e-3, 3e-3), p_B));
  m.elements.push_back(std::make_unique<SpringDashpot>("s", m, 0, P, 1, q_B, k, 3.0, L0));
  m.Finalize();
  return m;
}

}  // namespace

TEST(JointStiffness, PretensionedSpringMatchesMaterialPlusGeometricStiffness) {
  const Vec3 P(0.01, -0.03, 0.02), p_B(0.05, 0.04, -0.01), q_B(0.01, 0.02, 0.0);
  const double k = 2000, L0 = 0.06;
  const Model m = SpringModel(P, p_B, q_B, k, L0);
  Data d(m);
  InitializeState(m, d);
  JointFrame j;
  j.body_a = 0;
  j.body_b = 1;
  j.p_WO = Vec3(0.02, 0.01, 0.0);
  const JointStiffness js = LinearizeJoint(m, d, j);
  // closed form: Q in world, u from P to Q, tension T
  const Vec3 Q = p_B + q_B, dv = Q - P;
  const double L = dv.norm();
  const Vec3 u = dv / L;
  const double T = k * (L - L0);
  const Mat3 kg = k * u * u.transpose() + T / L * (Mat3::Identity() - u * u.transpose());
  const Vec3 r = Q - j.p_WO, F = -T * u;
  Mat6 K;
  K.topLeftCorner<3, 3>() = kg;
  K.topRightCorner<3, 3>() = -kg * Skew(r);
  K.bottomLeftCorner<3, 3>() = Skew(r) * kg + Skew(F);  // moment arm of F changes with δp
  K.bottomRightCorner<3, 3>() = -Skew(r) * kg * Skew(r) - Skew(F) * Skew(r);
  EXPECT_LT((js.K - K).cwiseAbs().maxCoeff(), 1e-5 * K.cwiseAbs().maxCoeff()) << js.K << "\n\n"
                                                                              << K;
  // damping: c u uᵀ at Q
  const Mat3 cg = 3.0 * u * u.transpose();
  EXPECT_LT((js.C.topLeftCorner<3, 3>() - cg).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(js.elements.size(), 1u);
}

TEST(CentreOfStiffness, SingleSpringIsItsAttachmentPoint) {
  const Vec3 P(0.0, -0.05, 0.0), p_B(0.02, 0.03, 0.01), q_B(0.01, -0.01, 0.02);
  const Model m = SpringModel(P, p_B, q_B, 1500, 0.05);  // pre-tensioned: full-rank K_tt
  Data d(m);
  InitializeState(m, d);
  JointFrame j;
  j.body_a = 0;
  j.body_b = 1;
  j.p_WO = Vec3(-0.01, 0.02, 0.03);
  j.R_WF = Eigen::AngleAxisd(0.6, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  const CentreOfStiffness c = FindCentreOfStiffness(LinearizeJoint(m, d, j).K, j);
  EXPECT_LT((c.p_W - (p_B + q_B)).norm(), 1e-6);
  EXPECT_LT(c.coupling_left, 1e-6);
}

TEST(CentreOfStiffness, SymmetricPairLiesOnTheSymmetryAxis) {
  // two equal springs mirrored about the y axis (x → −x)
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("bone", 1.0, Vec3(1e-3, 1e-3, 1e-3), Vec3(0.0, 0.0, 0.0)));
  for (int s : {+1, -1})
    m.elements.push_back(
        std::make_unique<SpringDashpot>(s > 0 ? "r" : "l", m, 0, Vec3(s * 0.04, -0.05, 0.01), 1,
                                        Vec3(s * 0.02, 0.01, 0.01), 1000, 0.0, 0.05));
  m.Finalize();
  Data d(m);
  InitializeState(m, d);
  JointFrame j;
  j.body_a = 0;
  j.body_b = 1;
  j.p_WO = Vec3(0.03, 0.0, 0.0);
  const CentreOfStiffness c = FindCentreOfStiffness(LinearizeJoint(m, d, j).K, j);
  EXPECT_NEAR(c.p_W.x(), 0.0, 1e-7);
}

namespace {

// Straight muscle from P (ground) to Q on a body hinged at O by a stiff bushing.
Model MuscleLever(double activation) {
  Model m;
  m.bodies.push_back(FixedBody("humerus"));
  m.bodies.push_back(FreeBody("forearm", 1.0, Vec3(1e-3, 5e-3, 5e-3), Vec3::Zero()));
  MuscleParams p;
  p.max_force = 300;
  p.optimal_length = 0.1;
  p.tendon_slack = 0.15;
  p.initial_activation = activation;
  TissuePath path(m, {{0, Vec3(0.02, 0.25, 0.0)}, {1, Vec3(0.04, 0.015, 0.0)}}, {});
  m.elements.push_back(
      std::make_unique<HillMuscle>("biceps", m, std::move(path), p, MakeConstant(activation)));
  m.Finalize();
  return m;
}

}  // namespace

TEST(MuscleJointStiffness, MatchesTheAnalyticMomentArmAndCurvature) {
  const Model m = MuscleLever(0.5);
  Data d(m);
  InitializeState(m, d);
  JointFrame j;
  j.body_a = 0;
  j.body_b = 1;
  const MuscleJointStiffness ms = MuscleStiffness(m, d, j);
  ASSERT_EQ(ms.muscles.size(), 1u);
  // x(θ) = |O + Rz(θ) r − P| about z: x' = d·d'/x, x'' = (d'·d' + d·d'')/x − (d·d')²/x³
  const Vec3 P(0.02, 0.25, 0.0), r(0.04, 0.015, 0.0), ez = Vec3::UnitZ();
  const Vec3 dv = r - P, d1 = ez.cross(r), d2 = ez.cross(ez.cross(r));
  const double x = dv.norm();
  const double x1 = dv.dot(d1) / x,
               x2 = (d1.dot(d1) + dv.dot(d2)) / x - std::pow(dv.dot(d1), 2) / (x * x * x);
  EXPECT_NEAR(ms.B(0, 5), x1, 1e-8);
  const double phi = ms.phi[0];
  EXPECT_GT(phi, 10.0);
  EXPECT_NEAR(ms.K_M[0], 23.4 * phi / 0.1, 1e-9);  // seed 004 eq. 7
  const double Rzz = x1 * x1 * ms.K_M[0] + phi * x2;
  EXPECT_NEAR(ms.R(5, 5), Rzz, 2e-4 * std::abs(Rzz));
  // and the whole matrix against dT/dq of T(q) = ∇x(q)ᵀ Φ(q), Φ = φ + K_M (x(q) − x(0)), in
  // the same coordinates q (one rigid displacement δp, rotation vector δθ about O)
  auto length_at = [&](const Vec6& q) {
    Model mm = MuscleLever(0.5);
    Data dd(mm);
    InitializeState(mm, dd);
    const auto s = StateOf(dd.x, mm.bodies[1]);  // the body's COM is at O = 0
    s.p_WBcm() = QuatFromRotationVector(q.tail<3>()) * Vec3(s.p_WBcm()) + q.head<3>();
    s.set_q_WB(QuatFromRotationVector(q.tail<3>()) * s.q_WB());
    Evaluate(mm, dd, 0, dd.x, dd.xdot);
    return dd.element_out[0];
  };
  auto torque = [&](const Vec6& q) {
    Vec6 T;
    const double hi = 1e-6;
    for (int c = 0; c < 6; ++c) {
      Vec6 e = Vec6::Zero();
      e[c] = hi;
      T[c] = (length_at(q + e) - length_at(q - e)) / (2 * hi);
    }
    return Vec6(T * (phi + ms.K_M[0] * (length_at(q) - x)));
  };
  Mat6 R_fd;
  const double h = 1e-4;
  for (int c = 0; c < 6; ++c) {
    Vec6 e = Vec6::Zero();
    e[c] = h;
    R_fd.col(c) = (torque(e) - torque(-e)) / (2 * h);
  }
  EXPECT_LT((ms.R - R_fd).cwiseAbs().maxCoeff(), 1e-3 * ms.R.cwiseAbs().maxCoeff())
      << ms.R << "\n\n"
      << R_fd;
}

TEST(Laxity, LinearSpringGivesForceOverStiffness) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("bone", 0.5, Vec3(1e-3, 1e-3, 1e-3), Vec3(0.1, 0, 0)));
  Mat6 k = Mat6::Zero(), c = Mat6::Zero();
  k.diagonal() << 4000, 4000, 4000, 20, 20, 20;
  m.elements.push_back(std::make_unique<LinearBushing>("b", m, 0, Vec3(0.1, 0, 0), Quat::Identity(),
                                                       1, Vec3::Zero(), Quat::Identity(), k, c));
  m.Finalize();
  LaxitySpec s;
  s.body = 1;
  s.moment = false;
  s.direction = Vec3::UnitX();
  s.max_load = 10;  // [N]
  s.steps = 4;
  const auto rows = RunLaxity(m, s, RelaxOptions{});
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& r : rows) {
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.displacement, r.load / 4000, 1e-8);  // residual force 1e-6 N / 4000 N/m
  }
}

namespace {

struct Curve {
  std::vector<double> moment, rotation_deg;
};

std::map<std::string, Curve> Nightingale(const std::string& segment) {
  const CsvText t = ReadCsvText(
      mjm::ResolveDataPath("shared:reference/cervical/nightingale2007_moment_rotation.csv", ""),
      "nightingale2007_moment_rotation.csv");
  std::map<std::string, Curve> out;  // key "flex/average" …
  for (const auto& r : t.rows) {
    if (r[1] != segment) continue;
    Curve& c = out[r[0] + "/" + r[2]];
    c.moment.push_back(std::stod(r[3]));
    c.rotation_deg.push_back(std::stod(r[4]));
  }
  return out;
}

// Linear interpolation in a digitised curve; beyond its ends (the corridor bounds were
// digitised to 3.47–3.52 N·m, not exactly 3.5) linear extrapolation from the end segment.
double Interp(std::vector<double> x, std::vector<double> y, double at) {
  std::vector<size_t> order(x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> xs, ys;
  for (size_t i : order) xs.push_back(x[i]), ys.push_back(y[i]);
  size_t i = 1;
  while (i + 1 < xs.size() && at > xs[i]) ++i;
  return ys[i - 1] + (ys[i] - ys[i - 1]) * (at - xs[i - 1]) / (xs[i] - xs[i - 1]);
}

}  // namespace

namespace {

// C4 on C5 held, joined by a bushing whose flexion–extension law is Nightingale et al.'s (2007)
// measured C4–C5 average curve itself (moment as a monotone cubic of rotation, extension
// points mirrored into negative rotations)
void NightingaleC4C5(Model& m, std::map<std::string, Curve>& data) {
  data = Nightingale("C45");
  std::vector<std::pair<double, double>> pts;  // (rotation rad, moment N·m)
  for (const char* dir : {"flex", "ext"}) {
    const Curve& c = data[std::string(dir) + "/average"];
    for (size_t i = 0; i < c.moment.size(); ++i)
      if (std::abs(c.moment[i]) > 1e-3) pts.push_back({c.rotation_deg[i] * kPi / 180, c.moment[i]});
  }
  pts.push_back({0.0, 0.0});
  std::sort(pts.begin(), pts.end());
  std::vector<double> th, mo;
  for (auto& p : pts) th.push_back(p.first), mo.push_back(p.second);
  std::array<ForceLawPtr, 6> laws;
  for (int i = 0; i < 3; ++i) laws[i] = MakePolynomialLaw({2e5});  // 200 N/mm in translation
  laws[3] = MakePolynomialLaw({20.0});  // lateral bending, axial rotation
  laws[5] = MakePolynomialLaw({20.0});
  laws[4] = MakeTabulatedLaw(th, mo, "Nightingale 2007 C4-C5 average");
  m.bodies.push_back(FixedBody("C5"));
  Body c4 = FreeBody("C4", 0.379, Vec3(2e-4, 2e-4, 3e-4), Vec3(0, 0, 0.0));
  c4.p_BoBcm_B = Vec3(0, 0, 0.01);  // centre of mass 10 mm above the joint centre
  m.bodies.push_back(c4);
  Mat6 c = Mat6::Zero();
  m.elements.push_back(std::make_unique<NonlinearBushing>(
      "C4C5",
      BushingFrames(m, 0, Vec3::Zero(), Quat::Identity(), 1, Vec3::Zero(), Quat::Identity()), laws,
      Mat6::Zero(), c));
  m.Finalize();
}

// The laxity test of that segment: ±3.5 N·m about y (flexion positive) in 7 steps
LaxitySpec NightingaleLaxity() {
  LaxitySpec s;
  s.body = 1;
  s.moment = true;
  s.direction = Vec3::UnitY();
  s.max_load = 3.5;
  s.steps = 7;
  return s;
}

}  // namespace

TEST(Calibration, C4C5BushingFromNightingaleReproducesTheCurveWithinItsCorridor) {
  Model m;
  std::map<std::string, Curve> data;
  NightingaleC4C5(m, data);
  const LaxitySpec s = NightingaleLaxity();
  RelaxOptions opt;
  opt.torque_tol = 1e-6;
  const auto rows = RunLaxity(m, s, opt);
  int checked = 0;
  for (const auto& r : rows) {
    if (r.load == 0) continue;
    ASSERT_TRUE(r.converged) << r.load;
    const std::string dir = r.load > 0 ? "flex" : "ext";
    const double rot = r.rotation * 180 / kPi;
    const double avg =
        Interp(data[dir + "/average"].moment, data[dir + "/average"].rotation_deg, r.load);
    const double lo =
        Interp(data[dir + "/lower"].moment, data[dir + "/lower"].rotation_deg, r.load);
    const double up =
        Interp(data[dir + "/upper"].moment, data[dir + "/upper"].rotation_deg, r.load);
    EXPECT_NEAR(rot, avg, 0.05) << "M = " << r.load;  // reproduces the curve it was built from
    EXPECT_GE(rot, std::min(lo, up)) << "M = " << r.load;
    EXPECT_LE(rot, std::max(lo, up)) << "M = " << r.load;
    ++checked;
  }
  EXPECT_EQ(checked, 14);
}

// Newton's method per level gives relaxation's curve; where it does not converge (here: allowed
// no iteration, so every loaded level fails), the level is relaxed and the curve is still
// relaxation's.
TEST(Laxity, NewtonLevelsItCannotSolveAreRelaxed) {
  Model m;
  std::map<std::string, Curve> data;
  NightingaleC4C5(m, data);
  RelaxOptions opt;
  opt.torque_tol = 1e-6;
  LaxitySpec s = NightingaleLaxity();
  const auto relaxation = RunLaxity(m, s, opt);
  s.newton = true;
  const auto newton = RunLaxity(m, s, opt);
  s.newton_iterations = 0;
  const auto fallback = RunLaxity(m, s, opt);
  ASSERT_EQ(newton.size(), relaxation.size());
  ASSERT_EQ(fallback.size(), relaxation.size());
  int relaxed = 0;
  for (size_t i = 0; i < relaxation.size(); ++i) {
    const LaxityRow &r = relaxation[i], &n = newton[i], &f = fallback[i];
    ASSERT_TRUE(r.converged && n.converged && f.converged) << r.load;
    EXPECT_FALSE(r.relaxed || n.relaxed) << r.load;  // relaxation alone; Newton solved them
    relaxed += f.relaxed ? 1 : 0;
    // 1e-6 N·m of residual torque on a segment of ≥ 0.05 N·m/deg: ≤ 2e-5 deg apart
    EXPECT_NEAR(n.rotation * 180 / kPi, r.rotation * 180 / kPi, 1e-4) << r.load;
    EXPECT_NEAR(f.rotation * 180 / kPi, r.rotation * 180 / kPi, 1e-4) << r.load;
  }
  EXPECT_EQ(relaxed, 2 * s.steps) << "every loaded level (the unloaded pose is in equilibrium)";
}
