// YAML case file → CaseSpec. Strict: unknown keys are errors, every message carries
// file:line:col and the element path.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/units.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/data_path.hpp"
#include "tissues/force_law.hpp"

namespace mjm {

namespace {

Mark MarkOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Human name of the dimension a field expects.
std::string DimensionName(const Dimension& d) {
  static const std::vector<std::pair<Dimension, std::string>> names = {
      {dim::kNone, "a dimensionless number or angle (rad, deg)"},
      {dim::kLength, "a length (m, mm)"},
      {dim::kMass, "a mass (kg, gram)"},
      {dim::kTime, "a time (s, ms)"},
      {dim::kVelocity, "a velocity (m/s)"},
      {dim::kAcceleration, "an acceleration (m/s^2, g)"},
      {dim::kAngularVelocity, "an angular velocity or frequency (rad/s, deg/s, Hz)"},
      {dim::kAngularAcceleration, "an angular acceleration (rad/s^2)"},
      {dim::kForce, "a force (N)"},
      {dim::kTorque, "a torque or rotational stiffness (N*m, N*m/rad)"},
      {dim::kStiffness, "a stiffness (N/m)"},
      {dim::kDamping, "a damping coefficient (N*s/m)"},
      {dim::kRotDamping, "a rotational damping coefficient (N*m*s/rad)"},
      {dim::kInertia, "a moment of inertia (kg*m^2)"},
      {dim::kDensity, "a density (kg/m^3)"},
      {Dimension{1, 1, -1}, "a force-time (N*s)"},
  };
  for (const auto& [dd, n] : names)
    if (dd == d) return n;
  return "a quantity in " + DescribeDimension(d);
}

class Reader {
 public:
  Reader(std::string file, std::string base_dir)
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
    std::string err;
    auto q = ParseQuantity(text, err);
    if (!q) Fail(n, path, "'" + key + "': " + err);
    if (q->has_unit && q->dimension != expected) {
      // a bare number is SI; a unit of the wrong kind is an error naming both
      Fail(n, path,
           "'" + key + "' expects " + DimensionName(expected) + ", but '" + text + "' is " +
               DimensionName(q->dimension));
    }
    return q->value;
  }

  double Positive(const YAML::Node& n, const Dimension& d, const std::string& path,
                  const std::string& key) const {
    const double v = Quantity(n, d, path, key);
    if (!(v > 0))
      Fail(n, path, "'" + key + "' must be positive, got '" + n.as<std::string>() + "'");
    return v;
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

  // A time function whose values have dimension d.
  TimeFunctionPtr Function(const YAML::Node& n, const Dimension& d, const std::string& path,
                           const std::string& key) const {
    if (n.IsScalar()) return MakeConstant(Quantity(n, d, path, key));
    RequireMap(n, path, "'" + key + "'");
    const std::string type =
        Choice(Required(n, "type", path), path, key + ".type",
               {"constant", "ramp", "sine", "half_sine", "smooth_step", "table"});
    const std::string k = key + ".";
    try {
      if (type == "constant") {
        CheckKeys(n, path, {"type", "value"});
        return MakeConstant(Quantity(Required(n, "value", path), d, path, k + "value"));
      }
      if (type == "ramp" || type == "smooth_step") {
        CheckKeys(n, path, {"type", "start", "end", "from", "to"});
        const double t0 = Quantity(Required(n, "start", path), dim::kTime, path, k + "start");
        const double t1 = Quantity(Required(n, "end", path), dim::kTime, path, k + "end");
        const double v0 = n["from"] ? Quantity(n["from"], d, path, k + "from") : 0.0;
        const double v1 = Quantity(Required(n, "to", path), d, path, k + "to");
        return type == "ramp" ? MakeRamp(t0, t1, v0, v1) : MakeSmoothStep(t0, t1, v0, v1);
      }
      if (type == "sine") {
        CheckKeys(n, path, {"type", "amplitude", "frequency", "phase", "offset"});
        return std::make_shared<Sine>(
            Quantity(Required(n, "amplitude", path), d, path, k + "amplitude"),
            Positive(Required(n, "frequency", path), dim::kFrequency, path, k + "frequency"),
            n["phase"] ? Quantity(n["phase"], dim::kNone, path, k + "phase") : 0.0,
            n["offset"] ? Quantity(n["offset"], d, path, k + "offset") : 0.0);
      }
      if (type == "half_sine") {
        CheckKeys(n, path, {"type", "amplitude", "start", "duration"});
        return std::make_shared<HalfSinePulse>(
            Quantity(Required(n, "amplitude", path), d, path, k + "amplitude"),
            n["start"] ? Quantity(n["start"], dim::kTime, path, k + "start") : 0.0,
            Positive(Required(n, "duration", path), dim::kTime, path, k + "duration"));
      }
      // table
      CheckKeys(n, path,
                {"type", "file", "points", "time_column", "value_column", "time_unit", "value_unit",
                 "scale", "time_shift", "interpolation"});
      Interpolation interp = Interpolation::kLinear;
      if (n["interpolation"])
        interp =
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
        return MakeTable(t, y, interp, "table(points)");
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
      return MakeTable(t, y, interp, "table(" + rel + ":" + value_col + ")");
    } catch (const std::invalid_argument& e) {
      Fail(n, path, "'" + key + "': " + e.what());
    }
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

std::string ElementPath(const std::string& section, size_t i, const std::string& name) {
  std::string p = section + "[" + std::to_string(i) + "]";
  if (!name.empty()) p += " '" + name + "'";
  return p;
}

void ParseSettings(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string path = "settings";
  r.RequireMap(n, path, "'settings'");
  r.CheckKeys(n, path,
              {"t_end", "integrator", "dt", "adaptive", "rtol", "atol", "dt_min", "dt_max",
               "stability", "energy_tolerance", "max_speed", "max_angular_speed"});
  Settings& s = spec.settings;
  spec.settings_mark = MarkOf(n);
  s.t_end = r.Positive(r.Required(n, "t_end", path), dim::kTime, path, "t_end");
  const std::string integ = r.Choice(r.Required(n, "integrator", path), path, "integrator",
                                     {"symplectic_euler", "rk4", "dopri5"});
  s.integrator = integ == "symplectic_euler" ? IntegratorKind::kSymplecticEuler
                 : integ == "rk4"            ? IntegratorKind::kRk4
                                             : IntegratorKind::kDormandPrince;
  s.dt = r.Positive(r.Required(n, "dt", path), dim::kTime, path, "dt");
  if (n["adaptive"]) s.adaptive = r.Bool(n["adaptive"], path, "adaptive");
  if (n["rtol"]) s.rtol = r.Positive(n["rtol"], dim::kNone, path, "rtol");
  if (n["atol"]) s.atol = r.Positive(n["atol"], dim::kNone, path, "atol");
  if (n["dt_min"]) s.dt_min = r.Positive(n["dt_min"], dim::kTime, path, "dt_min");
  if (n["dt_max"]) s.dt_max = r.Positive(n["dt_max"], dim::kTime, path, "dt_max");
  if (n["stability"])
    s.stability = r.Choice(n["stability"], path, "stability", {"refuse", "warn"}) == "warn"
                      ? StabilityPolicy::kWarn
                      : StabilityPolicy::kRefuse;
  if (n["energy_tolerance"])
    s.energy_growth_tolerance =
        r.Positive(n["energy_tolerance"], dim::kNone, path, "energy_tolerance");
  if (n["max_speed"]) s.max_speed = r.Positive(n["max_speed"], dim::kVelocity, path, "max_speed");
  if (n["max_angular_speed"])
    s.max_angular_speed =
        r.Positive(n["max_angular_speed"], dim::kAngularVelocity, path, "max_angular_speed");
}

void ParseOutput(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string path = "output";
  r.RequireMap(n, path, "'output'");
  r.CheckKeys(n, path, {"dt", "wrenches"});
  if (n["dt"]) {
    spec.settings.output_dt = r.Positive(n["dt"], dim::kTime, path, "dt");
    spec.output_dt_mark = MarkOf(n["dt"]);
  }
  if (n["wrenches"]) spec.settings.output_wrenches = r.Bool(n["wrenches"], path, "wrenches");
}

BodyRef Ref(const Reader& r, const YAML::Node& map, const std::string& key,
            const std::string& path) {
  const YAML::Node n = r.Required(map, key, path);
  return {r.String(n, path, key), MarkOf(n)};
}

// Mark and path text ("tissues[3] 'ALL_C4C5'") of the i-th element of a list section.
void StartElement(const Reader& r, const YAML::Node& n, const char* section, size_t i,
                  const char* what, Mark& mark, std::string& path) {
  mark = MarkOf(n);
  path = ElementPath(section, i, "");
  r.RequireMap(n, path, what);
  if (n["name"] && n["name"].IsScalar())
    path = ElementPath(section, i, n["name"].as<std::string>());
}

BodySpec ParseBody(const Reader& r, const YAML::Node& n, size_t i) {
  BodySpec b;
  StartElement(r, n, "bodies", i, "a body", b.mark, b.path);
  const std::string& p = b.path;
  r.CheckKeys(n, p,
              {"name", "type", "mass", "com", "inertia", "position", "orientation", "velocity",
               "angular_velocity", "motion", "geometry"});
  b.name = r.String(r.Required(n, "name", p), p, "name");
  const std::string type =
      n["type"] ? r.Choice(n["type"], p, "type", {"free", "fixed", "prescribed"}) : "free";
  b.kind = type == "free"    ? BodyKind::kFree
           : type == "fixed" ? BodyKind::kFixed
                             : BodyKind::kPrescribed;
  if (const YAML::Node g = n["geometry"]) {
    r.RequireMap(g, p, "'geometry'");
    r.CheckKeys(g, p,
                {"mesh", "points", "unit", "density", "edge", "scale", "position", "orientation"});
    GeometrySpec gs;
    gs.mark = MarkOf(g);
    if (g["mesh"] && g["points"]) r.Fail(g, p, "'geometry' takes either 'mesh' or 'points'");
    if (!g["mesh"] && !g["points"]) r.Fail(g, p, "'geometry' needs 'mesh' or 'points'");
    gs.points = static_cast<bool>(g["points"]);
    gs.file = r.String(g[gs.points ? "points" : "mesh"], p,
                       gs.points ? "geometry.points" : "geometry.mesh");
    gs.path = r.DataFile(g[gs.points ? "points" : "mesh"], p,
                         gs.points ? "geometry.points" : "geometry.mesh");
    if (g["unit"]) {
      std::string err;
      auto u = ParseUnit(r.String(g["unit"], p, "geometry.unit"), err);
      if (!u) r.Fail(g["unit"], p, "'geometry.unit': " + err);
      if (u->dimension != dim::kLength)
        r.Fail(g["unit"], p, "'geometry.unit' must be a length unit (m, mm, …)");
      gs.unit = u->value;
    }
    if (g["density"]) gs.density = r.Positive(g["density"], dim::kDensity, p, "geometry.density");
    if (g["edge"]) gs.edge = r.Positive(g["edge"], dim::kLength, p, "geometry.edge");
    if (g["scale"]) {
      gs.scale = r.Vector3(g["scale"], dim::kNone, p, "geometry.scale");
      if (!(gs.scale.minCoeff() > 0))
        r.Fail(g["scale"], p, "'geometry.scale' needs three positive factors");
    }
    if (g["position"]) gs.position = r.Vector3(g["position"], dim::kLength, p, "geometry.position");
    if (g["orientation"])
      gs.orientation = r.Orientation(g["orientation"], p, "geometry.orientation");
    if (gs.density && (n["mass"] || n["inertia"] || n["com"]))
      r.Fail(g, p,
             "mass, com and inertia come from the geometry when 'density' is given; remove them or "
             "the density");
    b.geometry = gs;
  }
  if (b.kind == BodyKind::kFree && !(b.geometry && b.geometry->density)) {
    r.Required(n, "mass", p);
    r.Required(n, "inertia", p);
  }
  if (n["mass"]) {
    b.mass = r.Quantity(n["mass"], dim::kMass, p, "mass");
    b.mass_mark = MarkOf(n["mass"]);
  }
  if (n["com"]) b.com = r.Vector3(n["com"], dim::kLength, p, "com");
  if (n["inertia"]) {
    b.inertia = r.Inertia(n["inertia"], p);
    b.inertia_mark = MarkOf(n["inertia"]);
  }
  if (n["position"]) b.position = r.Vector3(n["position"], dim::kLength, p, "position");
  if (n["orientation"]) b.orientation = r.Orientation(n["orientation"], p, "orientation");
  if (n["velocity"]) b.velocity = r.Vector3(n["velocity"], dim::kVelocity, p, "velocity");
  if (n["angular_velocity"])
    b.angular_velocity =
        r.Vector3(n["angular_velocity"], dim::kAngularVelocity, p, "angular_velocity");
  if (n["motion"]) {
    const YAML::Node m = n["motion"];
    b.has_motion = true;
    b.motion_mark = MarkOf(m);
    if (b.kind != BodyKind::kPrescribed)
      r.Fail(m, p, "'motion' is only for bodies of type prescribed");
    r.RequireMap(m, p, "'motion'");
    const std::vector<std::string> axes = {"x", "y", "z", "rx", "ry", "rz"};
    r.CheckKeys(m, p, axes);
    for (int a = 0; a < 6; ++a) {
      const YAML::Node ax = m[axes[a]];
      if (!ax) continue;
      const std::string key = "motion." + axes[a];
      r.RequireMap(ax, p, "'" + key + "'");
      r.CheckKeys(ax, p, {"position", "velocity", "acceleration"});
      if (ax.size() != 1)
        r.Fail(ax, p, "'" + key + "' needs exactly one of position, velocity, acceleration");
      const bool rot = a >= 3;
      const std::string kind = ax.begin()->first.as<std::string>();
      MotionSpec& ms = b.motion[a];
      Dimension d;
      if (kind == "position") {
        ms.kind = PrescribedKind::kPosition;
        d = rot ? dim::kNone : dim::kLength;
      } else if (kind == "velocity") {
        ms.kind = PrescribedKind::kVelocity;
        d = rot ? dim::kAngularVelocity : dim::kVelocity;
      } else {
        ms.kind = PrescribedKind::kAcceleration;
        d = rot ? dim::kAngularAcceleration : dim::kAcceleration;
      }
      ms.f = r.Function(ax.begin()->second, d, p, key + "." + kind);
    }
  }
  return b;
}

// Path: `path: [{body, point}, …]` or the two-point shorthand body1/point1/body2/point2; wraps.
void ParsePath(const Reader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  if (n["path"]) {
    if (n["body1"] || n["body2"] || n["point1"] || n["point2"])
      r.Fail(n["path"], p, "give either 'path' or body1/point1/body2/point2, not both");
    const YAML::Node pn = n["path"];
    if (!pn.IsSequence() || pn.size() < 2)
      r.Fail(pn, p, "'path' must be a list of at least 2 points");
    for (size_t k = 0; k < pn.size(); ++k) {
      const std::string key = "path[" + std::to_string(k) + "]";
      r.RequireMap(pn[k], p, "'" + key + "'");
      r.CheckKeys(pn[k], p, {"body", "point"});
      PathPointSpec pt;
      pt.body = Ref(r, pn[k], "body", p);
      if (pn[k]["point"]) pt.point = r.Vector3(pn[k]["point"], dim::kLength, p, key + ".point");
      t.path.push_back(pt);
    }
  } else {
    PathPointSpec a, b;
    a.body = Ref(r, n, "body1", p);
    b.body = Ref(r, n, "body2", p);
    if (n["point1"]) a.point = r.Vector3(n["point1"], dim::kLength, p, "point1");
    if (n["point2"]) b.point = r.Vector3(n["point2"], dim::kLength, p, "point2");
    t.path = {a, b};
  }
  t.body1 = t.path.front().body;
  t.body2 = t.path.back().body;
  if (const YAML::Node wn = n["wrap"]) {
    if (!wn.IsSequence()) r.Fail(wn, p, "'wrap' must be a list of obstacles");
    for (size_t k = 0; k < wn.size(); ++k) {
      const std::string key = "wrap[" + std::to_string(k) + "]";
      r.RequireMap(wn[k], p, "'" + key + "'");
      r.CheckKeys(wn[k], p,
                  {"type", "body", "center", "axis", "radius", "radii", "orientation", "segment"});
      WrapSpec w;
      w.mark = MarkOf(wn[k]);
      const std::string kind = r.Choice(r.Required(wn[k], "type", p), p, key + ".type",
                                        {"sphere", "cylinder", "ellipsoid"});
      w.kind = kind == "sphere"     ? WrapObstacle::Kind::kSphere
               : kind == "cylinder" ? WrapObstacle::Kind::kCylinder
                                    : WrapObstacle::Kind::kEllipsoid;
      w.body = Ref(r, wn[k], "body", p);
      if (wn[k]["center"]) w.center = r.Vector3(wn[k]["center"], dim::kLength, p, key + ".center");
      if (wn[k]["axis"]) {
        if (w.kind == WrapObstacle::Kind::kSphere) r.Fail(wn[k]["axis"], p, "a sphere has no axis");
        w.axis = r.Vector3(wn[k]["axis"], dim::kNone, p, key + ".axis");
      }
      if (w.kind == WrapObstacle::Kind::kEllipsoid) {
        if (wn[k]["radius"])
          r.Fail(wn[k]["radius"], p, "an ellipsoid takes 'radii' (three semi-axes)");
        w.radii = r.Vector3(r.Required(wn[k], "radii", p), dim::kLength, p, key + ".radii");
        if (wn[k]["orientation"])
          w.orientation = r.Orientation(wn[k]["orientation"], p, key + ".orientation");
      } else {
        if (wn[k]["radii"] || wn[k]["orientation"])
          r.Fail(wn[k], p, "'radii' and 'orientation' are for ellipsoids");
        w.radius = r.Positive(r.Required(wn[k], "radius", p), dim::kLength, p, key + ".radius");
      }
      w.segment =
          wn[k]["segment"]
              ? static_cast<int>(r.Quantity(wn[k]["segment"], dim::kNone, p, key + ".segment"))
              : 0;
      t.wraps.push_back(w);
    }
  }
}

// Dimension of the i-th polynomial coefficient (i ≥ 1): force per xⁱ.
Dimension CoefficientDim(const Dimension& force, bool length_variable, int i) {
  return length_variable ? Dimension{force.M, force.L - i, force.T} : force;
}

// A force law. `force` is the dimension of the law's output (force or torque);
// length_variable: x is a length (deflection) rather than a strain or angle.
// two_sided: bushing axes (linear means f = k x for all x).
LawSpec ParseLaw(const Reader& r, const YAML::Node& n, const std::string& p, const std::string& key,
                 Dimension force, bool allow_strain, bool two_sided, bool rotational) {
  LawSpec ls;
  ls.mark = MarkOf(n);
  r.RequireMap(n, p, "'" + key + "'");
  std::vector<std::string> types = {"linear", "polynomial", "table"};
  if (!two_sided) types.insert(types.end(), {"blankevoort", "mattucci"});
  const std::string type = r.Choice(r.Required(n, "type", p), p, key + ".type", types);
  const std::string k = key + ".";
  // variable: strain (ligaments, optional) or deflection; bushing rotation axes: angle
  bool strain = false;
  auto read_variable = [&]() {
    if (!n["variable"]) return;
    if (!allow_strain) r.Fail(n["variable"], p, "'" + k + "variable' only applies to ligaments");
    strain = r.Choice(n["variable"], p, k + "variable", {"strain", "deflection"}) == "strain";
  };
  try {
    if (type == "linear") {
      r.CheckKeys(n, p, {"type", "stiffness", "variable"});
      read_variable();
      const bool len = !(rotational || strain);
      const double kk = r.Quantity(r.Required(n, "stiffness", p), CoefficientDim(force, len, 1), p,
                                   k + "stiffness");
      ls.law = two_sided ? MakePolynomialLaw({kk}) : MakeLinearTensionLaw(kk);
    } else if (type == "polynomial") {
      r.CheckKeys(n, p, {"type", "coefficients", "variable"});
      read_variable();
      const bool len = !(rotational || strain);
      const YAML::Node cn = r.Required(n, "coefficients", p);
      if (!cn.IsSequence() || cn.size() == 0)
        r.Fail(cn, p, "'" + k + "coefficients' must be a list c1, c2, …");
      std::vector<double> c;
      for (size_t i = 0; i < cn.size(); ++i)
        c.push_back(r.Quantity(cn[i], CoefficientDim(force, len, static_cast<int>(i) + 1), p,
                               k + "coefficients[" + std::to_string(i) + "]"));
      ls.law = MakePolynomialLaw(c);
    } else if (type == "table" && n["file"]) {
      // the points from two columns of a CSV file (e.g. a calibrated law, `mjm calibrate`)
      r.CheckKeys(n, p, {"type", "file", "x_column", "f_column", "x_unit", "f_unit", "variable"});
      read_variable();
      const Dimension xd = (rotational || strain) ? dim::kNone : dim::kLength;
      const std::string rel = r.String(n["file"], p, k + "file");
      const CsvTable table = ReadCsv(r.DataFile(n["file"], p, k + "file"), rel);
      auto column = [&](const char* field) -> const std::vector<double>& {
        const std::string name = r.String(r.Required(n, field, p), p, k + field);
        if (const std::vector<double>* col = table.Find(name)) return *col;
        r.Fail(n[field], p,
               "'" + k + field + "': " + rel + " has no column '" + name +
                   "' (columns: " + table.NameList() + ")");
      };
      const std::vector<double>& xc = column("x_column");
      const std::vector<double>& fc = column("f_column");
      const double xs = r.UnitFactor(n, p, k, "x_unit", xd);
      const double fs = r.UnitFactor(n, p, k, "f_unit", force);
      if (xc.size() < 2) r.Fail(n["file"], p, "'" + k + "file': " + rel + " has fewer than 2 rows");
      std::vector<double> x(xc.size()), f(fc.size());
      for (size_t i = 0; i < x.size(); ++i) x[i] = xc[i] * xs;
      for (size_t i = 0; i < f.size(); ++i) f[i] = fc[i] * fs;
      ls.law = MakeTabulatedLaw(x, f, p + " " + key + " (" + rel + ")");
    } else if (type == "table") {
      r.CheckKeys(n, p, {"type", "points", "variable"});
      read_variable();
      const Dimension xd = (rotational || strain) ? dim::kNone : dim::kLength;
      const YAML::Node pts = r.Required(n, "points", p);
      if (!pts.IsSequence() || pts.size() < 2)
        r.Fail(pts, p, "'" + k + "points' must list at least 2 [x, f] pairs");
      std::vector<double> xs, fs;
      for (size_t i = 0; i < pts.size(); ++i) {
        if (!pts[i].IsSequence() || pts[i].size() != 2)
          r.Fail(pts[i], p, "'" + k + "points[" + std::to_string(i) + "]' must be [x, f]");
        xs.push_back(r.Quantity(pts[i][0], xd, p, k + "points[" + std::to_string(i) + "][0]"));
        fs.push_back(r.Quantity(pts[i][1], force, p, k + "points[" + std::to_string(i) + "][1]"));
      }
      ls.law = MakeTabulatedLaw(xs, fs, p + " " + key);
    } else if (type == "blankevoort") {
      r.CheckKeys(n, p, {"type", "stiffness", "transition_strain"});
      strain = true;
      ls.law = MakeBlankevoortLaw(
          r.Quantity(r.Required(n, "stiffness", p), dim::kForce, p, k + "stiffness"),
          n["transition_strain"]
              ? r.Positive(n["transition_strain"], dim::kNone, p, k + "transition_strain")
              : 0.03);
    } else {  // mattucci
      r.CheckKeys(n, p, {"type", "ligament", "failure"});
      const MattucciParams mp = MattucciCervical(r.Choice(
          r.Required(n, "ligament", p), p, k + "ligament", {"ALL", "PLL", "LF", "CL", "ISL"}));
      ls.law = MakeMattucciLaw(mp);
      if (n["failure"] && r.Bool(n["failure"], p, k + "failure"))
        ls.fail_deflection = mp.d_fail * 1e-3;
    }
  } catch (const std::invalid_argument& e) {
    r.Fail(n, p, "'" + key + "': " + e.what());
  }
  ls.variable = strain ? LawVariable::kStrain : LawVariable::kDeflection;
  return ls;
}

void ParseBushingFrames(const Reader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  t.body1 = Ref(r, n, "body1", p);
  t.body2 = Ref(r, n, "body2", p);
  if (n["frame1"]) t.frame1 = r.Frame(n["frame1"], p, "frame1");
  if (n["frame2"]) t.frame2 = r.Frame(n["frame2"], p, "frame2");
}

// body1/point1 and body2/point2 of a two-point element (spring-dashpot, joint).
void ParseAttachmentPoints(const Reader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  t.body1 = Ref(r, n, "body1", p);
  t.body2 = Ref(r, n, "body2", p);
  if (n["point1"]) t.point1 = r.Vector3(n["point1"], dim::kLength, p, "point1");
  if (n["point2"]) t.point2 = r.Vector3(n["point2"], dim::kLength, p, "point2");
}

// Table C of seed 004 (Yamaguchi et al. 1990) or any CSV with the same columns.
void LoadMuscleRow(const Reader& r, const YAML::Node& n, const std::string& p, MuscleParams& m) {
  r.RequireMap(n, p, "'parameters'");
  r.CheckKeys(n, p, {"file", "muscle"});
  const std::string rel = r.String(r.Required(n, "file", p), p, "parameters.file");
  const std::string want = r.String(r.Required(n, "muscle", p), p, "parameters.muscle");
  const CsvText t = ReadCsvText(r.DataFile(n["file"], p, "parameters.file"), rel);
  auto col = [&](const char* name) {
    for (size_t c = 0; c < t.names.size(); ++c)
      if (t.names[c] == name) return c;
    r.Fail(n["file"], p, rel + " has no column '" + name + "'");
  };
  const size_t cm = col("muscle"), cf = col("max_force_N"), cl = col("fiber_length_cm"),
               ct = col("tendon_length_cm"), ca = col("pcsa_cm2");
  for (size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][cm] != want) continue;
    auto num = [&](size_t c) {
      std::string err;
      auto q = ParseQuantity(t.rows[i][c], err);
      if (!q) throw InputError(rel, {t.line[i], static_cast<int>(c) + 1}, "", err);
      return q->value;
    };
    m.max_force = num(cf);
    m.optimal_length = num(cl) * 1e-2;
    m.tendon_slack = num(ct) * 1e-2;
    m.pe_area = num(ca) * 1e-4;
    return;
  }
  r.Fail(n["muscle"], p, "muscle '" + want + "' is not in " + rel);
}

TissueSpec ParseTissue(const Reader& r, const YAML::Node& n, size_t i) {
  TissueSpec t;
  StartElement(r, n, "tissues", i, "a tissue element", t.mark, t.path_text);
  const std::string& p = t.path_text;
  t.name = r.String(r.Required(n, "name", p), p, "name");
  t.type = r.Choice(r.Required(n, "type", p), p, "type",
                    {"spring_dashpot", "bushing", "ligament", "nonlinear_bushing", "joint_limit",
                     "joint_friction", "muscle", "joint"});
  if (t.type == "joint") {
    r.CheckKeys(n, p,
                {"name", "type", "kind", "body1", "point1", "axis1", "body2", "point2", "axis2",
                 "stiffness", "rotational_stiffness", "damping", "rotational_damping"});
    t.joint_kind =
        r.Choice(r.Required(n, "kind", p), p, "kind", {"spherical", "revolute", "universal"});
    ParseAttachmentPoints(r, n, t);
    t.stiffness = r.Positive(r.Required(n, "stiffness", p), dim::kStiffness, p, "stiffness");
    if (n["damping"]) t.damping = r.Quantity(n["damping"], dim::kDamping, p, "damping");
    if (t.joint_kind != "spherical") {
      t.axis = r.Vector3(r.Required(n, "axis1", p), dim::kNone, p, "axis1");
      t.axis2 = r.Vector3(r.Required(n, "axis2", p), dim::kNone, p, "axis2");
      t.rotational_stiffness = r.Quantity(r.Required(n, "rotational_stiffness", p), dim::kTorque, p,
                                          "rotational_stiffness");
      if (n["rotational_damping"])
        t.rotational_damping =
            r.Quantity(n["rotational_damping"], dim::kRotDamping, p, "rotational_damping");
    } else {
      for (const char* k : {"axis1", "axis2", "rotational_stiffness", "rotational_damping"})
        if (n[k]) r.Fail(n[k], p, std::string("'") + k + "' is not used by a spherical joint");
    }
  } else if (t.type == "spring_dashpot") {
    r.CheckKeys(n, p,
                {"name", "type", "body1", "point1", "body2", "point2", "stiffness", "damping",
                 "rest_length"});
    ParseAttachmentPoints(r, n, t);
    t.stiffness = r.Quantity(r.Required(n, "stiffness", p), dim::kStiffness, p, "stiffness");
    if (n["damping"]) t.damping = r.Quantity(n["damping"], dim::kDamping, p, "damping");
    if (n["rest_length"])
      t.rest_length = r.Quantity(n["rest_length"], dim::kLength, p, "rest_length");
  } else if (t.type == "bushing") {
    r.CheckKeys(n, p,
                {"name", "type", "body1", "frame1", "body2", "frame2", "stiffness", "damping"});
    ParseBushingFrames(r, n, t);
    t.stiffness6 = r.Matrix6(r.Required(n, "stiffness", p), dim::kStiffness, dim::kForce,
                             dim::kTorque, p, "stiffness");
    if (n["damping"])
      t.damping6 = r.Matrix6(n["damping"], dim::kDamping, Dimension{1, 1, -1}, dim::kRotDamping, p,
                             "damping");
  } else if (t.type == "ligament") {
    r.CheckKeys(
        n, p,
        {"name", "type", "path", "body1", "point1", "body2", "point2", "wrap", "law",
         "slack_length", "reference_strain", "reference_force", "reference_pose", "damping"});
    ParsePath(r, n, t);
    t.law = ParseLaw(r, r.Required(n, "law", p), p, "law", dim::kForce, true, false, false);
    const int given = (n["slack_length"] ? 1 : 0) + (n["reference_strain"] ? 1 : 0) +
                      (n["reference_force"] ? 1 : 0);
    if (given > 1) r.Fail(n, p, "give one of slack_length, reference_strain, reference_force");
    if (n["slack_length"])
      t.rest_length = r.Positive(n["slack_length"], dim::kLength, p, "slack_length");
    if (n["reference_strain"])
      t.reference_strain = r.Quantity(n["reference_strain"], dim::kNone, p, "reference_strain");
    if (n["reference_force"])
      t.reference_force = r.Positive(n["reference_force"], dim::kForce, p, "reference_force");
    if (n["damping"]) t.damping = r.Quantity(n["damping"], dim::kDamping, p, "damping");
    if (n["reference_pose"]) {
      t.reference_pose = r.String(n["reference_pose"], p, "reference_pose");
      t.reference_pose_mark = MarkOf(n["reference_pose"]);
    }
  } else if (t.type == "nonlinear_bushing") {
    r.CheckKeys(
        n, p,
        {"name", "type", "body1", "frame1", "body2", "frame2", "axes", "coupling", "damping"});
    ParseBushingFrames(r, n, t);
    const YAML::Node an = r.Required(n, "axes", p);
    r.RequireMap(an, p, "'axes'");
    const std::vector<std::string> axes = {"x", "y", "z", "rx", "ry", "rz"};
    r.CheckKeys(an, p, axes);
    for (int a = 0; a < 6; ++a)
      if (an[axes[a]])
        t.axis_laws[a] = ParseLaw(r, an[axes[a]], p, "axes." + axes[a],
                                  a < 3 ? dim::kForce : dim::kTorque, false, true, a >= 3)
                             .law;
    if (n["coupling"])
      t.stiffness6 =
          r.Matrix6(n["coupling"], dim::kStiffness, dim::kForce, dim::kTorque, p, "coupling");
    if (n["damping"])
      t.damping6 = r.Matrix6(n["damping"], dim::kDamping, Dimension{1, 1, -1}, dim::kRotDamping, p,
                             "damping");
  } else if (t.type == "joint_limit") {
    r.CheckKeys(n, p,
                {"name", "type", "body1", "frame1", "body2", "frame2", "axis", "lower", "upper",
                 "k_lower", "rate_lower", "k_upper", "rate_upper", "damping"});
    ParseBushingFrames(r, n, t);
    if (n["axis"]) t.axis = r.Vector3(n["axis"], dim::kNone, p, "axis");
    JointLimitParams& L = t.limit;
    L.theta_lo = r.Quantity(r.Required(n, "lower", p), dim::kNone, p, "lower");
    L.theta_hi = r.Quantity(r.Required(n, "upper", p), dim::kNone, p, "upper");
    L.k1 = r.Quantity(r.Required(n, "k_lower", p), dim::kTorque, p, "k_lower");
    L.k2 = r.Quantity(r.Required(n, "rate_lower", p), dim::kNone, p, "rate_lower");
    L.k3 = r.Quantity(r.Required(n, "k_upper", p), dim::kTorque, p, "k_upper");
    L.k4 = r.Quantity(r.Required(n, "rate_upper", p), dim::kNone, p, "rate_upper");
    if (n["damping"]) L.damping = r.Quantity(n["damping"], dim::kRotDamping, p, "damping");
  } else if (t.type == "joint_friction") {
    r.CheckKeys(n, p,
                {"name", "type", "body1", "frame1", "body2", "frame2", "axis", "torque",
                 "slip_rate", "viscous"});
    ParseBushingFrames(r, n, t);
    if (n["axis"]) t.axis = r.Vector3(n["axis"], dim::kNone, p, "axis");
    JointFrictionParams& F = t.friction;
    F.torque = r.Quantity(r.Required(n, "torque", p), dim::kTorque, p, "torque");
    if (!(F.torque >= 0)) r.Fail(n["torque"], p, "'torque' must be >= 0");
    if (n["slip_rate"])
      F.slip_rate = r.Positive(n["slip_rate"], dim::kAngularVelocity, p, "slip_rate");
    if (n["viscous"]) F.viscous = r.Quantity(n["viscous"], dim::kRotDamping, p, "viscous");
    if (!(F.viscous >= 0)) r.Fail(n["viscous"], p, "'viscous' must be >= 0");
  } else {  // muscle
    r.CheckKeys(n, p, {"name",           "type",
                       "path",           "body1",
                       "point1",         "body2",
                       "point2",         "wrap",
                       "parameters",     "max_force",
                       "optimal_length", "tendon_slack",
                       "max_velocity",   "pe_area",
                       "elastic_tendon", "tendon_strain",
                       "tau_act",        "tau_deact",
                       "min_activation", "fiber_damping",
                       "srs_gamma",      "initial_activation",
                       "excitation"});
    ParsePath(r, n, t);
    MuscleParams& m = t.muscle;
    if (n["parameters"]) LoadMuscleRow(r, n["parameters"], p, m);
    if (!n["parameters"]) {
      r.Required(n, "max_force", p);
      r.Required(n, "optimal_length", p);
    }
    if (n["max_force"]) m.max_force = r.Positive(n["max_force"], dim::kForce, p, "max_force");
    // 'initial': the path length at the initial pose less the tendon slack (seed 003: the
    // distance between the attachments in the neutral posture is the resting length)
    if (n["optimal_length"] && n["optimal_length"].IsScalar() &&
        n["optimal_length"].Scalar() == "initial")
      m.optimal_length_initial = true;
    else if (n["optimal_length"])
      m.optimal_length = r.Positive(n["optimal_length"], dim::kLength, p, "optimal_length");
    if (n["tendon_slack"])
      m.tendon_slack = r.Quantity(n["tendon_slack"], dim::kLength, p, "tendon_slack");
    if (n["max_velocity"])
      m.max_velocity = r.Positive(n["max_velocity"], dim::kNone, p, "max_velocity");
    if (n["pe_area"]) m.pe_area = r.Quantity(n["pe_area"], Dimension{0, 2, 0}, p, "pe_area");
    if (n["elastic_tendon"]) m.elastic_tendon = r.Bool(n["elastic_tendon"], p, "elastic_tendon");
    if (n["tendon_strain"])
      m.tendon_strain_at_fmax = r.Positive(n["tendon_strain"], dim::kNone, p, "tendon_strain");
    if (n["tau_act"]) m.tau_act = r.Positive(n["tau_act"], dim::kTime, p, "tau_act");
    if (n["tau_deact"]) m.tau_deact = r.Positive(n["tau_deact"], dim::kTime, p, "tau_deact");
    if (n["min_activation"])
      m.min_activation = r.Quantity(n["min_activation"], dim::kNone, p, "min_activation");
    if (n["fiber_damping"])
      m.fiber_damping = r.Positive(n["fiber_damping"], dim::kNone, p, "fiber_damping");
    if (n["srs_gamma"]) m.srs_gamma = r.Positive(n["srs_gamma"], dim::kNone, p, "srs_gamma");
    if (n["initial_activation"])
      m.initial_activation =
          r.Quantity(n["initial_activation"], dim::kNone, p, "initial_activation");
    if (n["excitation"]) t.excitation = r.Function(n["excitation"], dim::kNone, p, "excitation");
  }
  return t;
}

LoadSpec ParseLoad(const Reader& r, const YAML::Node& n, size_t i) {
  LoadSpec l;
  StartElement(r, n, "loads", i, "a load", l.mark, l.path);
  const std::string& p = l.path;
  r.CheckKeys(n, p, {"name", "type", "body", "point", "direction", "frame", "magnitude"});
  l.name = r.String(r.Required(n, "name", p), p, "name");
  l.type = r.Choice(r.Required(n, "type", p), p, "type", {"force", "torque"});
  l.body = Ref(r, n, "body", p);
  if (n["point"]) {
    if (l.type == "torque") r.Fail(n["point"], p, "a torque has no point of application");
    l.point = r.Vector3(n["point"], dim::kLength, p, "point");
  }
  const YAML::Node dn = r.Required(n, "direction", p);
  l.direction = r.Vector3(dn, dim::kNone, p, "direction");
  l.direction_mark = MarkOf(dn);
  if (n["frame"])
    l.direction_in_body = r.Choice(n["frame"], p, "frame", {"world", "body"}) == "body";
  l.magnitude = r.Function(r.Required(n, "magnitude", p),
                           l.type == "force" ? dim::kForce : dim::kTorque, p, "magnitude");
  return l;
}

// A surface's cartilage layer: "1.5 mm", or {file: t.csv, column: thickness, unit: mm} with one
// row per mesh vertex (checked against the mesh when the case is compiled).
contact::ContactLaw::Layer ParseLayer(const Reader& r, const YAML::Node& n, const std::string& p,
                                      const std::string& key) {
  contact::ContactLaw::Layer l;
  if (!n.IsMap()) {
    l.thickness = r.Quantity(n, dim::kLength, p, key);
    if (!(l.thickness >= 0)) r.Fail(n, p, "'" + key + "' must be >= 0");
    return l;
  }
  r.CheckKeys(n, p, {"file", "column", "unit"});
  const std::string rel = r.String(r.Required(n, "file", p), p, key + ".file");
  double unit = 1.0;
  if (n["unit"]) {
    std::string err;
    auto u = ParseUnit(r.String(n["unit"], p, key + ".unit"), err);
    if (!u) r.Fail(n["unit"], p, key + ".unit: " + err);
    if (u->dimension != dim::kLength) r.Fail(n["unit"], p, "'" + key + ".unit' must be a length");
    unit = u->value;
  }
  const CsvTable table = ReadCsv(r.DataFile(n["file"], p, key + ".file"), rel);
  const std::vector<double>* col = &table.columns.at(0);
  if (n["column"]) {
    const std::string name = r.String(n["column"], p, key + ".column");
    col = table.Find(name);
    if (!col)
      r.Fail(n["column"], p,
             "'" + key + ".column': " + rel + " has no column '" + name +
                 "' (columns: " + table.NameList() + ")");
  }
  for (size_t i = 0; i < col->size(); ++i) {
    if (!((*col)[i] >= 0))
      r.Fail(
          n["file"], p,
          "'" + key + "': " + rel + " row " + std::to_string(i + 1) + " is a negative thickness");
    l.per_vertex.push_back((*col)[i] * unit);
  }
  return l;
}

ContactSpec ParseContact(const Reader& r, const YAML::Node& n, size_t i) {
  ContactSpec c;
  StartElement(r, n, "contacts", i, "a contact pair", c.mark, c.path);
  const std::string& p = c.path;
  r.CheckKeys(n, p,
              {"name", "body1", "body2", "law", "stiffness", "youngs_modulus", "poisson",
               "thickness", "thickness1", "thickness2", "radius", "dissipation", "friction",
               "slip_velocity", "moment_point", "region"});
  c.name = r.String(r.Required(n, "name", p), p, "name");
  c.body1 = Ref(r, n, "body1", p);
  c.body2 = Ref(r, n, "body2", p);
  using K = contact::ContactLaw::Kind;
  const std::string law =
      r.Choice(r.Required(n, "law", p), p, "law",
               {"penalty", "elastic_foundation", "elastic_foundation_nonlinear", "hunt_crossley"});
  contact::ContactLaw& L = c.law;
  L.kind = law == "penalty"              ? K::kPenalty
           : law == "elastic_foundation" ? K::kElasticFoundation
           : law == "hunt_crossley"      ? K::kHuntCrossley
                                         : K::kElasticFoundationNonlinear;
  if (L.kind == K::kPenalty)
    L.stiffness =
        r.Positive(r.Required(n, "stiffness", p), Dimension{1, -2, -2}, p, "stiffness");  // Pa/m
  if (L.kind ==
      K::kHuntCrossley) {  // Hertz: K_H = (4/3) E* √R from the effective modulus and radius
    const double E =
        r.Positive(r.Required(n, "youngs_modulus", p), Dimension{1, -1, -2}, p, "youngs_modulus");
    const double R = r.Positive(r.Required(n, "radius", p), dim::kLength, p, "radius");
    L.stiffness = 4.0 / 3.0 * E * std::sqrt(R);
  }
  if (L.kind != K::kHuntCrossley && n["radius"])
    r.Fail(n["radius"], p, "'radius' is for the hunt_crossley law");
  for (const char* k : {"thickness", "thickness1", "thickness2"})
    if (!L.UsesThickness() && n[k])
      r.Fail(n[k], p, std::string("'") + k + "' is for the elastic-foundation laws");
  if (n["moment_point"]) L.p_AoM_A = r.Vector3(n["moment_point"], dim::kLength, p, "moment_point");
  if (const YAML::Node g = n["region"]) {  // a box in body1's frame
    r.RequireMap(g, p, "'region'");
    r.CheckKeys(g, p, {"min", "max"});
    L.region.active = true;
    L.region.lo_A = r.Vector3(r.Required(g, "min", p), dim::kLength, p, "region.min");
    L.region.hi_A = r.Vector3(r.Required(g, "max", p), dim::kLength, p, "region.max");
    if (!(L.region.hi_A.array() > L.region.lo_A.array()).all())
      r.Fail(g, p, "'region' needs max > min in every coordinate");
  }
  if (L.kind == K::kElasticFoundation || L.kind == K::kElasticFoundationNonlinear) {
    L.youngs_modulus =
        r.Positive(r.Required(n, "youngs_modulus", p), Dimension{1, -1, -2}, p, "youngs_modulus");
    if (n["thickness1"]) L.layer_a = ParseLayer(r, n["thickness1"], p, "thickness1");
    if (n["thickness2"]) L.layer_b = ParseLayer(r, n["thickness2"], p, "thickness2");
    if (L.layer_a.empty() && L.layer_b.empty())
      L.thickness = r.Positive(r.Required(n, "thickness", p), dim::kLength, p, "thickness");
    else if (n["thickness"])
      L.thickness = r.Quantity(n["thickness"], dim::kLength, p, "thickness");
    if (n["poisson"]) L.poisson = r.Quantity(n["poisson"], dim::kNone, p, "poisson");
  }
  if (n["dissipation"])
    L.dissipation = r.Quantity(n["dissipation"], Dimension{0, -1, 1}, p, "dissipation");
  if (n["friction"]) L.friction = r.Quantity(n["friction"], dim::kNone, p, "friction");
  if (n["slip_velocity"])
    L.slip_velocity = r.Positive(n["slip_velocity"], dim::kVelocity, p, "slip_velocity");
  return c;
}

template <class T, class F>
std::vector<T> ParseList(const Reader& r, const YAML::Node& n, const std::string& section, F f) {
  std::vector<T> out;
  if (!n) return out;
  if (!n.IsSequence()) r.Fail(n, section, "'" + section + "' must be a list");
  for (size_t i = 0; i < n.size(); ++i) out.push_back(f(r, n[i], i));
  return out;
}

void ParseSurrogate(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string p = "surrogate";
  SurrogateSpec& S = spec.surrogate;
  S.present = true;
  S.mark = MarkOf(n);
  r.RequireMap(n, p, "'surrogate'");
  r.CheckKeys(n, p,
              {"model", "r1", "r2", "r3", "r4", "c_s", "c_theta", "c_phi", "l0", "gap0", "sweep",
               "reference", "measured"});
  r.Choice(r.Required(n, "model", p), p, "model", {"forearm_pr_h_r_s"});
  double* lengths[] = {&S.geometry.r1, &S.geometry.r2, &S.geometry.r3, &S.geometry.r4};
  const char* names[] = {"r1", "r2", "r3", "r4"};
  for (int i = 0; i < 4; ++i)
    *lengths[i] = r.Positive(r.Required(n, names[i], p), dim::kLength, p, names[i]);
  S.springs.c_s = r.Positive(r.Required(n, "c_s", p), Dimension{1, 0, -2}, p, "c_s");
  S.springs.c_theta = r.Positive(r.Required(n, "c_theta", p), dim::kTorque, p, "c_theta");
  if (n["c_phi"]) S.springs.c_phi = r.Positive(n["c_phi"], dim::kTorque, p, "c_phi");
  if (n["l0"]) S.l0 = r.Quantity(n["l0"], dim::kLength, p, "l0");
  if (n["gap0"]) S.gap0 = r.Quantity(n["gap0"], dim::kLength, p, "gap0");
  if (const YAML::Node w = n["sweep"]) {
    r.RequireMap(w, p, "'sweep'");
    r.CheckKeys(w, p, {"from", "to", "step"});
    if (w["from"]) S.phi_from = r.Quantity(w["from"], dim::kNone, p, "sweep.from");
    if (w["to"]) S.phi_to = r.Quantity(w["to"], dim::kNone, p, "sweep.to");
    if (w["step"]) S.phi_step = r.Positive(w["step"], dim::kNone, p, "sweep.step");
    if (!(S.phi_to > S.phi_from)) r.Fail(w, p, "'sweep.to' must be larger than 'sweep.from'");
  }
  if (const YAML::Node ref = n["reference"]) {
    r.RequireMap(ref, p, "'reference'");
    r.CheckKeys(ref, p, {"theta_max", "gap_max"});
    if (ref["theta_max"])
      S.theta_max_ref = r.Quantity(ref["theta_max"], dim::kNone, p, "reference.theta_max");
    if (ref["gap_max"])
      S.gap_max_ref = r.Quantity(ref["gap_max"], dim::kLength, p, "reference.gap_max");
  }
  if (const YAML::Node m = n["measured"]) {
    r.RequireMap(m, p, "'measured'");
    r.CheckKeys(m, p,
                {"file", "phi_column", "theta_column", "gap_column", "angle_unit", "gap_unit",
                 "sigma_theta", "sigma_gap", "fit_gap0"});
    const std::string rel = r.String(r.Required(m, "file", p), p, "measured.file");
    S.measured_file = rel;
    const CsvTable t = ReadCsv(r.DataFile(m["file"], p, "measured.file"), rel);
    auto unit = [&](const char* key, const Dimension& d, double def) {
      if (!m[key]) return def;
      std::string err;
      auto u = ParseUnit(r.String(m[key], p, std::string("measured.") + key), err);
      if (!u) r.Fail(m[key], p, std::string("measured.") + key + ": " + err);
      if (u->dimension != d)
        r.Fail(m[key], p, std::string("'measured.") + key + "' must be " + DimensionName(d));
      return u->value;
    };
    const double au = unit("angle_unit", dim::kNone, kPi / 180),
                 gu = unit("gap_unit", dim::kLength, 1e-3);
    auto col = [&](const char* key, const char* def) -> const std::vector<double>& {
      const std::string name = m[key] ? r.String(m[key], p, std::string("measured.") + key) : def;
      if (const std::vector<double>* c = t.Find(name)) return *c;
      r.Fail(m[key] ? m[key] : m["file"], p,
             rel + " has no column '" + name + "' (columns: " + t.NameList() + ")");
    };
    for (double v : col("phi_column", "phi")) S.measured.phi.push_back(v * au);
    for (double v : col("theta_column", "theta")) S.measured.theta.push_back(v * au);
    for (double v : col("gap_column", "gap")) S.measured.gap.push_back(v * gu);
    if (m["sigma_theta"])
      S.sigma_theta = r.Positive(m["sigma_theta"], dim::kNone, p, "measured.sigma_theta");
    if (m["sigma_gap"])
      S.sigma_gap = r.Positive(m["sigma_gap"], dim::kLength, p, "measured.sigma_gap");
    if (m["fit_gap0"]) S.fit_gap0 = r.Bool(m["fit_gap0"], p, "measured.fit_gap0");
  }
}

void ParseStatic(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string p = "static";
  r.RequireMap(n, p, "'static'");
  r.CheckKeys(n, p,
              {"steps", "force_tol", "torque_tol", "translation_tol", "rotation_tol",
               "max_iterations", "abscissa"});
  if (spec.cyclic) r.Fail(n, p, "a case is either a cyclic protocol or a static analysis");
  StaticSpec& S = spec.statics;
  S.present = true;
  S.mark = MarkOf(n);
  auto count = [&](const char* key, int lo) {
    const double v = r.Quantity(n[key], dim::kNone, p, key);
    if (!(v >= lo && v <= 1e6 && v == std::floor(v)))
      r.Fail(n[key], p,
             std::string("'") + key + "' must be a whole number >= " + std::to_string(lo));
    return static_cast<int>(v);
  };
  if (n["steps"]) S.steps = count("steps", 1);
  if (n["max_iterations"]) S.max_iterations = count("max_iterations", 1);
  if (n["force_tol"]) S.force_tol = r.Positive(n["force_tol"], dim::kForce, p, "force_tol");
  if (n["torque_tol"]) S.torque_tol = r.Positive(n["torque_tol"], dim::kTorque, p, "torque_tol");
  if (n["translation_tol"] || n["rotation_tol"]) {
    S.translation_tol =
        r.Positive(r.Required(n, "translation_tol", p), dim::kLength, p, "translation_tol");
    S.rotation_tol = r.Positive(r.Required(n, "rotation_tol", p), dim::kNone, p, "rotation_tol");
  }
  if (const YAML::Node a = n["abscissa"]) {
    r.RequireMap(a, p, "'abscissa'");
    r.CheckKeys(a, p, {"label", "from", "to"});
    S.has_abscissa = true;
    S.abscissa_label = r.String(r.Required(a, "label", p), p, "abscissa.label");
    S.abscissa_from = r.Quantity(r.Required(a, "from", p), dim::kNone, p, "abscissa.from");
    S.abscissa_to = r.Quantity(r.Required(a, "to", p), dim::kNone, p, "abscissa.to");
  }
}

CaseSpec ParseRoot(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  Reader r(file, base_dir);
  CaseSpec spec;
  spec.file = file;
  if (!root || root.IsNull()) throw InputError(file, {}, "", "the case file is empty");
  r.RequireMap(root, "", "the case file");
  r.CheckKeys(root, "",
              {"mjm", "name", "description", "gravity", "settings", "output", "bodies", "tissues",
               "loads", "poses", "contacts", "surrogate", "diagnose_effects", "cyclic", "static"});
  // `diagnose_effects:` is the user's own candidate effects for mjm diagnose (read there) and
  // `cyclic:` the protocol of a cyclic-movement study (read by mjm run, cyclic.cpp); neither is
  // part of the model
  if (root["mjm"]) {
    const double v = r.Quantity(root["mjm"], dim::kNone, "", "mjm");
    if (v != 1) r.Fail(root["mjm"], "", "unsupported case format version (this mjm reads 1)");
  }
  spec.name = root["name"] ? r.String(root["name"], "", "name") : "";
  if (root["description"]) spec.description = r.String(root["description"], "", "description");
  if (root["gravity"]) spec.gravity = r.Vector3(root["gravity"], dim::kAcceleration, "", "gravity");
  spec.cyclic = root["cyclic"].IsDefined();
  if (const YAML::Node sn = root["surrogate"]) {  // a closed-form analysis, no multibody model
    for (const char* k : {"settings", "output", "bodies", "tissues", "loads", "poses", "contacts"})
      if (root[k]) r.Fail(root[k], "", std::string("'") + k + "' is not used by a surrogate case");
    ParseSurrogate(r, sn, spec);
    return spec;
  }
  ParseSettings(r, r.Required(root, "settings", ""), spec);
  if (root["output"]) ParseOutput(r, root["output"], spec);
  spec.bodies = ParseList<BodySpec>(r, r.Required(root, "bodies", ""), "bodies", ParseBody);
  spec.tissues = ParseList<TissueSpec>(r, root["tissues"], "tissues", ParseTissue);
  spec.loads = ParseList<LoadSpec>(r, root["loads"], "loads", ParseLoad);
  spec.contacts = ParseList<ContactSpec>(r, root["contacts"], "contacts", ParseContact);
  if (const YAML::Node sn = root["static"]) ParseStatic(r, sn, spec);
  if (const YAML::Node pn = root["poses"]) {
    r.RequireMap(pn, "poses", "'poses'");
    for (const auto& kv : pn) {
      PoseSpec ps;
      ps.name = kv.first.as<std::string>();
      ps.mark = MarkOf(kv.first);
      const std::string path = "poses." + ps.name;
      r.RequireMap(kv.second, path, "a pose (body: {position, orientation})");
      for (const auto& bkv : kv.second)
        ps.bodies.push_back({{bkv.first.as<std::string>(), MarkOf(bkv.first)},
                             r.Frame(bkv.second, path, bkv.first.as<std::string>())});
      spec.poses.push_back(ps);
    }
  }
  return spec;
}

}  // namespace

CaseSpec ParseCaseString(const std::string& yaml_text, const std::string& file_label,
                         const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file_label, {e.mark.line + 1, e.mark.column + 1}, "",
                     "malformed YAML: " + e.msg);
  }
  try {
    return ParseRoot(root, file_label, base_dir);
  } catch (const YAML::Exception& e) {
    throw InputError(file_label, {e.mark.line + 1, e.mark.column + 1}, "", e.msg);
  }
}

CaseSpec ParseCaseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, {}, "", "cannot open the case file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string base = std::filesystem::path(path).parent_path().string();
  return ParseCaseString(ss.str(), path, base.empty() ? "." : base);
}

}  // namespace mjm
