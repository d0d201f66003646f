// Seed 000 (Kecskeméthy et al.): the PR-H-R-S surrogate mechanism of forearm pronation–
// supination, in closed form, with its kinetostatics and stiffness identification.
//   Loop (eq. 6), humerus frame H at the humero-ulnar joint, ulna along −y in supination:
//     Trans[y, s] Rot[z, ϑ] Trans[r₁] Rot[y, φ + π/2] Rot[x, ψ₁] Trans[r₂] Rot[z, ψ₂] Trans[r₃]
//     R_S Trans[r₄] = I,   r₁ = (0, −r₁, 0), r₂ = (−r₂, 0, 0), r₃ = (0, r₃, 0), r₄ = (r₄, 0, 0)
//   s: axial displacement of the ulna, ϑ: its sway, φ: pronation (−π/2 supination, +π/2
//   pronation), ψ₁: radio-ulnar torsion, ψ₂: aperture at the virtual centre C, R_S: the
//   humero-radial spherical joint. Two degrees of freedom, (s, φ).
//   Sway (eqs. 16–17): A cos ϑ + B sin ϑ + C = 0; aperture (eq. 18); torsion (eq. 19c); all
//   derived again from the loop, which corrects two printed signs (see surrogate.cpp). With
//   these conventions the ulna sways to ϑ < 0 as the forearm pronates.
//   Kinetostatics: V = ½ c_s s² + ½ c_ϑ ϑ(s, φ)² + ½ c_φ (φ − φ*)², equilibrium ∇V = 0.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "mjm/core/spatial.hpp"

namespace mjm::forearm {

struct Geometry {
  double r1 = 0.269, r2 = 0.025, r3 = 0.269, r4 = 0.025;  // seed 000 Table 1 [m]
};

struct Pose {
  double s = 0, phi = 0;                 // degrees of freedom [m], [rad]
  double theta = 0, psi1 = 0, psi2 = 0;  // sway, torsion, aperture [rad]
  double J_s = 0, J_phi = 0;             // ∂ϑ/∂s [rad/m], ∂ϑ/∂φ (eq. 21)
  Eigen::Isometry3d X_HU, X_HW, X_HR;    // ulna (at the elbow), wrist link (at the distal
                                         // ulna D), radius (at C), in the humerus frame
  Vec3 p_HD, p_HC, p_HS;                 // distal ulna, virtual centre C, humero-radial S [m]
};

// The closed-form solution of the loop for the degrees of freedom (s, φ). Branch of eq. 17:
// ϑ = atan2(B, A) ± acos(−C / √(A² + B²)), the root nearest zero (ϑ = 0 in supination at s = 0,
// continuous along the range); throws std::domain_error where the loop cannot close.
Pose Solve(const Geometry& g, double s, double phi);

// Position residual of the loop (eq. 6 applied to the origin): the humero-radial centre reached
// through the chain minus −r₄ [m]; zero for a closed loop.
Vec3 LoopResidual(const Geometry& g, const Pose& p);

struct Springs {
  double c_s = 37.5;         // axial humero-ulnar spring [N/m] (Table 1: 0.0375 N/mm)
  double c_theta = 0.01175;  // sway spring [N m/rad] (Table 1: 11.75 N mm)
  double c_phi = 0;          // control spring about the pronation axis [N m/rad]; 0: φ = φ*
};

// Total spring energy [J] and its gradient (∂V/∂s [N], ∂V/∂φ [N m]).
double Energy(const Geometry& g, const Springs& k, double s, double phi, double phi_star,
              Eigen::Vector2d* grad = nullptr);

// Static equilibrium for the control input φ* by Newton–Raphson on ∇V = 0 (with φ = φ* and
// only s unknown when c_φ = 0). Converged to |∇V| ≤ 1e-12 of the spring scale; throws
// std::runtime_error otherwise.
Pose Equilibrium(const Geometry& g, const Springs& k, double phi_star, double s_guess = 0,
                 double phi_guess = 0);

// Observed humero-ulnar gap (Fig. 11): s̄ = −s + l₀ sin ϑ + s̄₀ [m].
inline double Gap(const Pose& p, double l0, double gap0) {
  return -p.s + l0 * std::sin(p.theta) + gap0;
}

// Tilt of the wrist line D→C out of the plane normal to the humeral long axis y [rad].
double WristTilt(const Pose& p);

// Classical spherical–spherical model (fixed ulna, the radius turning about the fixed axis
// through S and the distal ulna D): the wrist tilt at pronation φ [rad].
double ClassicalWristTilt(const Geometry& g, double phi);

// One equilibrium of a sweep of the control input φ*, with the observed gap, the wrist tilt and
// the classical (fixed-ulna) model's tilt at the same pronation [rad], [m].
struct SweepPoint {
  double phi_star = 0;
  Pose p;
  double gap = 0, tilt = 0, classical_tilt = 0;
};

// The equilibria for φ* from `from` to `to` in steps of `step` [rad] (the last point at `to`),
// each Newton–Raphson started from the previous; throws as Equilibrium does.
std::vector<SweepPoint> Sweep(const Geometry& g, const Springs& k, double from, double to,
                              double step, double l0, double gap0);

// Stiffness identification (eq. 25) with φ prescribed: the ratio c_ϑ/c_s [m²] (and the gap
// offset s̄₀ when fit_gap0) that best fits measured sway ϑ_M(φ) and gap s̄_M(φ), residuals
// weighted by their measurement scatter (σ_ϑ [rad], σ_s [m]) so that the two kinds of data
// can be summed. Levenberg–Marquardt (Eigen).
struct Measured {
  std::vector<double> phi, theta, gap;  // [rad], [rad], [m]
};
struct Identified {
  double ratio = 0;  // c_ϑ / c_s [m²]
  double gap0 = 0;   // [m]
  double rms = 0;    // weighted residual RMS
  int iterations = 0;
};
Identified Identify(const Geometry& g, const Measured& m, double l0, double gap0_guess,
                    bool fit_gap0, double sigma_theta, double sigma_gap, double ratio_guess = 0.01);

}  // namespace mjm::forearm
