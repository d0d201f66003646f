// 6-DOF linear bushing between frame F on body A and frame M on body B (seed 002, linear
// joint modelling). Generalised deflection u = [d; θ] in F: d = R_WFᵀ(p_WMo − p_WFo), θ = log(R_FM)
// (rotation vector). With stiffness k and damping c (6×6, symmetric, in F):
//   V = ½ uᵀ k u,  f = k u + c u̇,  dissipated power u̇ᵀ c u̇.
// The wrench is the exact gradient of V (torque = R_WF J_l⁻ᵀ(θ) f_θ), so energy is conserved
// at any deflection; for small deflections the global stiffness is K = T k Tᵀ (seed 002 eq. 8)
// with T = diag(R_WF, R_WF).
#pragma once

#include "mjm/core/force_element.hpp"
#include "mjm/core/model.hpp"

namespace mjm {

class LinearBushing final : public ForceElement {
 public:
  // X_AF: frame F in body A's frame; X_BM: frame M in body B's frame (positions [m]).
  // stiffness: [N/m | N/rad; N | N·m/rad] blocks, damping likewise with ·s.
  LinearBushing(std::string name, const Model& model, int body_a, const Vec3& p_AoFo_A,
                const Quat& q_AF, int body_b, const Vec3& p_BoMo_B, const Quat& q_BM,
                const Mat6& stiffness, const Mat6& damping);

  std::string type() const override { return "bushing"; }
  std::vector<std::string> OutputNames() const override {
    return {"dx", "dy", "dz", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz", "power"};
  }
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

 private:
  int a_, b_;
  Vec3 r_aF_, r_bM_;  // frame origins as offsets from each centre of mass, body axes [m]
  Mat3 R_AF_, R_BM_;
  Mat6 k_, c_;
};

}  // namespace mjm
