#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "mjm/app/commands.hpp"
#include "mjm/app/sweep_file.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_reader.hpp"
#include "mjm/core/simulator.hpp"
#include "mjm/core/stability.hpp"
#include "mjm/io/checkpoint.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/writers.hpp"
#include "mjm/studies/case_variants.hpp"

namespace fs = std::filesystem;

namespace mjm::sweep {

Spec ReadSpec(const std::string& path) {
  SpecReader r(path);
  const YAML::Node root = LoadSpecFile(path, "the sweep file");
  if (!root.IsMap()) r.Fail(root, "a sweep file is a map (base, parameters, outputs)");
  r.Keys(root, {"mjm_sweep", "description", "base", "sampling", "parameters", "outputs"});
  Spec s;
  s.file = path;
  s.base_case = r.DataFile(root, "base");
  if (const YAML::Node smp = root["sampling"]) {
    if (!smp.IsMap()) r.Fail(smp, "'sampling' is {method: grid} or {method: latin_hypercube, …}");
    r.Keys(smp, {"method", "samples", "seed"});
    s.method = r.Str(smp, "method");
    if (s.method != "grid" && s.method != "latin_hypercube")
      r.Fail(smp["method"], "'method' is grid or latin_hypercube");
    if (s.method == "latin_hypercube") {
      if (!smp["samples"]) r.Fail(smp, "latin_hypercube needs 'samples'");
      s.samples = smp["samples"].as<int>(0);
      if (s.samples < 1) r.Fail(smp["samples"], "'samples' must be a positive integer");
      if (smp["seed"]) s.seed = smp["seed"].as<std::uint64_t>(1);
    }
  }
  const YAML::Node ps = root["parameters"];
  if (!ps || !ps.IsSequence() || ps.size() == 0)
    r.Fail(root, "'parameters' must list at least one parameter");
  std::set<std::string> names;
  for (const YAML::Node& p : ps) {
    if (!p.IsMap()) r.Fail(p, "a parameter is a map {name, path, unit, values | min, max}");
    r.Keys(p, {"name", "path", "unit", "values", "min", "max", "scale"});
    Parameter q;
    q.name = r.Str(p, "name");
    q.path = r.Str(p, "path");
    q.line = p.Mark().line + 1;
    q.col = p.Mark().column + 1;
    if (!names.insert(q.name).second) r.Fail(p["name"], "duplicate parameter '" + q.name + "'");
    if (p["unit"]) {
      q.unit = p["unit"].as<std::string>();
      std::string err;
      if (!ParseUnit(q.unit, err)) r.Fail(p["unit"], "'unit': " + err);
    }
    auto number = [&](const YAML::Node& n, const char* what) {
      double v = 0;
      if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
        r.Fail(n, std::string("'") + what + "' must be a finite number (the unit goes in 'unit')");
      return v;
    };
    if (s.method == "grid") {
      if (!p["values"] || !p["values"].IsSequence() || p["values"].size() == 0)
        r.Fail(p, "a grid parameter needs 'values: [v1, v2, …]'");
      for (const YAML::Node& v : p["values"]) q.values.push_back(number(v, "values"));
    } else {
      if (!p["min"] || !p["max"]) r.Fail(p, "a latin_hypercube parameter needs 'min' and 'max'");
      q.min = number(p["min"], "min");
      q.max = number(p["max"], "max");
      if (!(q.max > q.min)) r.Fail(p, "'max' must be greater than 'min'");
      if (p["scale"]) {
        const std::string sc = p["scale"].as<std::string>();
        if (sc != "linear" && sc != "log") r.Fail(p["scale"], "'scale' is linear or log");
        q.log = sc == "log";
        if (q.log && !(q.min > 0)) r.Fail(p["min"], "a log scale needs 'min' > 0");
      }
    }
    s.parameters.push_back(q);
  }
  const YAML::Node os = root["outputs"];
  if (!os || !os.IsSequence() || os.size() == 0)
    r.Fail(root, "'outputs' must list at least one output {name, channel, stat}");
  for (const YAML::Node& o : os) {
    if (!o.IsMap()) r.Fail(o, "an output is a map {name, channel, stat}");
    r.Keys(o, {"name", "channel", "stat"});
    Output q{r.Str(o, "name"), r.Str(o, "channel"), r.Str(o, "stat")};
    if (!names.insert(q.name).second) r.Fail(o["name"], "duplicate column name '" + q.name + "'");
    static const std::set<std::string> kStats = {"min", "max", "absmax", "t_min", "t_max", "final"};
    if (!kStats.count(q.stat))
      r.Fail(o["stat"], "'stat' is min, max, absmax, t_min, t_max or final");
    s.outputs.push_back(q);
  }
  if (!fs::exists(s.base_case)) r.Fail(root["base"], "no base case '" + s.base_case + "'");
  // every path must name a value of the base case, every channel one of its columns
  const YAML::Node base = LoadSpecFile(s.base_case, "the file");
  for (size_t i = 0; i < s.parameters.size(); ++i) {
    const std::string err = studies::SetPath(YAML::Clone(base), s.parameters[i].path, "0");
    if (!err.empty()) r.Fail(ps[i]["path"], err);
  }
  try {
    const Model model = Compile(ParseCaseFile(s.base_case));
    std::vector<std::string> channels;
    for (const Output& o : s.outputs) channels.push_back(o.channel);
    const ChannelPicker check(model, channels);  // throws for a column the case has not
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    r.Fail(os, e.what());
  }
  s.digest = FileDigest(path) + FileDigest(s.base_case);
  return s;
}

}  // namespace mjm::sweep

namespace mjm {

namespace {

extern "C" void OnSweepSignal(int) {
  sweep::RequestStop();
}

bool FolderFree(const std::string& out, bool overwrite) {
  std::error_code ec;
  for (const char* f : {"table.csv", "sweep.json"}) {
    const fs::path p = fs::path(out) / f;
    if (!fs::exists(p, ec)) continue;
    if (!overwrite) {
      std::fprintf(stderr, "%s: output folder already holds a sweep (%s); use --overwrite\n",
                   out.c_str(), f);
      return false;
    }
    fs::remove(p, ec);
  }
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create the output folder: %s\n", out.c_str(),
                 ec.message().c_str());
    return false;
  }
  return true;
}

nlohmann::json Describe(const sweep::Spec& spec, size_t total) {
  nlohmann::json j;
  j["format"] = "mjm sweep 1";
  j["sweep"] = spec.file;
  j["base"] = spec.base_case;
  j["digest"] = spec.digest;
  j["method"] = spec.method;
  if (spec.method == "latin_hypercube") j["seed"] = spec.seed;
  j["variants"] = total;
  j["parameters"] = nlohmann::json::array();
  for (const auto& p : spec.parameters)
    j["parameters"].push_back({{"name", p.name}, {"path", p.path}, {"unit", p.unit}});
  j["outputs"] = nlohmann::json::array();
  for (const auto& o : spec.outputs)
    j["outputs"].push_back({{"name", o.name}, {"channel", o.channel}, {"stat", o.stat}});
  return j;
}

}  // namespace

int CmdSweep(const SweepOptions& opt) {
  sweep::Spec spec;
  int shard = 0, shards = 1;
  try {
    spec = sweep::ReadSpec(opt.sweep_file);
    if (!opt.shard.empty()) {
      const auto slash = opt.shard.find('/');
      size_t used1 = 0, used2 = 0;
      if (slash == std::string::npos) throw std::invalid_argument("");
      shard = std::stoi(opt.shard.substr(0, slash), &used1);
      shards = std::stoi(opt.shard.substr(slash + 1), &used2);
      if (used1 != slash || used2 != opt.shard.size() - slash - 1 || shards < 1 || shard < 0 ||
          shard >= shards)
        throw std::invalid_argument("");
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument&) {
    std::fprintf(stderr, "--shard: '%s' must be I/N with 0 <= I < N\n", opt.shard.c_str());
    return kExitBadInput;
  }
  if (!FolderFree(opt.out_dir, opt.overwrite)) return kExitBadInput;

  const auto variants = sweep::Variants(spec);
  std::vector<int> which;
  for (int i = 0; i < static_cast<int>(variants.size()); ++i)
    if (i % shards == shard) which.push_back(i);
  const int threads =
      opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  sweep::ResetStop();
  std::signal(SIGINT, OnSweepSignal);
  std::signal(SIGTERM, OnSweepSignal);
  const auto wall0 = std::chrono::steady_clock::now();
  const auto results = sweep::Run(spec, variants, which, threads);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (sweep::StopRequested()) {
    std::fprintf(stderr, "%s: interrupted; no table written\n", opt.sweep_file.c_str());
    return kExitInterrupted;
  }
  nlohmann::json j = Describe(spec, variants.size());
  j["shard"] = {{"index", shard}, {"count", shards}};
  j["threads"] = threads;
  j["wall_s"] = wall;
  j["rows"] = nlohmann::json::array();
  int completed = 0;
  for (size_t i = 0; i < which.size(); ++i) {
    completed += results[i].status == "completed";
    j["rows"].push_back({{"variant", which[i]},
                         {"status", results[i].status},
                         {"message", results[i].message},
                         {"wall_s", results[i].wall_s}});
  }
  try {
    WriteFileAtomic((fs::path(opt.out_dir) / "table.csv").string(),
                    sweep::Table(spec, variants, which, results));
    WriteFileAtomic((fs::path(opt.out_dir) / "sweep.json").string(), j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  std::printf("%s: %zu of %zu variants (shard %d/%d) on %d threads in %.3g s: %d completed\n",
              opt.sweep_file.c_str(), which.size(), variants.size(), shard, shards, threads, wall,
              completed);
  for (size_t i = 0; i < which.size(); ++i)
    if (results[i].status != "completed")
      std::printf("  variant %d %s: %s\n", which[i], results[i].status.c_str(),
                  results[i].message.c_str());
  std::printf("  outputs: %s/{table.csv, sweep.json}\n", opt.out_dir.c_str());
  return completed == static_cast<int>(which.size()) ? kExitOk : kExitRunFailed;
}

int CmdSweepGather(const SweepOptions& opt) {
  // Shards of one sweep: same digest and variant count, distinct shard indices, together every
  // variant exactly once. The merged table is the one an unsharded run writes.
  try {
    if (opt.gather_dirs.empty()) throw std::runtime_error("name the shards' output folders");
    nlohmann::json first;
    std::string header;
    std::map<int, std::string> rows;
    std::map<int, nlohmann::json> meta;
    std::set<int> shards_seen;
    for (const std::string& dir : opt.gather_dirs) {
      const fs::path jp = fs::path(dir) / "sweep.json", tp = fs::path(dir) / "table.csv";
      std::ifstream jin(jp);
      if (!jin) throw std::runtime_error(jp.string() + ": cannot read (not a sweep's folder?)");
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(jin);
      } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(jp.string() + ": " + e.what());
      }
      if (first.is_null()) first = j;
      if (j.value("digest", "") != first.value("digest", "") ||
          j.value("variants", -1) != first.value("variants", -1))
        throw std::runtime_error(jp.string() + ": a shard of another sweep (or of an edited one)");
      if (j["shard"]["count"] != first["shard"]["count"])
        throw std::runtime_error(jp.string() + ": split into " + j["shard"]["count"].dump() +
                                 " shards, the first folder into " +
                                 first["shard"]["count"].dump());
      if (!shards_seen.insert(j["shard"]["index"].get<int>()).second)
        throw std::runtime_error(jp.string() + ": shard " + j["shard"]["index"].dump() +
                                 " given twice");
      for (const auto& r : j["rows"]) meta[r["variant"].get<int>()] = r;
      std::ifstream tin(tp);
      if (!tin) throw std::runtime_error(tp.string() + ": cannot read");
      std::string line;
      std::getline(tin, line);
      if (header.empty()) header = line;
      if (line != header) throw std::runtime_error(tp.string() + ": other columns");
      for (int row = 2; std::getline(tin, line); ++row) {
        const int v = std::atoi(line.c_str());
        if (!rows.emplace(v, line).second)
          throw std::runtime_error(tp.string() + ":" + std::to_string(row) + ": variant " +
                                   std::to_string(v) + " also in another shard");
      }
    }
    const int total = first["variants"].get<int>();
    for (int v = 0; v < total; ++v)
      if (!rows.count(v))
        throw std::runtime_error("variant " + std::to_string(v) + " of " + std::to_string(total) +
                                 " is in none of the folders given");
    if (!FolderFree(opt.out_dir, opt.overwrite)) return kExitBadInput;
    std::string table = header + "\n";
    for (const auto& [v, line] : rows) table += line + "\n";
    nlohmann::json j = first;
    j.erase("shard");
    j.erase("threads");
    j.erase("wall_s");
    j["gathered_from"] = opt.gather_dirs;
    j["rows"] = nlohmann::json::array();
    for (const auto& [v, r] : meta) j["rows"].push_back(r);
    WriteFileAtomic((fs::path(opt.out_dir) / "table.csv").string(), table);
    WriteFileAtomic((fs::path(opt.out_dir) / "sweep.json").string(), j.dump(2) + "\n");
    std::printf("gathered %d variants from %zu folders into %s/table.csv\n", total,
                opt.gather_dirs.size(), opt.out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mjm sweep gather: %s\n", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace mjm
