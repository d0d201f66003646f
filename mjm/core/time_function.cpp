#include "mjm/core/time_function.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mjm/core/spatial.hpp"

namespace mjm {

namespace {
// ∫₀^τ of the cubic, and the double integral.
double CubicInt1(const PiecewiseCubic::Piece& p, double s) {
  return s * (p.a + s * (p.b / 2 + s * (p.c / 3 + s * p.d / 4)));
}
double CubicInt2(const PiecewiseCubic::Piece& p, double s) {
  return s * s * (p.a / 2 + s * (p.b / 6 + s * (p.c / 12 + s * p.d / 20)));
}
}  // namespace

PiecewiseCubic::PiecewiseCubic(std::vector<Piece> pieces, std::string description)
    : pieces_(std::move(pieces)), description_(std::move(description)) {
  if (pieces_.empty()) throw std::invalid_argument("piecewise function without pieces");
  for (size_t k = 1; k < pieces_.size(); ++k)
    if (!(pieces_[k].t0 > pieces_[k - 1].t0))
      throw std::invalid_argument("piecewise function: breakpoints must increase");
  // Integrals from 0. Before t_0 the function is the constant p_0(t_0) = a_0.
  const double a0 = pieces_[0].a, T0 = pieces_[0].t0;
  i1_first_ = a0 * T0;             // ∫₀^{T0} a0 (negative T0 works the same way)
  i2_first_ = 0.5 * a0 * T0 * T0;  // ∫₀^{T0} a0 s ds
  i1_.resize(pieces_.size());
  i2_.resize(pieces_.size());
  i1_[0] = i1_first_;
  i2_[0] = i2_first_;
  for (size_t k = 1; k < pieces_.size(); ++k) {
    const double h = pieces_[k].t0 - pieces_[k - 1].t0;
    i1_[k] = i1_[k - 1] + CubicInt1(pieces_[k - 1], h);
    i2_[k] = i2_[k - 1] + i1_[k - 1] * h + CubicInt2(pieces_[k - 1], h);
  }
}

int PiecewiseCubic::Find(double t) const {
  if (t < pieces_[0].t0) return -1;
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t,
                             [](double x, const Piece& p) { return x < p.t0; });
  return static_cast<int>(it - pieces_.begin()) - 1;
}

double PiecewiseCubic::Value(double t) const {
  const int k = Find(t);
  if (k < 0) return pieces_[0].a;
  const Piece& p = pieces_[k];
  const double s = t - p.t0;
  return p.a + s * (p.b + s * (p.c + s * p.d));
}

double PiecewiseCubic::D1(double t) const {
  const int k = Find(t);
  if (k < 0) return 0.0;
  const Piece& p = pieces_[k];
  const double s = t - p.t0;
  return p.b + s * (2 * p.c + 3 * s * p.d);
}

double PiecewiseCubic::D2(double t) const {
  const int k = Find(t);
  if (k < 0) return 0.0;
  const Piece& p = pieces_[k];
  return 2 * p.c + 6 * p.d * (t - p.t0);
}

double PiecewiseCubic::Int1(double t) const {
  const int k = Find(t);
  if (k < 0) return pieces_[0].a * t;
  return i1_[k] + CubicInt1(pieces_[k], t - pieces_[k].t0);
}

double PiecewiseCubic::Int2(double t) const {
  const int k = Find(t);
  if (k < 0) return 0.5 * pieces_[0].a * t * t;
  const double s = t - pieces_[k].t0;
  return i2_[k] + i1_[k] * s + CubicInt2(pieces_[k], s);
}

Sine::Sine(double amplitude, double frequency_hz, double phase_rad, double offset)
    : A_(amplitude), w_(2 * kPi * frequency_hz), phi_(phase_rad), c_(offset) {
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz))
    throw std::invalid_argument("sine: frequency must be positive");
}
double Sine::Value(double t) const {
  return A_ * std::sin(w_ * t + phi_) + c_;
}
double Sine::D1(double t) const {
  return A_ * w_ * std::cos(w_ * t + phi_);
}
double Sine::D2(double t) const {
  return -A_ * w_ * w_ * std::sin(w_ * t + phi_);
}
double Sine::Int1(double t) const {
  return -A_ / w_ * (std::cos(w_ * t + phi_) - std::cos(phi_)) + c_ * t;
}
double Sine::Int2(double t) const {
  return -A_ / w_ * ((std::sin(w_ * t + phi_) - std::sin(phi_)) / w_ - t * std::cos(phi_)) +
         0.5 * c_ * t * t;
}
std::string Sine::Describe() const {
  std::ostringstream s;
  s << "sine(A=" << A_ << ", f=" << w_ / (2 * kPi) << " Hz, phase=" << phi_ << ", offset=" << c_
    << ")";
  return s.str();
}

HalfSinePulse::HalfSinePulse(double amplitude, double start_s, double duration_s)
    : A_(amplitude), t0_(start_s), T_(duration_s) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw std::invalid_argument("half_sine: duration must be positive");
}
double HalfSinePulse::Value(double t) const {
  if (t < t0_ || t > t0_ + T_) return 0.0;
  return A_ * std::sin(kPi * (t - t0_) / T_);
}
double HalfSinePulse::D1(double t) const {
  if (t < t0_ || t > t0_ + T_) return 0.0;
  return A_ * kPi / T_ * std::cos(kPi * (t - t0_) / T_);
}
double HalfSinePulse::D2(double t) const {
  if (t < t0_ || t > t0_ + T_) return 0.0;
  return -A_ * (kPi / T_) * (kPi / T_) * std::sin(kPi * (t - t0_) / T_);
}
// Integrals from 0; the pulse may start before 0 only in principle, so integrate from
// max(0, t0) and treat the part before 0 as not having happened.
double HalfSinePulse::Int1(double t) const {
  const double w = kPi / T_;
  auto F = [&](double s) {  // ∫_{t0}^{s} for s in the pulse
    return A_ / w * (1.0 - std::cos(w * (s - t0_)));
  };
  const double lo = std::max(0.0, t0_);
  if (t <= lo) return 0.0;
  const double hi = std::min(t, t0_ + T_);
  return (hi > lo ? F(hi) - F(lo) : 0.0);
}
double HalfSinePulse::Int2(double t) const {
  const double w = kPi / T_;
  const double lo = std::max(0.0, t0_);
  if (t <= lo) return 0.0;
  // G(s) = ∫ F ds = A/w (s − t0 − sin(w (s − t0))/w), antiderivative of F.
  auto F = [&](double s) { return A_ / w * (1.0 - std::cos(w * (s - t0_))); };
  auto G = [&](double s) { return A_ / w * ((s - t0_) - std::sin(w * (s - t0_)) / w); };
  const double hi = std::min(t, t0_ + T_);
  if (hi <= lo) return 0.0;
  // ∫_lo^hi (F(s) − F(lo)) ds, then the constant velocity after the pulse.
  double v = G(hi) - G(lo) - F(lo) * (hi - lo);
  if (t > hi) v += (F(hi) - F(lo)) * (t - hi);
  return v;
}
std::string HalfSinePulse::Describe() const {
  std::ostringstream s;
  s << "half_sine(A=" << A_ << ", start=" << t0_ << " s, duration=" << T_ << " s)";
  return s.str();
}

TimeFunctionPtr MakeConstant(double value) {
  std::ostringstream s;
  s << "constant(" << value << ")";
  return std::make_shared<PiecewiseCubic>(std::vector<PiecewiseCubic::Piece>{{0.0, value, 0, 0, 0}},
                                          s.str());
}

TimeFunctionPtr MakeRamp(double t0, double t1, double v0, double v1) {
  if (!(t1 > t0)) throw std::invalid_argument("ramp: end must be after start");
  std::ostringstream s;
  s << "ramp(" << v0 << " at " << t0 << " s to " << v1 << " at " << t1 << " s)";
  const double slope = (v1 - v0) / (t1 - t0);
  return std::make_shared<PiecewiseCubic>(
      std::vector<PiecewiseCubic::Piece>{{t0, v0, slope, 0, 0}, {t1, v1, 0, 0, 0}}, s.str());
}

TimeFunctionPtr MakeSmoothStep(double t0, double t1, double v0, double v1) {
  if (!(t1 > t0)) throw std::invalid_argument("smooth_step: end must be after start");
  const double h = t1 - t0, dv = v1 - v0;
  std::ostringstream s;
  s << "smooth_step(" << v0 << " at " << t0 << " s to " << v1 << " at " << t1 << " s)";
  return std::make_shared<PiecewiseCubic>(
      std::vector<PiecewiseCubic::Piece>{{t0, v0, 0, 3 * dv / (h * h), -2 * dv / (h * h * h)},
                                         {t1, v1, 0, 0, 0}},
      s.str());
}

TimeFunctionPtr MakeTable(const std::vector<double>& t, const std::vector<double>& y,
                          Interpolation interp, std::string description) {
  const size_t n = t.size();
  if (n != y.size()) throw std::invalid_argument("table: time and value columns differ in length");
  if (n < 2) throw std::invalid_argument("table: needs at least 2 rows");
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("table: row " + std::to_string(i + 1) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument("table: time must increase strictly (row " +
                                  std::to_string(i + 1) + ")");
  }
  std::vector<PiecewiseCubic::Piece> pieces;
  pieces.reserve(n);
  if (interp == Interpolation::kLinear || n == 2) {
    for (size_t i = 0; i + 1 < n; ++i)
      pieces.push_back({t[i], y[i], (y[i + 1] - y[i]) / (t[i + 1] - t[i]), 0, 0});
  } else {
    // Natural cubic spline: second derivatives M_i with M_0 = M_{n−1} = 0, Thomas algorithm.
    std::vector<double> h(n - 1), M(n, 0.0), cp(n, 0.0), dp(n, 0.0);
    for (size_t i = 0; i + 1 < n; ++i) h[i] = t[i + 1] - t[i];
    for (size_t i = 1; i + 1 < n; ++i) {
      const double a = h[i - 1], b = 2 * (h[i - 1] + h[i]), c = h[i];
      const double r = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
      const double den = b - a * cp[i - 1];
      cp[i] = c / den;
      dp[i] = (r - a * dp[i - 1]) / den;
    }
    for (size_t i = n - 2; i >= 1; --i) M[i] = dp[i] - cp[i] * M[i + 1];
    for (size_t i = 0; i + 1 < n; ++i) {
      const double b = (y[i + 1] - y[i]) / h[i] - h[i] * (2 * M[i] + M[i + 1]) / 6;
      pieces.push_back({t[i], y[i], b, M[i] / 2, (M[i + 1] - M[i]) / (6 * h[i])});
    }
  }
  pieces.push_back({t[n - 1], y[n - 1], 0, 0, 0});  // hold the last value
  return std::make_shared<PiecewiseCubic>(std::move(pieces), std::move(description));
}

}  // namespace mjm
