// Scalar force laws f(x) of a generalised deflection x (a deflection [m], a strain [1] or a
// rotation [rad]), with the stiffness df/dx and the energy V(x) = ∫₀ˣ f. Laws used by
// tension-only ligaments satisfy f(x ≤ 0) = 0; bushing laws are two-sided.
#pragma once

#include <limits>

#include <memory>
#include <string>
#include <vector>

namespace mjm {

class ForceLaw {
 public:
  virtual ~ForceLaw() = default;
  virtual double Force(double x) const = 0;      // [N] or [N·m]
  virtual double Stiffness(double x) const = 0;  // df/dx
  virtual double Energy(double x) const = 0;     // ∫₀ˣ f(s) ds
  virtual std::string Describe() const = 0;
};
using ForceLawPtr = std::shared_ptr<const ForceLaw>;

// f = k x for x > 0, else 0 (tension-only linear). k [N per unit of x].
ForceLawPtr MakeLinearTensionLaw(double k);

// Blankevoort et al. (1991) ligament law in strain ε: f = k ε² / (4 ε_l) for 0 ≤ ε ≤ 2 ε_l,
// f = k (ε − ε_l) for ε > 2 ε_l, 0 for ε < 0. k [N per unit strain], ε_l the transition
// (linear) strain parameter (Blankevoort: 0.03).
ForceLawPtr MakeBlankevoortLaw(double k, double eps_l);

// Polynomial f = Σ_{i≥1} c_i xⁱ (two-sided), coefficients c_1, c_2, … in SI per power of x.
ForceLawPtr MakePolynomialLaw(std::vector<double> coefficients);

// Tabulated f(x) through (x_i, f_i), strictly increasing x, monotone piecewise-cubic Hermite
// interpolation (Fritsch & Carlson 1980): the curve is monotone wherever the data are.
// Extrapolation: linear beyond both ends, with the end slopes or, where given (finite), with
// slope_below [f per x] before the first point and slope_above after the last — a measured
// stiffness past the table's range (the curve is then continuous, its slope not). Throws
// std::invalid_argument.
ForceLawPtr MakeTabulatedLaw(std::vector<double> x, std::vector<double> f, std::string label,
                             double slope_below = std::numeric_limits<double>::quiet_NaN(),
                             double slope_above = std::numeric_limits<double>::quiet_NaN());

// Mattucci & Cronin (2015) three-region cervical ligament law, deflection d [m] (the paper's
// constants are in mm and N):
//   toe        F = C3 (exp(C4 d) − 1) d^m           0 ≤ d ≤ d_toe
//   linear     F = F_D + C5 (d − d_toe)             d_toe < d ≤ d_lin
//   post-lin.  F = A d³ + B d² + C d + D            d_lin < d ≤ d_fail
// Beyond the curve's maximum (d_fail, or where the cubic peaks before it) the force holds at
// that maximum, F = F_max, with zero stiffness: the measured curves end at failure, defined as
// the maximum force (Mattucci et al. 2012), and an element that does not fail must not soften
// (a negative stiffness makes the passive neck statically unstable). With failure the ligament
// element ruptures at d_fail instead (ligament.hpp). The toe's energy is integrated once.
struct MattucciParams {
  std::string name;
  double C3, C4, m, d_toe, F_D, C5, d_lin, A, B, C, D, d_fail;  // paper units: mm, N
};
ForceLawPtr MakeMattucciLaw(const MattucciParams& p);
// Rows of ../shared/reference/cervical/mattucci2015_ligaments.csv (ALL, PLL, LF, CL, ISL).
MattucciParams MattucciCervical(const std::string& ligament);

}  // namespace mjm
