// mjm diagnose: reads the measured-data mapping and the case, runs the study
// (mjm/studies/diagnose.hpp) and writes its report and the augmented case.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <thread>

#include "mjm/app/cli_util.hpp"
#include "mjm/app/commands.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_reader.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/case/units.hpp"
#include "mjm/core/format.hpp"
#include "mjm/forearm/surrogate.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"
#include "mjm/studies/case_variants.hpp"
#include "mjm/studies/diagnose.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {
extern "C" void OnDiagnoseSignal(int) {
  studies::RequestStop();
}
constexpr double kNaNValue = std::numeric_limits<double>::quiet_NaN();
std::string Short(double v) {  // two significant digits, for uncertainties
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}
}  // namespace

int CmdDiagnose(const DiagnoseOptions& opt) {
  diagnose::Measured measured;
  YAML::Node root;
  try {
    measured = diagnose::ReadMeasured(opt.measured);
    root = LoadSpecFile(opt.case_path, "the file");
    if (!root.IsMap()) throw InputError(opt.case_path + ": not a case file");
    if (const YAML::Node es = root["diagnose_effects"])
      for (diagnose::Effect& e : diagnose::ReadUserEffects(opt.case_path, es, "diagnose_effects"))
        measured.user_effects.push_back(std::move(e));
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  const fs::path case_path(opt.case_path);
  const std::string out_dir =
      opt.out_dir.empty()
          ? (case_path.parent_path() / (case_path.stem().string() + ".diagnose")).string()
          : opt.out_dir;
  std::error_code ec;
  if (fs::exists(fs::path(out_dir) / "diagnosis.json", ec) && !opt.overwrite) {
    std::fprintf(stderr, "%s: already holds a diagnosis; use --overwrite or another -o\n",
                 out_dir.c_str());
    return kExitBadInput;
  }
  fs::create_directories(out_dir, ec);
  diagnose::Options o;
  o.threads = opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  o.max_effects = opt.max_effects;
  if (opt.progress)
    o.progress = [](const std::string& line) {
      std::fprintf(stderr, "diagnose: %s\n", line.c_str());
      std::fflush(stderr);
    };
  if (!opt.effects.empty()) {
    std::string cur;
    for (char c : opt.effects + ",") {
      if (c == ',') {
        if (!cur.empty()) o.only.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
  }
  nlohmann::json j, plots;
  YAML::Node augmented;
  // an embedding program resets the request itself before it starts the command (a Ctrl-C in
  // between is not lost) and calls RequestStop from its own handlers
  std::optional<cli::SignalGuard> signals;
  if (opt.own_signals) studies::ResetStop(), signals.emplace(OnDiagnoseSignal);
  try {
    j = diagnose::Diagnose(root, opt.case_path, case_path.parent_path().string(), measured, o,
                           &augmented, &plots);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  signals.reset();
  if (studies::StopRequested()) {  // what it found so far is not a diagnosis
    std::fprintf(stderr, "%s: interrupted; no diagnosis written\n", opt.case_path.c_str());
    return kExitInterrupted;
  }
  // the augmented case beside the original, so that its relative file names still resolve
  std::string diagnosed;
  if (!j["added"].empty()) {
    diagnosed =
        (case_path.parent_path() / (case_path.stem().string() + ".diagnosed.yaml")).string();
    std::string head =
        "# " + opt.case_path + " with the effects mjm diagnose found in " + opt.measured + ":\n";
    std::vector<nlohmann::json> listed(j["added"].begin(), j["added"].end());
    if (j.contains("refit")) {
      nlohmann::json r = nlohmann::json::object();
      r["id"] = "refit (the baseline's own)";
      r["final_parameters"] = j["refit"]["final_parameters"];
      listed.insert(listed.begin(), r);
    }
    for (const auto& a : listed) {
      head += "#   " + a["id"].get<std::string>() + ":";
      for (const auto& p : a["final_parameters"])
        head += " " + p["name"].get<std::string>() + " = " +
                studies::WithUnit(p["value"].get<double>(), p["unit"].get<std::string>());
      head += "\n";
    }
    YAML::Emitter emit;
    emit << augmented;
    j["diagnosed_case"] = diagnosed;
    try {
      WriteFileAtomic(diagnosed, head + emit.c_str() + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kExitBadInput;
    }
  }
  // plots and the report
  std::string report =
      "# mjm diagnose: " + opt.case_path + "\n\nMeasured: " + opt.measured + "\n\n";
  // the measured channel of a name in diagnosis.json (every name there is one of them)
  auto channel = [&](const std::string& name) -> const diagnose::Channel& {
    return *std::find_if(measured.channels.begin(), measured.channels.end(),
                         [&](const diagnose::Channel& c) { return c.name == name; });
  };
  // a located lag or period in the unit its channel's abscissa is shown in
  auto shown = [&](const nlohmann::json& located, double v) {
    const diagnose::Channel& ch = channel(located["channel"].get<std::string>());
    return FormatNumber(v / ch.abscissa_scale) + " " + ch.abscissa_unit;  // 6 digits
  };
  auto located_lines = [&](const nlohmann::json& located) {
    std::string lines;
    for (const auto& l : located)
      lines += "- " + l["channel"].get<std::string>() + ": " +
               std::to_string(l["rms_over_noise"].get<double>()) + " x noise, " +
               std::to_string(l["windows"].size()) + " window(s) beyond 3 noise levels; bias " +
               std::to_string(l["structure"]["bias_over_noise"].get<double>()) + " noise, lag " +
               shown(l, l["structure"]["lag"].get<double>()) +
               (l["structure"]["periodic"].get<bool>()
                    ? ", periodic (period " + shown(l, l["structure"]["period"].get<double>()) + ")"
                    : "") +
               "\n";
    return lines;
  };
  for (const auto& it : j["iterations"]) {
    report += "## Iteration\n\nRMS of the residual over the noise: " +
              studies::ExactNumber(it["rms_over_noise"].get<double>()) + "\n\n";
    report += located_lines(it["located"]);
    if (it.contains("candidates")) {
      report +=
          "\n| candidate | parameters | dAICc | held-out RMS/noise | verdict "
          "|\n|---|---|---:|---:|---|\n";
      for (const auto& c : it["candidates"]) {
        std::string ps;
        for (const auto& p : c["parameters"])
          ps += p["name"].get<std::string>() + " = " +
                studies::WithUnit(p["value"].get<double>(), p["unit"].get<std::string>()) + " ";
        report += "| " + c["id"].get<std::string>() + " | " + ps + " | " +
                  std::to_string(c["delta_aicc"].get<double>()) + " | " +
                  std::to_string(c["heldout_rms_over_noise"].get<double>()) + " | " +
                  c["verdict"].get<std::string>() + " |\n";
      }
    }
    if (it.contains("chosen"))
      report += "\nChosen: **" + it["chosen"]["id"].get<std::string>() + "** — " +
                it["chosen"]["meaning"].get<std::string>() + "\n\n";
    if (it.contains("verdict")) report += "\n" + it["verdict"].get<std::string>() + "\n\n";
  }
  report += "## Where it ends\n\nRMS of the residual over the noise: " +
            studies::ExactNumber(j["final"]["rms_over_noise"].get<double>()) +
            (j["final"]["significant"].get<bool>() ? " (significant)" : " (within the noise)") +
            "\n\n" + located_lines(j["final"]["located"]) + "\n";
  std::string images;  // after the table, which an image line would break
  report +=
      "## Gap per channel\n\n| channel | NRMSE before | after | max error before | after | "
      "within 2 SD before | after |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& g : j["gap"]) {
    const std::string name = g["channel"].get<std::string>();
    report += "| " + name + " | " + std::to_string(g["before"]["nrmse"].get<double>()) + " | " +
              std::to_string(g["after"]["nrmse"].get<double>()) + " | " +
              std::to_string(g["before"]["max_error"].get<double>()) + " | " +
              std::to_string(g["after"]["max_error"].get<double>()) + " | " +
              std::to_string(g["before"]["within_2sd"].get<double>()) + " | " +
              std::to_string(g["after"]["within_2sd"].get<double>()) + " |\n";
    Plot p;
    p.title = name + ": measurement, baseline and diagnosed model";
    const diagnose::Channel* ch = &channel(name);
    p.x_label =
        ch->abscissa_model.empty() ? "t [s]" : ch->abscissa_model + " [" + ch->abscissa_unit + "]";
    p.y_label = name;
    const auto& d = plots[name];
    auto series = [&](const char* key, const char* label, const char* color, bool dashed) {
      PlotSeries s;
      s.label = label;
      for (const auto& v : d["t"]) s.x.push_back(v.get<double>() / ch->abscissa_scale);
      for (const auto& v : d[key]) s.y.push_back(v.is_number() ? v.get<double>() : kNaNValue);
      s.color = color;
      s.dashed = dashed;
      p.series.push_back(s);
    };
    series("measured", "measured", "#555555", false);
    series("baseline", "baseline", "#d62728", true);
    series("final", "diagnosed", "#1f77b4", false);
    images += "\n![" + name + "](" + name + ".svg)\n";
    try {
      WriteFileAtomic((fs::path(out_dir) / (name + ".svg")).string(), RenderSvg(p));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kExitBadInput;
    }
  }
  report += images;
  try {
    WriteFileAtomic((fs::path(out_dir) / "report.md").string(), report);
    WriteFileAtomic((fs::path(out_dir) / "diagnosis.json").string(), j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  // one screen on stdout
  std::printf("%s against %s: %zu candidate effects\n", opt.case_path.c_str(), opt.measured.c_str(),
              j["candidates"].size());
  for (const auto& it : j["iterations"]) {
    std::printf("  residual %.3g x noise", it["rms_over_noise"].get<double>());
    if (it.contains("chosen")) {
      const auto& c = it["chosen"];
      std::printf(" -> adds %s (%s):", c["id"].get<std::string>().c_str(),
                  c["family"].get<std::string>().c_str());
      for (const auto& p : c["parameters"])
        std::printf(
            " %s = %.4g%s%s", p["name"].get<std::string>().c_str(), p["value"].get<double>(),
            p["sigma"].is_number() ? (" +- " + Short(p["sigma"].get<double>())).c_str() : "",
            p["unit"].get<std::string>().empty() ? ""
                                                 : (" " + p["unit"].get<std::string>()).c_str());
      std::printf("; then %.3g x noise\n", c["rms_over_noise_after"].get<double>());
    } else {
      std::printf(": %s\n", it["verdict"].get<std::string>().c_str());
    }
  }
  for (size_t c = 0; c < j["gap"].size(); ++c) {
    const auto& g = j["gap"][c];
    const auto& l = j["final"]["located"][c];  // the same channels in the same order
    const char* what = "NRMSE";
    double before = g["before"]["nrmse"].get<double>(), after = g["after"]["nrmse"].get<double>();
    if (!std::isfinite(before)) {  // point data: no range to normalise by
      what = "max error [SI]";
      before = g["before"]["max_error"].get<double>();
      after = g["after"]["max_error"].get<double>();
    }
    std::printf(
        "  %s: %s %.3g -> %.3g, within 2 SD %.0f %% -> %.0f %%; at the end %.3g x noise, "
        "bias %.3g\n",
        g["channel"].get<std::string>().c_str(), what, before, after,
        100 * g["before"]["within_2sd"].get<double>(), 100 * g["after"]["within_2sd"].get<double>(),
        l["rms_over_noise"].get<double>(), l["structure"]["bias_over_noise"].get<double>());
  }
  if (j.contains("refit")) {
    std::printf("  refitted baseline parameters:");
    for (const auto& p : j["refit"]["final_parameters"])
      std::printf(
          " %s = %s", p["name"].get<std::string>().c_str(),
          studies::WithUnit(p["value"].get<double>(), p["unit"].get<std::string>()).c_str());
    std::printf("\n");
  }
  for (const auto& a : j["added"]) {  // the final values, refitted together
    std::printf("  added %s:", a["id"].get<std::string>().c_str());
    for (const auto& p : a["final_parameters"])
      std::printf(
          " %s = %s", p["name"].get<std::string>().c_str(),
          studies::WithUnit(p["value"].get<double>(), p["unit"].get<std::string>()).c_str());
    std::printf("\n");
  }
  if (!diagnosed.empty()) std::printf("  diagnosed case: %s\n", diagnosed.c_str());
  std::printf("  outputs: %s/{diagnosis.json, report.md, *.svg}\n", out_dir.c_str());
  return kExitOk;
}

}  // namespace mjm
