// Scalar functions of time f(t) with their derivatives and antiderivatives from t = 0.
// Prescribed motion given as acceleration integrates them exactly (no numerical quadrature):
//   velocity = v0 + Int1(t),  position = x0 + v0 t + Int2(t).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace mjm {

class TimeFunction {
 public:
  virtual ~TimeFunction() = default;
  virtual double Value(double t) const = 0;
  virtual double D1(double t) const = 0;    // df/dt
  virtual double D2(double t) const = 0;    // d²f/dt²
  virtual double Int1(double t) const = 0;  // ∫₀ᵗ f(s) ds
  virtual double Int2(double t) const = 0;  // ∫₀ᵗ ∫₀ˢ f(u) du ds
  virtual std::string Describe() const = 0;
};

using TimeFunctionPtr = std::shared_ptr<const TimeFunction>;

// Piecewise cubic p(t) = a + b τ + c τ² + d τ³, τ = t − t_k on [t_k, t_{k+1}); the last piece
// extends to +∞ and a constant piece (value p(t_0)) covers (−∞, t_0). Covers constant, ramp,
// smooth step and tabulated (linear or cubic spline) functions; antiderivatives are exact.
class PiecewiseCubic final : public TimeFunction {
 public:
  struct Piece {
    double t0, a, b, c, d;
  };
  // Pieces sorted by t0; the last piece is the extrapolation to +∞.
  PiecewiseCubic(std::vector<Piece> pieces, std::string description);

  double Value(double t) const override;
  double D1(double t) const override;
  double D2(double t) const override;
  double Int1(double t) const override;
  double Int2(double t) const override;
  std::string Describe() const override { return description_; }

 private:
  int Find(double t) const;  // index of piece containing t, −1 before the first
  std::vector<Piece> pieces_;
  std::vector<double> i1_, i2_;         // Int1, Int2 at each piece start
  double i1_first_ = 0, i2_first_ = 0;  // Int1, Int2 at pieces_[0].t0
  std::string description_;
};

// f = A sin(2π f t + φ) + c. A [value unit], frequency [Hz], phase [rad].
class Sine final : public TimeFunction {
 public:
  Sine(double amplitude, double frequency_hz, double phase_rad, double offset);
  double Value(double t) const override;
  double D1(double t) const override;
  double D2(double t) const override;
  double Int1(double t) const override;
  double Int2(double t) const override;
  std::string Describe() const override;

 private:
  double A_, w_, phi_, c_;
};

// f = A sin(π (t − t0)/T) for t0 ≤ t ≤ t0 + T, zero elsewhere. Velocity change of an
// acceleration pulse: Int1(∞) = 2 A T / π.
class HalfSinePulse final : public TimeFunction {
 public:
  HalfSinePulse(double amplitude, double start_s, double duration_s);
  double Value(double t) const override;
  double D1(double t) const override;
  double D2(double t) const override;
  double Int1(double t) const override;
  double Int2(double t) const override;
  std::string Describe() const override;

 private:
  double A_, t0_, T_;
};

// Constructors of the piecewise kinds.
TimeFunctionPtr MakeConstant(double value);
// Holds v0 until t0, linear to v1 at t1, holds v1 afterwards.
TimeFunctionPtr MakeRamp(double t0, double t1, double v0, double v1);
// Cubic smooth step (MSC Adams STEP form): v0 + (v1 − v0) s² (3 − 2 s), s = (t − t0)/(t1 − t0).
TimeFunctionPtr MakeSmoothStep(double t0, double t1, double v0, double v1);
enum class Interpolation { kLinear, kCubic };
// Through (t_i, y_i), strictly increasing t; cubic = natural cubic spline. Outside the table
// the end values are held (f' = 0). Throws std::invalid_argument on bad tables.
TimeFunctionPtr MakeTable(const std::vector<double>& t, const std::vector<double>& y,
                          Interpolation interp, std::string description);

}  // namespace mjm
