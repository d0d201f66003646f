// The sweep file (sweep_file.hpp).
#include "mjm/studies/sweep_file.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_reader.hpp"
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
