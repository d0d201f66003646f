// Seed 000's forearm surrogate: the closed form against the loop it solves (eq. 6), the
// Jacobian against finite differences, the equilibrium against the energy it minimises, and
// the identification against stiffnesses it must recover from synthetic noisy data.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "geometry/mass_properties.hpp"
#include "geometry/mesh_io.hpp"
#include "mjm/analysis/equilibrium.hpp"
#include "mjm/analysis/relaxation.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/core/simulator.hpp"
#include "mjm/core/time_function.hpp"
#include "mjm/forearm/multibody.hpp"
#include "mjm/forearm/surrogate.hpp"
#include "test_util.hpp"

using namespace mjm;
using namespace mjm::forearm;
namespace geometry = mjm::geometry;

namespace {
const double kDeg = kPi / 180;
}

TEST(ForearmSurrogate, ClosedFormClosesTheLoopAtMachinePrecision) {
  const Geometry g;
  double worst = 0;
  for (double s : {-1e-3, 0.0, 0.8e-3, 2e-3})
    for (double phi = -90 * kDeg; phi <= 90 * kDeg + 1e-12; phi += 5 * kDeg) {
      const Pose p = Solve(g, s, phi);
      worst = std::max(worst, LoopResidual(g, p).norm());
      EXPECT_LT(std::abs(p.theta), 0.5) << "the physical (small) sway branch";
    }
  EXPECT_LT(worst, 1e-15);  // [m]; the loop is 0.6 m around
  // supination at s = 0 is the parallelogram: no sway, no torsion, no aperture
  const Pose sup = Solve(g, 0, -90 * kDeg);
  EXPECT_NEAR(sup.theta, 0, 1e-15);
  EXPECT_NEAR(sup.psi1, 0, 1e-15);
  EXPECT_NEAR(sup.psi2, 0, 1e-15);
  // a geometry with unequal lengths closes too
  Geometry h{0.25, 0.02, 0.26, 0.03};
  EXPECT_LT(LoopResidual(h, Solve(h, 0.5e-3, 20 * kDeg)).norm(), 1e-15);
}

TEST(ForearmSurrogate, JacobianMatchesFiniteDifferences) {
  const Geometry g;
  for (double s : {0.0, 1e-3})
    for (double phi : {-80 * kDeg, -30 * kDeg, 10 * kDeg, 60 * kDeg}) {
      const Pose p = Solve(g, s, phi);
      const double hs = 1e-7, hp = 1e-6;
      const double Js = (Solve(g, s + hs, phi).theta - Solve(g, s - hs, phi).theta) / (2 * hs);
      const double Jp = (Solve(g, s, phi + hp).theta - Solve(g, s, phi - hp).theta) / (2 * hp);
      EXPECT_NEAR(p.J_s, Js, 1e-6 * std::abs(Js));
      EXPECT_NEAR(p.J_phi, Jp, 1e-6 * std::abs(Jp) + 1e-12);
    }
  // at full supination and pronation J_φ vanishes (seed 000 §3.2)
  EXPECT_NEAR(Solve(g, 0.5e-3, -90 * kDeg).J_phi, 0, 1e-12);
  EXPECT_NEAR(Solve(g, 0.5e-3, 90 * kDeg).J_phi, 0, 1e-12);
}

TEST(ForearmSurrogate, EquilibriumIsAnEnergyMinimumThatReducesTheDeflections) {
  const Geometry g;
  Springs k;      // Table 1
  k.c_phi = 5.0;  // [N m/rad]
  double s = 0, phi = -90 * kDeg;
  for (double phi_star = -90 * kDeg; phi_star <= 90 * kDeg + 1e-12; phi_star += 15 * kDeg) {
    const Pose p = Equilibrium(g, k, phi_star, s, phi);
    s = p.s;
    phi = p.phi;
    Eigen::Vector2d grad;
    Energy(g, k, p.s, p.phi, phi_star, &grad);
    EXPECT_LT(std::abs(grad[0]), 1e-12);
    EXPECT_LT(std::abs(grad[1]), 1e-12);
    // an energy minimum: every nearby point costs more (a test independent of the gradient)
    const double V = Energy(g, k, p.s, p.phi, phi_star);
    for (double ds : {-1e-5, 0.0, 1e-5})
      for (double dp : {-1e-4, 0.0, 1e-4})
        if (ds != 0 || dp != 0) {
          EXPECT_GT(Energy(g, k, p.s + ds, p.phi + dp, phi_star), V);
        }
    // the springs reduce the deflections: the sway is smaller than with s held at zero, and
    // the axial displacement is the one that reduces it (ϑ J_s s < 0)
    if (phi_star > -85 * kDeg) {
      EXPECT_LT(std::abs(p.theta), std::abs(Solve(g, 0, p.phi).theta));
      EXPECT_LT(p.theta * p.J_s * p.s, 0);
    }
  }
}

TEST(ForearmSurrogate, IdentificationRecoversTheStiffnessRatioFromNoisyData) {
  const Geometry g;
  Springs truth;  // Table 1 ratio c_ϑ / c_s = 313 mm²
  const double l0 = 0.015, gap0 = 0.1e-3, sig_t = 0.1 * kDeg, sig_g = 0.02e-3;
  std::mt19937 rng(7);
  std::normal_distribution<double> nt(0, sig_t), ng(0, sig_g);
  Measured m;
  double s = 0;
  for (double phi = -90 * kDeg; phi <= 90 * kDeg + 1e-12; phi += 7.5 * kDeg) {
    const Pose p = Equilibrium(g, truth, phi, s);
    s = p.s;
    m.phi.push_back(phi);
    m.theta.push_back(p.theta + nt(rng));
    m.gap.push_back(Gap(p, l0, gap0) + ng(rng));
  }
  const double ratio = truth.c_theta / truth.c_s;
  const Identified id = Identify(g, m, l0, 0.0, true, sig_t, sig_g, 3 * ratio);
  EXPECT_NEAR(id.ratio, ratio, 0.02 * ratio);
  EXPECT_NEAR(id.gap0, gap0, 3 * sig_g);
  EXPECT_LT(id.rms, 1.5);  // residuals at the noise level
}

TEST(ForearmSurrogate, FixedUlnaTiltsTheWristByTwiceTheAxisObliquity) {
  // fixed ulna: the radius turns about the axis through S and the distal ulna, oblique to the
  // humeral y axis by atan(r4 / r1); after half a turn the wrist line has tilted by twice that
  const Geometry g;
  EXPECT_NEAR(ClassicalWristTilt(g, 90 * kDeg), 2 * std::atan(g.r4 / g.r1), 1e-12);
  EXPECT_NEAR(ClassicalWristTilt(g, -90 * kDeg), 0, 1e-15);
  // in the surrogate the wrist line turns with the ulna about the ulna's own axis, so at
  // pronation it tilts by the sway itself: smaller, and to the other side (the ulna's distal
  // end swings towards the radius to keep |C − S| = r3)
  const Pose p = Equilibrium(g, Springs{}, 90 * kDeg);
  EXPECT_NEAR(WristTilt(p), p.theta, 1e-12);
  EXPECT_LT(std::abs(WristTilt(p)), std::abs(ClassicalWristTilt(g, 90 * kDeg)));
}

TEST(ForearmMultibody, RelaxationSweepAgreesWithTheClosedForm) {
  // layer B against layer A: each φ* relaxed (kinetic damping, no assembly) from the previous
  // equilibrium; the sway and axial displacement at the relaxed φ must match the closed-form
  // equilibrium at that φ (the control spring only sets where φ ends up)
  const Geometry g;
  const Springs k;
  MultibodyOptions o;
  Pose start = Solve(g, 0, -90 * kDeg);
  double worst_theta = 0, worst_s = 0;
  for (double phi_star = -90 * kDeg; phi_star <= 90 * kDeg + 1e-9; phi_star += 30 * kDeg) {
    const Model m = BuildMultibody(g, k, o, phi_star, start);
    Data d(m);
    InitializeState(m, d);
    RelaxOptions ro;
    ro.force_tol = 1e-7;
    ro.torque_tol = 1e-9;
    const RelaxResult rr = Relax(m, d, ro);
    ASSERT_TRUE(rr.converged) << "phi* " << phi_star / kDeg << " steps " << rr.steps;
    const MultibodyAngles a = Measure(m, d);
    Springs stiff_control = k;  // φ given
    const Pose ref = Equilibrium(g, stiff_control, a.phi);
    worst_theta = std::max(worst_theta, std::abs(a.theta - ref.theta));
    worst_s = std::max(worst_s, std::abs(a.s - ref.s));
    std::printf("phi* %6.1f phi %8.3f theta %8.4f (%8.4f) s %8.5f mm (%8.5f) steps %ld\n",
                phi_star / kDeg, a.phi / kDeg, a.theta / kDeg, ref.theta / kDeg, a.s * 1e3,
                ref.s * 1e3, rr.steps);
    start = Solve(g, a.s, a.phi);
  }
  EXPECT_LT(worst_theta, 0.1 * kDeg);
  EXPECT_LT(worst_s, 0.02e-3);
}

TEST(ForearmMultibody, NewtonEquilibriumSweepAgreesWithTheClosedFormAndTheRelaxation) {
  // the same sweep by Newton's method on the bodies' net wrenches (equilibrium.hpp): the
  // closed-form sway and axial displacement at the solved φ, as above; and at one φ* the same
  // state as dynamic relaxation reaches (a second, independent solver)
  const Geometry g;
  const Springs k;
  MultibodyOptions o;
  Pose start = Solve(g, 0, -90 * kDeg);
  double worst_theta = 0, worst_s = 0;
  for (double phi_star = -90 * kDeg; phi_star <= 90 * kDeg + 1e-9; phi_star += 15 * kDeg) {
    const Model m = BuildMultibody(g, k, o, phi_star, start);
    Data d(m);
    InitializeState(m, d);
    EquilibriumOptions eo;
    const EquilibriumResult er = SolveEquilibrium(m, d, eo);
    ASSERT_TRUE(er.converged) << "phi* " << phi_star / kDeg << " residual " << er.residual_force
                              << " N " << er.residual_torque << " N m";
    const MultibodyAngles a = Measure(m, d);
    const Pose ref = Equilibrium(g, k, a.phi);
    worst_theta = std::max(worst_theta, std::abs(a.theta - ref.theta));
    worst_s = std::max(worst_s, std::abs(a.s - ref.s));
    std::printf(
        "phi* %6.1f phi %8.3f theta %9.5f (%9.5f) s %9.6f mm (%9.6f) iterations %d, %ld "
        "evaluations\n",
        phi_star / kDeg, a.phi / kDeg, a.theta / kDeg, ref.theta / kDeg, a.s * 1e3, ref.s * 1e3,
        er.iterations, er.evaluations);
    if (std::abs(phi_star) < 1e-9) {  // against dynamic relaxation from the same start
      Data dr(m);
      InitializeState(m, dr);
      RelaxOptions ro;
      ro.force_tol = 1e-7;
      ro.torque_tol = 1e-9;
      ASSERT_TRUE(Relax(m, dr, ro).converged);
      const MultibodyAngles b = Measure(m, dr);
      EXPECT_NEAR(a.phi, b.phi, 1e-6);
      EXPECT_NEAR(a.theta, b.theta, 1e-6);
      EXPECT_NEAR(a.s, b.s, 1e-8);
    }
    start = Solve(g, a.s, a.phi);
  }
  EXPECT_LT(worst_theta, 0.1 * kDeg);
  EXPECT_LT(worst_s, 0.02e-3);
}

TEST(ForearmMultibody, TorqueStepPronatesTheRadiusNotTheWholeForearm) {
  // a 0.2 N m pronation torque step on the wrist link from rest at supination, no control
  // spring: the simulated initial accelerations against the mechanism's own equations of
  // motion, M(q) q̈ = Q at rest, with M = Σ_b (m_b J_vᵀ J_v + J_ωᵀ I_b J_ω) from the closed-form
  // poses (Jacobians by central differences, q = (s, φ)); then the pronation inertia this
  // two-segment model turns against that of one merged forearm segment (seed 001: the
  // ulna's inertia, 11 times the radius's, would be turned too).
  const Geometry g;
  const Springs k;
  MultibodyOptions o;
  o.c_phi = 0;
  // stiff penalties: the joints' own vibration (10⁴–10⁵ rad/s) averages out over the 4 ms in
  // which the start of the motion is measured (φ turns by 1° in them; windows of 0.5, 1 and
  // 2 ms read 7, 5 and 1 % high from that vibration)
  o.k_t = 1e8;
  o.k_r = 1e5;
  const double phi0 = -90 * kDeg, T = 0.2;
  const Pose start = Solve(g, 0, phi0);
  Model m = BuildMultibody(g, k, o, phi0, start);
  Load torque;
  torque.name = "twist";
  torque.kind = Load::Kind::kTorque;
  torque.body = kWrist;
  torque.direction = Vec3::UnitY();  // about the ulna's axis, the axis of φ at supination
  torque.magnitude = MakeConstant(T);
  m.loads.push_back(torque);
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.rtol = 1e-10;
  m.settings.atol = 1e-13;
  m.settings.dt_max = 1e-6;
  m.settings.t_end = 4e-3;
  m.settings.output_dt = 4e-3;
  m.Finalize();
  Data d(m);
  mjm::test::Recorder rec([](const Model& mm, const Data& dd) {
    const MultibodyAngles a = Measure(mm, dd);
    return std::vector<double>{a.s, a.phi};
  });
  ASSERT_EQ(Simulate(m, d, rec, {}).status, "completed");
  const double t = rec.t.back();
  const Eigen::Vector2d qdd_sim(2 * (rec.rows.back()[0] - rec.rows.front()[0]) / (t * t),
                                2 * (rec.rows.back()[1] - rec.rows.front()[1]) / (t * t));
  // the closed-form equations of motion at q0
  struct Kin {
    Vec3 p[3];
    Mat3 R[3];
  };
  auto kin = [&](double s, double phi) {
    const Pose p = Solve(g, s, phi);
    Kin K;
    const Eigen::Isometry3d* X[3] = {&p.X_HU, &p.X_HW, &p.X_HR};
    for (int b = 0; b < 3; ++b) {
      K.R[b] = X[b]->linear();
      K.p[b] = *X[b] * m.bodies[b + 1].p_BoBcm_B;
    }
    return K;
  };
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  Eigen::Vector2d Q = Eigen::Vector2d::Zero();
  const double h[2] = {1e-7, 1e-6};
  Vec3 v[3][2], w[3][2];
  for (int i = 0; i < 2; ++i) {
    const Kin kp = kin(i == 0 ? h[0] : 0, phi0 + (i == 1 ? h[1] : 0));
    const Kin km = kin(i == 0 ? -h[0] : 0, phi0 - (i == 1 ? h[1] : 0));
    for (int b = 0; b < 3; ++b) {
      v[b][i] = (kp.p[b] - km.p[b]) / (2 * h[i]);
      const Eigen::AngleAxisd aa(Mat3(kp.R[b] * km.R[b].transpose()));
      w[b][i] = aa.angle() * aa.axis() / (2 * h[i]);
    }
  }
  const Kin k0 = kin(0, phi0);
  for (int b = 0; b < 3; ++b) {
    const Body& B = m.bodies[b + 1];
    const Mat3 I_W = k0.R[b] * B.I_Bcm_B * k0.R[b].transpose();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        M(i, j) += B.mass * v[b][i].dot(v[b][j]) + w[b][i].dot(I_W * w[b][j]);
  }
  for (int i = 0; i < 2; ++i) Q[i] = T * Vec3::UnitY().dot(w[1][i]);  // torque on the wrist link
  const Eigen::Vector2d qdd = M.ldlt().solve(Q);
  EXPECT_NEAR(qdd_sim[1], qdd[1], 0.01 * std::abs(qdd[1]));  // φ̈
  // s̈: the axial slide is a small motion (0.34 m/s² against 55 m/s² of the wrist's
  // tangential φ̈ r₄) stiffly coupled to the joints, whose vibration leaves ≈ 10 % in its
  // 4 ms average; 15 % still tells its sign and size
  EXPECT_NEAR(qdd_sim[0], qdd[0], 0.15 * std::abs(qdd[0]));
  // the pronation inertia turned, against a merged forearm segment about the same axis
  const PronationInertia I = PronationAxisInertia(g);
  const double I_two = T / qdd[1];
  std::printf(
      "pronation inertia: two segments %.4g, radius about the S-D axis %.4g, ulna %.4g, "
      "merged %.4g kg m^2 (merged / two = %.1f)\n",
      I_two, I.radius, I.ulna, I.merged, I.merged / I_two);
  EXPECT_GT(I.merged / I_two, 10.0);
}

TEST(ForearmMultibody, SecondSubjectBySeed001ScalingMatchesTheScaledBones) {
  // seed 001 Appendix A: a second subject 12 % longer and 5 % narrower / 3 % deeper than the
  // first, scaled along the anatomical axes (the bone meshes' x, y and long axis z). The scaled
  // mass properties of each synthetic bone (density 1140 kg/m³, seed 001) against the direct
  // integration of the scaled mesh.
  const Vec3 e(0.95, 1.03, 1.12);
  for (const char* bone : {"ulna", "radius"}) {
    const TriMesh mesh = geometry::ReadMesh(
        std::filesystem::path(MJM_SOURCE_DIR) / "cases/geometry" / (std::string(bone) + ".stl"),
        1e-3);
    const geometry::MassProperties p1 = geometry::ComputeMassProperties(mesh, 1140);
    const geometry::MassProperties scaled = geometry::ScaleMassProperties(p1, e);
    const geometry::MassProperties direct =
        geometry::ComputeMassProperties(geometry::ScaledMesh(mesh, e), 1140);
    EXPECT_NEAR(scaled.mass, direct.mass, 1e-9 * direct.mass) << bone;
    EXPECT_LT((scaled.com - direct.com).norm(), 1e-12) << bone;
    EXPECT_LT((scaled.inertia - direct.inertia).norm(), 1e-9 * direct.inertia.norm()) << bone;
    EXPECT_NEAR(scaled.mass, p1.mass * e.prod(), 1e-12 * p1.mass);  // m' = m e_x e_y e_z
  }
}
