// The subcommands' own YAML files (reference mappings, sweeps, diagnose effects, calibration
// targets, the cyclic protocol) read with the case reader (mjm/case/yaml_reader.hpp): the same
// key check with suggestions, unit check against the field's dimension and data paths, and the
// same error, InputError (FILE:LINE:COL: message; exit 2 at the command).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>

#include "mjm/case/yaml_reader.hpp"

namespace mjm {

// A subcommand's YAML file; `what` names it when it cannot be read ("the sweep file").
inline YAML::Node LoadSpecFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, {}, "", "cannot read " + what);
  } catch (const YAML::Exception& e) {
    throw InputError(path, {e.mark.line + 1, e.mark.column + 1}, "", e.msg);
  }
}

// The case reader with the file's folder as the base of relative data paths and no element
// path: its messages are FILE:LINE:COL: message.
class SpecReader : public YamlReader {
 public:
  explicit SpecReader(const std::string& file)
      : YamlReader(file, std::filesystem::path(file).parent_path().string()) {}
  // FILE:LINE:COL of a node
  std::string Place(const YAML::Node& n) const {
    return file_ + ":" + std::to_string(n.Mark().line + 1) + ":" +
           std::to_string(n.Mark().column + 1);
  }
  using YamlReader::Fail;
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& msg) const {
    YamlReader::Fail(n, "", msg);
  }
  std::string Str(const YAML::Node& n, const char* key) const {
    if (!n[key] || !n[key].IsScalar()) Fail(n, std::string("missing '") + key + "'");
    return n[key].as<std::string>();
  }
  // The data file named at n[key] (README "Data": relative to this file, or "shared:"): the
  // path to open, or the one-line error with the path tried.
  std::string DataFile(const YAML::Node& n, const char* key) const {
    Str(n, key);
    return YamlReader::DataFile(n[key], "", key);
  }
  // The SI factor of the unit at n[key] (def when absent), of dimension `want`.
  double Unit(const YAML::Node& n, const char* key, double def, const Dimension& want) const {
    if (!n[key]) return def;
    return UnitFactor(n, "", "", key, want);
  }
  // The SI factor of the unit at n[key] (def when absent) of a measured channel, whose
  // dimension is the channel's (any).
  double AnyUnit(const YAML::Node& n, const char* key, double def) const {
    if (!n[key]) return def;
    std::string err;
    auto u = ParseUnit(String(n[key], "", key), err);
    if (!u) Fail(n[key], std::string("'") + key + "': " + err);
    return u->value;
  }
  // A number whose unit, if it has one, must be of dimension d.
  double Quantity(const YAML::Node& n, const char* what, const Dimension& d) const {
    return YamlReader::Quantity(n, d, "", what);
  }
  // A number with any unit (a measured channel's value or abscissa, whose dimension is the
  // channel's).
  double AnyQuantity(const YAML::Node& n, const char* what) const {
    if (!n.IsScalar()) Fail(n, std::string("'") + what + "' must be a number (with its unit)");
    std::string err;
    auto q = ParseQuantity(n.as<std::string>(), err);
    if (!q) Fail(n, std::string("'") + what + "': " + err);
    return q->value;
  }
  // Unknown (and repeated) keys are errors, the closest allowed key suggested.
  void Keys(const YAML::Node& n, std::initializer_list<const char*> allowed) const {
    CheckKeys(n, "", std::vector<std::string>(allowed.begin(), allowed.end()));
  }
};

}  // namespace mjm
