// Prescribed bodies: a half-sine acceleration pulse gives the exact velocity change 2AT/π and
// the exact displacement; prescribed rotations give angular velocity and acceleration that
// agree with finite differences of the orientation.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

using namespace mjm;
using namespace mjm::test;

TEST(Prescribed, HalfSineAccelerationPulseExactVelocityAndDisplacement) {
  const double A = -15 * kStandardGravity, t0 = 0.05, T = 0.1, v0 = 0.3, x0 = 0.2;
  Model m;
  Body b = FixedBody("torso", Vec3(x0, 0, 0));
  b.kind = BodyKind::kPrescribed;
  b.v_WBo0 = Vec3(v0, 0, 0);
  b.motion[0] = {PrescribedKind::kAcceleration, std::make_shared<HalfSinePulse>(A, t0, T)};
  m.bodies.push_back(b);
  m.settings.integrator = IntegratorKind::kRk4;
  m.settings.dt = 1e-3;
  m.settings.t_end = 0.3;
  m.settings.output_dt = 1e-3;
  m.Finalize();
  Data d(m);
  Recorder rec([](const Model& mm, const Data& data) {
    const BodyKinematics& k = data.kin[0];
    return std::vector<double>{OriginPosition(mm.bodies[0], k).x(), k.v_WBcm.x(), k.a_WBcm.x()};
  });
  Simulate(m, d, rec, {});
  const double w = kPi / T;
  for (size_t i = 0; i < rec.t.size(); ++i) {
    const double t = rec.t[i];
    double x, v, a;
    if (t < t0) {
      x = x0 + v0 * t, v = v0, a = 0;
    } else if (t <= t0 + T) {
      const double s = t - t0;
      a = A * std::sin(w * s);
      v = v0 + A / w * (1 - std::cos(w * s));
      x = x0 + v0 * t + A / w * (s - std::sin(w * s) / w);
    } else {
      const double dv = 2 * A * T / kPi;  // velocity change of the whole pulse
      const double x_end = x0 + v0 * (t0 + T) + A / w * T;
      a = 0, v = v0 + dv, x = x_end + (v0 + dv) * (t - t0 - T);
    }
    EXPECT_NEAR(rec.rows[i][0], x, 1e-12) << "t = " << t;
    EXPECT_NEAR(rec.rows[i][1], v, 1e-12) << "t = " << t;
    EXPECT_NEAR(rec.rows[i][2], a, 1e-9) << "t = " << t;
  }
  EXPECT_NEAR(rec.rows.back()[1] - v0, 2 * A * T / kPi, 1e-12);
}

TEST(Prescribed, RotationRatesMatchFiniteDifferences) {
  Model m;
  Body b = FixedBody("link");
  b.kind = BodyKind::kPrescribed;
  b.q_WB0 = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  b.p_BoBcm_B = Vec3(0.01, -0.02, 0.05);
  b.motion[3] = {PrescribedKind::kPosition, std::make_shared<Sine>(0.5, 1.0, 0.0, 0.0)};
  b.motion[4] = {PrescribedKind::kVelocity, std::make_shared<Sine>(2.0, 0.7, 0.3, 0.1)};
  b.motion[5] = {PrescribedKind::kAcceleration, std::make_shared<Sine>(5.0, 1.3, 0.0, 1.0)};
  m.bodies.push_back(b);
  m.Finalize();
  Data d(m);
  auto at = [&](double t) {
    UpdateKinematics(m, d, t, d.x);
    return d.kin[0];
  };
  for (double t : {0.1, 0.37, 0.8}) {
    const double h = 1e-6;
    const BodyKinematics k = at(t), kp = at(t + h), km = at(t - h);
    // ω from R(t+h) R(t−h)ᵀ ≈ exp(2h [ω]x)
    const Vec3 w_fd = RotationVectorFromQuat(Quat(kp.R_WB * km.R_WB.transpose())) / (2 * h);
    EXPECT_LT((w_fd - k.w_WB).norm(), 1e-6) << "t = " << t;
    const Vec3 alpha_fd = (kp.w_WB - km.w_WB) / (2 * h);
    EXPECT_LT((alpha_fd - k.alpha_WB).norm(), 1e-5) << "t = " << t;
    const Vec3 v_fd = (kp.p_WBcm - km.p_WBcm) / (2 * h);
    EXPECT_LT((v_fd - k.v_WBcm).norm(), 1e-7) << "t = " << t;
    const Vec3 a_fd = (kp.v_WBcm - km.v_WBcm) / (2 * h);
    EXPECT_LT((a_fd - k.a_WBcm).norm(), 1e-5) << "t = " << t;
  }
}
