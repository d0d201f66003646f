// Reading the small YAML files of the subcommands (reference mappings, sweeps): errors as
// FILE:LINE:COL: message, thrown as SpecError (exit 2 at the command).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "mjm/case/units.hpp"
#include "mjm/io/data_path.hpp"

namespace mjm::cli {

struct SpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A subcommand's YAML file; `what` names it when it cannot be read ("the sweep file").
inline YAML::Node LoadSpecFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SpecError(path + ": cannot read " + what);
  } catch (const YAML::Exception& e) {
    throw SpecError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                    std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

class SpecReader {
 public:
  explicit SpecReader(std::string file) : file_(std::move(file)) {}
  // FILE:LINE:COL of a node
  std::string Place(const YAML::Node& n) const {
    return file_ + ":" + std::to_string(n.Mark().line + 1) + ":" +
           std::to_string(n.Mark().column + 1);
  }
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& msg) const {
    throw SpecError(Place(n) + ": " + msg);
  }
  std::string Str(const YAML::Node& n, const char* key) const {
    if (!n[key] || !n[key].IsScalar()) Fail(n, std::string("missing '") + key + "'");
    return n[key].as<std::string>();
  }
  // The data file named at n[key] (README "Data": relative to this file, or "shared:"): the
  // path to open, or the one-line error with the path tried.
  std::string DataFile(const YAML::Node& n, const char* key) const {
    const DataFileLookup f =
        LookUpDataFile(Str(n, key), std::filesystem::path(file_).parent_path().string());
    if (!f.missing.empty()) Fail(n[key], std::string("'") + key + "': " + f.missing);
    return f.path;
  }
  // a unit's factor to SI
  double Unit(const YAML::Node& n, const char* key, double def) const {
    if (!n[key]) return def;
    std::string err;
    auto u = ParseUnit(n[key].as<std::string>(), err);
    if (!u) Fail(n[key], std::string("'") + key + "': " + err);
    return u->value;
  }
  double Quantity(const YAML::Node& n, const char* what) const {
    if (!n.IsScalar()) Fail(n, std::string("'") + what + "' must be a number (with its unit)");
    std::string err;
    auto q = ParseQuantity(n.as<std::string>(), err);
    if (!q) Fail(n, std::string("'") + what + "': " + err);
    return q->value;
  }
  void Keys(const YAML::Node& n, std::initializer_list<const char*> allowed) const {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok |= k == a;
      if (!ok) Fail(kv.first, "unknown key '" + k + "'");
    }
  }

 private:
  std::string file_;
};

}  // namespace mjm::cli
