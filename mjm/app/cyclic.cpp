// `mjm run` on a case with a `cyclic:` protocol: tunes each position's bursts (the study,
// mjm/studies/cyclic.hpp), writes and runs the tuned case, and reports the movement durations
// beside the reference table (seed 003 Table 3).
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "mjm/app/commands.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"
#include "mjm/studies/case_variants.hpp"
#include "mjm/studies/cyclic.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {
std::string Fixed(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
}  // namespace

int RunCyclic(const std::string& case_path, const std::string& out_dir) {
  using namespace studies::cyclic;
  const std::string base_dir = fs::path(case_path).parent_path().string();
  CaseSpec spec;
  Protocol P;
  YAML::Node root;
  Model model;
  try {
    spec = ParseCaseFile(case_path);
    model = Compile(spec);
    root = LoadSpecFile(case_path, "the file");
    P = ReadProtocol(SpecReader(case_path), root["cyclic"], spec);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  } catch (const YAML::Exception& e) {  // a value of the wrong kind in the protocol
    std::fprintf(stderr, "%s:%d:%d: cyclic: %s\n", case_path.c_str(), e.mark.line + 1,
                 e.mark.column + 1, e.msg.c_str());
    return kExitBadInput;
  }
  const int b1 = model.FindBody(P.body1), b2 = model.FindBody(P.body2);
  SurfaceCache surfaces;  // the bone meshes and contact surfaces of every run below
  Runner runner(root, P, case_path + " (cyclic variant)", base_dir, model, b1, b2, &surfaces);

  std::vector<Tuned> tuned(P.positions.size());
  double level = P.excitation;
  int fit_iterations = 0;
  try {
    if (!P.fit_position.empty()) {  // burst level whose mean duration at that position is T
      const LevelFit fit = FitLevel(runner, P);
      if (fit.full_too_slow)
        std::fprintf(stderr,
                     "%s: cyclic: even full excitation takes %.1f ms at '%s' (> %.1f ms): "
                     "using full excitation\n",
                     case_path.c_str(), 1e3 * fit.full_duration, P.fit_position.c_str(),
                     1e3 * P.fit_duration);
      level = fit.level;
      fit_iterations = fit.iterations;
    }
    for (size_t i = 0; i < P.positions.size(); ++i) tuned[i] = runner.Tune(P.positions[i], level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: cyclic: %s\n", case_path.c_str(), e.what());
    return kExitRunFailed;
  }

  // Each position as a plain case: written, then run to the standard outputs.
  nlohmann::json positions = nlohmann::json::array();
  std::string durations =
      "position,movement,direction,from_deg,to_deg,start_s,end_s,duration_ms,burst_switch_s\n";
  Plot angles{
      "Cyclic pronation-supination (seed 003)", "time [s]", "angle [deg] (supination +)", {}, {}};
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  for (size_t i = 0; i < P.positions.size(); ++i) {
    const Position& q = P.positions[i];
    const Tuned& T = tuned[i];
    const double t_end = T.reversals.back() + 0.05;
    const YAML::Node v = runner.Variant({T.level_sup, T.level_pro}, T.switches, q.first, t_end,
                                        spec.name + "_" + q.name);
    const fs::path dir = fs::path(out_dir) / q.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    YAML::Emitter em;
    em << v;
    AngleProbe probe(b1, b2, P.axis);
    std::unique_ptr<CsvRunWriter> writer;
    struct Both final : SampleSink {
      SampleSink* a = nullptr;
      SampleSink* b = nullptr;
      void Sample(const Model& m, const Data& d) override {
        a->Sample(m, d);
        b->Sample(m, d);
      }
    } both;
    studies::YamlRun run;
    try {
      WriteFileAtomic((dir / "case.yaml").string(),
                      "# " + q.name + " position of " + case_path +
                          ", bursts tuned by mjm run (cyclic); relative paths as from " +
                          (base_dir.empty() ? std::string(".") : base_dir) + "\n" + em.c_str() +
                          "\n");
      run = studies::RunVariant(
          v, (dir / "case.yaml").string(), base_dir,
          [&](const Model& m) -> SampleSink& {
            writer = std::make_unique<CsvRunWriter>(m, dir.string());
            both.a = writer.get();
            both.b = &probe;
            return both;
          },
          nullptr, &surfaces);
      if (writer) writer->Finish();
      nlohmann::json js = ToJson(run.result);
      js["case"] = (dir / "case.yaml").string();
      js["outputs"] = {"bodies.csv", "tissues.csv"};
      WriteFileAtomic((dir / "summary.json").string(), js.dump(2) + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", dir.string().c_str(), e.what());
      return kExitRunFailed;
    }
    if (run.status != "completed") {
      std::fprintf(stderr, "%s: %s: %s\n", dir.string().c_str(), run.status.c_str(),
                   run.message.c_str());
      return kExitRunFailed;
    }
    nlohmann::json moves = nlohmann::json::array();
    for (size_t k = 0; k < T.reversals.size(); ++k) {
      const double start = k == 0 ? 0.0 : T.reversals[k - 1];
      const double from = k == 0 ? 0.0 : T.angles[k - 1];
      const char* dn = T.dirs[k] > 0 ? "supination" : "pronation";
      durations += q.name + "," + std::to_string(k) + "," + dn + "," + Fixed(from / kDeg, 3) + "," +
                   Fixed(T.angles[k] / kDeg, 3) + "," + Fixed(start, 6) + "," +
                   Fixed(T.reversals[k], 6) + "," + Fixed(1e3 * (T.reversals[k] - start), 2) + "," +
                   Fixed(T.switches[k], 6) + "\n";
      moves.push_back({{"movement", k},
                       {"direction", dn},
                       {"from_deg", from / kDeg},
                       {"to_deg", T.angles[k] / kDeg},
                       {"start_s", start},
                       {"end_s", T.reversals[k]},
                       {"duration_ms", 1e3 * (T.reversals[k] - start)},
                       {"burst_switch_s", T.switches[k]}});
    }
    positions.push_back(
        {{"name", q.name},
         {"range_deg", {q.lo / kDeg, q.hi / kDeg}},
         {"supinator_level", T.level_sup},
         {"pronator_level", T.level_pro},
         {"supination_ms", 1e3 * MeanDuration(T, 1)},
         {"pronation_ms", 1e3 * MeanDuration(T, -1)},
         {"movements", moves},
         {"outputs", q.name + "/{case.yaml, bodies.csv, tissues.csv, summary.json}"}});
    PlotSeries s{q.name, probe.t, probe.theta, colors[i % 5]};
    for (double& a : s.y) a /= kDeg;
    angles.series.push_back(s);
    for (double lim : {q.lo, q.hi})
      angles.series.push_back(
          {"", {0, t_end}, {lim / kDeg, lim / kDeg}, colors[i % 5], false, true});
  }

  // The durations beside the reference table.
  std::string table = "position,model_supination_ms,model_pronation_ms";
  std::vector<std::string> labels;
  for (const Reference& ref : P.reference)
    for (const auto& [k, v] : ref.rows)
      if (std::find(labels.begin(), labels.end(), k) == labels.end()) labels.push_back(k);
  for (const std::string& l : labels) table += "," + l + "_supination_ms," + l + "_pronation_ms";
  table += "\n";
  std::printf("%s: cyclic pronation-supination, burst excitation %.4g%s%s\n", spec.name.c_str(),
              level, P.fit_position.empty() ? "" : (" (fitted at " + P.fit_position + ")").c_str(),
              P.balance ? ", the stronger group balanced to the weaker at each position" : "");
  std::printf("  %-10s %18s", "position", "model sup/pro [ms]");
  for (const std::string& l : labels) std::printf(" %22s", (l + " sup/pro").c_str());
  std::printf("\n");
  for (size_t i = 0; i < P.positions.size(); ++i) {
    const double su = 1e3 * MeanDuration(tuned[i], 1), pr = 1e3 * MeanDuration(tuned[i], -1);
    table += P.positions[i].name + "," + Fixed(su, 2) + "," + Fixed(pr, 2);
    std::printf("  %-10s %8.1f / %-8.1f", P.positions[i].name.c_str(), su, pr);
    for (const std::string& l : labels) {
      std::string cell = ",,";
      char buf[64] = "";
      for (const Reference& ref : P.reference)
        if (ref.position == P.positions[i].name)
          for (const auto& [k, v] : ref.rows)
            if (k == l) {
              cell = "," + Fixed(v[0], 1) + "," + Fixed(v[1], 1);
              std::snprintf(buf, sizeof buf, "%6.0f / %-6.0f", v[0], v[1]);
            }
      table += cell;
      std::printf(" %22s", buf);
    }
    table += "\n";
    std::printf("\n");
  }
  // middle-is-faster: the central cycle (the position whose range holds 0) quicker than both
  // others, by the mean of its supination and pronation
  nlohmann::json effects = nlohmann::json::object();
  int central = -1;
  for (size_t i = 0; i < P.positions.size(); ++i)
    if (P.positions[i].lo < 0 && P.positions[i].hi > 0) central = static_cast<int>(i);
  auto cycle = [&](size_t i) {
    return 0.5 * (MeanDuration(tuned[i], 1) + MeanDuration(tuned[i], -1));
  };
  if (central >= 0 && P.positions.size() > 1) {
    bool faster = true;
    for (size_t i = 0; i < P.positions.size(); ++i)
      if (static_cast<int>(i) != central) faster &= cycle(central) < cycle(i);
    effects["middle_is_faster"] = faster;
    std::printf("  middle-is-faster: %s (mean movement: %s)\n", faster ? "yes" : "no",
                [&] {
                  std::string s;
                  for (size_t i = 0; i < P.positions.size(); ++i)
                    s += (i ? ", " : "") + P.positions[i].name + " " + Fixed(1e3 * cycle(i), 1) +
                         " ms";
                  return s;
                }()
                    .c_str());
  }
  nlohmann::json pron = nlohmann::json::object();
  for (size_t i = 0; i < P.positions.size(); ++i)
    pron[P.positions[i].name] = MeanDuration(tuned[i], -1) < MeanDuration(tuned[i], 1);
  effects["pronation_faster_than_supination"] = pron;

  // Moment arms of the muscles about the axis through body 2's origin, r = −dL/dφ, over the
  // positions' span ±10° (+: supinating).
  std::string arms_csv = "angle_deg";
  Plot arms{"Muscle moment arms about the rotation axis",
            "angle [deg] (supination +)",
            "moment arm [mm] (+ supinates)",
            {},
            {}};
  std::vector<const HillMuscle*> ms;
  for (const auto& e : model.elements)
    if (const auto* m = dynamic_cast<const HillMuscle*>(e.get())) {
      ms.push_back(m);
      arms_csv += "," + m->name() + "_mm";
    }
  arms_csv += "\n";
  {
    double lo = 0, hi = 0;
    for (const Position& q : P.positions) lo = std::min(lo, q.lo), hi = std::max(hi, q.hi);
    lo -= 10 * kDeg, hi += 10 * kDeg;
    std::vector<PlotSeries> series(ms.size());
    for (size_t j = 0; j < ms.size(); ++j) series[j] = {ms[j]->name(), {}, {}, colors[j % 5]};
    for (double deg = std::round(lo / kDeg); deg <= hi / kDeg + 1e-9; deg += 1) {
      arms_csv += Fixed(deg, 0);
      for (size_t j = 0; j < ms.size(); ++j) {
        const double r = MomentArm(model, *ms[j], b1, b2, P.axis, deg * kDeg);
        arms_csv += "," + Fixed(1e3 * r, 4);
        series[j].x.push_back(deg);
        series[j].y.push_back(1e3 * r);
      }
      arms_csv += "\n";
    }
    for (size_t j = 5; j < series.size(); ++j) series[j].dashed = true;
    arms.series = series;
  }

  nlohmann::json j;
  j["status"] = "completed";
  j["case"] = case_path;
  j["name"] = spec.name;
  j["analysis"] = "cyclic";
  j["excitation"] = level;
  j["balance"] = P.balance;
  if (!P.fit_position.empty())
    j["excitation_fit"] = {{"position", P.fit_position},
                           {"duration_ms", 1e3 * P.fit_duration},
                           {"iterations", fit_iterations}};
  j["positions"] = positions;
  j["effects"] = effects;
  j["outputs"] = {"durations.csv", "table3.csv", "angles.svg", "moment_arms.csv",
                  "moment_arms.svg"};
  try {
    WriteFileAtomic((fs::path(out_dir) / "durations.csv").string(), durations);
    WriteFileAtomic((fs::path(out_dir) / "table3.csv").string(), table);
    WriteFileAtomic((fs::path(out_dir) / "angles.svg").string(), RenderSvg(angles));
    WriteFileAtomic((fs::path(out_dir) / "moment_arms.csv").string(), arms_csv);
    WriteFileAtomic((fs::path(out_dir) / "moment_arms.svg").string(), RenderSvg(arms));
    WriteFileAtomic((fs::path(out_dir) / "summary.json").string(), j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitRunFailed;
  }
  std::printf(
      "  outputs: %s/{summary.json, durations.csv, table3.csv, angles.svg, moment_arms.csv, "
      "moment_arms.svg, POSITION/}\n",
      out_dir.c_str());
  return kExitOk;
}

}  // namespace mjm
