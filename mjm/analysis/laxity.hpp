// Laxity test, as surgeons do it: a load (force or moment) on a body, in a named direction of
// a reference body's frame (or world), stepped quasi-statically from zero to its maximum (and
// to minus the maximum), each level relaxed to equilibrium from the previous one; the
// displacement of a point of the body and its rotation relative to the reference are recorded.
#pragma once

#include <string>
#include <vector>

#include "mjm/analysis/relaxation.hpp"

namespace mjm {

struct LaxitySpec {
  int body = -1;                   // loaded body
  int reference = -1;              // −1: world
  bool moment = true;              // moment [N·m] or force [N]
  Vec3 direction = Vec3::UnitY();  // unit, in the reference frame
  Vec3 p_BoP_B = Vec3::Zero();     // force point / displacement point on the body [m]
  double max_load = 1;             // [N] or [N·m]
  int steps = 10;                  // levels per direction
  bool both_directions = true;
  // each level by Newton's method (equilibrium.hpp; converged when its step moves the body
  // less than 0.1 µm and 0.001°, the floor of mesh contact's residual) instead of relaxation;
  // a level Newton does not solve is relaxed
  bool newton = false;
  int newton_iterations = 100;  // most Newton iterations per level
  // most relaxation steps at a level Newton did not solve: C0–C1's levels converge within it;
  // with relaxation's own 2·10⁶, C5–C6's calibration ran over 8 min without finishing, with
  // this 3 min (its one such level unsettled)
  long fallback_steps = 300000;
};

struct LaxityRow {
  double load = 0;          // signed, along the direction
  double displacement = 0;  // of P along the direction, relative to the unloaded state [m]
  double rotation = 0;      // about the direction [rad]
  Vec3 displacement_R = Vec3::Zero(), rotation_R = Vec3::Zero();  // full vectors, reference frame
  bool converged = false;
  bool relaxed = false;  // with newton: Newton did not converge, relaxation solved the level
  double residual_force = 0, residual_torque = 0;
};

// Rows ordered from −max to +max (load 0 is the unloaded equilibrium, listed once).
std::vector<LaxityRow> RunLaxity(const Model& model, const LaxitySpec& spec, RelaxOptions options);

}  // namespace mjm
