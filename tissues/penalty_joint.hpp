// An idealised joint as a stiff tissue element (penalty, no kinematic constraint) between
// point P and axis a on body A and point Q and axis b on body B:
//   all kinds:  V_t = ½ k_t |p_Q − p_P|²                      (the points coincide)
//   revolute:   V_r = ½ k_r |a × b|²                          (the axes stay aligned)
//   universal:  V_r = ½ k_r (a · b)²                          (the axes stay perpendicular:
//                                                              a Hooke joint about a and b)
//   spherical:  V_r = 0
// with torques τ_B = −k_r (a·b)(a × b) (revolute) or −k_r (a·b)(b × a) (universal), τ_A = −τ_B;
// for a small misalignment α the restoring torque is k_r α. Optional damping: c_t on the
// relative velocity of the points, c_r on the relative angular velocity about the axis the
// rotational penalty acts on.
#pragma once

#include "mjm/core/force_element.hpp"
#include "mjm/core/model.hpp"

namespace mjm {

class PenaltyJoint final : public ForceElement {
 public:
  enum class Kind { kSpherical, kRevolute, kUniversal };
  // p_AoP_A, p_BoQ_B [m] and axes a_A, b_B (unit after normalisation) in the body frames;
  // k_t [N/m] > 0, k_r [N m/rad] ≥ 0, c_t [N s/m] ≥ 0, c_r [N m s/rad] ≥ 0.
  PenaltyJoint(std::string name, const Model& model, Kind kind, int body_a, const Vec3& p_AoP_A,
               const Vec3& a_A, int body_b, const Vec3& p_BoQ_B, const Vec3& b_B, double k_t,
               double k_r, double c_t, double c_r);

  ElementKind kind() const override { return ElementKind::kJoint; }
  std::vector<std::string> OutputNames() const override {
    return {"gap", "misalignment", "force", "torque"};  // m, rad, N, N·m
  }
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

 private:
  Kind kind_;
  int a_, b_;
  Vec3 r_a_, r_b_, axis_a_, axis_b_;
  double kt_, kr_, ct_, cr_;
};

}  // namespace mjm
