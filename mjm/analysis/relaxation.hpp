// Quasi-static equilibrium without assembly: dynamic relaxation with kinetic damping
// (Cundall 1976; Barnes 1999). Symplectic-Euler steps at a fraction of the critical step,
// time frozen; whenever the power of the forces on the new velocities turns negative every
// velocity is zeroed (the power test of FIRE, Bitzek et al. 2006).
// Converged when every free body's residual force and torque are below the tolerances.
#pragma once

#include <functional>

#include "mjm/core/model.hpp"

namespace mjm {

struct RelaxOptions {
  double force_tol = 1e-6;   // [N]
  double torque_tol = 1e-7;  // [N·m]
  long max_steps = 2000000;
  double time = 0;  // drivers and loads are evaluated at this time [s]
  // step = factor × critical step of symplectic Euler. Zeroing velocities can raise the
  // integrator's modified energy by ~h ω x v, so large steps (ω h near 2) make the resets
  // themselves unstable: 0.5 diverged on a 2-DOF translation–rotation test, 0.3 converged.
  double step_factor = 0.25;
  // Called before every evaluation (to keep an applied load aligned with a moving frame).
  std::function<void(const Model&, Data&)> before_step;
};

struct RelaxResult {
  bool converged = false;
  long steps = 0;
  double residual_force = 0, residual_torque = 0;  // [N], [N·m]
  double step = 0;                                 // [s]
};

// Relaxes data (from its current state) to static equilibrium.
RelaxResult Relax(const Model& model, Data& data, const RelaxOptions& options);

}  // namespace mjm
