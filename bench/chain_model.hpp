// The benchmark chain: N free bodies in a row along world x, 0.1 m apart, each tied to the one
// before (the first to ground) by a point-to-point spring-dashpot between attachments offset
// from the centres of mass, so that rotation couples in. Shared by bench_chain (mjm alone) and
// bench_mujoco (the same chain in MuJoCo), so both measure the same model.
#pragma once

#include <memory>
#include <string>

#include "mjm/core/model.hpp"
#include "tissues/spring_dashpot.hpp"

namespace mjm::bench {

struct ChainParameters {
  double mass = 0.1;                  // [kg]
  double inertia = 1e-4;              // principal moments, all three [kg m²]
  double spacing = 0.1;               // between centres of mass [m]
  Vec3 p_out = Vec3(0.005, 0.01, 0);  // attachment towards the next body, body frame [m]
  Vec3 p_in = Vec3(-0.005, 0.01, 0);  // attachment towards the previous body [m]
  double stiffness = 1e3;             // [N/m]
  double damping = 0.5;               // [N s/m]
  double rest_length = 0.095;         // [m]
  Vec3 w0 = Vec3(0, 0.1, 0.2);        // initial angular velocity, world [rad/s]
  Vec3 gravity = Vec3(0, 0, -9.81);   // [m/s²]
};

inline Model Chain(int n, IntegratorKind integ, const ChainParameters& c = {}) {
  Model m;
  Body g;
  g.name = "ground";
  g.kind = BodyKind::kFixed;
  m.bodies.push_back(g);
  for (int i = 0; i < n; ++i) {
    Body b;
    b.name = "b" + std::to_string(i);
    b.mass = c.mass;
    b.I_Bcm_B = Vec3::Constant(c.inertia).asDiagonal();
    b.I_Bcm_B_inv = b.I_Bcm_B.inverse();
    b.I_min = c.inertia;
    b.p_WBo0 = Vec3(c.spacing * (i + 1), 0, 0);
    b.w_WB0 = c.w0;
    m.bodies.push_back(b);
  }
  for (int i = 0; i < n; ++i)
    m.elements.push_back(std::make_unique<SpringDashpot>("s" + std::to_string(i), m, i, c.p_out,
                                                         i + 1, c.p_in, c.stiffness, c.damping,
                                                         c.rest_length));
  m.gravity = c.gravity;
  m.settings.integrator = integ;
  m.Finalize();
  return m;
}

}  // namespace mjm::bench
