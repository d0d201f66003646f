// `mjm run` on a surrogate case: seed 000's forearm mechanism swept from supination to
// pronation; writes surrogate.csv, angles.svg, displacements.svg and summary.json.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "mjm/app/commands.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {
constexpr double kDeg = kPi / 180;

// c_ϑ/c_s [m²] whose equilibrium sway at φ = φ_end has magnitude |ϑ_target|, by bisection in
// log space (|ϑ| falls as the ratio grows: a stiffer sway spring leaves more to s).
double RatioForSway(const forearm::Geometry& g, double phi_end, double theta_target) {
  double lo = std::log(1e-8), hi = std::log(1.0);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    forearm::Springs k;
    k.c_s = 1;
    k.c_theta = std::exp(mid);
    const double th = std::abs(forearm::Equilibrium(g, k, phi_end).theta);
    (th > std::abs(theta_target) ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}
}  // namespace

int RunSurrogate(const CaseSpec& spec, const std::string& out_dir) {
  const SurrogateSpec& S = spec.surrogate;
  const forearm::Geometry& g = S.geometry;
  using Row = forearm::SweepPoint;
  std::vector<Row> rows;
  try {
    rows = forearm::Sweep(g, S.springs, S.phi_from, S.phi_to, S.phi_step, S.l0, S.gap0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", spec.file.c_str(), e.what());
    return kExitRunFailed;
  }

  std::string csv =
      "phi_star_deg,phi_deg,s_mm,theta_deg,psi1_deg,psi2_deg,gap_mm,J_s_rad_per_mm,J_phi,"
      "wrist_tilt_deg,classical_tilt_deg,loop_residual_m\n";
  const Row* th_max = &rows[0];
  const Row* gap_max = &rows[0];
  const Row* s_max = &rows[0];
  double residual = 0;
  for (const Row& r : rows) {
    char buf[512];
    const double res = forearm::LoopResidual(g, r.p).norm();
    residual = std::max(residual, res);
    std::snprintf(buf, sizeof buf, "%.6g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.3g\n",
                  r.phi_star / kDeg, r.p.phi / kDeg, r.p.s * 1e3, r.p.theta / kDeg, r.p.psi1 / kDeg,
                  r.p.psi2 / kDeg, r.gap * 1e3, r.p.J_s * 1e-3, r.p.J_phi, r.tilt / kDeg,
                  r.classical_tilt / kDeg, res);
    csv += buf;
    if (std::abs(r.p.theta) > std::abs(th_max->p.theta)) th_max = &r;
    if (r.gap > gap_max->gap) gap_max = &r;
    if (std::abs(r.p.s) > std::abs(s_max->p.s)) s_max = &r;
  }

  // plots: the seed 000 Fig. 12 quantities against pronation, the Table 1 maxima marked
  auto series = [&](const char* label, const std::string& color, auto f, bool dashed = false) {
    PlotSeries ps;
    ps.label = label;
    ps.color = color;
    ps.dashed = dashed;
    for (const Row& r : rows) ps.x.push_back(r.p.phi / kDeg), ps.y.push_back(f(r));
    return ps;
  };
  auto level = [&](const std::string& label, double y, const std::string& color) {
    PlotSeries ps;
    ps.label = label;
    ps.color = color;
    ps.dashed = true;
    ps.x = {rows.front().p.phi / kDeg, rows.back().p.phi / kDeg};
    ps.y = {y, y};
    return ps;
  };
  Plot angles;
  angles.title = spec.name + ": angles against pronation (seed 000 Fig. 12)";
  angles.x_label = "pronation angle phi [deg] (-90 supination, +90 pronation)";
  angles.y_label = "angle [deg]";
  angles.series.push_back(
      series("sway theta", "#1f77b4", [](const Row& r) { return r.p.theta / kDeg; }));
  angles.series.push_back(
      series("torsion psi1", "#2ca02c", [](const Row& r) { return r.p.psi1 / kDeg; }));
  angles.series.push_back(
      series("aperture psi2", "#ff7f0e", [](const Row& r) { return r.p.psi2 / kDeg; }));
  angles.series.push_back(
      series("wrist tilt", "#9467bd", [](const Row& r) { return r.tilt / kDeg; }));
  angles.series.push_back(series(
      "wrist tilt, fixed ulna", "#8c564b", [](const Row& r) { return r.classical_tilt / kDeg; },
      true));
  if (S.theta_max_ref > 0)
    angles.series.push_back(level("-theta_max, Table 1", -S.theta_max_ref / kDeg, "#d62728"));
  Plot disp;
  disp.title = spec.name + ": humero-ulnar displacements against pronation";
  disp.x_label = angles.x_label;
  disp.y_label = "[mm]";
  disp.series.push_back(
      series("axial displacement s", "#1f77b4", [](const Row& r) { return r.p.s * 1e3; }));
  disp.series.push_back(
      series("observed gap s-bar", "#ff7f0e", [](const Row& r) { return r.gap * 1e3; }));
  if (S.gap_max_ref > 0)
    disp.series.push_back(level("gap max, Table 1", S.gap_max_ref * 1e3, "#d62728"));
  if (!S.measured.phi.empty()) {
    PlotSeries mt, mg;
    mt.label = "measured theta";
    mg.label = "measured gap";
    mt.markers = mg.markers = true;
    mt.color = "#1f77b4";
    mg.color = "#ff7f0e";
    for (size_t i = 0; i < S.measured.phi.size(); ++i) {
      mt.x.push_back(S.measured.phi[i] / kDeg), mt.y.push_back(S.measured.theta[i] / kDeg);
      mg.x.push_back(S.measured.phi[i] / kDeg), mg.y.push_back(S.measured.gap[i] * 1e3);
    }
    angles.series.push_back(mt);
    disp.series.push_back(mg);
  }

  nlohmann::json j;
  j["status"] = "completed";
  j["case"] = spec.file;
  j["name"] = spec.name;
  j["model"] = "forearm_pr_h_r_s (seed 000)";
  j["parameters"] = {{"r1_mm", g.r1 * 1e3},
                     {"r2_mm", g.r2 * 1e3},
                     {"r3_mm", g.r3 * 1e3},
                     {"r4_mm", g.r4 * 1e3},
                     {"c_s_N_per_mm", S.springs.c_s * 1e-3},
                     {"c_theta_Nmm", S.springs.c_theta * 1e3},
                     {"c_phi_Nm", S.springs.c_phi},
                     {"ratio_mm2", S.springs.c_theta / S.springs.c_s * 1e6},
                     {"l0_mm", S.l0 * 1e3},
                     {"gap0_mm", S.gap0 * 1e3}};
  j["maxima"] = {{"theta_deg", th_max->p.theta / kDeg},
                 {"theta_at_phi_deg", th_max->p.phi / kDeg},
                 {"gap_mm", gap_max->gap * 1e3},
                 {"gap_at_phi_deg", gap_max->p.phi / kDeg},
                 {"s_mm", s_max->p.s * 1e3},
                 {"wrist_tilt_deg", rows.back().tilt / kDeg},
                 {"classical_wrist_tilt_deg", rows.back().classical_tilt / kDeg}};
  j["loop_residual_max_m"] = residual;
  if (S.theta_max_ref > 0) {
    const double ratio = RatioForSway(g, rows.back().p.phi, S.theta_max_ref);
    j["reference"] = {{"theta_max_deg", S.theta_max_ref / kDeg},
                      {"gap_max_mm", S.gap_max_ref * 1e3},
                      {"ratio_reproducing_theta_max_mm2", ratio * 1e6}};
  }
  if (!S.measured.phi.empty()) {
    try {
      const forearm::Identified id =
          forearm::Identify(g, S.measured, S.l0, S.gap0, S.fit_gap0, S.sigma_theta, S.sigma_gap,
                            S.springs.c_theta / S.springs.c_s);
      j["identification"] = {{"file", S.measured_file},     {"points", S.measured.phi.size()},
                             {"ratio_mm2", id.ratio * 1e6}, {"gap0_mm", id.gap0 * 1e3},
                             {"weighted_rms", id.rms},      {"iterations", id.iterations}};
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: identification failed: %s\n", spec.file.c_str(), e.what());
      return kExitRunFailed;
    }
  }
  j["outputs"] = {"surrogate.csv", "angles.svg", "displacements.svg"};
  try {
    WriteFileAtomic((fs::path(out_dir) / "surrogate.csv").string(), csv);
    WriteFileAtomic((fs::path(out_dir) / "angles.svg").string(), RenderSvg(angles));
    WriteFileAtomic((fs::path(out_dir) / "displacements.svg").string(), RenderSvg(disp));
    WriteFileAtomic((fs::path(out_dir) / "summary.json").string(), j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  std::printf("%s: completed — %zu equilibria from phi* = %.4g to %.4g deg\n",
              spec.name.empty() ? spec.file.c_str() : spec.name.c_str(), rows.size(),
              S.phi_from / kDeg, S.phi_to / kDeg);
  std::printf("  max |sway| %.3f deg at phi = %.1f deg", std::abs(th_max->p.theta) / kDeg,
              th_max->p.phi / kDeg);
  if (S.theta_max_ref > 0) std::printf(" (reference %.3g deg)", S.theta_max_ref / kDeg);
  std::printf("; max gap %.3f mm", gap_max->gap * 1e3);
  if (S.gap_max_ref > 0) std::printf(" (reference %.3g mm)", S.gap_max_ref * 1e3);
  std::printf("; max axial s %.3f mm\n", s_max->p.s * 1e3);
  std::printf("  wrist tilt at the end of the sweep %.2f deg (fixed-ulna model %.2f deg)\n",
              rows.back().tilt / kDeg, rows.back().classical_tilt / kDeg);
  if (j.contains("identification"))
    std::printf("  identified c_theta/c_s = %.4g mm^2 (weighted rms %.3g)\n",
                j["identification"]["ratio_mm2"].get<double>(),
                j["identification"]["weighted_rms"].get<double>());
  std::printf("  outputs: %s/{summary.json, surrogate.csv, angles.svg, displacements.svg}\n",
              out_dir.c_str());
  return kExitOk;
}

}  // namespace mjm
