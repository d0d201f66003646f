#include "tissues/joint_friction.hpp"

#include <cmath>
#include <stdexcept>

namespace mjm {

JointFriction::JointFriction(std::string name, BushingFrames frames, const Vec3& axis_F,
                             const JointFrictionParams& p)
    : ForceElement(std::move(name)), frames_(frames), p_(p) {
  if (axis_F.norm() < 1e-12) throw std::invalid_argument("axis must not be zero");
  axis_ = axis_F.normalized();
  if (!(p.torque >= 0) || !std::isfinite(p.torque) || !(p.viscous >= 0) ||
      !std::isfinite(p.viscous))
    throw std::invalid_argument("friction torque and viscous part must be finite and >= 0");
  if (!(p.slip_rate > 0) || !std::isfinite(p.slip_rate))
    throw std::invalid_argument("slip rate must be finite and > 0");
}

// τ = −τ_c tanh(θ̇/ω_s) − c θ̇
double JointFriction::Torque(double thd) const {
  return -p_.torque * std::tanh(thd / p_.slip_rate) - p_.viscous * thd;
}

ElementEnergy JointFriction::Apply(const Model&, Data& data, const double*, double*,
                                   double* out) const {
  const BushingFrames::State s = frames_.Evaluate(data);
  const double thd = axis_.dot(s.udot.tail<3>());
  const double tau = Torque(thd);
  Vec6 f = Vec6::Zero();
  f.tail<3>() = -tau * axis_;  // the frames apply −f to body 2: a resisting generalised force
  frames_.Apply(data, s, f, kDamping);
  out[0] = thd;
  out[1] = tau;
  out[2] = tau * thd;
  return {0.0, -tau * thd, 0.0};
}

void JointFriction::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  // Its steepest slope, at rest: a damper of τ_c/ω_s + c (the step-size estimate needs it).
  StiffnessLink l = frames_.Link();
  l.c_rot = p_.torque / p_.slip_rate + p_.viscous;
  links.push_back(l);
}

}  // namespace mjm
