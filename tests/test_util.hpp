// Helpers for building small models in code and recording runs.
#pragma once

#include <functional>
#include <vector>

#include "mjm/core/dynamics.hpp"
#include "mjm/core/model.hpp"
#include "mjm/core/simulator.hpp"

namespace mjm::test {

inline Body FreeBody(const std::string& name, double mass, const Vec3& principal,
                     const Vec3& position = Vec3::Zero()) {
  Body b;
  b.name = name;
  b.kind = BodyKind::kFree;
  b.mass = mass;
  b.I_Bcm_B = principal.asDiagonal();
  b.I_Bcm_B_inv = b.I_Bcm_B.inverse();
  b.I_min = principal.minCoeff();
  b.p_WBo0 = position;
  return b;
}

inline Body FixedBody(const std::string& name, const Vec3& position = Vec3::Zero()) {
  Body b;
  b.name = name;
  b.kind = BodyKind::kFixed;
  b.mass = 1;
  b.p_WBo0 = position;
  return b;
}

// Records one scalar (or several) per sample.
class Recorder final : public SampleSink {
 public:
  using Probe = std::function<std::vector<double>(const Model&, const Data&)>;
  explicit Recorder(Probe p) : probe_(std::move(p)) {}
  void Sample(const Model& m, const Data& d) override {
    t.push_back(d.t);
    rows.push_back(probe_(m, d));
  }
  std::vector<double> Column(size_t i) const {
    std::vector<double> c;
    for (const auto& r : rows) c.push_back(r.at(i));
    return c;
  }
  std::vector<double> t;
  std::vector<std::vector<double>> rows;

 private:
  Probe probe_;
};

// ∫ₐᵇ f by composite Simpson with n (even) panels: an oracle independent of analytic integrals.
inline double Simpson(const std::function<double(double)>& f, double a, double b, int n = 2000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

// Times where the sampled signal crosses zero upwards, linearly interpolated.
inline std::vector<double> UpwardZeroCrossings(const std::vector<double>& t,
                                               const std::vector<double>& y) {
  std::vector<double> z;
  for (size_t i = 1; i < y.size(); ++i)
    if (y[i - 1] < 0 && y[i] >= 0)
      z.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
  return z;
}

}  // namespace mjm::test
