#include "mjm/forearm/multibody.hpp"

#include <memory>

#include "tissues/linear_bushing.hpp"
#include "tissues/penalty_joint.hpp"

namespace mjm::forearm {

namespace {

// seed 001 anatomical axes → this model's body axes: z (long axis, proximal) → y,
// x → x, y → −z
const Mat3& AnatomicalToBody() {
  static const Mat3 M = (Mat3() << 1, 0, 0, 0, 0, 1, 0, -1, 0).finished();
  return M;
}

Body MakeBody(const std::string& name, const Eigen::Isometry3d& X_HB, double mass,
              const Vec3& com_B, const Mat3& I_B) {
  Body b;
  b.name = name;
  b.kind = BodyKind::kFree;
  b.mass = mass;
  b.p_BoBcm_B = com_B;
  b.I_Bcm_B = I_B;
  b.I_Bcm_B_inv = I_B.inverse();
  b.I_min = Eigen::SelfAdjointEigenSolver<Mat3>(I_B).eigenvalues().minCoeff();
  b.p_WBo0 = X_HB.translation();
  b.q_WB0 = Quat(X_HB.linear());
  return b;
}

Mat3 Inertia(const Segment& s) {
  const Mat3 R = AnatomicalToBody() * s.axes;
  return R * s.moments.asDiagonal() * R.transpose();
}

}  // namespace

Segment UlnarSegment() {
  Segment s;
  s.mass = 0.970;
  s.com = Vec3(0.0050, 0.0075, -0.0951);
  s.axes << 0.9971, -0.0355, 0.0679, 0.0319, 0.9981, 0.0535, -0.0696, -0.0511, 0.9963;
  s.moments = Vec3(4.211e-3, 4.373e-3, 0.6741e-3);
  return s;
}

Segment RadialSegment() {
  Segment s;
  s.mass = 0.205;
  s.com = Vec3(0.0116, 0.0033, -0.1881);
  s.axes << 0.9683, -0.2139, 0.1293, 0.2231, 0.9728, -0.0617, -0.1126, 0.0886, 0.9897;
  s.moments = Vec3(3.598e-4, 3.323e-4, 0.6175e-4);
  return s;
}

Model BuildMultibody(const Geometry& g, const Springs& k, const MultibodyOptions& o,
                     double phi_star, const Pose& start) {
  Model m;
  m.name = "forearm_multibody";
  Body humerus;
  humerus.name = "humerus";
  humerus.kind = BodyKind::kFixed;
  humerus.mass = 1;
  m.bodies.push_back(humerus);
  // ulna: the seed 001 ulnar frame's origin at the elbow, as this body's
  const Segment u = UlnarSegment(), r = RadialSegment();
  m.bodies.push_back(MakeBody("ulna", start.X_HU, u.mass, AnatomicalToBody() * u.com, Inertia(u)));
  const double wm = o.wrist_mass, wI = wm * g.r2 * g.r2 / 12;
  m.bodies.push_back(MakeBody("wrist_link", start.X_HW, wm, Vec3(-0.5 * g.r2, 0, 0),
                              Vec3(wI * 0.1, wI, wI).asDiagonal()));
  // radius: body frame at C; seed 001's radial origin is proximal (≈ S, r₃ up the axis)
  m.bodies.push_back(MakeBody("radius", start.X_HR, r.mass,
                              Vec3(0, g.r3, 0) + AnatomicalToBody() * r.com, Inertia(r)));
  const Mat6 zero = Mat6::Zero();
  Vec6 khu;
  khu << o.k_t, k.c_s, o.k_t, o.k_r, o.k_r, k.c_theta;
  m.elements.push_back(std::make_unique<LinearBushing>(
      "humero_ulnar", m, kHumerus, Vec3::Zero(), Quat::Identity(), kUlna, Vec3::Zero(),
      Quat::Identity(), Mat6(khu.asDiagonal()), zero));
  using K = PenaltyJoint::Kind;
  m.elements.push_back(
      std::make_unique<PenaltyJoint>("H", m, K::kUniversal, kUlna, Vec3(0, -g.r1, 0), Vec3::UnitY(),
                                     kWrist, Vec3::Zero(), Vec3::UnitX(), o.k_t, o.k_r, 0, 0));
  m.elements.push_back(std::make_unique<PenaltyJoint>(
      "R2", m, K::kRevolute, kWrist, Vec3(-g.r2, 0, 0), Vec3::UnitZ(), kRadius, Vec3::Zero(),
      Vec3::UnitZ(), o.k_t, o.k_r, 0, 0));
  m.elements.push_back(std::make_unique<PenaltyJoint>(
      "S", m, K::kSpherical, kRadius, Vec3(0, g.r3, 0), Vec3::UnitZ(), kHumerus, Vec3(-g.r4, 0, 0),
      Vec3::UnitZ(), o.k_t, 0, 0, 0));
  // control spring: rest where the wrist link is turned by φ* + π/2 about the ulna's y
  Vec6 kc = Vec6::Zero();
  kc[4] = o.c_phi;
  m.elements.push_back(std::make_unique<LinearBushing>(
      "control", m, kUlna, Vec3(0, -g.r1, 0),
      Quat(Eigen::AngleAxisd(phi_star + kPi / 2, Vec3::UnitY())), kWrist, Vec3::Zero(),
      Quat::Identity(), Mat6(kc.asDiagonal()), zero));
  m.Finalize();
  return m;
}

PronationInertia PronationAxisInertia(const Geometry& g) {
  const Vec3 S(-g.r4, 0, 0), D(0, -g.r1, 0), n = (S - D).normalized();
  auto about_axis = [&](const Segment& seg, const Vec3& com_H) {
    const Mat3 R = AnatomicalToBody() * seg.axes;
    const Mat3 I = R * seg.moments.asDiagonal() * R.transpose();
    const Vec3 r = com_H - D;
    const double d2 = (r - r.dot(n) * n).squaredNorm();
    return n.dot(I * n) + seg.mass * d2;
  };
  const Segment u = UlnarSegment(), r = RadialSegment();
  // at supination the body axes are the humeral axes: ulna at the elbow, radius at C
  const Vec3 com_u = AnatomicalToBody() * u.com;
  const Vec3 com_r = Vec3(-g.r2, -g.r1, 0) + Vec3(0, g.r3, 0) + AnatomicalToBody() * r.com;
  PronationInertia p;
  p.ulna = about_axis(u, com_u);
  p.radius = about_axis(r, com_r);
  p.merged = p.ulna + p.radius;
  return p;
}

// ulna pose ≈ Trans[y, s] Rot[z, ϑ]; wrist link relative to the ulna = Rot[y, φ + π/2] Rot[x, ψ₁]
MultibodyAngles Measure(const Model& m, const Data& d) {
  const BodyKinematics& ku = d.kin[kUlna];
  const Mat3 R_HU = ku.R_WB;  // the humerus frame is the world frame
  const Mat3 R_UW = R_HU.transpose() * d.kin[kWrist].R_WB;
  MultibodyAngles a;
  a.s = OriginPosition(m.bodies[kUlna], ku).y();
  a.theta = std::atan2(R_HU(1, 0), R_HU(0, 0));
  a.phi = std::atan2(-R_UW(2, 0), R_UW(0, 0)) - kPi / 2;
  return a;
}

}  // namespace mjm::forearm
