#include "mjm/forearm/surrogate.hpp"

#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include <cmath>
#include <stdexcept>
#include <string>

#include "mjm/core/lm_functor.hpp"

namespace mjm::forearm {

namespace {

double Wrap(double a) {
  return std::remainder(a, 2 * kPi);
}

Eigen::Isometry3d Trans(const Vec3& v) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = v;
  return X;
}
Eigen::Isometry3d Rot(const Vec3& axis, double a) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(a, axis).toRotationMatrix();
  return X;
}

}  // namespace

Pose Solve(const Geometry& g, double s, double phi) {
  Pose p;
  p.s = s;
  p.phi = phi;
  const double sp = std::sin(phi), cp = std::cos(phi);
  // eq. 16, |C − S| = r₃ for the virtual centre C. The loop of eq. 6 with the vectors of
  // eq. 9 gives B = 2 (r₂ s sin φ + r₁ r₄); the printed "− r₁ r₄" does not close that loop, while
  // the printed A_ϑ of eq. 20b is the derivative of this form (a sign typo in eq. 16).
  const double A = 2 * (g.r2 * g.r4 * sp - g.r1 * s);
  const double B = 2 * (g.r2 * s * sp + g.r1 * g.r4);
  const double C = g.r1 * g.r1 + g.r2 * g.r2 + g.r4 * g.r4 + s * s - g.r3 * g.r3;
  const double Cbar = std::hypot(A, B);
  if (!(std::abs(C) <= Cbar))
    throw std::domain_error("the forearm loop cannot close at s = " + std::to_string(s) +
                            " m, phi = " + std::to_string(phi) + " rad");
  // eq. 17, both roots; the physical one is the root nearest zero
  const double base = std::atan2(B, A), d = std::acos(-C / Cbar);
  const double t1 = Wrap(base + d), t2 = Wrap(base - d);
  p.theta = std::abs(t1) <= std::abs(t2) ? t1 : t2;
  const double st = std::sin(p.theta), ct = std::cos(p.theta);
  const double w = g.r4 * ct + s * st;
  // eq. 18
  p.psi2 = std::asin(-(g.r2 + sp * w) / g.r3);
  // eq. 19c (eq. 19b as printed lacks its minus sign; the loop closure has it)
  p.psi1 = std::atan2(-cp * w, g.r1 + g.r4 * st - s * ct);
  // eqs. 20–21 by implicit differentiation of F = A cos ϑ + B sin ϑ + C. F_ϑ/2 is eq. 20b's
  // A_ϑ; F_s/2 = −r₁ cos ϑ + r₂ sin φ sin ϑ + s, where eq. 20b prints +r₁ cos ϑ and no s.
  const double F_theta = -A * st + B * ct;
  const double F_s = -2 * g.r1 * ct + 2 * g.r2 * sp * st + 2 * s;
  const double F_phi = 2 * g.r2 * cp * w;
  p.J_s = -F_s / F_theta;
  p.J_phi = -F_phi / F_theta;
  // bone poses along the loop
  p.X_HU = Trans(Vec3(0, s, 0)) * Rot(Vec3::UnitZ(), p.theta);
  p.p_HD = p.X_HU * Vec3(0, -g.r1, 0);
  p.X_HW = p.X_HU * Trans(Vec3(0, -g.r1, 0)) * Rot(Vec3::UnitY(), phi + kPi / 2) *
           Rot(Vec3::UnitX(), p.psi1);
  p.p_HC = p.X_HW * Vec3(-g.r2, 0, 0);
  p.X_HR = p.X_HW * Trans(Vec3(-g.r2, 0, 0)) * Rot(Vec3::UnitZ(), p.psi2);
  p.p_HS = p.X_HR * Vec3(0, g.r3, 0);
  return p;
}

Vec3 LoopResidual(const Geometry& g, const Pose& p) {
  return p.p_HS - Vec3(-g.r4, 0, 0);
}

// V = ½ c_s s² + ½ c_ϑ ϑ² + ½ c_φ (φ − φ*)²; ∇V = (c_s s + c_ϑ ϑ J_s, c_ϑ ϑ J_φ + c_φ (φ − φ*))
double Energy(const Geometry& g, const Springs& k, double s, double phi, double phi_star,
              Eigen::Vector2d* grad) {
  const Pose p = Solve(g, s, phi);
  if (grad)
    *grad = Eigen::Vector2d(k.c_s * s + k.c_theta * p.theta * p.J_s,
                            k.c_theta * p.theta * p.J_phi + k.c_phi * (phi - phi_star));
  return 0.5 * k.c_s * s * s + 0.5 * k.c_theta * p.theta * p.theta +
         0.5 * k.c_phi * (phi - phi_star) * (phi - phi_star);
}

Pose Equilibrium(const Geometry& g, const Springs& k, double phi_star, double s_guess,
                 double phi_guess) {
  const bool prescribed = !(k.c_phi > 0);
  double s = s_guess, phi = prescribed ? phi_star : phi_guess;
  const double hs = 1e-8, hp = 1e-7;  // difference steps [m], [rad]
  for (int it = 0; it < 60; ++it) {
    Eigen::Vector2d gr;
    Energy(g, k, s, phi, phi_star, &gr);
    if (prescribed) {
      Eigen::Vector2d gp, gm;
      Energy(g, k, s + hs, phi, phi_star, &gp);
      Energy(g, k, s - hs, phi, phi_star, &gm);
      const double H = (gp[0] - gm[0]) / (2 * hs);
      if (!(H > 0)) break;  // not a minimum along s
      const double ds = -gr[0] / H;
      s += ds;
      if (std::abs(ds) < 1e-15) return Solve(g, s, phi);
    } else {
      Eigen::Matrix2d H;
      for (int j = 0; j < 2; ++j) {
        const double h = j == 0 ? hs : hp;
        Eigen::Vector2d gp, gm;
        Energy(g, k, s + (j == 0 ? h : 0), phi + (j == 1 ? h : 0), phi_star, &gp);
        Energy(g, k, s - (j == 0 ? h : 0), phi - (j == 1 ? h : 0), phi_star, &gm);
        H.col(j) = (gp - gm) / (2 * h);
      }
      H = 0.5 * (H + H.transpose());
      const Eigen::Vector2d dx = -H.ldlt().solve(gr);
      if (!dx.allFinite()) break;
      s += dx[0];
      phi += dx[1];
      if (std::abs(dx[0]) < 1e-15 && std::abs(dx[1]) < 1e-13) return Solve(g, s, phi);
    }
  }
  throw std::runtime_error(
      "forearm equilibrium did not converge at phi* = " + std::to_string(phi_star) + " rad");
}

double WristTilt(const Pose& p) {
  const Vec3 v = p.p_HC - p.p_HD;
  return std::asin(v.y() / v.norm());
}

double ClassicalWristTilt(const Geometry& g, double phi) {
  const Vec3 S(-g.r4, 0, 0), D(0, -g.r1, 0), C0(-g.r2, -g.r1, 0);
  const Vec3 axis = (S - D).normalized();  // pronation turns about +y, as Rot[y, φ + π/2]
  const Vec3 C = D + Eigen::AngleAxisd(phi + kPi / 2, axis) * (C0 - D);
  const Vec3 v = C - D;
  return std::asin(v.y() / v.norm());
}

namespace {
struct FitFunctor : DynamicSizeLmFunctor {
  const Geometry* g;
  const Measured* m;
  double l0, gap0, sigma_theta, sigma_gap;
  bool fit_gap0;
  int inputs() const { return fit_gap0 ? 2 : 1; }
  int values() const { return 2 * static_cast<int>(m->phi.size()); }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    Springs k;
    k.c_s = 1.0;
    k.c_theta = std::exp(x[0]);
    const double offset = fit_gap0 ? x[1] : gap0;
    double s = 0;
    for (size_t i = 0; i < m->phi.size(); ++i) {
      const Pose p = Equilibrium(*g, k, m->phi[i], s);
      s = p.s;
      f[2 * i] = (p.theta - m->theta[i]) / sigma_theta;
      f[2 * i + 1] = (Gap(p, l0, offset) - m->gap[i]) / sigma_gap;
    }
    return 0;
  }
};
}  // namespace

Identified Identify(const Geometry& g, const Measured& m, double l0, double gap0_guess,
                    bool fit_gap0, double sigma_theta, double sigma_gap, double ratio_guess) {
  if (m.phi.empty() || m.phi.size() != m.theta.size() || m.phi.size() != m.gap.size())
    throw std::invalid_argument("identification needs as many sway and gap values as angles");
  FitFunctor f{{}, &g, &m, l0, gap0_guess, sigma_theta, sigma_gap, fit_gap0};
  Eigen::NumericalDiff<FitFunctor> nd(f);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<FitFunctor>> lm(nd);
  Eigen::VectorXd x(f.inputs());
  x[0] = std::log(ratio_guess);
  if (fit_gap0) x[1] = gap0_guess;
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  lm.minimize(x);
  Eigen::VectorXd r(f.values());
  f(x, r);
  Identified out;
  out.ratio = std::exp(x[0]);
  out.gap0 = fit_gap0 ? x[1] : gap0_guess;
  out.rms = std::sqrt(r.squaredNorm() / r.size());
  out.iterations = static_cast<int>(lm.iter);
  return out;
}

std::vector<SweepPoint> Sweep(const Geometry& g, const Springs& k, double from, double to,
                              double step, double l0, double gap0) {
  std::vector<SweepPoint> rows;
  double s = 0, phi = from;
  const int n = static_cast<int>(std::floor((to - from) / step + 1e-9));
  for (int i = 0; i <= n; ++i) {
    const double phi_star = i == n ? to : from + i * step;
    const Pose p = Equilibrium(g, k, phi_star, s, phi);
    s = p.s;
    phi = p.phi;
    rows.push_back({phi_star, p, Gap(p, l0, gap0), WristTilt(p), ClassicalWristTilt(g, p.phi)});
  }
  return rows;
}

}  // namespace mjm::forearm
