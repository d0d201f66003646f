#include "mjm/app/compare_reference.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <utility>

#include "mjm/case/spec_reader.hpp"
#include "mjm/case/units.hpp"
#include "mjm/core/input_error.hpp"

namespace mjm {

ReferenceSpec ReadReferenceSpec(const std::string& path) {
  SpecReader r(path);
  const YAML::Node root = LoadSpecFile(path, "the reference file");
  if (!root.IsMap() || !root["channels"] || !root["channels"].IsSequence())
    r.Fail(root, "expected 'channels:' with a list of channels");
  r.Keys(root, {"description", "source", "channels", "paths"});
  ReferenceSpec spec;
  std::vector<ChannelSpec>& out = spec.channels;
  for (const YAML::Node& c : root["channels"]) {
    if (!c.IsMap()) r.Fail(c, "a channel is a map");
    r.Keys(c, {"name", "file", "time_column", "time_unit", "mean_column", "sd_column",
               "subject_prefix", "lower_column", "upper_column", "corridor_margin", "unit",
               "window", "model"});
    ChannelSpec s;
    s.name = r.Str(c, "name");
    s.file = r.DataFile(c, "file");
    if (c["time_column"]) s.time_column = c["time_column"].as<std::string>();
    s.time_unit = r.Unit(c, "time_unit", 1.0, dim::kTime);
    if (c["mean_column"]) s.mean_column = c["mean_column"].as<std::string>();
    if (c["sd_column"]) s.sd_column = c["sd_column"].as<std::string>();
    if (c["subject_prefix"]) s.subject_prefix = c["subject_prefix"].as<std::string>();
    if (c["lower_column"]) s.lower_column = c["lower_column"].as<std::string>();
    if (c["upper_column"]) s.upper_column = c["upper_column"].as<std::string>();
    if (s.lower_column.empty() != s.upper_column.empty())
      r.Fail(c, "a corridor needs both 'lower_column' and 'upper_column'");
    if (c["corridor_margin"]) {
      if (s.lower_column.empty()) r.Fail(c["corridor_margin"], "'corridor_margin' needs bounds");
      s.corridor_margin = r.Quantity(c["corridor_margin"], "corridor_margin", dim::kNone);
      if (!(s.corridor_margin >= 0)) r.Fail(c["corridor_margin"], "'corridor_margin' must be ≥ 0");
    }
    s.unit_text = c["unit"] ? c["unit"].as<std::string>() : "";
    s.unit = r.AnyUnit(c, "unit", 1.0);
    if (!c["window"] || !c["window"].IsSequence() || c["window"].size() != 2)
      r.Fail(c, "'window' must be [begin, end] with time units");
    s.t0 = r.Quantity(c["window"][0], "window", dim::kTime);
    s.t1 = r.Quantity(c["window"][1], "window", dim::kTime);
    if (!(s.t1 > s.t0)) r.Fail(c["window"], "'window' must end after it begins");
    const YAML::Node m = c["model"];
    if (!m) r.Fail(c, "missing 'model: {column, …}'");
    s.model = ReadModelExpression(r, m, {"file", "unit", "time_shift"});
    if (m.IsMap()) {
      if (m["file"]) s.model_file = r.Str(m, "file");
      s.model_unit = r.AnyUnit(m, "unit", 1.0);
      if (m["time_shift"]) s.time_shift = r.Quantity(m["time_shift"], "time_shift", dim::kTime);
    }
    out.push_back(s);
  }
  if (const YAML::Node ps = root["paths"]) {
    if (!ps.IsSequence()) r.Fail(ps, "'paths' is a list of {name, x, y} (channel names)");
    for (const YAML::Node& p : ps) {
      if (!p.IsMap()) r.Fail(p, "a path is a map {name, x, y}");
      r.Keys(p, {"name", "x", "y"});
      PathSpec q{r.Str(p, "name"), r.Str(p, "x"), r.Str(p, "y")};
      for (const std::string* c : {&q.x, &q.y}) {
        bool found = false;
        for (const ChannelSpec& ch : out) found |= ch.name == *c;
        if (!found) r.Fail(p, "path '" + q.name + "': no channel named '" + *c + "'");
      }
      spec.paths.push_back(q);
    }
  }
  return spec;
}

namespace {
const std::vector<double>& Column(const CsvTable& t, const std::string& name,
                                  const std::string& where, const std::string& channel) {
  if (const std::vector<double>* c = t.Find(name)) return *c;
  throw InputError(where + " has no column '" + name + "' (channel " + channel + ")");
}

}  // namespace

ReferenceSignal LoadReferenceSignal(const ChannelSpec& s) {
  const CsvTable ref = ReadCsv(s.file, s.file);
  auto col = [&](const std::string& name) -> const std::vector<double>& {
    return Column(ref, name, s.file, s.name);
  };
  auto scaled = [&](const std::vector<double>& v, double f) {
    std::vector<double> out;
    for (double x : v) out.push_back(x * f);
    return out;
  };
  ReferenceSignal rs;
  rs.t = scaled(s.time_column.empty() ? ref.columns.at(0) : col(s.time_column), s.time_unit);
  rs.mean = scaled(col(s.mean_column), s.unit);
  if (ref.Find(s.sd_column)) rs.sd = scaled(*ref.Find(s.sd_column), s.unit);
  if (!s.subject_prefix.empty())
    for (size_t c = 0; c < ref.names.size(); ++c)
      if (ref.names[c].rfind(s.subject_prefix, 0) == 0)
        rs.subjects.push_back(scaled(ref.columns[c], s.unit));
  if (!s.lower_column.empty()) {
    rs.lower = scaled(col(s.lower_column), s.unit);
    rs.upper = scaled(col(s.upper_column), s.unit);
    rs.margin = s.corridor_margin;
  }
  return rs;
}

Signal ModelSignal(const ChannelSpec& s, const CsvTable& mt, const std::string& path) {
  std::vector<const std::vector<double>*> columns;
  for (const std::string& name : s.model.Columns())
    columns.push_back(&Column(mt, name, path, s.name));
  Signal sim;
  sim.y = s.model.Evaluate(columns, s.model_unit);
  for (size_t i = 0; i < sim.y.size(); ++i) sim.t.push_back(mt.columns[0][i] + s.time_shift);
  return sim;
}

}  // namespace mjm
