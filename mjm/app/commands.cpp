#include "mjm/app/commands.hpp"
#include "mjm/app/run_summary.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "contact/vtk_output.hpp"
#include "mjm/app/cli_util.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/core/integrator.hpp"
#include "mjm/core/simulator.hpp"
#include "mjm/core/stability.hpp"
#include "mjm/io/checkpoint.hpp"
#include "mjm/io/writers.hpp"
#include "tissues/ligament.hpp"

namespace fs = std::filesystem;

#include "mjm/core/format.hpp"

namespace mjm {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) {
  g_stop.store(true);
}

}  // namespace

namespace {

void PrintProgress(double frac, double t_end) {
  const int width = 30;
  const int fill = static_cast<int>(frac * width + 0.5);
  std::fprintf(stderr, "\r[%.*s%*s] %3.0f%%  t = %.4g / %.4g s", fill,
               "##############################", width - fill, "", 100 * frac, frac * t_end, t_end);
  std::fflush(stderr);
}

}  // namespace

int CmdValidate(const std::string& case_path) {
  try {
    const CaseSpec spec = ParseCaseFile(case_path);
    if (spec.surrogate.present) {
      std::printf("%s: ok: surrogate forearm_pr_h_r_s, c_theta/c_s = %.4g mm^2\n",
                  case_path.c_str(),
                  spec.surrogate.springs.c_theta / spec.surrogate.springs.c_s * 1e6);
      return kExitOk;
    }
    const Model model = Compile(spec);
    std::vector<std::string> warnings;
    const StabilityEstimate est = CheckStability(spec, model, warnings);
    std::printf(
        "%s: ok: %zu bodies, %zu tissues, %zu loads, %d states; critical step %s s "
        "(%s), dt %s s\n",
        case_path.c_str(), model.bodies.size(), model.elements.size(), model.loads.size(),
        model.num_states, FormatNumber(est.dt_critical, 4).c_str(),
        IntegratorName(model.settings.integrator), FormatNumber(model.settings.dt, 4).c_str());
    for (const auto& e : model.elements)
      if (const auto* lig = dynamic_cast<const Ligament*>(e.get()))
        std::printf(
            "  ligament %s: slack length %.6g mm (path length %.6g mm at the initial pose)\n",
            lig->name().c_str(), lig->slack_length() * 1e3, lig->path().InitialLength(model) * 1e3);
    for (const auto& w : warnings) std::printf("warning: %s\n", w.c_str());
    return kExitOk;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
}

int CmdRun(const RunOptions& opt, const RunHooks& hooks) {
  CaseSpec spec;
  Model model;
  std::vector<std::string> warnings;
  StabilityEstimate est;
  // the one line of a bad input or a failed run: on stderr, or to the embedding code
  auto say = [&](const std::string& line) {
    if (hooks.error)
      *hooks.error = line;
    else
      std::fprintf(stderr, "%s\n", line.c_str());
  };
  // Output folder: never mix two runs' files.
  const char* run_files[] = {
      "summary.json",  "bodies.csv",        "tissues.csv", "contacts.csv",    "vtk",
      "surrogate.csv", "displacements.svg", "angles.svg",  "checkpoint.json", "durations.csv",
      "table3.csv",    "moment_arms.csv",   "static.csv",  "static.svg",      "helical_axes.csv"};
  auto held = [&]() -> const char* {  // the first file of an earlier run in the folder
    std::error_code ec;
    for (const char* f : run_files)
      if (fs::exists(fs::path(opt.out_dir) / f, ec)) return f;
    return nullptr;
  };
  try {
    spec = hooks.spec ? *hooks.spec : ParseCaseFile(opt.case_path);
    // said before the model is built, which can take seconds (bones reconstructed)
    if (const char* f = opt.resume || opt.overwrite ? nullptr : held()) {
      say(opt.out_dir + ": output folder already holds a run (" + f +
          "); use --overwrite or another -o");
      return kExitBadInput;
    }
    if (!spec.surrogate.present) {
      model = Compile(spec);
      if (hooks.edit_model) hooks.edit_model(model);
      if (!spec.statics.present) est = CheckStability(spec, model, warnings);
    }
  } catch (const std::exception& e) {  // InputError, or the embedding code's edit refused
    say(e.what());
    return kExitBadInput;
  }
  if (hooks.spec && opt.resume) {
    say(opt.out_dir + ": cannot resume a case given without its file (its digest is the file's)");
    return kExitBadInput;
  }

  std::error_code ec;
  if (fs::exists(opt.out_dir, ec) && !fs::is_directory(opt.out_dir, ec)) {
    say(opt.out_dir + ": exists and is not a folder");
    return kExitBadInput;
  }
  // Resuming: the folder holds the interrupted run; its checkpoint must be this case's.
  const std::string checkpoint_path = (fs::path(opt.out_dir) / "checkpoint.json").string();
  Checkpoint resume;
  RunOptions o = opt;
  std::string digest;  // of the case file, written into checkpoints and checked on resume
  if (opt.resume || opt.checkpoint_every > 0) {
    try {
      digest = hooks.spec ? "" : FileDigest(opt.case_path);
    } catch (const std::exception& e) {
      say(e.what());
      return kExitBadInput;
    }
  }
  if (opt.resume) {
    try {
      if (opt.overwrite) throw std::runtime_error("--resume and --overwrite exclude each other");
      if (spec.surrogate.present)
        throw std::runtime_error("a surrogate case is solved in closed form: nothing to resume");
      if (spec.cyclic)
        throw std::runtime_error("a cyclic protocol is tuned afresh each time: nothing to resume");
      if (spec.statics.present)
        throw std::runtime_error("a static analysis is solved afresh each time: nothing to resume");
      resume = ReadCheckpoint(checkpoint_path);
      if (resume.case_digest != digest || resume.num_states != model.num_states)
        throw std::runtime_error(checkpoint_path + " was written for another case, or " +
                                 opt.case_path + " changed since: resume with the same case");
      o.vtk = resume.extra.contains("vtk");
      if (o.checkpoint_every <= 0) o.checkpoint_every = resume.extra.value("checkpoint_every", 0.0);
    } catch (const std::exception& e) {
      say(opt.out_dir + ": cannot resume: " + e.what());
      return kExitBadInput;
    }
    fs::remove(fs::path(opt.out_dir) / "summary.json", ec);  // the run is not over any more
  }
  for (const char* f : run_files) {
    if (opt.resume) break;
    const fs::path p = fs::path(opt.out_dir) / f;
    if (!fs::exists(p, ec)) continue;
    if (!opt.overwrite) {
      say(opt.out_dir + ": output folder already holds a run (" + f +
          "); use --overwrite or another -o");
      return kExitBadInput;
    }
    fs::remove_all(p, ec);
  }
  fs::create_directories(opt.out_dir, ec);
  if (ec) {
    say(opt.out_dir + ": cannot create the output folder: " + ec.message());
    return kExitBadInput;
  }

  if (hooks.spec && (spec.surrogate.present || spec.cyclic || spec.statics.present)) {
    say(opt.case_path + ": a surrogate, cyclic or static case runs from its file only");
    return kExitBadInput;
  }
  if (spec.surrogate.present) return RunSurrogate(spec, opt.out_dir);
  if (spec.cyclic) return RunCyclic(opt.case_path, opt.out_dir);
  if (spec.statics.present) return RunStatic(spec, model, opt.out_dir, opt.quiet, o.vtk);

  const bool show_progress = !opt.quiet && isatty(STDERR_FILENO);
  const auto wall0 = std::chrono::steady_clock::now();
  bool progress_shown = false;
  RunControl control;
  g_stop.store(false);
  std::optional<cli::SignalGuard> signals;
  if (hooks.stop) {  // the embedding code keeps its own signal handlers
    control.stop = hooks.stop;
  } else {
    signals.emplace(OnSignal);
    control.stop = &g_stop;
  }
  control.profile_every = 16;  // summary.json: profile
  control.threads = opt.threads;
  if (show_progress) {
    control.progress = [&](double frac) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (wall < 1.0 && !progress_shown) return;  // only for runs longer than about a second
      progress_shown = true;
      PrintProgress(frac, model.settings.t_end);
    };
  }

  RunResult res;
  std::map<std::string, ColumnStats> stats;
  try {
    Data data(model);
    std::unique_ptr<CsvRunWriter> csv =
        opt.resume ? std::make_unique<CsvRunWriter>(model, opt.out_dir, resume.csv)
                   : std::make_unique<CsvRunWriter>(model, opt.out_dir);
    CsvRunWriter& writer = *csv;
    std::unique_ptr<contact::VtkSeriesWriter> vtk;
    if (o.vtk) vtk = std::make_unique<contact::VtkSeriesWriter>(model, opt.out_dir);
    if (vtk && opt.resume) {
      std::vector<contact::VtkSeriesWriter::Entry> entries;
      for (const auto& e : resume.extra.at("vtk").at("entries"))
        entries.push_back({e.at(0).get<double>(), e.at(1).get<int>(), e.at(2).get<std::string>()});
      vtk->Resume(std::move(entries), resume.extra.at("vtk").at("samples").get<long>());
    }
    if (opt.resume) control.resume = &resume.sim;
    control.checkpoint_every = o.checkpoint_every;
    // a checkpoint: rows on disk first, then the state that produced them, atomically
    control.checkpoint = [&](const SimulatorState& state) {
      Checkpoint c;
      c.case_digest = digest;
      c.num_states = model.num_states;
      c.sim = state;
      c.csv = writer.Checkpoint();
      c.extra["checkpoint_every"] = o.checkpoint_every;
      if (vtk) {
        nlohmann::json entries = nlohmann::json::array();
        for (const auto& e : vtk->entries()) entries.push_back({e.t, e.part, e.file});
        c.extra["vtk"] = {{"entries", entries}, {"samples", vtk->samples()}};
      }
      c.wall_s = resume.wall_s +
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      WriteCheckpoint(checkpoint_path, c);
    };
    // both writers see every sample
    struct Both final : SampleSink {
      SampleSink* a;
      SampleSink* b;
      void Sample(const Model& m, const Data& d) override {
        a->Sample(m, d);
        if (b) b->Sample(m, d);
      }
    } both, all;
    both.a = &writer;
    both.b = vtk.get();
    all.a = &both;
    all.b = hooks.also;
    res = Simulate(model, data, all, control);
    writer.Finish();
    if (vtk) vtk->Finish();
    stats = writer.Stats();
  } catch (const std::exception& e) {
    say(opt.out_dir + ": " + e.what());
    return kExitBadInput;
  }
  signals.reset();
  if (progress_shown) std::fprintf(stderr, "\n");
  const double wall =
      resume.wall_s +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.warnings.insert(res.warnings.begin(), warnings.begin(), warnings.end());
  if (res.status == "completed") {  // nothing left to resume
    fs::remove(checkpoint_path, ec);
    fs::remove(checkpoint_path + ".partial", ec);
  }

  nlohmann::json j = ToJson(res);
  j["case"] = opt.case_path;
  j["name"] = model.name;
  j["integrator"] = IntegratorName(model.settings.integrator);
  j["adaptive"] =
      model.settings.integrator == IntegratorKind::kDormandPrince && model.settings.adaptive;
  j["dt"] = model.settings.dt;
  j["t_end"] = model.settings.t_end;
  j["output_dt"] = model.settings.output_dt;
  j["wall_s"] = wall;
  if (opt.resume) j["resumed_at"] = resume.sim.t;
  j["real_time_factor"] = res.t_reached > 0 ? wall / res.t_reached : 0.0;
  j["stability"] = {{"dt_critical", est.dt_critical},
                    {"omega_max", est.omega_max},
                    {"zeta", est.zeta},
                    {"body", est.body},
                    {"element", est.element}};
  if (!std::isfinite(est.dt_critical)) j["stability"]["dt_critical"] = nullptr;
  nlohmann::json peaks = nlohmann::json::object();
  for (const auto& [name, st] : stats)
    if (st.seen)
      peaks[name] = {{"min", st.min}, {"t_min", st.t_min}, {"max", st.max}, {"t_max", st.t_max}};
  j["channels"] = peaks;
  if (const auto& e = model.initial_equilibrium; e.solved) {
    j["initial_equilibrium"] = {{"iterations", e.iterations},
                                {"residual_force", e.residual_force},
                                {"residual_torque", e.residual_torque},
                                {"moved", e.moved},
                                {"turned", e.turned}};
    if (!e.tone.empty()) {
      nlohmann::json t = nlohmann::json::object();
      for (const auto& [name, a] : e.tone) t[name] = a;
      j["initial_equilibrium"]["tone"] = {{"activations", t},
                                          {"force_without_tone", e.tone_force_before},
                                          {"force_with_tone", e.tone_force_after},
                                          {"pose", e.tone_pose_solved ? "solved" : "given"}};
      if (e.tone_pose_solved) {
        auto& t2 = j["initial_equilibrium"]["tone"];
        t2["iterations"] = e.tone_iterations;
        t2["moved"] = e.tone_moved;
        t2["turned"] = e.tone_turned;
      }
    }
  }
  if (const auto& rc = model.reconstructions; rc.made + rc.read > 0)
    j["reconstructions"] = {{"made", rc.made},
                            {"made_s", rc.made_s},
                            {"read_from_store", rc.read},
                            {"store", rc.store}};
  j["outputs"] = {"bodies.csv", "tissues.csv"};
  if (o.vtk) j["outputs"].push_back("vtk/series.pvd");
  for (const auto& e : model.elements)
    if (e->kind() == ElementKind::kContact) {
      j["outputs"].push_back("contacts.csv");
      break;
    }
  try {
    WriteFileAtomic((fs::path(opt.out_dir) / "summary.json").string(), j.dump(2) + "\n");
  } catch (const std::exception& e) {
    say(e.what());
    return kExitBadInput;
  }
  if (hooks.summary) *hooks.summary = j;

  if (!opt.quiet || !hooks.error)
    PrintRunSummary(model, res, stats, wall, opt.case_path, opt.out_dir, o.vtk);
  if (res.status == "failed") {
    say(opt.case_path + ": run failed: " + res.message);
    return kExitRunFailed;
  }
  if (res.status == "interrupted") return kExitInterrupted;
  return kExitOk;
}

}  // namespace mjm
