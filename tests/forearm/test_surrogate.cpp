// Seed 000's forearm surrogate: the closed form against the loop it solves (eq. 6), the
// Jacobian against finite differences, the equilibrium against the energy it minimises, and
// the identification against stiffnesses it must recover from synthetic noisy data.
#include <gtest/gtest.h>

#include <random>

#include "mjm/analysis/relaxation.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/forearm/multibody.hpp"
#include "mjm/forearm/surrogate.hpp"

using namespace mjm;
using namespace mjm::forearm;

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
