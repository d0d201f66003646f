#include "mjm/app/compare_reference.hpp"

#include <yaml-cpp/yaml.h>

#include "mjm/case/spec_reader.hpp"
#include "mjm/case/units.hpp"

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
               "subject_prefix", "unit", "window", "model"});
    ChannelSpec s;
    s.name = r.Str(c, "name");
    s.file = r.DataFile(c, "file");
    if (c["time_column"]) s.time_column = c["time_column"].as<std::string>();
    s.time_unit = r.Unit(c, "time_unit", 1.0, dim::kTime);
    if (c["mean_column"]) s.mean_column = c["mean_column"].as<std::string>();
    if (c["sd_column"]) s.sd_column = c["sd_column"].as<std::string>();
    if (c["subject_prefix"]) s.subject_prefix = c["subject_prefix"].as<std::string>();
    s.unit_text = c["unit"] ? c["unit"].as<std::string>() : "";
    s.unit = r.AnyUnit(c, "unit", 1.0);
    if (!c["window"] || !c["window"].IsSequence() || c["window"].size() != 2)
      r.Fail(c, "'window' must be [begin, end] with time units");
    s.t0 = r.Quantity(c["window"][0], "window", dim::kTime);
    s.t1 = r.Quantity(c["window"][1], "window", dim::kTime);
    if (!(s.t1 > s.t0)) r.Fail(c["window"], "'window' must end after it begins");
    const YAML::Node m = c["model"];
    if (!m || !m.IsMap()) r.Fail(c, "missing 'model: {column, …}'");
    r.Keys(m, {"file", "column", "unit", "minus", "zero_start", "scale", "time_shift", "twist"});
    if (m["twist"]) {
      const std::string a = m["twist"].as<std::string>();
      if (a != "x" && a != "y" && a != "z") r.Fail(m["twist"], "'twist' is x, y or z");
      s.twist = a[0];
    }
    if (m["file"]) s.model_file = m["file"].as<std::string>();
    s.model_column = r.Str(m, "column");
    s.model_unit = r.AnyUnit(m, "unit", 1.0);
    if (m["minus"]) s.minus_column = m["minus"].as<std::string>();
    if (m["zero_start"]) s.zero_start = m["zero_start"].as<bool>();
    if (m["scale"]) s.scale = r.Quantity(m["scale"], "scale", dim::kNone);
    if (m["time_shift"]) s.time_shift = r.Quantity(m["time_shift"], "time_shift", dim::kTime);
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

}  // namespace mjm
