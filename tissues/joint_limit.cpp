#include "tissues/joint_limit.hpp"

#include <cmath>
#include <stdexcept>

namespace mjm {

JointLimit::JointLimit(std::string name, BushingFrames frames, const Vec3& axis_F,
                       const JointLimitParams& p)
    : ForceElement(std::move(name)), frames_(frames), p_(p) {
  if (axis_F.norm() < 1e-12) throw std::invalid_argument("axis must not be zero");
  axis_ = axis_F.normalized();
  for (double v : {p.k1, p.k2, p.k3, p.k4, p.damping})
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument("k1..k4 and damping must be finite and >= 0");
  if (!(p.theta_hi > p.theta_lo)) throw std::invalid_argument("theta_hi must exceed theta_lo");
}

double JointLimit::Torque(double th, double thd) const {
  return p_.k1 * std::exp(-p_.k2 * (th - p_.theta_lo)) -
         p_.k3 * std::exp(-p_.k4 * (p_.theta_hi - th)) - p_.damping * thd;
}

ElementEnergy JointLimit::Apply(const Model&, Data& data, const double*, double*,
                                double* out) const {
  const BushingFrames::State s = frames_.Evaluate(data);
  const double th = axis_.dot(s.u.tail<3>()), thd = axis_.dot(s.udot.tail<3>());
  const double e1 = p_.k1 * std::exp(-p_.k2 * (th - p_.theta_lo));
  const double e2 = p_.k3 * std::exp(-p_.k4 * (p_.theta_hi - th));
  const double dVdth = -e1 + e2;  // = −τ_elastic
  Vec6 f = Vec6::Zero();
  f.tail<3>() = dVdth * axis_;
  frames_.Apply(data, s, f, kTissue);
  f.tail<3>() = p_.damping * thd * axis_;
  frames_.Apply(data, s, f, kDamping);
  const double V = (p_.k2 > 0 ? e1 / p_.k2 : 0.0) + (p_.k4 > 0 ? e2 / p_.k4 : 0.0);
  out[0] = th;
  out[1] = -dVdth - p_.damping * thd;
  out[2] = (dVdth + p_.damping * thd) * thd;
  return {V, p_.damping * thd * thd, 0.0};
}

void JointLimit::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  // Tangent stiffness at the limits (it grows beyond them; the divergence checks watch that).
  StiffnessLink l = frames_.Link();
  l.k_rot = std::max(p_.k1 * p_.k2, p_.k3 * p_.k4);
  l.c_rot = p_.damping;
  links.push_back(l);
}

}  // namespace mjm
