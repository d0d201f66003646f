#include "mjm/core/stability.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace mjm {

StabilityEstimate EstimateCriticalStep(const Model& model, IntegratorKind integrator) {
  const size_t nb = model.bodies.size();
  std::vector<double> k_row(nb, 0.0), c_row(nb, 0.0), best(nb, 0.0);
  std::vector<int> best_element(nb, -1);
  std::vector<StiffnessLink> links;
  auto free = [&](int b) { return b >= 0 && model.bodies[b].kind == BodyKind::kFree; };
  auto mobility = [&](int b, const Vec3& r) {
    if (!free(b)) return 0.0;
    const Body& B = model.bodies[b];
    return 1.0 / B.mass + r.squaredNorm() / B.I_min;
  };
  auto rot_mobility = [&](int b) { return free(b) ? 1.0 / model.bodies[b].I_min : 0.0; };

  for (size_t e = 0; e < model.elements.size(); ++e) {
    links.clear();
    model.elements[e]->StiffnessLinks(model, links);
    for (const StiffnessLink& L : links) {
      const double wa = mobility(L.body_a, L.r_a), wb = mobility(L.body_b, L.r_b);
      const double ua = rot_mobility(L.body_a), ub = rot_mobility(L.body_b);
      const double cross_w = std::sqrt(wa * wb), cross_u = std::sqrt(ua * ub);
      auto add = [&](int b, double w, double u) {
        if (!free(b)) return;
        const double dk = L.k * (w + cross_w) + L.k_rot * (u + cross_u);
        k_row[b] += dk;
        c_row[b] += L.c * (w + cross_w) + L.c_rot * (u + cross_u);
        if (dk > best[b]) {
          best[b] = dk;
          best_element[b] = static_cast<int>(e);
        }
      };
      add(L.body_a, wa, ua);
      add(L.body_b, wb, ub);
    }
  }
  const double factor = integrator == IntegratorKind::kSymplecticEuler ? 2.0 : 2.785;
  StabilityEstimate est;
  est.dt_critical = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < nb; ++b) {
    if (!free(static_cast<int>(b))) continue;
    const double w = std::sqrt(k_row[b]);
    double dt;
    double zeta = 0;
    if (w > 0) {
      zeta = c_row[b] / (2 * w);
      dt = factor / w * (std::sqrt(1 + zeta * zeta) - zeta);
    } else if (c_row[b] > 0) {
      dt = factor / c_row[b];  // pure damping: h c/m < 2
    } else {
      continue;
    }
    if (dt < est.dt_critical) {
      est.dt_critical = dt;
      est.omega_max = w;
      est.zeta = zeta;
      est.body = model.bodies[b].name;
      est.element = best_element[b] >= 0 ? model.elements[best_element[b]]->name() : "";
    }
  }
  return est;
}

}  // namespace mjm
