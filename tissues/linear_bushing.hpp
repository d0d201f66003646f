// 6-DOF linear bushing between frame F on body A and frame M on body B (seed 002, linear
// joint modelling). Generalised deflection u = [d; θ] in F (see bushing_frames.hpp). With
// stiffness k and damping c (6×6, symmetric, in F):
//   V = ½ uᵀ k u,  f = k u + c u̇,  dissipated power u̇ᵀ c u̇.
// The wrench is the exact gradient of V, so energy is conserved at any deflection; for small
// deflections the global stiffness is K = T k Tᵀ (seed 002 eq. 8) with T = diag(R_WF, R_WF).
#pragma once

#include "tissues/bushing_frames.hpp"

namespace mjm {

class LinearBushing final : public ForceElement {
 public:
  // stiffness: [N/m | N/rad; N | N·m/rad] blocks, damping likewise with ·s.
  LinearBushing(std::string name, const Model& model, int body_a, const Vec3& p_AoFo_A,
                const Quat& q_AF, int body_b, const Vec3& p_BoMo_B, const Quat& q_BM,
                const Mat6& stiffness, const Mat6& damping);

  ElementKind kind() const override { return ElementKind::kBushing; }
  std::vector<std::string> OutputNames() const override;
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

 private:
  BushingFrames frames_;
  Mat6 k_, c_;
};

// Names of the bushing output channels: dx dy dz rx ry rz fx fy fz mx my mz power.
std::vector<std::string> BushingOutputNames();
// Writes u, the generalised force on B (−f) and the power into out.
void WriteBushingOutputs(const Vec6& u, const Vec6& f, double power, double* out);
// Throws std::invalid_argument unless m is finite, symmetric and positive semi-definite.
void CheckSymmetricPsd(const Mat6& m, const char* what);
// Largest eigenvalue of a symmetric 3×3 block (≥ 0).
double MaxEigen3(const Mat3& m);

}  // namespace mjm
