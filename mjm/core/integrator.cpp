#include "mjm/core/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "mjm/core/body_state.hpp"
#include "mjm/core/dynamics.hpp"

namespace mjm {

const char* IntegratorName(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kSymplecticEuler:
      return "symplectic_euler";
    case IntegratorKind::kRk4:
      return "rk4";
    case IntegratorKind::kDormandPrince:
      return "dopri5";
  }
  return "?";
}

void StepSymplecticEuler(const Model& model, Data& data, double h) {
  Eigen::VectorXd& k = data.stage[0];
  Evaluate(model, data, data.t, data.x, k);
  for (const Body& b : model.bodies) {
    if (b.kind != BodyKind::kFree) continue;
    const auto s = StateOf(data.x, b);
    const auto rate = StateOf(k, b);
    s.v_WBcm() += h * rate.v_WBcm();
    s.w_B() += h * rate.w_B();
    s.p_WBcm() += h * s.v_WBcm();
    const Vec3 wB = s.w_B();
    Quat q = s.q_WB();
    q = q * QuatFromRotationVector(h * wB);
    q.normalize();
    s.set_q_WB(q);
  }
  // Element states, work and dissipation: explicit Euler.
  const int n0 = model.num_body_states;
  data.x.segment(n0, model.num_states - n0) += h * k.segment(n0, model.num_states - n0);
  data.t += h;
}

void StepRk4(const Model& model, Data& data, double h) {
  auto& k1 = data.stage[0];
  auto& k2 = data.stage[1];
  auto& k3 = data.stage[2];
  auto& k4 = data.stage[3];
  auto& y = data.xtmp;
  const double t = data.t;
  Evaluate(model, data, t, data.x, k1);
  y = data.x + 0.5 * h * k1;
  Evaluate(model, data, t + 0.5 * h, y, k2);
  y = data.x + 0.5 * h * k2;
  Evaluate(model, data, t + 0.5 * h, y, k3);
  y = data.x + h * k3;
  Evaluate(model, data, t + h, y, k4);
  data.x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  NormalizeQuaternions(model, data.x);
  data.t = t + h;
}

namespace {
// Dormand–Prince 5(4) tableau.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                 b6 = 11.0 / 84;
// b − b̂ (error estimate weights), b̂ the embedded 4th-order solution.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

// Stages 2..7 given k1 in stage[0]; the 5th-order solution goes to xtmp, k7 to stage[6],
// the error estimate to xerr.
void DormandPrinceStages(const Model& model, Data& data, double h) {
  auto& k = data.stage;
  auto& y = data.xtmp;
  const auto& x = data.x;
  const double t = data.t;
  y = x + h * a21 * k[0];
  Evaluate(model, data, t + c2 * h, y, k[1]);
  y = x + h * (a31 * k[0] + a32 * k[1]);
  Evaluate(model, data, t + c3 * h, y, k[2]);
  y = x + h * (a41 * k[0] + a42 * k[1] + a43 * k[2]);
  Evaluate(model, data, t + c4 * h, y, k[3]);
  y = x + h * (a51 * k[0] + a52 * k[1] + a53 * k[2] + a54 * k[3]);
  Evaluate(model, data, t + c5 * h, y, k[4]);
  y = x + h * (a61 * k[0] + a62 * k[1] + a63 * k[2] + a64 * k[3] + a65 * k[4]);
  Evaluate(model, data, t + h, y, k[5]);
  y = x + h * (b1 * k[0] + b3 * k[2] + b4 * k[3] + b5 * k[4] + b6 * k[5]);
  Evaluate(model, data, t + h, y, k[6]);
  data.xerr = h * (e1 * k[0] + e3 * k[2] + e4 * k[3] + e5 * k[4] + e6 * k[5] + e7 * k[6]);
}
}  // namespace

void StepDormandPrinceFixed(const Model& model, Data& data, double h) {
  Evaluate(model, data, data.t, data.x, data.stage[0]);
  DormandPrinceStages(model, data, h);
  data.x = data.xtmp;
  NormalizeQuaternions(model, data.x);
  data.t += h;
}

double StepDormandPrinceAdaptive(const Model& model, Data& data, double& h, double h_max,
                                 double& err_previous) {
  const Settings& s = model.settings;
  Evaluate(model, data, data.t, data.x, data.stage[0]);
  h = std::min(h, h_max);
  // PI control: h_new = h · 0.9 · err^−(0.2 − 0.75 β) · err_prev^β, β = 0.04, the factor in
  // [0.2, 10], and no growth right after a rejection (Hairer, Nørsett & Wanner, Solving ODEs I,
  // II.4, eq. 4.13, and their DOPRI5 code). The previous error's term damps the alternation of
  // accepted and rejected steps where stability, not accuracy, limits h.
  constexpr double kBeta = 0.04, kExpo = 0.2 - 0.75 * kBeta;
  bool rejected = false;
  for (;;) {
    if (h < s.dt_min) return -1.0;
    DormandPrinceStages(model, data, h);
    // RMS of the scaled error (Hairer, Nørsett & Wanner, II.4).
    double sum = 0;
    const int n = model.num_states;
    auto scaled = [&](int i) {
      return data.xerr[i] /
             (s.atol + s.rtol * std::max(std::abs(data.x[i]), std::abs(data.xtmp[i])));
    };
    for (int i = 0; i < n; ++i) {
      const double r = scaled(i);
      sum += r * r;
    }
    const double err = n > 0 ? std::sqrt(sum / n) : 0.0;
    if (std::isfinite(err) && err <= 1.0) {
      const double e = std::max(err, 1e-10);
      double factor =
          std::clamp(0.9 * std::pow(e, -kExpo) * std::pow(err_previous, kBeta), 0.2, 10.0);
      if (rejected) factor = std::min(factor, 1.0);
      err_previous = std::max(err, 1e-4);
      const double taken = h;
      data.x = data.xtmp;
      NormalizeQuaternions(model, data.x);
      data.t += taken;
      h = std::min(taken * factor, s.dt_max);
      return taken;
    }
    rejected = true;
    if (std::isfinite(err) && !data.profile.rejected_by_state.empty()) {
      // profiled runs only, and on rejection only: the state with the largest scaled error
      int worst = 0;
      for (int i = 1; i < n; ++i)
        if (std::abs(scaled(i)) > std::abs(scaled(worst))) worst = i;
      ++data.profile.rejected_by_state[worst];
    }
    h *= std::isfinite(err) ? std::clamp(0.9 * std::pow(err, -kExpo), 0.2, 1.0) : 0.2;
  }
}

void StepFixed(const Model& model, Data& data, double h) {
  switch (model.settings.integrator) {
    case IntegratorKind::kSymplecticEuler:
      StepSymplecticEuler(model, data, h);
      break;
    case IntegratorKind::kRk4:
      StepRk4(model, data, h);
      break;
    case IntegratorKind::kDormandPrince:
      StepDormandPrinceFixed(model, data, h);
      break;
  }
}

}  // namespace mjm
