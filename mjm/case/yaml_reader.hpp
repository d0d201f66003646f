// The one reader of mjm's YAML case input: strict keys (unknown ones are errors, with the
// closest allowed key suggested), quantities whose unit must match the field's dimension,
// vectors, orientations, frames, inertias, 6x6 matrices and time functions. Every failure is an
// InputError with file:line:col and the element path ("tissues[3] 'ALL_C4C5'"). The element
// types of tissue_types.cpp and the parser read through it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/units.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/data_path.hpp"

namespace mjm {

// 1-based line and column of a node (0: unknown).
Mark MarkOf(const YAML::Node& n);
size_t EditDistance(const std::string& a, const std::string& b);
// Human name of the dimension a field expects: "a stiffness (N/m)".
std::string DimensionName(const Dimension& d);

class YamlReader {
 public:
  YamlReader(std::string file, std::string base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& path,
                         const std::string& msg) const {
    throw InputError(file_, MarkOf(n), path, msg);
  }

  void RequireMap(const YAML::Node& n, const std::string& path, const std::string& what) const {
    if (!n.IsMap()) Fail(n, path, what + " must be a map of key: value");
  }

  // Unknown keys are errors, with the closest allowed key suggested.
  void CheckKeys(const YAML::Node& n, const std::string& path,
                 const std::vector<std::string>& allowed) const {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (!seen.insert(key).second) Fail(kv.first, path, "duplicate key '" + key + "'");
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string best;
      size_t best_d = 1000;
      for (const auto& a : allowed) {
        const size_t d = EditDistance(key, a);
        if (d < best_d) {
          best_d = d;
          best = a;
        }
      }
      std::string msg = "unknown key '" + key + "'";
      if (best_d <= std::max<size_t>(2, key.size() / 3))
        msg += " (did you mean '" + best + "'?)";
      else {
        msg += " (allowed:";
        for (const auto& a : allowed) msg += " " + a;
        msg += ")";
      }
      Fail(kv.first, path, msg);
    }
  }

  YAML::Node Required(const YAML::Node& map, const std::string& key,
                      const std::string& path) const {
    const YAML::Node n = map[key];
    if (!n) Fail(map, path, "missing required key '" + key + "'");
    return n;
  }

  std::string String(const YAML::Node& n, const std::string& path, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, path, "'" + key + "' must be a string");
    return n.as<std::string>();
  }

  // A data file named by the scalar n (README "Data": relative to the case, or "shared:"):
  // the path to open, or the one-line error with the path tried.
  std::string DataFile(const YAML::Node& n, const std::string& path, const std::string& key) const {
    const DataFileLookup f = LookUpDataFile(String(n, path, key), base_dir_);
    if (!f.missing.empty()) Fail(n, path, "'" + key + "': " + f.missing);
    return f.path;
  }

  bool Bool(const YAML::Node& n, const std::string& path, const std::string& key) const {
    if (n.IsScalar()) {
      const std::string s = n.as<std::string>();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    Fail(n, path, "'" + key + "' must be true or false");
  }

  std::string Choice(const YAML::Node& n, const std::string& path, const std::string& key,
                     const std::vector<std::string>& options) const {
    const std::string s = String(n, path, key);
    if (std::find(options.begin(), options.end(), s) != options.end()) return s;
    std::string msg = "'" + key + "' is '" + s + "'; expected one of:";
    for (const auto& o : options) msg += " " + o;
    Fail(n, path, msg);
  }

  // A number with an optional unit; the dimension must match.
  double Quantity(const YAML::Node& n, const Dimension& expected, const std::string& path,
                  const std::string& key) const {
    if (!n.IsScalar())
      Fail(n, path,
           "'" + key + "' must be " + DimensionName(expected) + ", got a " +
               (n.IsSequence() ? "list"
                : n.IsMap()    ? "map"
                               : "null"));
    return QuantityText(n, n.as<std::string>(), expected, path, key);
  }

  double QuantityText(const YAML::Node& n, const std::string& text, const Dimension& expected,
                      const std::string& path, const std::string& key) const {
    return QuantityText(MarkOf(n), text, expected, path, key);
  }
  // The same for a text placed at mark (a value a study sets: spec_value.hpp).
  double QuantityText(Mark mark, const std::string& text, const Dimension& expected,
                      const std::string& path, const std::string& key) const {
    std::string err;
    auto q = ParseQuantity(text, err);
    if (!q) throw InputError(file_, mark, path, "'" + key + "': " + err);
    if (q->has_unit && q->dimension != expected) {
      // a bare number is SI; a unit of the wrong kind is an error naming both
      throw InputError(file_, mark, path,
                       "'" + key + "' expects " + DimensionName(expected) + ", but '" + text +
                           "' is " + DimensionName(q->dimension));
    }
    return q->value;
  }

  double Positive(const YAML::Node& n, const Dimension& d, const std::string& path,
                  const std::string& key) const {
    const double v = Quantity(n, d, path, key);
    if (!(v > 0)) Fail(n, path, PositiveMessage(key, n.as<std::string>()));
    return v;
  }
  static std::string PositiveMessage(const std::string& key, const std::string& text) {
    return "'" + key + "' must be positive, got '" + text + "'";
  }

  // [x, y, z] with a unit per entry, or "x y z unit".
  Eigen::VectorXd Vector(const YAML::Node& n, int size, const Dimension& d, const std::string& path,
                         const std::string& key) const {
    Eigen::VectorXd v(size);
    if (n.IsSequence()) {
      if (static_cast<int>(n.size()) != size)
        Fail(n, path,
             "'" + key + "' must have " + std::to_string(size) + " entries, got " +
                 std::to_string(n.size()));
      for (int i = 0; i < size; ++i)
        v[i] = Quantity(n[i], d, path, key + "[" + std::to_string(i) + "]");
      return v;
    }
    if (n.IsScalar()) {
      std::istringstream in(n.as<std::string>());
      std::vector<std::string> tok;
      for (std::string t; in >> t;) tok.push_back(t);
      std::string unit;
      if (static_cast<int>(tok.size()) == size + 1) {
        unit = tok.back();
        tok.pop_back();
      }
      if (static_cast<int>(tok.size()) == size) {
        for (int i = 0; i < size; ++i) v[i] = QuantityText(n, tok[i] + " " + unit, d, path, key);
        return v;
      }
    }
    Fail(n, path,
         "'" + key + "' must be a list of " + std::to_string(size) +
             " numbers (each may carry a unit) or a string \"x y z unit\"");
  }

  Vec3 Vector3(const YAML::Node& n, const Dimension& d, const std::string& path,
               const std::string& key) const {
    return Vector(n, 3, d, path, key);
  }

  // {quaternion: [w,x,y,z]} | {axis: [..], angle: ..} | {cardan_xyz: [a,b,c]}
  Quat Orientation(const YAML::Node& n, const std::string& path, const std::string& key) const {
    RequireMap(n, path, "'" + key + "'");
    CheckKeys(n, path, {"quaternion", "axis", "angle", "cardan_xyz"});
    if (n["quaternion"]) {
      if (n.size() != 1) Fail(n, path, "'" + key + "': quaternion excludes other keys");
      const Eigen::VectorXd q = Vector(n["quaternion"], 4, dim::kNone, path, "quaternion");
      if (q.norm() < 1e-9) Fail(n["quaternion"], path, "quaternion must not be zero");
      return Quat(q[0], q[1], q[2], q[3]).normalized();
    }
    if (n["cardan_xyz"]) {
      if (n.size() != 1) Fail(n, path, "'" + key + "': cardan_xyz excludes other keys");
      return Quat(RotationFromCardanXYZ(Vector3(n["cardan_xyz"], dim::kNone, path, "cardan_xyz")));
    }
    if (n["axis"] || n["angle"]) {
      const Vec3 axis = Vector3(Required(n, "axis", path), dim::kNone, path, "axis");
      const double angle = Quantity(Required(n, "angle", path), dim::kNone, path, "angle");
      if (axis.norm() < 1e-12) Fail(n["axis"], path, "axis must not be zero");
      return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
    }
    Fail(n, path, "'" + key + "' needs quaternion, axis + angle, or cardan_xyz");
  }

  FrameSpec Frame(const YAML::Node& n, const std::string& path, const std::string& key) const {
    RequireMap(n, path, "'" + key + "'");
    CheckKeys(n, path, {"position", "orientation"});
    FrameSpec f;
    if (n["position"]) f.position = Vector3(n["position"], dim::kLength, path, key + ".position");
    if (n["orientation"]) f.orientation = Orientation(n["orientation"], path, key + ".orientation");
    return f;
  }

  // Inertia about the COM: [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (tensor entries),
  // or {principal: [I1, I2, I3], axes: <orientation of the principal axes in the body frame>}.
  Mat3 Inertia(const YAML::Node& n, const std::string& path) const {
    if (n.IsMap()) {
      CheckKeys(n, path, {"principal", "axes"});
      const Vec3 p =
          Vector3(Required(n, "principal", path), dim::kInertia, path, "inertia.principal");
      const Quat q = n["axes"] ? Orientation(n["axes"], path, "inertia.axes") : Quat::Identity();
      const Mat3 R = q.toRotationMatrix();
      return R * p.asDiagonal() * R.transpose();
    }
    if (n.IsSequence() && n.size() == 3) {
      return Vector3(n, dim::kInertia, path, "inertia").asDiagonal();
    }
    if (n.IsSequence() && n.size() == 6) {
      const Eigen::VectorXd v = Vector(n, 6, dim::kInertia, path, "inertia");
      Mat3 I;
      I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
      return I;
    }
    Fail(n, path,
         "'inertia' must be [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or "
         "{principal: [...], axes: ...}");
  }

  // 6×6 matrix: 6 diagonal entries, or {matrix: 6 rows of 6}. Block dimensions: translation
  // rows/cols carry dt, rotation ones dr, the coupling blocks dc.
  Mat6 Matrix6(const YAML::Node& n, const Dimension& dt, const Dimension& dc, const Dimension& dr,
               const std::string& path, const std::string& key) const {
    Mat6 m = Mat6::Zero();
    auto d_of = [&](int i, int j) { return (i < 3 && j < 3) ? dt : (i >= 3 && j >= 3) ? dr : dc; };
    if (n.IsSequence()) {
      if (n.size() != 6)
        Fail(n, path,
             "'" + key +
                 "' must have 6 diagonal entries (x y z rx ry rz) or be "
                 "{matrix: [[...] x6]}");
      for (int i = 0; i < 6; ++i)
        m(i, i) = Quantity(n[i], d_of(i, i), path, key + "[" + std::to_string(i) + "]");
      return m;
    }
    RequireMap(n, path, "'" + key + "'");
    CheckKeys(n, path, {"matrix"});
    const YAML::Node rows = Required(n, "matrix", path);
    if (!rows.IsSequence() || rows.size() != 6)
      Fail(rows, path, "'" + key + ".matrix' needs 6 rows");
    for (int i = 0; i < 6; ++i) {
      if (!rows[i].IsSequence() || rows[i].size() != 6)
        Fail(rows[i], path, "'" + key + ".matrix' row " + std::to_string(i) + " needs 6 entries");
      for (int j = 0; j < 6; ++j)
        m(i, j) = Quantity(rows[i][j], d_of(i, j), path,
                           key + ".matrix[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
    return m;
  }

  // A time function whose values have dimension d (built by the compiler, BuildTimeFunction).
  TimeFunctionSpec Function(const YAML::Node& n, const Dimension& d, const std::string& path,
                            const std::string& key) const {
    using K = TimeFunctionSpec::Kind;
    TimeFunctionSpec f;
    f.mark = MarkOf(n);
    f.element = path;
    f.key = key;
    if (n.IsScalar()) {
      f.kind = K::kConstant;
      f.value = Quantity(n, d, path, key);
      return f;
    }
    RequireMap(n, path, "'" + key + "'");
    const std::string type =
        Choice(Required(n, "type", path), path, key + ".type",
               {"constant", "ramp", "sine", "half_sine", "smooth_step", "table"});
    const std::string k = key + ".";
    if (type == "constant") {
      CheckKeys(n, path, {"type", "value"});
      f.kind = K::kConstant;
      f.value = Quantity(Required(n, "value", path), d, path, k + "value");
      return f;
    }
    if (type == "ramp" || type == "smooth_step") {
      CheckKeys(n, path, {"type", "start", "end", "from", "to"});
      f.kind = type == "ramp" ? K::kRamp : K::kSmoothStep;
      f.start = Quantity(Required(n, "start", path), dim::kTime, path, k + "start");
      f.end = Quantity(Required(n, "end", path), dim::kTime, path, k + "end");
      f.from = n["from"] ? Quantity(n["from"], d, path, k + "from") : 0.0;
      f.to = Quantity(Required(n, "to", path), d, path, k + "to");
      return f;
    }
    if (type == "sine") {
      CheckKeys(n, path, {"type", "amplitude", "frequency", "phase", "offset"});
      f.kind = K::kSine;
      f.amplitude = Quantity(Required(n, "amplitude", path), d, path, k + "amplitude");
      f.frequency =
          Positive(Required(n, "frequency", path), dim::kFrequency, path, k + "frequency");
      f.phase = n["phase"] ? Quantity(n["phase"], dim::kNone, path, k + "phase") : 0.0;
      f.offset = n["offset"] ? Quantity(n["offset"], d, path, k + "offset") : 0.0;
      return f;
    }
    if (type == "half_sine") {
      CheckKeys(n, path, {"type", "amplitude", "start", "duration"});
      f.kind = K::kHalfSine;
      f.amplitude = Quantity(Required(n, "amplitude", path), d, path, k + "amplitude");
      f.start = n["start"] ? Quantity(n["start"], dim::kTime, path, k + "start") : 0.0;
      f.duration = Positive(Required(n, "duration", path), dim::kTime, path, k + "duration");
      return f;
    }
    // table
    CheckKeys(n, path,
              {"type", "file", "points", "time_column", "value_column", "time_unit", "value_unit",
               "scale", "time_shift", "interpolation"});
    f.kind = K::kTable;
    if (n["interpolation"])
      f.interpolation =
          Choice(n["interpolation"], path, k + "interpolation", {"linear", "cubic"}) == "cubic"
              ? Interpolation::kCubic
              : Interpolation::kLinear;
    if (const YAML::Node pn = n["points"]) {  // inline [[t, value], ...], each with its unit
      if (n["file"] || n["time_column"] || n["value_column"] || n["time_unit"] || n["value_unit"])
        Fail(pn, path, "'" + k + "points' replaces 'file' and its columns and units");
      if (!pn.IsSequence() || pn.size() < 2)
        Fail(pn, path, "'" + k + "points' must be a list of at least two [time, value] pairs");
      const double scale = n["scale"] ? Quantity(n["scale"], dim::kNone, path, k + "scale") : 1.0;
      const double shift =
          n["time_shift"] ? Quantity(n["time_shift"], dim::kTime, path, k + "time_shift") : 0.0;
      std::vector<double> t, y;
      for (size_t i = 0; i < pn.size(); ++i) {
        const std::string ki = k + "points[" + std::to_string(i) + "]";
        if (!pn[i].IsSequence() || pn[i].size() != 2)
          Fail(pn[i], path, "'" + ki + "' must be a [time, value] pair");
        t.push_back(Quantity(pn[i][0], dim::kTime, path, ki + "[0]") + shift);
        y.push_back(Quantity(pn[i][1], d, path, ki + "[1]") * scale);
      }
      f.t = t;
      f.y = y;
      f.label = "table(points)";
      return f;
    }
    const std::string rel = String(Required(n, "file", path), path, k + "file");
    const std::string fp = DataFile(n["file"], path, k + "file");
    const std::string time_col =
        n["time_column"] ? String(n["time_column"], path, k + "time_column") : "";
    const std::string value_col =
        String(Required(n, "value_column", path), path, k + "value_column");
    const double ts = UnitFactor(n, path, k, "time_unit", dim::kTime);
    const double vs = UnitFactor(n, path, k, "value_unit", d);
    const double scale = n["scale"] ? Quantity(n["scale"], dim::kNone, path, k + "scale") : 1.0;
    const double shift =
        n["time_shift"] ? Quantity(n["time_shift"], dim::kTime, path, k + "time_shift") : 0.0;
    const CsvTable table = ReadCsv(fp, rel);  // throws InputError with file:row
    auto column = [&](const std::string& name, const char* field) -> const std::vector<double>& {
      if (const std::vector<double>* col = table.Find(name)) return *col;
      Fail(n[field], path,
           "'" + k + field + "': " + rel + " has no column '" + name +
               "' (columns: " + table.NameList() + ")");
    };
    const std::vector<double>& tc =
        time_col.empty() ? table.columns.at(0) : column(time_col, "time_column");
    const std::vector<double>& vc = column(value_col, "value_column");
    std::vector<double> t(tc.size()), y(vc.size());
    for (size_t i = 0; i < t.size(); ++i) t[i] = tc[i] * ts + shift;
    for (size_t i = 0; i < y.size(); ++i) y[i] = vc[i] * vs * scale;
    f.t = t;
    f.y = y;
    f.label = "table(" + rel + ":" + value_col + ")";
    return f;
  }

  // The SI factor of the unit at n[field] (1 when absent), which must have dimension want.
  double UnitFactor(const YAML::Node& n, const std::string& path, const std::string& k,
                    const char* field, const Dimension& want) const {
    if (!n[field]) return 1.0;
    std::string err;
    auto u = ParseUnit(String(n[field], path, k + field), err);
    if (!u) Fail(n[field], path, "'" + k + field + "': " + err);
    if (u->dimension != want)
      Fail(n[field], path,
           "'" + k + field + "' must be " + DimensionName(want) + ", got " +
               DimensionName(u->dimension));
    return u->value;
  }

  std::string file_, base_dir_;
};

// "tissues[3] 'ALL_C4C5'" (no name: "tissues[3]").
std::string ElementPath(const std::string& section, size_t i, const std::string& name);

// A body named at map[key], with its position in the file.
BodyRef Ref(const YamlReader& r, const YAML::Node& map, const std::string& key,
            const std::string& path);

// Mark and path text ("tissues[3] 'ALL_C4C5'") of the i-th element of a list section.
void StartElement(const YamlReader& r, const YAML::Node& n, const char* section, size_t i,
                  const char* what, Mark& mark, std::string& path);

}  // namespace mjm
