#include "tissues/nonlinear_bushing.hpp"

#include <algorithm>
#include <stdexcept>

#include "tissues/linear_bushing.hpp"

namespace mjm {

NonlinearBushing::NonlinearBushing(std::string name, BushingFrames frames,
                                   std::array<ForceLawPtr, 6> laws, const Mat6& coupling,
                                   const Mat6& damping, const Vec6& relaxation_stiffness,
                                   double relaxation_time)
    : ForceElement(std::move(name)),
      frames_(frames),
      laws_(std::move(laws)),
      kc_(coupling),
      c_(damping),
      km_(relaxation_stiffness),
      tau_(relaxation_time) {
  CheckSymmetricPsd(coupling, "coupling stiffness");
  CheckSymmetricPsd(damping, "damping");
  for (int i = 0; i < 6; ++i) {
    if (!(km_[i] >= 0)) throw std::invalid_argument("relaxation stiffness must be >= 0");
    if (km_[i] > 0) relax_axes_.push_back(i);
  }
  if (!relax_axes_.empty() && !(tau_ > 0))
    throw std::invalid_argument("relaxation time must be > 0");
}

void NonlinearBushing::InitialStates(double* x) const {
  for (size_t j = 0; j < relax_axes_.size(); ++j) x[j] = 0;  // relaxed at the initial pose
}

std::vector<std::string> NonlinearBushing::OutputNames() const {
  return BushingOutputNames();
}

ElementEnergy NonlinearBushing::Apply(const Model&, Data& data, const double* x, double* xdot,
                                      double* out) const {
  const BushingFrames::State s = frames_.Evaluate(data);
  Vec6 f_el = kc_ * s.u;
  double V = 0.5 * s.u.dot(f_el);
  for (int i = 0; i < 6; ++i) {
    if (!laws_[i]) continue;
    f_el[i] += laws_[i]->Force(s.u[i]);
    V += laws_[i]->Energy(s.u[i]);
  }
  // the Maxwell branches: the spring's stretch w = u − q carries k_m w through the dashpot
  double relaxing = 0;  // the power the dashpots dissipate [W]
  for (size_t j = 0; j < relax_axes_.size(); ++j) {
    const int i = relax_axes_[j];
    const double w = s.u[i] - x[j];
    f_el[i] += km_[i] * w;
    V += 0.5 * km_[i] * w * w;
    xdot[j] = w / tau_;
    relaxing += km_[i] * w * w / tau_;
  }
  const Vec6 f_d = c_ * s.udot;
  frames_.Apply(data, s, f_el, kTissue);
  frames_.Apply(data, s, f_d, kDamping);
  const Vec6 f = f_el + f_d;
  WriteBushingOutputs(s.u, f, f.dot(s.udot), out);
  return {V, s.udot.dot(f_d) + relaxing, 0.0};
}

void NonlinearBushing::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  // Largest tangent stiffness per axis over ±20 mm / ±0.5 rad, plus the coupling.
  Vec6 kmax = Vec6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (!laws_[i]) continue;
    const double range = i < 3 ? 0.02 : 0.5;
    for (int j = -100; j <= 100; ++j)
      kmax[i] = std::max(kmax[i], laws_[i]->Stiffness(range * j / 100.0));
  }
  StiffnessLink l = frames_.Link();
  kmax += km_;  // the branches' springs act at once
  l.k = kmax.head<3>().maxCoeff() + MaxEigen3(kc_.topLeftCorner<3, 3>());
  l.k_rot = kmax.tail<3>().maxCoeff() + MaxEigen3(kc_.bottomRightCorner<3, 3>());
  l.c = MaxEigen3(c_.topLeftCorner<3, 3>());
  l.c_rot = MaxEigen3(c_.bottomRightCorner<3, 3>());
  links.push_back(l);
}

}  // namespace mjm
