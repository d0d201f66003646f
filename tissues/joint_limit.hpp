// Passive joint-limit torque about an axis (Winters & Stark 1985, as used in seed 003):
//   τ(θ, θ̇) = k1 exp(−k2 (θ − θ_lo)) − k3 exp(−k4 (θ_hi − θ)) − c θ̇,
// near zero inside [θ_lo, θ_hi], rising steeply beyond. θ = â·log(R_FM) is the rotation of
// frame M (body 2) relative to frame F (body 1) about the axis â fixed in F; the potential
//   V = (k1/k2) exp(−k2 (θ − θ_lo)) + (k3/k4) exp(−k4 (θ_hi − θ))
// is applied as an exact gradient, so energy is conserved with c = 0.
#pragma once

#include "tissues/bushing_frames.hpp"

namespace mjm {

struct JointLimitParams {
  double k1 = 0, k2 = 0;              // lower-limit torque [N·m] and its rate [1/rad]
  double k3 = 0, k4 = 0;              // upper-limit torque [N·m] and its rate [1/rad]
  double theta_lo = 0, theta_hi = 0;  // [rad]
  double damping = 0;                 // [N·m·s/rad]
};

class JointLimit final : public ForceElement {
 public:
  JointLimit(std::string name, BushingFrames frames, const Vec3& axis_F, const JointLimitParams& p);

  ElementKind kind() const override { return ElementKind::kJointLimit; }
  std::vector<std::string> OutputNames() const override { return {"angle", "torque", "power"}; }
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

  // Restoring torque on body 2 about the axis at angle θ [rad], rate θ̇ [rad/s].
  double Torque(double theta, double theta_dot) const;

 private:
  BushingFrames frames_;
  Vec3 axis_;
  JointLimitParams p_;
};

}  // namespace mjm
