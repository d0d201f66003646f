// Nonlinear 6-DOF bushing (intervertebral joints): per-axis force/moment laws of the
// generalised deflection u = [d; θ] in frame F (see bushing_frames.hpp), optional linear
// coupling stiffness, linear damping:
//   f_i = law_i(u_i) + (k_c u)_i + (c u̇)_i,   V = Σ ∫₀^{u_i} law_i + ½ uᵀ k_c u.
// An axis without a law is free (zero force) unless the coupling matrix stiffens it.
// Optional relaxation (a Maxwell branch per axis, the standard linear solid with the law as its
// relaxed spring): a spring k_m,i in series with a dashpot k_m,i τ, its state q_i the dashpot's
// deflection (0 at the start: relaxed at the initial pose),
//   f_i += k_m,i (u_i − q_i),   q̇_i = (u_i − q_i)/τ,   V += ½ k_m,i (u_i − q_i)²,
//   dissipated k_m,i (u_i − q_i)²/τ.
// Under a step the branch adds k_m,i u_i e^(−t/τ); the instantaneous stiffness is the law's
// tangent plus k_m,i, the relaxed one the law's.
#pragma once

#include <array>
#include <vector>

#include "tissues/bushing_frames.hpp"
#include "tissues/force_law.hpp"

namespace mjm {

class NonlinearBushing final : public ForceElement {
 public:
  // relaxation_stiffness: k_m per axis [N/m ×3, N·m/rad ×3] (0: no branch on that axis);
  // relaxation_time: τ [s], > 0 where any k_m is.
  NonlinearBushing(std::string name, BushingFrames frames, std::array<ForceLawPtr, 6> laws,
                   const Mat6& coupling_stiffness, const Mat6& damping,
                   const Vec6& relaxation_stiffness = Vec6::Zero(), double relaxation_time = 0);

  ElementKind kind() const override { return ElementKind::kNonlinearBushing; }
  std::vector<std::string> OutputNames() const override;
  int NumStates() const override { return static_cast<int>(relax_axes_.size()); }
  void InitialStates(double* x) const override;
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;
  // axis 0..5 (x y z rx ry rz): its law, null where free
  const ForceLawPtr& law(int axis) const { return laws_.at(axis); }

 private:
  BushingFrames frames_;
  std::array<ForceLawPtr, 6> laws_;
  Mat6 kc_, c_;
  Vec6 km_;                      // the branches' stiffness [N/m, N·m/rad]
  double tau_ = 0;               // their relaxation time [s]
  std::vector<int> relax_axes_;  // the axes with a branch, in state order
};

}  // namespace mjm
