#include "tissues/penalty_joint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mjm {

PenaltyJoint::PenaltyJoint(std::string name, const Model& model, Kind kind, int body_a,
                           const Vec3& p_AoP_A, const Vec3& a_A, int body_b, const Vec3& p_BoQ_B,
                           const Vec3& b_B, double k_t, double k_r, double c_t, double c_r)
    : ForceElement(std::move(name)),
      kind_(kind),
      a_(body_a),
      b_(body_b),
      kt_(k_t),
      kr_(k_r),
      ct_(c_t),
      cr_(c_r) {
  if (!(k_t > 0) || !std::isfinite(k_t)) throw std::invalid_argument("stiffness must be > 0 N/m");
  for (double v : {k_r, c_t, c_r})
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument("rotational stiffness and damping must be finite and >= 0");
  if (body_a == body_b) throw std::invalid_argument("both ends on the same body");
  if (kind != Kind::kSpherical && (a_A.norm() < 1e-12 || b_B.norm() < 1e-12))
    throw std::invalid_argument("a revolute or universal joint needs two non-zero axes");
  r_a_ = p_AoP_A - model.bodies.at(body_a).p_BoBcm_B;
  r_b_ = p_BoQ_B - model.bodies.at(body_b).p_BoBcm_B;
  axis_a_ = kind == Kind::kSpherical ? Vec3::UnitX() : a_A.normalized();
  axis_b_ = kind == Kind::kSpherical ? Vec3::UnitX() : b_B.normalized();
}

ElementEnergy PenaltyJoint::Apply(const Model&, Data& data, const double*, double*,
                                  double* out) const {
  const BodyKinematics& ka = data.kin[a_];
  const BodyKinematics& kb = data.kin[b_];
  // points: V_t = ½ k_t |d|², force on Q −k_t d − c_t ḋ, on P the opposite
  const Vec3 p_WP = ka.PointW(r_a_), p_WQ = kb.PointW(r_b_);
  const Vec3 d = p_WQ - p_WP;
  const Vec3 ddot = kb.PointVelocityW(r_b_) - ka.PointVelocityW(r_a_);
  const Vec3 f_el = -kt_ * d, f_d = -ct_ * ddot;
  data.AddForce(b_, kTissue, f_el, p_WQ);
  data.AddForce(a_, kTissue, -f_el, p_WP);
  data.AddForce(b_, kDamping, f_d, p_WQ);
  data.AddForce(a_, kDamping, -f_d, p_WP);
  double V = 0.5 * kt_ * d.squaredNorm(), diss = ct_ * ddot.squaredNorm();
  double misalignment = 0;
  Vec3 tau_el = Vec3::Zero();
  if (kind_ != Kind::kSpherical) {
    const Vec3 a = ka.R_WB * axis_a_, b = kb.R_WB * axis_b_;
    const double ab = a.dot(b);
    Vec3 n;  // direction of the rotation the penalty resists
    if (kind_ == Kind::kRevolute) {
      const Vec3 c = a.cross(b);
      V += 0.5 * kr_ * c.squaredNorm();
      tau_el = -kr_ * ab * c;  // on B
      misalignment = std::atan2(c.norm(), ab);
      n = c.norm() > 1e-15 ? Vec3(c.normalized()) : Vec3::Zero();
    } else {
      V += 0.5 * kr_ * ab * ab;
      tau_el = -kr_ * ab * b.cross(a);
      misalignment = std::asin(std::clamp(ab, -1.0, 1.0));
      const Vec3 ba = b.cross(a);
      n = ba.norm() > 1e-15 ? Vec3(ba.normalized()) : Vec3::Zero();
    }
    data.AddTorque(b_, kTissue, tau_el);
    data.AddTorque(a_, kTissue, -tau_el);
    if (cr_ > 0) {
      // damping of the relative rotation the penalty resists (revolute: both directions
      // normal to the axis; universal: about b × a)
      const Vec3 w = kb.w_WB - ka.w_WB;
      const Vec3 w_c = kind_ == Kind::kRevolute ? Vec3(w - w.dot(a) * a) : Vec3(w.dot(n) * n);
      const Vec3 tau_d = -cr_ * w_c;
      data.AddTorque(b_, kDamping, tau_d);
      data.AddTorque(a_, kDamping, -tau_d);
      diss += cr_ * w_c.squaredNorm();
    }
  }
  out[0] = d.norm();
  out[1] = misalignment;
  out[2] = (f_el + f_d).norm();
  out[3] = tau_el.norm();
  return {V, diss};
}

void PenaltyJoint::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  StiffnessLink l;
  l.body_a = a_;
  l.body_b = b_;
  l.r_a = r_a_;
  l.r_b = r_b_;
  l.k = kt_;
  l.c = ct_;
  l.k_rot = kr_;
  l.c_rot = cr_;
  links.push_back(l);
}

}  // namespace mjm
