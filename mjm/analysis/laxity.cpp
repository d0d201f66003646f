#include "mjm/analysis/laxity.hpp"

#include <algorithm>
#include <stdexcept>

#include "mjm/analysis/equilibrium.hpp"
#include "mjm/core/dynamics.hpp"

namespace mjm {

namespace {
Mat3 RotRef(const Data& d, int ref) {
  return ref < 0 ? Mat3::Identity() : d.kin[ref].R_WB;
}
Vec3 PosRef(const Model& m, const Data& d, int ref) {
  return ref < 0 ? Vec3::Zero() : OriginPosition(m.bodies[ref], d.kin[ref]);
}
}  // namespace

std::vector<LaxityRow> RunLaxity(const Model& m, const LaxitySpec& spec, RelaxOptions opt) {
  if (spec.body < 0 || m.bodies[spec.body].kind != BodyKind::kFree)
    throw std::invalid_argument("the loaded body must be a free body");
  if (!(spec.steps >= 1)) throw std::invalid_argument("steps must be >= 1");
  const Body& B = m.bodies[spec.body];
  const Vec3 r_P = spec.p_BoP_B - B.p_BoBcm_B;  // point from the COM, body axes
  const Vec3 dir = spec.direction.normalized();
  Data d(m);
  InitializeState(m, d);
  double level = 0;
  opt.before_step = [&](const Model& mm, Data& dd) {
    UpdateKinematics(mm, dd, opt.time, dd.x);
    const Vec3 dW = RotRef(dd, spec.reference) * dir;
    std::fill(dd.applied_f_W.begin(), dd.applied_f_W.end(), Vec3::Zero());
    std::fill(dd.applied_t_W.begin(), dd.applied_t_W.end(), Vec3::Zero());
    if (spec.moment) {
      dd.applied_t_W[spec.body] = level * dW;
    } else {
      dd.applied_f_W[spec.body] = level * dW;
      dd.applied_t_W[spec.body] = (dd.kin[spec.body].R_WB * r_P).cross(level * dW);
    }
  };
  auto measure = [&](LaxityRow& row, const Vec3& p0_R, const Mat3& R0_RB) {
    UpdateKinematics(m, d, opt.time, d.x);
    const Mat3 R_WR = RotRef(d, spec.reference);
    const Vec3 p_R =
        R_WR.transpose() * (d.kin[spec.body].PointW(r_P) - PosRef(m, d, spec.reference));
    const Mat3 R_RB = R_WR.transpose() * d.kin[spec.body].R_WB;
    row.displacement_R = p_R - p0_R;
    row.rotation_R = RotationVectorFromQuat(Quat(R_RB * R0_RB.transpose()));
    row.displacement = dir.dot(row.displacement_R);
    row.rotation = dir.dot(row.rotation_R);
  };
  // one level's equilibrium, by relaxation or by Newton's method (the load set before each
  // evaluation, as relaxation sets it before each step)
  EquilibriumOptions eo;
  eo.force_tol = opt.force_tol;
  eo.torque_tol = opt.torque_tol;
  eo.time = opt.time;
  eo.step_translation_tol = 1e-7;
  eo.step_rotation_tol = 1e-3 * kPi / 180;
  eo.before_evaluation = opt.before_step;
  eo.max_iterations = spec.newton_iterations;
  // Where Newton's method does not converge (the condyles in the atlas' sockets: 13 of 70
  // levels), the level is relaxed from the previous level's equilibrium, so that what Newton
  // cannot solve costs relaxation's time at those levels only.
  auto solve = [&](LaxityRow& row) {
    RelaxResult r;
    if (spec.newton) {
      const Eigen::VectorXd x_before = d.x;
      const EquilibriumResult e = SolveEquilibrium(m, d, eo);
      r.converged = e.converged;
      r.residual_force = e.residual_force;
      r.residual_torque = e.residual_torque;
      if (!e.converged) d.x = x_before;
    }
    if (!r.converged) {
      row.relaxed = spec.newton;
      RelaxOptions ro = opt;
      if (spec.newton) ro.max_steps = std::min(ro.max_steps, spec.fallback_steps);
      r = Relax(m, d, ro);
    }
    row.converged = r.converged;
    row.residual_force = r.residual_force;
    row.residual_torque = r.residual_torque;
  };
  // unloaded equilibrium
  LaxityRow zero;
  solve(zero);
  UpdateKinematics(m, d, opt.time, d.x);
  const Mat3 R_WR0 = RotRef(d, spec.reference);
  const Vec3 p0_R =
      R_WR0.transpose() * (d.kin[spec.body].PointW(r_P) - PosRef(m, d, spec.reference));
  const Mat3 R0_RB = R_WR0.transpose() * d.kin[spec.body].R_WB;
  const Eigen::VectorXd x_unloaded = d.x;
  std::vector<LaxityRow> rows;
  rows.push_back(zero);
  for (int sgn : {+1, -1}) {
    if (sgn < 0 && !spec.both_directions) break;
    d.x = x_unloaded;
    for (int k = 1; k <= spec.steps; ++k) {
      level = sgn * spec.max_load * k / spec.steps;
      LaxityRow row;
      row.load = level;
      solve(row);
      measure(row, p0_R, R0_RB);
      rows.push_back(row);
    }
  }
  std::sort(rows.begin(), rows.end(),
            [](const LaxityRow& a, const LaxityRow& b) { return a.load < b.load; });
  return rows;
}

}  // namespace mjm
