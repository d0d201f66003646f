// Joint analyses at the current pose (seed 002, linear joint modelling; seed 004):
//  * linearised 6×6 stiffness K and damping C of all elements joining body a and body b:
//    W = [F; M_O] on b (force, moment about O, in frame F) for a small displacement δp and
//    rotation δθ of b about O (in F) with a held: K = −∂W/∂u, C = −∂W/∂u̇ (central differences)
//  * centre of stiffness (seed 002 eqs. 27–30): the point ρ about which a rotation produces no
//    force, K_tθ(ρ) = K_tθ(O) + K_tt [ρ]× = 0, solved in the least-squares sense (exact when it
//    exists), with the decoupled translational and rotational stiffnesses
//  * muscle-based joint stiffness (seed 004 eq. 12): R = Bᵀ K_M B + Γ with the moment-arm
//    matrix B = ∂x/∂q (path lengths by finite differences), the short-range stiffness
//    K_M = diag(γ φ / x₀) (eq. 7) and Γ_ij = Σ_m φ_m ∂²x_m/∂q_i∂q_j (eq. 11)
#pragma once

#include <string>
#include <vector>

#include "mjm/core/model.hpp"

namespace mjm {

struct JointFrame {
  int body_a = -1, body_b = -1;
  Vec3 p_WO = Vec3::Zero();      // the point O [m], world
  Mat3 R_WF = Mat3::Identity();  // the frame F in which K is expressed
};

struct JointStiffness {
  Mat6 K = Mat6::Zero();              // [N/m, N/rad; N·m/m, N·m/rad]
  Mat6 C = Mat6::Zero();              // damping, same blocks with ·s
  std::vector<std::string> elements;  // the elements joining the two bodies
};

// data must hold an evaluated state (e.g. after InitializeState or a relaxation).
JointStiffness LinearizeJoint(const Model& model, const Data& data, const JointFrame& j,
                              double h_lin = 1e-7, double h_rot = 1e-6);

struct CentreOfStiffness {
  Vec3 rho_F = Vec3::Zero();  // centre from O, in F [m]
  Vec3 p_W = Vec3::Zero();    // centre in world [m]
  double coupling_left = 0;   // ‖K_tθ(ρ)‖ / ‖K_tθ(O)‖ (0: fully decoupled)
  Mat3 K_tt = Mat3::Zero(), K_rr = Mat3::Zero();                  // decoupled blocks about ρ
  Vec3 principal_tt = Vec3::Zero(), principal_rr = Vec3::Zero();  // their eigenvalues
};
CentreOfStiffness FindCentreOfStiffness(const Mat6& K, const JointFrame& j);

// K about another point: O' = O + ρ (ρ in F).
Mat6 ShiftStiffness(const Mat6& K, const Vec3& rho_F);

struct MuscleJointStiffness {
  std::vector<std::string> muscles;
  Eigen::MatrixXd B;    // moment arms ∂x_m/∂q_i [m/m, m/rad], muscles × 6
  Eigen::VectorXd phi;  // muscle forces [N]
  Eigen::VectorXd K_M;  // short-range stiffness γ φ / x₀ [N/m]
  Mat6 Gamma = Mat6::Zero();
  Mat6 R = Mat6::Zero();  // Bᵀ K_M B + Γ
};
MuscleJointStiffness MuscleStiffness(const Model& model, const Data& data, const JointFrame& j,
                                     double h_lin = 1e-5, double h_rot = 1e-4);

}  // namespace mjm
