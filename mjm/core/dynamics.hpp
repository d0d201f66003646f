// The evaluation pipeline, one short script of named stages (Box2D v3 style):
//   kinematics → force elements → loads and gravity → per-body Newton–Euler → state derivative.
// No global mass or stiffness matrix: each free body solves m a = F and
// I ω̇ + ω × I ω = τ (body axes) on its own.
#pragma once

#include "mjm/core/model.hpp"

namespace mjm {

// Fills data.x with the model's initial state and evaluates once at t = 0.
void InitializeState(const Model& model, Data& data);

// Kinematics of every body at time t from the state x (free bodies) or the motion (others).
void UpdateKinematics(const Model& model, Data& data, double t, const Eigen::VectorXd& x);

// Full evaluation: xdot = f(t, x). Leaves kin, wrenches, element outputs and energies of
// (t, x) in data. Does not allocate.
void Evaluate(const Model& model, Data& data, double t, const Eigen::VectorXd& x,
              Eigen::VectorXd& xdot);

// Net force [N] and torque about the centre of mass [N·m] on body i in world from the last
// evaluation: gravity, then every wrench category (the sum Newton–Euler uses).
inline void NetWrench(const Model& model, const Data& data, int i, Vec3& F, Vec3& T) {
  F = model.gravity * model.bodies[i].mass;
  T.setZero();
  for (int c = 0; c < kNumCategories; ++c) {
    F += data.wrench[i].f_W[c];
    T += data.wrench[i].t_W[c];
  }
}

// Energies of the last evaluation: kinetic of free bodies, potential of elements. [J]
double KineticEnergy(const Model& model, const Data& data);
double PotentialEnergy(const Model& model, const Data& data);

// After an accepted step: lets elements with discrete states update them (failure latches).
void PostStep(const Model& model, Data& data);

// Renormalises the quaternions of free bodies in x.
void NormalizeQuaternions(const Model& model, Eigen::VectorXd& x);

}  // namespace mjm
