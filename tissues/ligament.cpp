#include "tissues/ligament.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mjm {

Ligament::Ligament(std::string name, TissuePath path, ForceLawPtr law, LawVariable variable,
                   double slack_length, double damping, std::optional<double> fail_deflection,
                   PastFailure past_failure)
    : ForceElement(std::move(name)),
      path_(std::move(path)),
      law_(std::move(law)),
      var_(variable),
      L0_(slack_length),
      c_(damping),
      fail_(fail_deflection),
      past_failure_(past_failure) {
  if (!(slack_length > 0) || !std::isfinite(slack_length))
    throw std::invalid_argument("slack length must be positive");
  if (!(damping >= 0) || !std::isfinite(damping))
    throw std::invalid_argument("damping must be finite and >= 0 N*s/m");
  if (std::abs(law_->Force(0.0)) > 1e-9 || law_->Force(-1e-3) > 1e-9)
    throw std::invalid_argument(
        "a ligament law must give zero force at zero and negative "
        "deflection (" +
        law_->Describe() + ")");
  if (fail_ && !(*fail_ > 0)) throw std::invalid_argument("failure deflection must be positive");
}

double Ligament::ElasticForce(double L) const {
  const double x = Variable(L);
  return x > 0 ? law_->Force(x) : 0.0;
}

ElementEnergy Ligament::Apply(const Model& model, Data& data, const double*, double*,
                              double* out) const {
  const TissuePath::Kinematics pk = path_.Evaluate(data);
  const double L = pk.length, Ldot = pk.rate;
  const double x = Variable(L);
  const bool failed =
      fail_ && past_failure_ == PastFailure::kReleases && data.Discrete(model, *this)[0] != 0;
  double f_el = 0, T = 0, V = 0;
  if (x > 0 && !failed) {
    f_el = law_->Force(x);
    T = std::max(0.0, f_el + c_ * Ldot);
    V = law_->Energy(x) * (var_ == LawVariable::kStrain ? L0_ : 1.0);
  }
  const double f_d = T - f_el;  // same sign as L̇ (the clamp only removes push)
  // elastic part and damping part in their own wrench categories
  path_.ApplyTensions(data, f_el, kTissue, f_d, kDamping);
  out[0] = L;
  out[1] = L0_;
  out[2] = (L - L0_) / L0_;
  out[3] = L - L0_;
  out[4] = T;
  out[5] = f_el;
  out[6] = f_d;
  out[7] = T * Ldot;
  out[8] = failed ? 1.0 : 0.0;
  out[9] = pk.wrapped;
  return {V, f_d * Ldot, 0.0};
}

void Ligament::PostStep(const Model&, Data& data, double* discrete,
                        std::vector<ElementEvent>& events) const {
  if (!fail_ || discrete[0] != 0) return;
  const double d = path_.Evaluate(data).length - L0_;
  if (d > *fail_) {
    discrete[0] = 1;
    char past[96];
    std::snprintf(past, sizeof past, "deflection %.3f mm exceeded d_fail %.3f mm", d * 1e3,
                  *fail_ * 1e3);
    events.push_back({data.t, name(),
                      past_failure_ == PastFailure::kReleases
                          ? std::string("failed: ") + past
                          : std::string("past failure: ") + past +
                                "; the force held at the law's maximum (failure: false), where "
                                "the measured ligament failed"});
  }
}

void Ligament::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  // Largest slope of the law over the working range up to twice the failure or 50 % strain.
  double kmax = 0;
  const double xmax = var_ == LawVariable::kStrain ? 0.5 : (fail_ ? 1.5 * *fail_ : 0.5 * L0_);
  for (int i = 1; i <= 200; ++i) kmax = std::max(kmax, law_->Stiffness(xmax * i / 200));
  const double k = var_ == LawVariable::kStrain ? kmax / L0_ : kmax;
  StiffnessLink l;
  l.body_a = path_.first_body();
  l.body_b = path_.last_body();
  l.r_a = path_.first_offset();
  l.r_b = path_.last_offset();
  l.k = k;
  l.c = c_;
  links.push_back(l);
}

double SlackLengthForReferenceForce(const ForceLaw& law, LawVariable var, double L_ref,
                                    double F_ref) {
  if (!(F_ref > 0)) throw std::invalid_argument("reference force must be positive");
  auto force = [&](double L0) {
    const double x = var == LawVariable::kStrain ? (L_ref - L0) / L0 : L_ref - L0;
    return x > 0 ? law.Force(x) : 0.0;
  };
  double hi = L_ref, lo = L_ref * 1e-3;  // F(hi) = 0 < F_ref; F decreases with L0
  if (force(lo) < F_ref)
    throw std::invalid_argument("reference force is not reached by the law at any slack length");
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > F_ref ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace mjm
