// Critical time step of the explicit integrators, from the element stiffnesses and the body
// masses and inertias, without assembling the system matrices.
//
// Mass-normalised stiffness rows are bounded by Gershgorin's theorem: for free body i,
//   ω_i² = Σ_links k (w_i + √(w_i w_j)) + k_rot (u_i + √(u_i u_j)),
// with the point mobility w = 1/m + |r|²/I_min at the attachment and u = 1/I_min (w_j = u_j = 0
// for a fixed or driven partner), and ζ from the damping rows the same way. This is exact for a
// point mass on one spring (ω² = k/m) and for the interior of a uniform chain (4k/m).
// Symplectic Euler on ẍ + 2ζωẋ + ω²x = 0 is stable for ωh < 2(√(1+ζ²) − ζ) (Jury criterion);
// RK4's real-axis limit is 2.785, used with the same damping factor.
#pragma once

#include <string>

#include "mjm/core/model.hpp"

namespace mjm {

struct StabilityEstimate {
  double dt_critical = 0;  // [s]; +∞ when nothing is stiff
  double omega_max = 0;    // [rad/s]
  double zeta = 0;         // damping ratio of the limiting row
  std::string body;        // body of the limiting row
  std::string element;     // element contributing most to that row
};

StabilityEstimate EstimateCriticalStep(const Model& model, IntegratorKind integrator);

}  // namespace mjm
