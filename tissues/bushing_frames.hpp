// Shared kinematics of 6-DOF bushings between frame F on body A and frame M on body B:
// generalised deflection u = [d; θ] (d = R_WFᵀ(p_WMo − p_WFo), θ = log(R_FM)), its rate, and
// the application of a generalised force f = ∂V/∂u (+ damping) as the exact wrench pair:
// on B, −F at Mo and −τ; on A, +F at Mo and +τ, with F = R_WF f_d and τ = R_WF J_l⁻ᵀ(θ) f_θ.
#pragma once

#include "mjm/core/model.hpp"

namespace mjm {

struct BushingFrames {
  int a = -1, b = -1;
  Vec3 r_aF = Vec3::Zero(), r_bM = Vec3::Zero();  // frame origins from each COM, body axes [m]
  Mat3 R_AF = Mat3::Identity(), R_BM = Mat3::Identity();

  BushingFrames() = default;
  BushingFrames(const Model& model, int body_a, const Vec3& p_AoFo_A, const Quat& q_AF, int body_b,
                const Vec3& p_BoMo_B, const Quat& q_BM);

  struct State {
    Vec6 u, udot;
    Mat3 R_WF, Jinv;
    Vec3 p_WMo;
  };
  State Evaluate(const Data& data) const;
  // Adds the wrenches of generalised force f (∂V/∂u convention) in category c.
  void Apply(Data& data, const State& s, const Vec6& f, WrenchCategory c) const;
  StiffnessLink Link() const;
};

}  // namespace mjm
