#include "tissues/spring_dashpot.hpp"

#include <cmath>
#include <stdexcept>

namespace mjm {

double InitialDistance(const Model& model, int body_a, const Vec3& p_AoP_A, int body_b,
                       const Vec3& p_BoQ_B) {
  const Body& A = model.bodies.at(body_a);
  const Body& B = model.bodies.at(body_b);
  const Vec3 p_WP = A.p_WBo0 + A.q_WB0 * p_AoP_A;
  const Vec3 p_WQ = B.p_WBo0 + B.q_WB0 * p_BoQ_B;
  return (p_WQ - p_WP).norm();
}

SpringDashpot::SpringDashpot(std::string name, const Model& model, int body_a, const Vec3& p_AoP_A,
                             int body_b, const Vec3& p_BoQ_B, double stiffness, double damping,
                             double rest_length)
    : ForceElement(std::move(name)),
      a_(body_a),
      b_(body_b),
      k_(stiffness),
      c_(damping),
      L0_(rest_length) {
  if (!(stiffness >= 0) || !std::isfinite(stiffness))
    throw std::invalid_argument("stiffness must be finite and ≥ 0 N/m");
  if (!(damping >= 0) || !std::isfinite(damping))
    throw std::invalid_argument("damping must be finite and ≥ 0 N*s/m");
  if (!(rest_length >= 0) || !std::isfinite(rest_length))
    throw std::invalid_argument("rest_length must be finite and ≥ 0 m");
  if (body_a == body_b) throw std::invalid_argument("both ends on the same body");
  r_a_ = p_AoP_A - model.bodies.at(body_a).p_BoBcm_B;
  r_b_ = p_BoQ_B - model.bodies.at(body_b).p_BoBcm_B;
}

ElementEnergy SpringDashpot::Apply(const Model&, Data& data, const double*, double*,
                                   double* out) const {
  const BodyKinematics& ka = data.kin[a_];
  const BodyKinematics& kb = data.kin[b_];
  const Vec3 p_WP = ka.PointW(r_a_), p_WQ = kb.PointW(r_b_);
  const Vec3 d = p_WQ - p_WP;
  const double L = d.norm();
  // Direction undefined at zero length: no force there (reported by length = 0).
  const Vec3 u = L > 1e-15 ? Vec3(d / L) : Vec3::Zero();
  const Vec3 v_rel = kb.PointVelocityW(r_b_) - ka.PointVelocityW(r_a_);
  const double Ldot = u.dot(v_rel);
  const double f_el = k_ * (L - L0_), f_d = c_ * Ldot;
  // Tension pulls Q towards P and P towards Q.
  data.AddForce(b_, kTissue, -f_el * u, p_WQ);
  data.AddForce(a_, kTissue, f_el * u, p_WP);
  data.AddForce(b_, kDamping, -f_d * u, p_WQ);
  data.AddForce(a_, kDamping, f_d * u, p_WP);
  out[0] = L;
  out[1] = L - L0_;
  out[2] = f_el + f_d;
  out[3] = f_el;
  out[4] = f_d;
  out[5] = (f_el + f_d) * Ldot;
  return {0.5 * k_ * (L - L0_) * (L - L0_), c_ * Ldot * Ldot};
}

void SpringDashpot::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  StiffnessLink l;
  l.body_a = a_;
  l.body_b = b_;
  l.r_a = r_a_;
  l.r_b = r_b_;
  l.k = k_;
  l.c = c_;
  links.push_back(l);
}

}  // namespace mjm
