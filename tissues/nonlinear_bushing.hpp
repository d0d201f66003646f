// Nonlinear 6-DOF bushing (intervertebral joints): per-axis force/moment laws of the
// generalised deflection u = [d; θ] in frame F (see bushing_frames.hpp), optional linear
// coupling stiffness, linear damping:
//   f_i = law_i(u_i) + (k_c u)_i + (c u̇)_i,   V = Σ ∫₀^{u_i} law_i + ½ uᵀ k_c u.
// An axis without a law is free (zero force) unless the coupling matrix stiffens it.
#pragma once

#include <array>

#include "tissues/bushing_frames.hpp"
#include "tissues/force_law.hpp"

namespace mjm {

class NonlinearBushing final : public ForceElement {
 public:
  NonlinearBushing(std::string name, BushingFrames frames, std::array<ForceLawPtr, 6> laws,
                   const Mat6& coupling_stiffness, const Mat6& damping);

  ElementKind kind() const override { return ElementKind::kNonlinearBushing; }
  std::vector<std::string> OutputNames() const override;
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;
  // axis 0..5 (x y z rx ry rz): its law, null where free
  const ForceLawPtr& law(int axis) const { return laws_.at(axis); }

 private:
  BushingFrames frames_;
  std::array<ForceLawPtr, 6> laws_;
  Mat6 kc_, c_;
};

}  // namespace mjm
