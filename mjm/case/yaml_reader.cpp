#include "mjm/case/yaml_reader.hpp"

namespace mjm {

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

std::string ElementPath(const std::string& section, size_t i, const std::string& name) {
  std::string p = section + "[" + std::to_string(i) + "]";
  if (!name.empty()) p += " '" + name + "'";
  return p;
}

BodyRef Ref(const YamlReader& r, const YAML::Node& map, const std::string& key,
            const std::string& path) {
  const YAML::Node n = r.Required(map, key, path);
  return {r.String(n, path, key), MarkOf(n)};
}

void StartElement(const YamlReader& r, const YAML::Node& n, const char* section, size_t i,
                  const char* what, Mark& mark, std::string& path) {
  mark = MarkOf(n);
  path = ElementPath(section, i, "");
  r.RequireMap(n, path, what);
  if (n["name"] && n["name"].IsScalar())
    path = ElementPath(section, i, n["name"].as<std::string>());
}

}  // namespace mjm
