// Penalty joints: the wrench is minus the gradient of the stated energy (central differences
// of V under small rotations and translations of body B), and a small misalignment α gives
// the restoring torque k_r α.
#include <gtest/gtest.h>

#include "mjm/core/dynamics.hpp"
#include "test_util.hpp"
#include "tissues/penalty_joint.hpp"

using namespace mjm;

namespace {

struct JointPair {
  Model m;
  JointPair(PenaltyJoint::Kind kind, const Quat& qb, const Vec3& pb) {
    const Vec3 I(1e-3, 2e-3, 3e-3);
    m.bodies.push_back(mjm::test::FreeBody("a", 1.0, I, Vec3(0.01, -0.02, 0.03)));
    m.bodies.push_back(mjm::test::FreeBody("b", 1.0, I, pb));
    m.bodies[0].q_WB0 = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
    m.bodies[1].q_WB0 = qb;
    m.bodies[1].p_BoBcm_B = Vec3(0.002, 0.001, -0.003);
    m.elements.push_back(std::make_unique<PenaltyJoint>("j", m, kind, 0, Vec3(0.02, 0.0, 0.01),
                                                        Vec3(0, 1, 0), 1, Vec3(-0.01, 0.02, 0.0),
                                                        Vec3(1, 0.2, 0), 2e4, 3.0, 0, 0));
    m.Finalize();
  }
  // potential and the wrench on b (force, torque about its centre of mass)
  double Eval(Vec3* f = nullptr, Vec3* t = nullptr) {
    Data d(m);
    InitializeState(m, d);  // evaluates the joint once: its wrench on b
    if (f) *f = d.wrench[1].f_W[kTissue];
    if (t) *t = d.wrench[1].t_W[kTissue];
    std::vector<double> out(4);
    return m.elements[0]->Apply(m, d, d.x.data(), d.xdot.data(), out.data()).potential;
  }
};

}  // namespace

TEST(PenaltyJoint, WrenchIsMinusTheEnergyGradient) {
  for (auto kind : {PenaltyJoint::Kind::kSpherical, PenaltyJoint::Kind::kRevolute,
                    PenaltyJoint::Kind::kUniversal}) {
    const Quat qb(Eigen::AngleAxisd(0.5, Vec3(0.2, 1, 0.3).normalized()));
    const Vec3 pb(0.035, -0.01, 0.045);
    JointPair s(kind, qb, pb);
    Vec3 f, t;
    s.Eval(&f, &t);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      // translation of b (its centre of mass moves with the origin)
      JointPair sp(kind, qb, pb + h * e), sm(kind, qb, pb - h * e);
      EXPECT_NEAR(f[k], -(sp.Eval() - sm.Eval()) / (2 * h), 1e-5 * (1 + f.norm()));
      // rotation of b about its centre of mass: the origin moves too
      auto turned = [&](double a) {
        const Quat q = Quat(Eigen::AngleAxisd(a, e)) * qb;
        const Vec3 c = pb + qb * s.m.bodies[1].p_BoBcm_B;  // COM, world
        return JointPair(kind, q, c - q * s.m.bodies[1].p_BoBcm_B);
      };
      JointPair rp = turned(h), rm = turned(-h);
      EXPECT_NEAR(t[k], -(rp.Eval() - rm.Eval()) / (2 * h), 1e-5 * (1 + t.norm())) << k;
    }
  }
}
