// Quantities with units in case files: "269 mm", "0.0375 N/mm", "11.75 N*mm/rad", "15 g",
// "20 deg", "1140 kg/m^3". SI by default; angles are dimensionless (rad = 1, deg = π/180);
// "g" is standard gravity 9.80665 m/s² (grams are "gram").
#pragma once

#include <array>
#include <optional>
#include <string>

namespace mjm {

// Exponents of kg, m, s.
struct Dimension {
  int M = 0, L = 0, T = 0;
  bool operator==(const Dimension& o) const { return M == o.M && L == o.L && T == o.T; }
  bool operator!=(const Dimension& o) const { return !(*this == o); }
  Dimension operator*(const Dimension& o) const { return {M + o.M, L + o.L, T + o.T}; }
  Dimension Pow(int n) const { return {M * n, L * n, T * n}; }
};

namespace dim {
inline constexpr Dimension kNone{0, 0, 0};
inline constexpr Dimension kLength{0, 1, 0};
inline constexpr Dimension kMass{1, 0, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kVelocity{0, 1, -1};
inline constexpr Dimension kAcceleration{0, 1, -2};
inline constexpr Dimension kAngularVelocity{0, 0, -1};
inline constexpr Dimension kAngularAcceleration{0, 0, -2};
inline constexpr Dimension kForce{1, 1, -2};
inline constexpr Dimension kTorque{1, 2, -2};
inline constexpr Dimension kStiffness{1, 0, -2};     // N/m
inline constexpr Dimension kDamping{1, 0, -1};       // N·s/m
inline constexpr Dimension kRotStiffness{1, 2, -2};  // N·m/rad
inline constexpr Dimension kRotDamping{1, 2, -1};    // N·m·s/rad
inline constexpr Dimension kInertia{1, 2, 0};        // kg·m²
inline constexpr Dimension kDensity{1, -3, 0};
inline constexpr Dimension kFrequency{0, 0, -1};
inline constexpr Dimension kForcePerAngle{1, 1, -2};  // N/rad (bushing coupling)
}  // namespace dim

// "kg*m^2/s^2" style description of a dimension, e.g. for error messages.
std::string DescribeDimension(const Dimension& d);

struct ParsedQuantity {
  double value;
  Dimension dimension;
  bool has_unit = false;  // false: a bare number, SI in whatever dimension is expected
};

// Parses "<number> [unit]". Returns nullopt with `error` set on failure.
std::optional<ParsedQuantity> ParseQuantity(const std::string& text, std::string& error);

// Parses a unit expression alone ("N*mm/rad"); returns the factor to SI.
std::optional<ParsedQuantity> ParseUnit(const std::string& unit, std::string& error);

}  // namespace mjm
