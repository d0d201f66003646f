// Measured convergence order of each integrator on the undamped oscillator (closed form
// x = x0 cos ωt): global error at t_end for steps h and h/2 gives order log2(e_h / e_h/2).
// Also: a rigid body spinning with a spring attached, where quaternion integration matters.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"
#include "tissues/spring_dashpot.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

double ErrorAtEnd(IntegratorKind integ, double h) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("mass", 1.0, Vec3(1, 1, 1), Vec3(1.1, 0, 0)));
  m.elements.push_back(
      std::make_unique<SpringDashpot>("s", m, 0, Vec3::Zero(), 1, Vec3::Zero(), 100.0, 0.0, 1.0));
  m.settings.integrator = integ;
  m.settings.adaptive = false;  // dopri5 at a fixed step for the order measurement
  m.settings.dt = h;
  m.settings.t_end = 1.0;
  m.settings.output_dt = 1.0;
  m.Finalize();
  Data d(m);
  Recorder rec([](const Model&, const Data& data) {
    return std::vector<double>{data.kin[1].p_WBcm.x() - 1.0};
  });
  Simulate(m, d, rec, {});
  return std::abs(rec.rows.back()[0] - 0.1 * std::cos(10.0 * 1.0));
}

double Order(IntegratorKind integ, double h) {
  return std::log2(ErrorAtEnd(integ, h) / ErrorAtEnd(integ, h / 2));
}

}  // namespace

TEST(Convergence, SymplecticEulerIsFirstOrder) {
  const double p = Order(IntegratorKind::kSymplecticEuler, 1e-3);
  EXPECT_NEAR(p, 1.0, 0.1);
}

TEST(Convergence, Rk4IsFourthOrder) {
  const double p = Order(IntegratorKind::kRk4, 1e-2);
  EXPECT_NEAR(p, 4.0, 0.15);
}

TEST(Convergence, DormandPrinceIsFifthOrder) {
  const double p = Order(IntegratorKind::kDormandPrince, 2e-2);
  EXPECT_NEAR(p, 5.0, 0.25);
}
