#include "mjm/case/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

namespace mjm {

namespace {

struct UnitDef {
  double factor;
  Dimension dim;
};

const std::map<std::string, UnitDef>& Units() {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kLbf = 4.4482216152605;  // [N], international avoirdupois pound-force
  constexpr double kIn = 0.0254;            // [m]
  static const std::map<std::string, UnitDef> u = {
      {"1", {1, dim::kNone}},           {"rad", {1, dim::kNone}},
      {"deg", {kPi / 180, dim::kNone}}, {"rev", {2 * kPi, dim::kNone}},
      {"%", {0.01, dim::kNone}},        {"m", {1, dim::kLength}},
      {"cm", {1e-2, dim::kLength}},     {"mm", {1e-3, dim::kLength}},
      {"um", {1e-6, dim::kLength}},     {"km", {1e3, dim::kLength}},
      {"in", {kIn, dim::kLength}},      {"ft", {0.3048, dim::kLength}},
      {"kg", {1, dim::kMass}},          {"gram", {1e-3, dim::kMass}},
      {"lb", {0.45359237, dim::kMass}}, {"s", {1, dim::kTime}},
      {"ms", {1e-3, dim::kTime}},       {"us", {1e-6, dim::kTime}},
      {"min", {60, dim::kTime}},        {"h", {3600, dim::kTime}},
      {"Hz", {1, dim::kFrequency}},     {"N", {1, dim::kForce}},
      {"mN", {1e-3, dim::kForce}},      {"kN", {1e3, dim::kForce}},
      {"lbf", {kLbf, dim::kForce}},     {"Pa", {1, {1, -1, -2}}},
      {"kPa", {1e3, {1, -1, -2}}},      {"MPa", {1e6, {1, -1, -2}}},
      {"GPa", {1e9, {1, -1, -2}}},      {"J", {1, {1, 2, -2}}},
      {"W", {1, {1, 2, -3}}},           {"g", {9.80665, dim::kAcceleration}},  // standard gravity
  };
  return u;
}

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

}  // namespace

std::string DescribeDimension(const Dimension& d) {
  if (d == dim::kNone) return "dimensionless";
  std::ostringstream s;
  bool first = true;
  auto put = [&](const char* n, int e) {
    if (e == 0) return;
    if (!first) s << "*";
    first = false;
    s << n;
    if (e != 1) s << "^" << e;
  };
  put("kg", d.M);
  put("m", d.L);
  put("s", d.T);
  return s.str();
}

// Normalises "N·mm", "N mm" to "N*mm": a middle dot or blanks between two units multiply.
static std::string NormalizeUnit(const std::string& in) {
  std::string s;
  for (size_t i = 0; i < in.size(); ++i) {
    if (static_cast<unsigned char>(in[i]) == 0xC2 && i + 1 < in.size() &&
        static_cast<unsigned char>(in[i + 1]) == 0xB7) {
      s += '*';
      ++i;
    } else {
      s += in[i];
    }
  }
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != ' ') {
      out += s[i];
      continue;
    }
    size_t j = i;
    while (j < s.size() && s[j] == ' ') ++j;
    const char prev = out.empty() ? '*' : out.back();
    const char next = j < s.size() ? s[j] : '*';
    if (prev != '*' && prev != '/' && prev != '^' && next != '*' && next != '/' && next != '^')
      out += '*';
    i = j - 1;
  }
  return out;
}

std::optional<ParsedQuantity> ParseUnit(const std::string& unit_in, std::string& error) {
  const std::string unit = NormalizeUnit(Trim(unit_in));
  ParsedQuantity q{1.0, dim::kNone, !unit.empty()};
  if (unit.empty()) return q;
  size_t i = 0;
  int sign = +1;  // * or / before the next factor
  bool expect_factor = true;
  while (i < unit.size()) {
    const char ch = unit[i];
    if (ch == '*' || ch == '/') {
      if (expect_factor) {
        error =
            "unit '" + unit + "': operator '" + std::string(1, ch) + "' without a unit before it";
        return std::nullopt;
      }
      sign = (ch == '/') ? -1 : +1;
      expect_factor = true;
      ++i;
      continue;
    }
    if (!expect_factor) {
      error = "unit '" + unit + "': expected '*' or '/' between units";
      return std::nullopt;
    }
    size_t j = i;
    while (j < unit.size() && (std::isalpha(static_cast<unsigned char>(unit[j])) ||
                               unit[j] == '%' || (j == i && unit[j] == '1')))
      ++j;
    const std::string name = unit.substr(i, j - i);
    auto it = Units().find(name);
    if (name.empty() || it == Units().end()) {
      error = "unknown unit '" + (name.empty() ? unit.substr(i) : name) + "' in '" + unit +
              "' (known: m mm cm in, kg gram lb, s ms, N kN lbf, Pa kPa MPa GPa, J W Hz, rad deg, "
              "g = standard gravity)";
      return std::nullopt;
    }
    int expo = 1;
    if (j < unit.size() && unit[j] == '^') {
      ++j;
      const char* b = unit.data() + j;
      const char* e = unit.data() + unit.size();
      auto [p, ec] = std::from_chars(b, e, expo);
      if (ec != std::errc()) {
        error = "unit '" + unit + "': '^' must be followed by an integer";
        return std::nullopt;
      }
      j = p - unit.data();
    }
    expo *= sign;
    q.value *= std::pow(it->second.factor, expo);
    q.dimension = q.dimension * it->second.dim.Pow(expo);
    sign = +1;
    expect_factor = false;
    i = j;
  }
  if (expect_factor) {
    error = "unit '" + unit + "' ends with an operator";
    return std::nullopt;
  }
  return q;
}

std::optional<ParsedQuantity> ParseQuantity(const std::string& text_in, std::string& error) {
  const std::string text = Trim(text_in);
  const char* b = text.data();
  const char* e = text.data() + text.size();
  double v = 0;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p == b) {
    // from_chars does not take "inf"/"nan" spellings we want to reject clearly
    error = "'" + text + "' is not a number (with an optional unit, e.g. \"269 mm\")";
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    error = "'" + text + "' is not a finite number";
    return std::nullopt;
  }
  auto u = ParseUnit(std::string(p, e), error);
  if (!u) return std::nullopt;
  const bool has_unit = p != e && !Trim(std::string(p, e)).empty();
  return ParsedQuantity{v * u->value, u->dimension, has_unit};
}

}  // namespace mjm
