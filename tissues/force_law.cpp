#include "tissues/force_law.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mjm/core/format.hpp"

namespace mjm {

namespace {

// Real roots of a x² + b x + c (a may be 0), by the cancellation-free form q = −(b ± √D)/2.
std::vector<double> QuadraticRoots(double a, double b, double c) {
  if (a == 0) return b != 0 ? std::vector<double>{-c / b} : std::vector<double>{};
  const double D = b * b - 4 * a * c;
  if (D < 0) return {};
  const double q = -0.5 * (b + std::copysign(std::sqrt(D), b));
  if (q == 0) return {0.0};
  return {q / a, c / q};
}

class LinearTension final : public ForceLaw {
 public:
  explicit LinearTension(double k) : k_(k) {
    if (!(k >= 0) || !std::isfinite(k)) throw std::invalid_argument("stiffness must be >= 0");
  }
  double Force(double x) const override { return x > 0 ? k_ * x : 0.0; }
  double Stiffness(double x) const override { return x > 0 ? k_ : 0.0; }
  double Energy(double x) const override { return x > 0 ? 0.5 * k_ * x * x : 0.0; }
  std::string Describe() const override { return "linear(k=" + FormatNumber(k_) + ")"; }

 private:
  double k_;
};

class Blankevoort final : public ForceLaw {
 public:
  Blankevoort(double k, double el) : k_(k), el_(el) {
    if (!(k >= 0) || !std::isfinite(k)) throw std::invalid_argument("stiffness must be >= 0");
    if (!(el > 0) || !std::isfinite(el))
      throw std::invalid_argument("transition strain must be > 0");
  }
  double Force(double e) const override {
    if (e <= 0) return 0.0;
    if (e <= 2 * el_) return k_ * e * e / (4 * el_);
    return k_ * (e - el_);
  }
  double Stiffness(double e) const override {
    if (e <= 0) return 0.0;
    if (e <= 2 * el_) return k_ * e / (2 * el_);
    return k_;
  }
  double Energy(double e) const override {
    if (e <= 0) return 0.0;
    if (e <= 2 * el_) return k_ * e * e * e / (12 * el_);
    // toe energy k (2ε_l)³/(12 ε_l) = 2 k ε_l²/3, then the linear part
    return 2 * k_ * el_ * el_ / 3 + k_ * (0.5 * (e * e - 4 * el_ * el_) - el_ * (e - 2 * el_));
  }
  std::string Describe() const override {
    return "blankevoort(k=" + FormatNumber(k_) + ", eps_l=" + FormatNumber(el_) + ")";
  }

 private:
  double k_, el_;
};

class Polynomial final : public ForceLaw {
 public:
  explicit Polynomial(std::vector<double> c) : c_(std::move(c)) {
    if (c_.empty()) throw std::invalid_argument("polynomial needs at least one coefficient");
    for (double v : c_)
      if (!std::isfinite(v)) throw std::invalid_argument("polynomial coefficient not finite");
  }
  double Force(double x) const override {
    double f = 0, p = x;
    for (double c : c_) f += c * p, p *= x;
    return f;
  }
  double Stiffness(double x) const override {
    double k = 0, p = 1;
    for (size_t i = 0; i < c_.size(); ++i) k += (i + 1) * c_[i] * p, p *= x;
    return k;
  }
  double Energy(double x) const override {
    double V = 0, p = x * x;
    for (size_t i = 0; i < c_.size(); ++i) V += c_[i] * p / (i + 2), p *= x;
    return V;
  }
  std::string Describe() const override {
    std::string s = "polynomial(";
    for (size_t i = 0; i < c_.size(); ++i) s += (i ? ", " : "") + FormatNumber(c_[i]);
    return s + ")";
  }

 private:
  std::vector<double> c_;
};

// Cubic Hermite pieces on [x_i, x_{i+1}] in local s = x − x_i: a + b s + c s² + d s³.
struct Cubic {
  double x0, a, b, c, d;
  double F(double s) const { return a + s * (b + s * (c + s * d)); }
  double dF(double s) const { return b + s * (2 * c + 3 * s * d); }
  double I(double s) const { return s * (a + s * (b / 2 + s * (c / 3 + s * d / 4))); }
};

class Tabulated final : public ForceLaw {
 public:
  Tabulated(std::vector<double> x, std::vector<double> f, std::string label, double slope_below,
            double slope_above)
      : x_(std::move(x)), label_(std::move(label)) {
    const size_t n = x_.size();
    if (n < 2 || f.size() != n)
      throw std::invalid_argument("tabulated law needs >= 2 points with matching columns");
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(x_[i]) || !std::isfinite(f[i]))
        throw std::invalid_argument("tabulated law: point " + std::to_string(i + 1) +
                                    " is not finite");
      if (i && !(x_[i] > x_[i - 1]))
        throw std::invalid_argument("tabulated law: abscissae must increase strictly (point " +
                                    std::to_string(i + 1) + ")");
    }
    // Fritsch–Carlson slopes
    std::vector<double> del(n - 1), m(n);
    for (size_t i = 0; i + 1 < n; ++i) del[i] = (f[i + 1] - f[i]) / (x_[i + 1] - x_[i]);
    m[0] = del[0];
    m[n - 1] = del[n - 2];
    for (size_t i = 1; i + 1 < n; ++i)
      m[i] = (del[i - 1] * del[i] <= 0) ? 0.0 : 0.5 * (del[i - 1] + del[i]);
    for (size_t i = 0; i + 1 < n; ++i) {
      if (del[i] == 0) {
        m[i] = m[i + 1] = 0;
        continue;
      }
      const double a = m[i] / del[i], b = m[i + 1] / del[i];
      const double r = a * a + b * b;
      if (r > 9) {
        const double t = 3 / std::sqrt(r);
        m[i] = t * a * del[i];
        m[i + 1] = t * b * del[i];
      }
    }
    for (size_t i = 0; i + 1 < n; ++i) {
      const double h = x_[i + 1] - x_[i];
      const double c = (3 * del[i] - 2 * m[i] - m[i + 1]) / h;
      const double d = (m[i] + m[i + 1] - 2 * del[i]) / (h * h);
      pieces_.push_back({x_[i], f[i], m[i], c, d});
    }
    f_first_ = f.front();
    f_last_ = f.back();
    if (std::isinf(slope_below) || std::isinf(slope_above))
      throw std::invalid_argument("tabulated law: an extrapolation slope must be finite");
    m_first_ = std::isnan(slope_below) ? m.front() : slope_below;
    m_last_ = std::isnan(slope_above) ? m.back() : slope_above;
    cum_.assign(n, 0.0);  // ∫_{x_0}^{x_i}
    for (size_t i = 0; i + 1 < n; ++i) cum_[i + 1] = cum_[i] + pieces_[i].I(x_[i + 1] - x_[i]);
    V0_ = Integral(0.0);
  }
  double Force(double x) const override {
    if (x <= x_.front()) return f_first_ + m_first_ * (x - x_.front());
    if (x >= x_.back()) return f_last_ + m_last_ * (x - x_.back());
    const Cubic& p = pieces_[Find(x)];
    return p.F(x - p.x0);
  }
  double Stiffness(double x) const override {
    if (x <= x_.front()) return m_first_;
    if (x >= x_.back()) return m_last_;
    const Cubic& p = pieces_[Find(x)];
    return p.dF(x - p.x0);
  }
  double Energy(double x) const override { return Integral(x) - V0_; }
  std::string Describe() const override { return "table(" + label_ + ")"; }

 private:
  size_t Find(double x) const {
    auto it = std::upper_bound(x_.begin(), x_.end(), x);
    return static_cast<size_t>(it - x_.begin()) - 1;
  }
  // ∫_{x_0}^{x} f, valid for any x (linear extrapolation outside)
  double Integral(double x) const {
    if (x <= x_.front()) {
      const double s = x - x_.front();
      return f_first_ * s + 0.5 * m_first_ * s * s;
    }
    if (x >= x_.back()) {
      const double s = x - x_.back();
      return cum_.back() + f_last_ * s + 0.5 * m_last_ * s * s;
    }
    const size_t i = Find(x);
    return cum_[i] + pieces_[i].I(x - pieces_[i].x0);
  }
  std::vector<double> x_;
  std::vector<Cubic> pieces_;
  std::vector<double> cum_;
  double f_first_, f_last_, m_first_, m_last_, V0_ = 0;
  std::string label_;
};

class Mattucci final : public ForceLaw {
 public:
  explicit Mattucci(const MattucciParams& p) : p_(p) {
    if (!(p.d_toe > 0 && p.d_lin > p.d_toe && p.d_fail > p.d_lin))
      throw std::invalid_argument("Mattucci law needs 0 < d_toe < d_lin < d_fail");
    // Toe energy by composite Simpson on a fine grid, stored for Hermite interpolation
    // (V' = F known exactly), accurate to ~1e-12 of the toe energy.
    const int n = 400;
    toe_V_.assign(n + 1, 0.0);
    const double h = p.d_toe / n;  // [mm]
    for (int i = 0; i < n; ++i) {
      const double a = i * h, b = a + h, mid = a + h / 2;
      toe_V_[i + 1] = toe_V_[i] + h / 6 * (ToeMm(a) + 4 * ToeMm(mid) + ToeMm(b));
    }
    toe_h_ = h;
    V_toe_ = toe_V_.back();
    V_lin_ = V_toe_ + p.F_D * (p.d_lin - p.d_toe) + 0.5 * p.C5 * Sq(p.d_lin - p.d_toe);
    // The curve's maximum: the first zero of the cubic's slope 3A d² + 2B d + C in
    // (d_lin, d_fail], else d_fail. The curve ends at failure, the ligament's maximum force
    // (Mattucci et al. 2012, J Mech Behav Biomed Mater 10:216); where the rounded constants
    // put the maximum just before d_fail (ISL 6.70 of 6.93 mm, LF 5.51 of 5.53 mm) the short
    // falling stretch is an artefact of the fit, not a measured softening.
    d_peak_ = p.d_fail;
    const double a = 3 * p.A, b = 2 * p.B, c = p.C;
    for (double root : QuadraticRoots(a, b, c))
      if (root > p.d_lin && root < d_peak_ && 2 * a * root + b < 0) d_peak_ = root;
    V_peak_ = V_lin_ + CubicInt(d_peak_) - CubicInt(p.d_lin);
    F_peak_ = CubicMm(d_peak_);
  }
  // SI wrappers: x [m] → d [mm]; energy ∫F dx [J] = (1/1000) ∫F dd [N·mm]
  double Force(double x) const override { return ForceMm(1e3 * x); }
  double Stiffness(double x) const override { return 1e3 * StiffMm(1e3 * x); }
  double Energy(double x) const override { return 1e-3 * EnergyMm(1e3 * x); }
  std::string Describe() const override { return "mattucci2015(" + p_.name + ")"; }
  double d_fail_m() const { return 1e-3 * p_.d_fail; }

 private:
  static double Sq(double v) { return v * v; }
  double ToeMm(double d) const {
    return d <= 0 ? 0.0 : p_.C3 * std::expm1(p_.C4 * d) * std::pow(d, p_.m);
  }
  double ToeStiffMm(double d) const {
    if (d <= 0) return 0.0;
    return p_.C3 * (p_.C4 * std::exp(p_.C4 * d) * std::pow(d, p_.m) +
                    std::expm1(p_.C4 * d) * p_.m * std::pow(d, p_.m - 1));
  }
  double CubicMm(double d) const { return ((p_.A * d + p_.B) * d + p_.C) * d + p_.D; }
  double CubicInt(double d) const {
    return d * (p_.D + d * (p_.C / 2 + d * (p_.B / 3 + d * p_.A / 4)));
  }
  double ForceMm(double d) const {
    if (d <= 0) return 0.0;
    if (d <= p_.d_toe) return ToeMm(d);
    if (d <= p_.d_lin) return p_.F_D + p_.C5 * (d - p_.d_toe);
    if (d <= d_peak_) return CubicMm(d);
    return F_peak_;
  }
  double StiffMm(double d) const {
    if (d <= 0) return 0.0;
    if (d <= p_.d_toe) return ToeStiffMm(d);
    if (d <= p_.d_lin) return p_.C5;
    if (d <= d_peak_) return 3 * p_.A * d * d + 2 * p_.B * d + p_.C;
    return 0.0;
  }
  double EnergyMm(double d) const {
    if (d <= 0) return 0.0;
    if (d <= p_.d_toe) {
      const int i = std::min(static_cast<int>(d / toe_h_), static_cast<int>(toe_V_.size()) - 2);
      const double a = i * toe_h_, s = d - a, h = toe_h_;
      // cubic Hermite of V on [a, a+h] with V' = F at both ends
      const double V0 = toe_V_[i], V1 = toe_V_[i + 1], F0 = ToeMm(a), F1 = ToeMm(a + h);
      const double t = s / h;
      const double h00 = 2 * t * t * t - 3 * t * t + 1, h10 = t * t * t - 2 * t * t + t;
      const double h01 = -2 * t * t * t + 3 * t * t, h11 = t * t * t - t * t;
      return h00 * V0 + h10 * h * F0 + h01 * V1 + h11 * h * F1;
    }
    if (d <= p_.d_lin) return V_toe_ + p_.F_D * (d - p_.d_toe) + 0.5 * p_.C5 * Sq(d - p_.d_toe);
    if (d <= d_peak_) return V_lin_ + CubicInt(d) - CubicInt(p_.d_lin);
    return V_peak_ + F_peak_ * (d - d_peak_);
  }
  MattucciParams p_;
  std::vector<double> toe_V_;
  double toe_h_ = 0, V_toe_ = 0, V_lin_ = 0;
  double d_peak_ = 0, V_peak_ = 0, F_peak_ = 0;  // the curve's maximum [mm], [N·mm], [N]
};

}  // namespace

ForceLawPtr MakeLinearTensionLaw(double k) {
  return std::make_shared<LinearTension>(k);
}
ForceLawPtr MakeBlankevoortLaw(double k, double eps_l) {
  return std::make_shared<Blankevoort>(k, eps_l);
}
ForceLawPtr MakePolynomialLaw(std::vector<double> c) {
  return std::make_shared<Polynomial>(std::move(c));
}
ForceLawPtr MakeTabulatedLaw(std::vector<double> x, std::vector<double> f, std::string label,
                             double slope_below, double slope_above) {
  return std::make_shared<Tabulated>(std::move(x), std::move(f), std::move(label), slope_below,
                                     slope_above);
}
ForceLawPtr MakeMattucciLaw(const MattucciParams& p) {
  return std::make_shared<Mattucci>(p);
}

MattucciParams MattucciCervical(const std::string& lig) {
  // Mattucci & Cronin (2015), J Mech Behav Biomed Mater 41:251–260, characteristic average
  // quasi-static curves (../shared/reference/cervical/mattucci2015_ligaments.csv).
  static const std::vector<MattucciParams> rows = {
      {"ALL", 1839710, 1.79e-5, 1.167, 1.79, 116.0, 140.4, 2.70, 0.47, -48.37, 390.97, -468.41,
       4.12},
      {"PLL", 3353314, 3.49e-5, 1.167, 0.79, 69, 217.6, 1.26, 0.63, -72.94, 397.73, -215.29, 2.69},
      {"LF", 2513946, 3.07e-7, 2.761, 3.82, 119.7, 117.7, 4.29, -0.10, -46.69, 523.98, -1206.13,
       5.53},
      {"CL", 1726474, 1.55e-5, 1.184, 1.33, 50.2, 82.2, 1.76, -0.17, -14.72, 135.58, -106.90, 4.16},
      {"ISL", 610863, 4.86e-6, 1.050, 3.02, 28.6, 19.4, 3.60, 0.32, -8.06, 64.90, -104.41, 6.93},
  };
  for (const auto& r : rows)
    if (r.name == lig) return r;
  throw std::invalid_argument("unknown Mattucci ligament '" + lig + "' (ALL, PLL, LF, CL, ISL)");
}

}  // namespace mjm
