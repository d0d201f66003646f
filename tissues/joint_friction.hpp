// Dry (Coulomb) friction in a joint about an axis, regularised for an explicit integrator:
//   τ(θ̇) = −τ_c tanh(θ̇ / ω_s) − c θ̇,
// with θ̇ = â·ω_FM the rate of rotation of frame M (body 2) relative to frame F (body 1) about
// the axis â fixed in F. Below the slip rate ω_s it acts as a viscous damper of τ_c/ω_s, above
// it as a constant torque τ_c opposing the motion (the friction of articular surfaces, or the
// hysteresis of a capsule, seen from the joint). It only dissipates.
#pragma once

#include "tissues/bushing_frames.hpp"

namespace mjm {

struct JointFrictionParams {
  double torque = 0;       // Coulomb friction torque τ_c [N·m]
  double slip_rate = 0.1;  // regularisation rate ω_s [rad/s]
  double viscous = 0;      // viscous part c [N·m·s/rad]
};

class JointFriction final : public ForceElement {
 public:
  JointFriction(std::string name, BushingFrames frames, const Vec3& axis_F,
                const JointFrictionParams& p);

  ElementKind kind() const override { return ElementKind::kJointFriction; }
  std::vector<std::string> OutputNames() const override { return {"rate", "torque", "power"}; }
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

  // Friction torque on body 2 about the axis at the rate θ̇ [rad/s], [N·m].
  double Torque(double theta_dot) const;

 private:
  BushingFrames frames_;
  Vec3 axis_;
  JointFrictionParams p_;
};

}  // namespace mjm
