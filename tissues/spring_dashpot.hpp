// Linear point-to-point spring-dashpot (Kelvin–Voigt) between P on body A and Q on body B:
//   T = k (L − L0) + c L̇   (tension positive), acting along the line PQ,
//   V = ½ k (L − L0)²,  dissipated power c L̇².
// Acts in tension and compression (a tension-only ligament is in the ligament element).
#pragma once

#include "mjm/core/force_element.hpp"
#include "mjm/core/model.hpp"

namespace mjm {

class SpringDashpot final : public ForceElement {
 public:
  // body_a/body_b: body indices; p_AoP_A, p_BoQ_B attachment points in the body frames [m];
  // stiffness [N/m] ≥ 0, damping [N·s/m] ≥ 0, rest_length [m] ≥ 0.
  SpringDashpot(std::string name, const Model& model, int body_a, const Vec3& p_AoP_A, int body_b,
                const Vec3& p_BoQ_B, double stiffness, double damping, double rest_length);

  ElementKind kind() const override { return ElementKind::kSpringDashpot; }
  std::vector<std::string> OutputNames() const override {
    return {"length", "deflection", "force", "elastic_force", "damping_force", "power"};
  }
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

  double rest_length() const { return L0_; }

 private:
  int a_, b_;
  Vec3 r_a_, r_b_;  // attachment offsets from each centre of mass, body axes [m]
  double k_, c_, L0_;
};

// Length of the segment between two body-fixed points at the model's initial pose [m].
double InitialDistance(const Model& model, int body_a, const Vec3& p_AoP_A, int body_b,
                       const Vec3& p_BoQ_B);

}  // namespace mjm
