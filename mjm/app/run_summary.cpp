#include "mjm/app/run_summary.hpp"

#include <algorithm>
#include <cstdio>

#include "mjm/core/format.hpp"
#include "mjm/core/integrator.hpp"

namespace mjm {

void PrintRunSummary(const Model& model, const RunResult& res,
                     const std::map<std::string, ColumnStats>& stats, double wall,
                     const std::string& case_path, const std::string& out_dir, bool vtk) {
  std::printf("%s: %s — %s\n", model.name.empty() ? case_path.c_str() : model.name.c_str(),
              res.status.c_str(), res.message.c_str());
  std::printf("  %s, %ld steps, %ld samples, wall %.3g s (%.3g x real time)\n",
              IntegratorName(model.settings.integrator), res.steps, res.samples, wall,
              res.t_reached > 0 ? wall / res.t_reached : 0.0);
  if (const auto& rc = model.reconstructions; rc.made + rc.read > 0) {
    std::string what;
    if (rc.made > 0)
      what = std::to_string(rc.made) + " reconstructed (" + FormatNumber(rc.made_s, 3) + " s)" +
             (rc.store.empty() ? ", not kept (MJM_SURFACE_CACHE=off)" : ", kept for later runs");
    if (rc.read > 0) what += (what.empty() ? "" : "; ") + std::to_string(rc.read) + " read back";
    std::printf("  bone surfaces: %s%s%s (summary.json: reconstructions)\n", what.c_str(),
                rc.store.empty() ? "" : " in the surface store ", rc.store.c_str());
  }
  if (const auto& e = model.initial_equilibrium; e.solved)
    std::printf(
        "  started from the static equilibrium at t = 0: %d iterations, residual %.3g N, %.3g "
        "N·m; free bodies moved up to %.4g mm, %.4g deg from the pose given\n",
        e.iterations, e.residual_force, e.residual_torque, 1e3 * e.moved, e.turned * 180 / kPi);
  if (const auto& e = model.initial_equilibrium; e.solved && !e.tone.empty()) {
    double largest = 0, mean = 0;
    for (const auto& [name, a] : e.tone) largest = std::max(largest, a), mean += a / e.tone.size();
    if (e.tone_pose_solved)
      std::printf(
          "  tone of %zu muscles solved with the pose (%d iterations): activation mean %.3g, "
          "largest %.3g; residual %.3g N at the pose given without it, %.3g N with it where "
          "the pose moved (%.4g mm, %.4g deg; summary.json: initial_equilibrium.tone)\n",
          e.tone.size(), e.tone_iterations, mean, largest, e.tone_force_before, e.tone_force_after,
          1e3 * e.tone_moved, e.tone_turned * 180 / kPi);
    else
      std::printf(
          "  tone of %zu muscles solved at the pose given: activation mean %.3g, largest %.3g; "
          "residual there %.3g N without it, %.3g N with it (summary.json: "
          "initial_equilibrium.tone)\n",
          e.tone.size(), mean, largest, e.tone_force_before, e.tone_force_after);
  }
  std::printf(
      "  energy [J]: initial %.6g, final %.6g, work in %.6g, dissipated %.6g, balance drift %.3g\n",
      res.energy.initial, res.energy.final, res.energy.work_in, res.energy.dissipated,
      res.energy.max_drift);
  int shown = 0, hidden = 0;
  for (const auto& e : model.elements) {
    const auto it = stats.find(e->name() + ".force");
    if (it == stats.end()) continue;
    if (shown == 12) {  // a long list belongs in summary.json
      ++hidden;
      continue;
    }
    ++shown;
    std::printf("  %s: force %.4g .. %.4g N\n", e->name().c_str(), it->second.min, it->second.max);
  }
  if (hidden) std::printf("  … and %d more elements (summary.json: channels)\n", hidden);
  if (res.profile.total > 0) {
    const StageTimes& p = res.profile;
    const auto pc = [&](double v) { return 100 * v / p.total; };
    std::printf(
        "  time by stage: contact detection %.0f %%, contact forces %.0f %%, tissues %.0f %%, "
        "kinematics and dynamics %.0f %%, integration %.0f %%, output %.0f %% (summary.json: "
        "profile)\n",
        pc(p.contact_detection), pc(p.contact_forces), pc(p.tissues), pc(p.kinematics_dynamics),
        pc(p.integration), pc(p.output));
    // what limits the adaptive steps: where the rejected steps' error was largest
    long rejected = 0;
    for (const auto& r : p.rejected_steps) rejected += r.second;
    if (rejected > 0) {
      std::string top;
      for (size_t i = 0; i < p.rejected_steps.size() && i < 3; ++i)
        top += (i ? ", " : "") + p.rejected_steps[i].first + " " +
               std::to_string(
                   static_cast<int>(std::lround(100.0 * p.rejected_steps[i].second / rejected))) +
               " %";
      std::printf("  rejected steps: %ld, the largest error in %s (summary.json: profile)\n",
                  rejected, top.c_str());
    }
  }
  for (const auto& w : res.warnings) std::printf("  warning: %s\n", w.c_str());
  // events (a ligament failed or passed its failure deflection): the first few, in time order
  for (size_t i = 0; i < res.events.size() && i < 5; ++i)
    std::printf("  event at %.4g s: %s %s\n", res.events[i].t, res.events[i].element.c_str(),
                res.events[i].what.c_str());
  if (res.events.size() > 5)
    std::printf("  … and %zu more events (summary.json: events)\n", res.events.size() - 5);
  const bool has_contacts =
      std::any_of(model.elements.begin(), model.elements.end(),
                  [](const auto& e) { return e->kind() == ElementKind::kContact; });
  std::printf("  outputs: %s/{summary.json, bodies.csv, tissues.csv%s%s}\n", out_dir.c_str(),
              has_contacts ? ", contacts.csv" : "", vtk ? ", vtk/series.pvd" : "");
}

}  // namespace mjm
