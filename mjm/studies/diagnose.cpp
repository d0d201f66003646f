#include "mjm/studies/diagnose.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "mjm/analysis/compare.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_reader.hpp"
#include "mjm/case/spec_value.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/case/units.hpp"
#include "mjm/core/format.hpp"
#include "mjm/core/lm_functor.hpp"
#include "mjm/forearm/surrogate.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"
#include "mjm/studies/case_variants.hpp"

namespace fs = std::filesystem;

namespace mjm::diagnose {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// White-noise level from second differences: for y = s + e with s smooth on the sampling scale,
// Var(e_{i+1} − 2e_i + e_{i−1}) = 6σ². [unit of y]
double NoiseFromSecondDifferences(const std::vector<double>& y) {
  if (y.size() < 5) return 0;
  double s = 0;
  for (size_t i = 1; i + 1 < y.size(); ++i) {
    const double d = y[i + 1] - 2 * y[i] + y[i - 1];
    s += d * d;
  }
  return std::sqrt(s / (6.0 * static_cast<double>(y.size() - 2)));
}

// Records the requested model columns at every output sample, in SI (bodies.csv's angles in
// radians), as the measured channels are read.
class SeriesSink final : public SampleSink {
 public:
  SeriesSink(const Model& model, const std::vector<std::string>& columns)
      : values(columns.size()), picker_(model, columns) {}
  void Sample(const Model& model, const Data& data) override {
    picker_.Pick(model, data, row_);
    t.push_back(data.t);
    for (size_t i = 0; i < row_.size(); ++i) values[i].push_back(row_[i] * picker_.SiFactor(i));
  }
  std::vector<double> t;
  std::vector<std::vector<double>> values;

 private:
  ChannelPicker picker_;
  std::vector<double> row_;
};

double Interpolate(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (t.empty() || x < t.front() - 1e-12 || x > t.back() + 1e-12) return kNaN;
  const auto it = std::lower_bound(t.begin(), t.end(), x);
  if (it == t.begin()) return y.front();
  if (it == t.end()) return y.back();
  const size_t i = static_cast<size_t>(it - t.begin());
  const double w = (x - t[i - 1]) / (t[i] - t[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

// y where x first reaches the value v, interpolated in the sample interval that brackets it
// (NaN when x never reaches v): the model against its driving variable.
double AtFirstCrossing(const std::vector<double>& x, const std::vector<double>& y, double v) {
  const double tol = 1e-12 * std::max(1.0, std::abs(v));  // an end reached to round-off
  for (size_t k = 1; k < x.size(); ++k) {
    const double a = x[k - 1], b = x[k];
    if (!((a - tol <= v && v <= b + tol) || (b - tol <= v && v <= a + tol))) continue;
    if (a == b) return y[k];
    return y[k - 1] + (v - a) / (b - a) * (y[k] - y[k - 1]);
  }
  return kNaN;
}

// The output columns a channel reads, each with the place in the measured file that asks for
// it: its model expression's (ModelExpression::Columns), then the abscissa's.
std::vector<std::pair<std::string, std::string>> ChannelColumns(const Channel& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& col : c.model.Columns()) out.push_back({col, c.model.place});
  if (!c.abscissa_model.empty()) out.push_back({c.abscissa_model, c.abscissa_place});
  return out;
}

// Every output column the channels read, once each; fills each channel's `raw` indices.
std::vector<std::string> RawColumns(Measured& m) {
  std::vector<std::string> cols;
  for (Channel& c : m.channels) {
    c.raw.clear();
    for (const auto& [col, at] : ChannelColumns(c)) {
      (void)at;
      auto it = std::find(cols.begin(), cols.end(), col);
      if (it == cols.end()) it = cols.insert(cols.end(), col);
      c.raw.push_back(static_cast<size_t>(it - cols.begin()));
    }
  }
  return cols;
}

// The channel's model series from the raw columns (SI, at the run's samples).
std::vector<double> ModelSeries(const Channel& c, const std::vector<std::vector<double>>& raw) {
  const size_t n = c.model.Columns().size();  // the expression's come first in c.raw
  std::vector<const std::vector<double>*> columns;
  for (size_t k = 0; k < n; ++k) columns.push_back(&raw[c.raw[k]]);
  return c.model.Evaluate(columns);
}

// The model's channels at the measured times (NaN where the run did not reach).
struct Prediction {
  std::string status, message;
  std::vector<std::vector<double>> y;  // per channel, per measured sample
};

struct Problem {
  const Measured* measured;
  std::string label, base_dir;
  std::vector<std::string> columns;
  SurfaceCache* surfaces;  // the meshes and contact surfaces every evaluation shares
};

// The model's output series: the abscissa of its samples (time, or φ* [rad] for a surrogate
// case) and the requested columns, SI.
struct Series {
  std::string status, message;
  std::vector<double> t;
  std::vector<std::vector<double>> values;
};

// Seed 000's surrogate mechanism (a `surrogate:` case) swept quasi-statically: its equilibria
// as samples over φ*, columns phi_star phi s theta psi1 psi2 gap wrist_tilt classical_tilt.
Series SurrogateSeries(const Problem& pb, const YAML::Node& root) {
  Series out;
  try {
    YAML::Emitter emit;
    emit << root;
    const SurrogateSpec S = ParseCaseString(emit.c_str(), pb.label, pb.base_dir).surrogate;
    const std::vector<forearm::SweepPoint> rows =
        forearm::Sweep(S.geometry, S.springs, S.phi_from, S.phi_to, S.phi_step, S.l0, S.gap0);
    for (const std::string& c : pb.columns) {
      std::vector<double> v;
      for (const forearm::SweepPoint& r : rows) {
        const double x = c == "phi_star"         ? r.phi_star
                         : c == "phi"            ? r.p.phi
                         : c == "s"              ? r.p.s
                         : c == "theta"          ? r.p.theta
                         : c == "psi1"           ? r.p.psi1
                         : c == "psi2"           ? r.p.psi2
                         : c == "gap"            ? r.gap
                         : c == "wrist_tilt"     ? r.tilt
                         : c == "classical_tilt" ? r.classical_tilt
                                                 : kNaN;
        if (std::isnan(x))
          throw std::runtime_error("no output channel '" + c +
                                   "' (a surrogate case's: phi_star, phi, s, theta, psi1, psi2, "
                                   "gap, wrist_tilt, classical_tilt)");
        v.push_back(x);
      }
      out.values.push_back(std::move(v));
    }
    for (const forearm::SweepPoint& r : rows) out.t.push_back(r.phi_star);
    out.status = "completed";
  } catch (const std::exception& e) {
    out.status = "refused";
    out.message = e.what();
  }
  return out;
}

// The base with edits, run (a surrogate: swept from its tree).
Series RunSeries(const Problem& pb, const studies::BaseCase& base,
                 const std::vector<studies::ValueEdit>& edits) {
  if (base.surrogate()) {
    YAML::Node root;
    if (const std::string err = base.Tree(edits, root); !err.empty()) {
      Series out;
      out.status = "refused";
      out.message = err;
      return out;
    }
    return SurrogateSeries(pb, root);
  }
  if (studies::StopRequested()) {
    Series out;
    out.status = "interrupted";
    return out;
  }
  std::unique_ptr<SeriesSink> sink;
  const studies::YamlRun run = base.Run(
      edits, pb.label,
      [&](const Model& model) -> SampleSink& {
        sink = std::make_unique<SeriesSink>(model, pb.columns);
        return *sink;
      },
      studies::StopFlag(), pb.surfaces);
  Series out;
  out.status = run.status;
  out.message = run.message;
  if (sink) {
    out.t = std::move(sink->t);
    out.values = std::move(sink->values);
  }
  return out;
}

Prediction Predict(const Problem& pb, const studies::BaseCase& base,
                   const std::vector<studies::ValueEdit>& edits) {
  Prediction p;
  const Series run = RunSeries(pb, base, edits);
  p.status = run.status;
  p.message = run.message;
  const auto& ch = pb.measured->channels;
  p.y.resize(ch.size());
  for (size_t c = 0; c < ch.size(); ++c) {
    p.y[c].assign(ch[c].t.size(), kNaN);
    if (run.status != "completed" || run.values.size() != pb.columns.size()) continue;
    const std::vector<double> y = ModelSeries(ch[c], run.values);
    if (ch[c].abscissa_model.empty()) {
      for (size_t i = 0; i < ch[c].t.size(); ++i) p.y[c][i] = Interpolate(run.t, y, ch[c].t[i]);
    } else {
      const size_t a = static_cast<size_t>(
          std::find(pb.columns.begin(), pb.columns.end(), ch[c].abscissa_model) -
          pb.columns.begin());
      for (size_t i = 0; i < ch[c].t.size(); ++i)
        p.y[c][i] = AtFirstCrossing(run.values[a], y, ch[c].t[i]);
    }
  }
  return p;
}

// A case tree as it is (parsed for this one run).
Prediction Predict(const Problem& pb, const YAML::Node& root) {
  return Predict(pb, studies::BaseCase(root, pb.base_dir), {});
}

// The baseline's peak relative angular speed of every pair of bodies, from the bodies' world
// angular velocities at the output samples; a body the model does not integrate (ground) is at
// rest. An empty function when the case is a surrogate or does not run (the diagnosis then
// reports the baseline's failure itself).
JointRate BaselineJointRates(const Problem& pb, const YAML::Node& root) {
  if (root["surrogate"]) return nullptr;
  std::unique_ptr<SeriesSink> sink;
  std::vector<std::string> names;
  const studies::YamlRun run = studies::RunVariant(
      root, pb.label, pb.base_dir,
      [&](const Model& model) -> SampleSink& {
        std::vector<std::string> columns;
        for (const Body& b : model.bodies) {
          names.push_back(b.name);
          for (const char* w : {".wx", ".wy", ".wz"}) columns.push_back(b.name + w);
        }
        sink = std::make_unique<SeriesSink>(model, columns);
        return *sink;
      },
      studies::StopFlag(), pb.surfaces);
  if (run.status != "completed" || !sink) return nullptr;
  auto omega = std::make_shared<std::map<std::string, std::vector<Eigen::Vector3d>>>();
  for (size_t b = 0; b < names.size(); ++b) {
    std::vector<Eigen::Vector3d>& w = (*omega)[names[b]];
    for (size_t i = 0; i < sink->t.size(); ++i)
      w.emplace_back(sink->values[3 * b][i], sink->values[3 * b + 1][i],
                     sink->values[3 * b + 2][i]);
  }
  const size_t n = sink->t.size();
  return [omega, n](const std::string& body1, const std::string& body2) {
    const auto w1 = omega->find(body1), w2 = omega->find(body2);
    double peak = 0;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d a = w1 == omega->end() ? Eigen::Vector3d::Zero() : w1->second[i];
      const Eigen::Vector3d b = w2 == omega->end() ? Eigen::Vector3d::Zero() : w2->second[i];
      peak = std::max(peak, (b - a).norm());
    }
    return peak;
  };
}

enum class Part { kFit, kHeldOut, kAll };

// fold ≥ 0 (point data, Measured::channel_folds): the fitted part is every channel but that
// one, the held-out part that channel; fold −1 there means all the data.
bool InPart(const Measured& m, size_t channel, size_t i, Part part, int fold) {
  const Channel& c = m.channels[channel];
  if (part == Part::kAll) return true;
  if (m.channel_folds) {
    if (fold < 0) return true;
    return (static_cast<int>(channel) == fold) == (part == Part::kHeldOut);
  }
  const int block = std::min(c.split_blocks - 1,
                             static_cast<int>(c.split_blocks * (c.t[i] - c.t0) / (c.t1 - c.t0)));
  const bool fitted = block % 2 == 0;
  return part == Part::kFit ? fitted : !fitted;
}

// Normalised residuals (model − measured)/sd over a part; a failed run gives a large constant so
// that the fit steps back.
Eigen::VectorXd Residuals(const Measured& m, const Prediction& p, Part part, int fold = -1) {
  std::vector<double> r;
  for (size_t c = 0; c < m.channels.size(); ++c) {
    const Channel& ch = m.channels[c];
    for (size_t i = 0; i < ch.t.size(); ++i) {
      if (!InPart(m, c, i, part, fold)) continue;
      const double v = (p.y[c][i] - ch.y[i]) / ch.sd[i];
      r.push_back(std::isfinite(v) ? v : 1e3);
    }
  }
  return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

double Rms(const Eigen::VectorXd& r) {
  return r.size() ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0;
}

// AICc for Gaussian residuals of known scale... with the scale unknown: N ln(RSS/N) + 2k +
// 2k(k+1)/(N−k−1) (Hurvich & Tsai 1989).
double Aicc(double rss, int n, int k) {
  const double nn = n;
  if (n - k - 1 <= 0) return kNaN;  // undefined: as many parameters as data
  return nn * std::log(std::max(rss, 1e-300) / nn) + 2.0 * k + 2.0 * k * (k + 1) / (nn - k - 1);
}

// Significant disagreement: RMS² of the normalised residual beyond the 5σ spread of a χ²/N of
// pure noise, 1 + 5 √(2/N).
bool Significant(const Eigen::VectorXd& r) {
  if (r.size() == 0) return false;
  const double n = static_cast<double>(r.size());
  return r.squaredNorm() / n > 1 + 5 * std::sqrt(2 / n);
}

// Where and how a channel disagrees (step 2).
nlohmann::json Locate(const Channel& ch, const std::vector<double>& model) {
  nlohmann::json j;
  const size_t n = ch.t.size();
  std::vector<double> r(n);
  double mean = 0, pos = 0, ss = 0;
  for (size_t i = 0; i < n; ++i) {
    r[i] = (model[i] - ch.y[i]) / ch.sd[i];
    if (!std::isfinite(r[i])) r[i] = 0;
    mean += r[i];
    pos += r[i] > 0;
    ss += r[i] * r[i];
  }
  mean /= std::max<size_t>(n, 1);
  const double rms = std::sqrt(ss / std::max<size_t>(n, 1));
  j["channel"] = ch.name;
  j["rms_over_noise"] = rms;
  j["noise"] = ch.sd.empty() ? 0.0 : ch.sd[0];
  j["noise_estimated"] = ch.sd_estimated;
  // windows: runs of at least 5 samples beyond 3 noise levels
  nlohmann::json windows = nlohmann::json::array();
  for (size_t i = 0; i < n;) {
    if (std::abs(r[i]) <= 3) {
      ++i;
      continue;
    }
    size_t k = i;
    double peak = 0;
    while (k < n && std::abs(r[k]) > 3) peak = std::max(peak, std::abs(r[k])), ++k;
    if (k - i >= 5) windows.push_back({{"from", ch.t[i]}, {"to", ch.t[k - 1]}, {"peak", peak}});
    i = k;
  }
  j["windows"] = windows;
  // structure: bias, scaling (residual against the measured signal), lag (best shift of the
  // model against the measurement), growth with amplitude and with rate, one-sidedness
  double ym = 0;
  for (double v : ch.y) ym += v;
  ym /= std::max<size_t>(n, 1);
  double syy = 0, sry = 0, sa = 0, sra = 0, saa = 0, sv = 0, srv = 0, svv = 0, srr = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dy = ch.y[i] - ym, a = std::abs(dy);
    const double rate = i + 1 < n ? (ch.y[i + 1] - ch.y[i]) / (ch.t[i + 1] - ch.t[i]) : 0;
    syy += dy * dy, sry += r[i] * dy;
    sa += a, sra += std::abs(r[i]) * a, saa += a * a;
    sv += rate, srv += r[i] * rate, svv += rate * rate;
    srr += r[i] * r[i];
  }
  auto corr = [&](double sxy, double sxx, double sx, double sy) {
    const double nn = static_cast<double>(n);
    const double cov = sxy - sx * sy / nn, vx = sxx - sx * sx / nn, vy = srr - sy * sy / nn;
    return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : 0.0;
  };
  double sr = 0, sabs = 0;
  for (double v : r) sr += v, sabs += std::abs(v);
  j["structure"] = {{"bias_over_noise", mean},
                    {"scaling", syy > 0 ? sry / syy * (ch.sd.empty() ? 1 : ch.sd[0]) : 0.0},
                    {"grows_with_amplitude", corr(sra, saa, sa, sabs)},
                    {"follows_rate", corr(srv, svv, sv, sr)},
                    {"fraction_positive", n ? pos / n : 0.0}};
  // lag: the shift of the model (in samples, ±10 % of the window) that best matches
  const int max_lag = static_cast<int>(n / 10);
  int best_lag = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int L = -max_lag; L <= max_lag; ++L) {
    double s = 0;
    int cnt = 0;
    for (size_t i = 0; i < n; ++i) {
      const long k = static_cast<long>(i) + L;
      if (k < 0 || k >= static_cast<long>(n) || !std::isfinite(model[k])) continue;
      const double d = model[k] - ch.y[i];
      s += d * d, ++cnt;
    }
    if (cnt > 0 && s / cnt < best) best = s / cnt, best_lag = L;
  }
  const double dt = n > 1 ? (ch.t.back() - ch.t.front()) / static_cast<double>(n - 1) : 0.0;
  j["abscissa"] = ch.abscissa_model.empty() ? "t" : ch.abscissa_model;
  j["structure"]["lag"] = best_lag * dt;  // [s], or the driving variable's SI unit
  // periodicity: the first maximum of the residual's autocorrelation (mean removed) after its
  // first zero crossing; periodic when it exceeds 0.5
  std::vector<double> c(n / 2 + 1, 0.0);
  double c0 = 0;
  for (size_t i = 0; i < n; ++i) c0 += (r[i] - mean) * (r[i] - mean);
  for (size_t L = 1; L < c.size() && c0 > 0; ++L) {
    double acc = 0;
    for (size_t i = 0; i + L < n; ++i) acc += (r[i] - mean) * (r[i + L] - mean);
    c[L] = acc / c0 * static_cast<double>(n) / static_cast<double>(n - L);  // unbiased
  }
  size_t L = 1;
  while (L < c.size() && c[L] > 0) ++L;  // past the first zero crossing
  size_t peak = 0;
  for (; L + 1 < c.size(); ++L)
    if (c[L] > c[L - 1] && c[L] >= c[L + 1]) {
      peak = L;
      break;
    }
  const bool periodic = peak > 0 && c[peak] > 0.5;
  j["structure"]["periodic"] = periodic;
  j["structure"]["period"] = periodic ? nlohmann::json(peak * dt) : nlohmann::json(nullptr);
  j["structure"]["autocorrelation_at_period"] = peak > 0 ? c[peak] : 0.0;
  return j;
}

// θ in (lo, hi) from an unbounded u: lo + (hi − lo)(1 + tanh u)/2.
double ToTheta(const ParameterSpec& p, double u) {
  return p.lo + (p.hi - p.lo) * 0.5 * (1 + std::tanh(u));
}
double ToU(const ParameterSpec& p, double theta) {
  const double x = std::clamp(2 * (theta - p.lo) / (p.hi - p.lo) - 1, -0.999, 0.999);
  return std::atanh(x);
}

struct Fit {
  const Effect* effect = nullptr;
  std::vector<double> theta, sigma;  // fitted values, 1σ uncertainty
  std::vector<std::vector<double>> correlation;
  double rss_fit = 0, aicc = 0, heldout_rms = 0, all_rms = 0;
  int n_fit = 0, evaluations = 0;
  bool at_bound = false, identifiable = true, ok = false;
  std::vector<bool> free;  // per parameter: at a free_below bound
  std::string message;
};

// LM on the unbounded parameters; residuals of the chosen part; forward-difference Jacobian
// (a step of 1e-4 in u: the simulations are smooth in their parameters, and a step far above
// an adaptive integrator's tolerance keeps the difference quotient clean).
struct FitFunctor : DynamicSizeLmFunctor {
  const Problem* pb;
  const studies::BaseCase* base;  // the case with the effect's structure, parsed once
  const Effect* effect;
  Part part;
  int fold;
  int n_values;
  mutable int evaluations = 0;  // simulations run (repeats of a point are not rerun)
  // The last few points and their residuals: Eigen's LM evaluates f at a point and then asks
  // for the Jacobian there, whose forward difference needs f at the same point again, and the
  // final covariance asks for both once more. The simulation is deterministic, so a repeat is
  // the same vector bit for bit.
  mutable std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> recent;
  int inputs() const { return static_cast<int>(effect->parameters.size()); }
  int values() const { return n_values; }
  Eigen::VectorXd Eval(const Eigen::VectorXd& u) const {
    for (const auto& [u_seen, f_seen] : recent)
      if (u_seen.size() == u.size() && u_seen == u) return f_seen;
    ++evaluations;
    std::vector<double> th(u.size());
    for (Eigen::Index i = 0; i < u.size(); ++i) th[i] = ToTheta(effect->parameters[i], u[i]);
    // a refused variant (a value out of its range, a path the case lacks) predicts NaN: 1e3 each
    Eigen::VectorXd f =
        Residuals(*pb->measured, Predict(*pb, *base, effect->values(th)), part, fold);
    if (recent.size() == 4) recent.erase(recent.begin());
    recent.emplace_back(u, f);
    return f;
  }
  int operator()(const Eigen::VectorXd& u, Eigen::VectorXd& f) const {
    f = Eval(u);
    return 0;
  }
  int df(const Eigen::VectorXd& u, Eigen::MatrixXd& J) const {
    const Eigen::VectorXd f0 = Eval(u);
    J.resize(n_values, u.size());
    for (Eigen::Index k = 0; k < u.size(); ++k) {
      Eigen::VectorXd v = u;
      const double h = 1e-4 * std::max(1.0, std::abs(u[k]));
      v[k] += h;
      J.col(k) = (Eval(v) - f0) / h;
    }
    return 0;
  }
};

Fit FitEffect(const Problem& pb, const YAML::Node& base, const Effect& e, Part part,
              const std::vector<double>* start, int fold = -1) {
  Fit out;
  out.effect = &e;
  // a structure that cannot be written leaves its values' paths out of the tree: every
  // evaluation is then refused (residuals of 1e3)
  YAML::Node tree = YAML::Clone(base);
  if (e.structure) e.structure(tree);
  const studies::BaseCase with_effect(tree, pb.base_dir);
  int n_fit = 0;
  for (size_t c = 0; c < pb.measured->channels.size(); ++c)
    for (size_t i = 0; i < pb.measured->channels[c].t.size(); ++i)
      n_fit += InPart(*pb.measured, c, i, part, fold) ? 1 : 0;
  FitFunctor f{{}, &pb, &with_effect, &e, part, fold, n_fit, 0, {}};
  const int k = f.inputs();
  Eigen::VectorXd u(k);
  for (int i = 0; i < k; ++i)
    u[i] = ToU(e.parameters[i], start ? (*start)[i] : e.parameters[i].initial);
  // a scan of the first parameter, the others at their start: the fit starts from the best
  if (e.parameters[0].scan > 0) {
    const ParameterSpec& p = e.parameters[0];
    double best = f.Eval(u).squaredNorm();
    for (int i = 0; i < p.scan; ++i) {
      Eigen::VectorXd v = u;
      v[0] = ToU(p, p.lo + (p.hi - p.lo) * (i + 0.5) / p.scan);
      const double ss = f.Eval(v).squaredNorm();
      if (ss < best) best = ss, u = v;
    }
  }
  Eigen::LevenbergMarquardt<FitFunctor> lm(f);
  lm.parameters.maxfev = 60;  // Jacobian evaluations: k simulations each besides the point
  lm.parameters.xtol = 1e-8;
  // done when a step reduces the sum of squares by less than this, relative: AICc (n ln RSS)
  // then moves by n·1e-6, under 0.01 for n ≤ 10⁴ samples, three decades below the selection's
  // threshold of 10 (1e-10 before: in the NBDL head-mass fit the extra steps moved ‖r‖ by
  // 3e-7, relative, and took 11 of its 23 simulations)
  lm.parameters.ftol = 1e-6;
  // A parameter within 1 % of the range of a bound it may not sit on (the verdict's margin,
  // below) for two iterations in a row ends the fit: the candidate is rejected on that bound
  // whatever the others do, and there, where the bounded transform flattens the residual, LM
  // spends its evaluations on steps that change nothing.
  auto on_bound = [&](const Eigen::VectorXd& x) {
    for (int i = 0; i < k; ++i) {
      const ParameterSpec& p = e.parameters[i];
      const double th = ToTheta(p, x[i]), margin = 0.01 * (p.hi - p.lo);
      if (th > p.hi - margin || (th < p.lo + margin && !p.free_below)) return true;
    }
    return false;
  };
  if (lm.minimizeInit(u) != Eigen::LevenbergMarquardtSpace::ImproperInputParameters) {
    int at_bound_iterations = 0;
    while (lm.minimizeOneStep(u) == Eigen::LevenbergMarquardtSpace::Running) {
      at_bound_iterations = on_bound(u) ? at_bound_iterations + 1 : 0;
      if (at_bound_iterations == 2) break;
    }
  }
  out.evaluations = f.evaluations;
  for (int i = 0; i < k; ++i) out.theta.push_back(ToTheta(e.parameters[i], u[i]));
  const Eigen::VectorXd r = f.Eval(u);
  out.n_fit = n_fit;
  out.rss_fit = r.squaredNorm();
  out.aicc = Aicc(out.rss_fit, n_fit, k);
  // uncertainty: s² (J_θᵀ J_θ)⁻¹ with J_θ = J_u du/dθ
  Eigen::MatrixXd J;
  f.df(u, J);
  out.free.assign(k, false);
  std::vector<int> kept;  // the parameters the covariance is about (not free)
  for (int i = 0; i < k; ++i) {
    const ParameterSpec& p = e.parameters[i];
    const double dtheta_du = (p.hi - p.lo) * 0.5 * (1 - std::tanh(u[i]) * std::tanh(u[i]));
    J.col(i) /= dtheta_du;
    const double margin = 0.01 * (p.hi - p.lo);
    if (p.free_below && out.theta[i] < p.lo + margin)
      out.free[i] = true;  // the element no longer matters: no uncertainty to speak of
    else if (out.theta[i] < p.lo + margin || out.theta[i] > p.hi - margin)
      out.at_bound = true;
    if (!out.free[i]) kept.push_back(i);
  }
  const int kk = static_cast<int>(kept.size());
  Eigen::MatrixXd Jk(J.rows(), kk);
  for (int c = 0; c < kk; ++c) Jk.col(c) = J.col(kept[c]);
  const Eigen::MatrixXd JtJ = Jk.transpose() * Jk;
  const double s2 = n_fit > k ? out.rss_fit / (n_fit - k) : 0;
  out.correlation.assign(k, std::vector<double>(k, kNaN));
  out.sigma.assign(k, kNaN);
  Eigen::FullPivLU<Eigen::MatrixXd> lu;
  if (kk > 0) lu.compute(JtJ);
  if (kk == 0) {
    // every parameter free: nothing to be identified beyond "free"
  } else if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = s2 * lu.inverse();
    for (int a = 0; a < kk; ++a) out.sigma[kept[a]] = std::sqrt(std::max(0.0, cov(a, a)));
    for (int a = 0; a < kk; ++a)
      for (int b = 0; b < kk; ++b) {
        const double c = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
        out.correlation[kept[a]][kept[b]] = c;
        if (a != b && !(std::abs(c) < 0.99)) out.identifiable = false;
      }
  } else {
    out.identifiable = false;
  }
  out.ok = std::isfinite(out.rss_fit) && out.rss_fit < 1e3 * 1e3 * n_fit * 0.5;
  return out;
}

std::string Q(double v, const std::string& unit) {
  return studies::WithUnit(v, unit);
}

// A candidate of the family "viscous damping in a tissue group" for the tissues of type `group`:
// its id and meaning ("the GROUP" + what), its parameters still to come.
Effect GroupDamping(const std::string& group, const std::string& what) {
  Effect e;
  e.id = "damping:" + group;
  e.family = "viscous damping in a tissue group";
  e.meaning = "the " + group + what;
  return e;
}

// The case's numbers as its reader read them (SI, units checked), by dotted path; NaN where
// the spec does not hold one typed, or the case does not parse (the baseline then says why).
class CaseNumbers {
 public:
  CaseNumbers(const YAML::Node& root, const std::string& base_dir) {
    try {
      YAML::Emitter emit;
      emit << root;
      spec_ = ParseCaseString(emit.c_str(), "the case", base_dir);
    } catch (const std::exception&) {
    }
  }
  double operator()(const std::string& path) {
    const SpecValue v = FindSpecValue(spec_, path);
    return v ? *v.value : kNaN;
  }
  const CaseSpec& spec() const { return spec_; }

 private:
  CaseSpec spec_;
};

// The effects added so far followed by a candidate, as one effect with their parameters
// concatenated; applied in that order.
Effect Combine(const std::vector<const Effect*>& added, const Effect& candidate) {
  Effect c = candidate;
  std::vector<const Effect*> all = added;
  all.push_back(&candidate);
  c.parameters.clear();
  for (const Effect* e : all)
    for (const auto& p : e->parameters) c.parameters.push_back(p);
  c.structure = [all](YAML::Node root) {
    for (const Effect* e : all)
      if (e->structure)
        if (std::string err = e->structure(root); !err.empty()) return err;
    return std::string();
  };
  c.values = [all](const std::vector<double>& th) {
    std::vector<studies::ValueEdit> edits;
    size_t at = 0;
    for (const Effect* e : all) {
      const size_t n = e->parameters.size();
      for (studies::ValueEdit& v :
           e->values(std::vector<double>(th.begin() + at, th.begin() + at + n)))
        edits.push_back(std::move(v));
      at += n;
    }
    return edits;
  };
  return c;
}

}  // namespace

Effect GroupedEffect(const std::string& id, const std::vector<Effect>& candidates) {
  const size_t colon = id.find(':');
  if (colon == std::string::npos || id.find('+') < colon)
    throw std::invalid_argument("'" + id + "': a group is FAMILY:A+B.SUFFIX");
  std::vector<std::string> targets;
  std::string cur;
  for (char c : id.substr(colon + 1) + "+") {
    if (c != '+') {
      cur += c;
      continue;
    }
    if (cur.empty()) throw std::invalid_argument("'" + id + "': an empty target");
    targets.push_back(cur);
    cur.clear();
  }
  const size_t dot = targets.back().rfind('.');
  const std::string suffix = dot == std::string::npos ? "" : targets.back().substr(dot);
  std::vector<const Effect*> members;
  for (std::string t : targets) {
    if (t.find('.') == std::string::npos) t += suffix;
    const std::string member = id.substr(0, colon + 1) + t;
    const Effect* m = nullptr;
    for (const Effect& e : candidates)
      if (e.id == member) m = &e;
    if (!m) throw std::invalid_argument("'" + id + "': '" + member + "' is not a candidate here");
    if (!members.empty()) {
      const auto& p0 = members[0]->parameters;
      bool same = m->parameters.size() == p0.size();
      for (size_t k = 0; same && k < p0.size(); ++k)
        same = m->parameters[k].name == p0[k].name && m->parameters[k].lo == p0[k].lo &&
               m->parameters[k].hi == p0[k].hi;
      if (!same)
        throw std::invalid_argument("'" + id + "': '" + member + "' and '" + members[0]->id +
                                    "' do not have the same parameters");
    }
    members.push_back(m);
  }
  Effect g;
  g.id = id;
  g.family = members[0]->family;
  std::string names;
  for (size_t i = 0; i < targets.size(); ++i)
    names += (i ? i + 1 == targets.size() ? " and " : ", " : "") + targets[i];
  g.meaning = "the same effect, one set of values, at " + names + ": " + members[0]->meaning;
  g.parameters = members[0]->parameters;
  // copies: the group outlives the candidate list it was made from
  std::vector<Effect> ms;
  for (const Effect* m : members) ms.push_back(*m);
  g.structure = [ms](YAML::Node root) {
    for (const Effect& m : ms)
      if (m.structure)
        if (std::string err = m.structure(root); !err.empty()) return err;
    return std::string();
  };
  g.values = [ms](const std::vector<double>& theta) {
    std::vector<studies::ValueEdit> all;
    for (const Effect& m : ms)
      for (studies::ValueEdit& v : m.values(theta)) all.push_back(std::move(v));
    return all;
  };
  return g;
}

std::string Apply(const Effect& e, YAML::Node root, const std::vector<double>& theta) {
  if (e.structure)
    if (std::string err = e.structure(root); !err.empty()) return err;
  for (const studies::ValueEdit& v : e.values(theta))
    if (std::string err = studies::SetPath(root, v.path, v.value); !err.empty()) return err;
  return "";
}

namespace {

// Parameters [from, to) of a fit with their uncertainties.
nlohmann::json ParamsJson(const Fit& f, size_t from, size_t to) {
  nlohmann::json a = nlohmann::json::array();
  for (size_t k = from; k < to; ++k)
    a.push_back({{"name", f.effect->parameters[k].name},
                 {"value", f.theta[k]},
                 {"sigma", std::isfinite(f.sigma[k]) ? nlohmann::json(f.sigma[k]) : nullptr},
                 {"unit", f.effect->parameters[k].unit},
                 {"free", k < f.free.size() && f.free[k]}});
  return a;
}

// An effect that sets one value of the case, at path, to its parameter (with its unit).
Effect OneValue(std::string id, std::string family, std::string meaning, ParameterSpec p,
                std::string path) {
  Effect e;
  e.id = std::move(id);
  e.family = std::move(family);
  e.meaning = std::move(meaning);
  e.parameters.push_back(p);
  e.values = [path, unit = p.unit](const std::vector<double>& th) {
    return std::vector<studies::ValueEdit>{{path, Q(th[0], unit)}};
  };
  return e;
}

// An effect that adds one element, made by `make` with its fitted key at a start value, to a
// list of the case ("tissues", "contacts"), and fits that key as 10^θ₀ in unit.
void AddsElement(Effect& e, const std::string& list, const std::string& name,
                 const std::string& key, const std::string& unit,
                 std::function<YAML::Node()> make) {
  e.structure = [list, make](YAML::Node r) {
    r[list].push_back(make());
    return std::string();
  };
  e.values = [path = list + "." + name + "." + key, unit](const std::vector<double>& th) {
    return std::vector<studies::ValueEdit>{{path, Q(std::pow(10.0, th[0]), unit)}};
  };
}

// [{path, unit, min, max, initial}] → the effect's parameters and its values
void ReadParameters(const SpecReader& r, const YAML::Node& ps, Effect& ef) {
  for (const YAML::Node& p : ps) {
    r.Keys(p, {"path", "unit", "min", "max", "initial"});
    ParameterSpec q;
    q.name = r.Str(p, "path");
    q.unit = p["unit"] ? p["unit"].as<std::string>() : "";
    if (!p["min"] || !p["max"]) r.Fail(p, "a parameter needs 'min' and 'max'");
    q.lo = p["min"].as<double>();
    q.hi = p["max"].as<double>();
    if (!(q.hi > q.lo)) r.Fail(p, "'max' must be greater than 'min'");
    q.initial = p["initial"] ? p["initial"].as<double>() : 0.5 * (q.lo + q.hi);
    ef.parameters.push_back(q);
  }
  const auto params = ef.parameters;
  ef.values = [params](const std::vector<double>& th) {
    std::vector<studies::ValueEdit> edits;
    for (size_t i = 0; i < params.size(); ++i)
      edits.push_back({params[i].name, Q(th[i], params[i].unit)});
    return edits;
  };
}

}  // namespace

// `effects:` of a measured file or `diagnose_effects:` of a case: [{name, meaning, parameters}].
std::vector<Effect> ReadUserEffects(const std::string& file, const YAML::Node& es,
                                    const std::string& key) {
  const SpecReader r(file);
  if (!es.IsSequence()) r.Fail(es, "'" + key + "' is a list of {name, meaning, parameters}");
  std::vector<Effect> out;
  for (const YAML::Node& e : es) {
    r.Keys(e, {"name", "meaning", "parameters"});
    Effect ef;
    ef.id = "user:" + r.Str(e, "name");
    ef.family = "user effect '" + r.Str(e, "name") + "'";
    ef.meaning = e["meaning"] ? e["meaning"].as<std::string>() : "";
    const YAML::Node ps = e["parameters"];
    if (!ps || !ps.IsSequence() || ps.size() == 0)
      r.Fail(e, "an effect needs 'parameters: [{path, unit, min, max, initial}]'");
    ReadParameters(r, ps, ef);
    out.push_back(std::move(ef));
  }
  return out;
}

Measured ReadMeasured(const std::string& path) {
  SpecReader r(path);
  const YAML::Node root = LoadSpecFile(path, "the file");
  if (!root.IsMap() || !root["channels"] || !root["channels"].IsSequence())
    r.Fail(root, "expected 'channels:' with a list of measured channels");
  r.Keys(root, {"description", "source", "channels", "effects", "split_blocks", "refit"});
  Measured m;
  m.file = path;
  int blocks = 2;
  if (const YAML::Node b = root["split_blocks"]) {
    const double v = r.Quantity(b, "split_blocks", dim::kNone);
    if (!(v >= 2 && v <= 100 && v == std::floor(v)))
      r.Fail(b, "'split_blocks' is a whole number from 2 to 100");
    blocks = static_cast<int>(v);
  }
  for (const YAML::Node& c : root["channels"]) {
    if (!c.IsMap()) r.Fail(c, "a channel is a map");
    r.Keys(c, {"name", "file", "time_column", "time_unit", "abscissa", "value_column", "unit", "sd",
               "sd_column", "lower_column", "upper_column", "corridor_margin", "model", "window"});
    Channel ch;
    ch.name = r.Str(c, "name");
    if (!c["model"]) r.Fail(c, "missing 'model'");
    ch.model = ReadModelExpression(r, c["model"]);
    const std::string file = r.DataFile(c, "file");
    CsvTable table;
    try {
      table = ReadCsv(file, r.Str(c, "file"));
    } catch (const std::exception& e) {
      r.Fail(c["file"], e.what());
    }
    std::string tc = c["time_column"] ? c["time_column"].as<std::string>() : "t";
    double tu = r.Unit(c, "time_unit", 1.0, dim::kTime);
    // a driving variable as the abscissa: {column, unit, model}
    if (const YAML::Node a = c["abscissa"]) {
      if (!a.IsMap() || !a["column"] || !a["model"])
        r.Fail(a, "'abscissa' is {column: C, unit: U, model: MODEL_COLUMN}");
      if (c["time_column"] || c["time_unit"])
        r.Fail(a, "give 'abscissa' or 'time_column'/'time_unit', not both");
      r.Keys(a, {"column", "unit", "model"});
      tc = r.Str(a, "column");
      ch.abscissa_model = r.Str(a, "model");
      ch.abscissa_place = r.Place(a["model"]);
      tu = r.AnyUnit(a, "unit", 1.0);
      ch.abscissa_unit = a["unit"] ? a["unit"].as<std::string>() : "SI";
      ch.abscissa_scale = tu;
    }
    const auto* tcol = table.Find(tc);
    if (!tcol) r.Fail(c, "'" + file + "' has no column '" + tc + "' (" + table.NameList() + ")");
    auto column = [&](const char* key) {
      const std::string name = r.Str(c, key);
      const std::vector<double>* v = table.Find(name);
      if (!v)
        r.Fail(c[key], "'" + file + "' has no column '" + name + "' (" + table.NameList() + ")");
      return v;
    };
    // a corridor given by its bounds: its mid-line, and its half-width as one SD
    const bool bounds = c["lower_column"] || c["upper_column"];
    if (bounds && !(c["lower_column"] && c["upper_column"]))
      r.Fail(c, "a corridor needs both 'lower_column' and 'upper_column'");
    if (bounds && (c["value_column"] || c["sd"] || c["sd_column"]))
      r.Fail(c,
             "a corridor's bounds give its value (mid-line) and its sd (half-width): not "
             "'value_column', 'sd' or 'sd_column' too");
    std::vector<double> mid, half;
    const std::vector<double>* vcol = nullptr;
    const std::vector<double>* sdcol = nullptr;
    if (bounds) {
      const std::vector<double>& lo = *column("lower_column");
      const std::vector<double>& hi = *column("upper_column");
      for (size_t i = 0; i < lo.size(); ++i) {
        mid.push_back(0.5 * (lo[i] + hi[i]));
        half.push_back(0.5 * (hi[i] - lo[i]));
      }
      vcol = &mid;
      sdcol = &half;
    } else {
      vcol = column("value_column");
    }
    const double vu = r.AnyUnit(c, "unit", 1.0);
    if (c["sd_column"]) sdcol = column("sd_column");
    double t0 = -1e300, t1 = 1e300;
    if (c["window"]) {
      if (!c["window"].IsSequence() || c["window"].size() != 2)
        r.Fail(c["window"], "'window' is [begin, end] in the abscissa's units (time by default)");
      t0 = r.AnyQuantity(c["window"][0], "window");
      t1 = r.AnyQuantity(c["window"][1], "window");
      if (!(t1 > t0)) r.Fail(c["window"], "'window' must end after it begins");
    }
    for (size_t i = 0; i < tcol->size(); ++i) {
      const double t = (*tcol)[i] * tu;
      if (t < t0 || t > t1) continue;
      ch.t.push_back(t);
      ch.y.push_back((*vcol)[i] * vu);
      if (sdcol) ch.sd.push_back((*sdcol)[i] * vu);
    }
    if (ch.t.empty()) r.Fail(c, "no samples in the window");
    // a corridor widened by margin · max|mid| on either side (as `mjm compare`'s bounds): for a
    // range of few specimens, whose bounds meet where their curves cross
    if (const YAML::Node g = c["corridor_margin"]) {
      if (!bounds) r.Fail(g, "'corridor_margin' widens a corridor: it needs its bounds");
      const double margin = r.Quantity(g, "corridor_margin", dim::kNone);
      if (!(margin >= 0)) r.Fail(g, "'corridor_margin' must be >= 0");
      double peak = 0;
      for (double v : ch.y) peak = std::max(peak, std::abs(v));
      for (double& sd : ch.sd) sd += margin * peak;
    }
    if (ch.t.size() < 10 && !c["sd"] && !sdcol)
      r.Fail(c,
             "fewer than 10 samples in the window: point data needs its uncertainty ('sd' or "
             "'sd_column'; the noise cannot be estimated from so few)");
    if (ch.t.size() < 10) m.channel_folds = true;
    for (size_t i = 1; i < ch.t.size(); ++i)
      if (!(ch.t[i] > ch.t[i - 1]))
        r.Fail(c, ch.abscissa_model.empty() ? "the time column must increase"
                                            : "the abscissa column must increase");
    ch.t0 = ch.t.front();
    ch.t1 = ch.t.back();
    ch.split_blocks = blocks;
    if (c["sd"]) {
      const double sd = r.AnyQuantity(c["sd"], "sd");
      ch.sd.assign(ch.t.size(), sd);
    } else if (!sdcol) {
      ch.sd.assign(ch.t.size(), NoiseFromSecondDifferences(ch.y));
      ch.sd_estimated = true;
    }
    for (size_t i = 0; i < ch.sd.size(); ++i)
      if (!(ch.sd[i] > 0))
        r.Fail(c, bounds ? "the corridor has no width at " + FormatNumber(ch.t[i]) +
                               " (abscissa, SI): its half-width is the uncertainty; start the "
                               "window where the bounds part"
                         : "the measurement uncertainty must be positive (give 'sd' or "
                           "'sd_column': the estimate from the data is zero)");
    m.channels.push_back(std::move(ch));
  }
  if (m.channels.empty()) r.Fail(root["channels"], "no channels");
  m.columns = RawColumns(m);
  if (m.channel_folds && m.channels.size() < 2)
    r.Fail(root["channels"],
           "point data (a channel of fewer than 10 samples) needs at least two channels: each is "
           "held out in turn while the others are fitted");
  if (const YAML::Node es = root["effects"]) m.user_effects = ReadUserEffects(path, es, "effects");
  if (const YAML::Node rf = root["refit"]) {
    if (!rf.IsSequence() || rf.size() == 0)
      r.Fail(rf, "'refit' is a list of the baseline's parameters {path, unit, min, max, initial}");
    m.refit.id = "refit";
    m.refit.family = "the baseline's own free parameters";
    m.refit.meaning = "refitted with every candidate";
    ReadParameters(r, rf, m.refit);
  }
  return m;
}

std::vector<Effect> Candidates(const YAML::Node& root, const std::string& base_dir,
                               const std::vector<Effect>& user, const JointRate& joint_rate) {
  std::vector<Effect> out;
  CaseNumbers number(root, base_dir);
  if (const YAML::Node S = root["surrogate"]) {
    // seed 000's mechanism: its two humero-ulnar springs are the joint's compliant degrees of
    // freedom; each may be missing (held rigid by a stiff value): fitted as log10 of the
    // stiffness from the case's value down seven decades (only c_ϑ/c_s shapes the path)
    const struct {
      const char *key, *axis, *unit, *what;
    } springs[] = {{"c_theta", "sway", "N*m",
                    "sways (rotates about the axis normal to the "
                    "ulna and the elbow's flexion axis)"},
                   {"c_s", "axial", "N/m", "slides along the ulna's axis"}};
    for (const auto& k : springs) {
      const forearm::Springs& sp = number.spec().surrogate.springs;
      const double v = std::string(k.key) == "c_theta" ? sp.c_theta : sp.c_s;
      if (!(v > 0)) continue;
      Effect e;
      e.id = std::string("dof:humero_ulnar.") + k.axis;
      e.family = "missing compliant degree of freedom at a joint";
      e.meaning = std::string("the ulna ") + k.what + " at the humero-ulnar joint against a " +
                  "spring of 10^log10_stiffness " + k.unit + ", more than the model lets it";
      const double top = std::log10(v);
      ParameterSpec p{"log10_stiffness", "", top - 7, top, top - 1, false};
      p.scan = 15;  // the path is flat in c_ϑ/c_s far from its working range
      e.parameters.push_back(p);
      const std::string key = k.key, unit = k.unit;
      e.values = [key, unit](const std::vector<double>& th) {
        return std::vector<studies::ValueEdit>{
            {"surrogate." + key, Q(std::pow(10.0, th[0]), unit)}};
      };
      out.push_back(e);
    }
    for (const Effect& e : user) out.push_back(e);
    return out;
  }
  const YAML::Node tissues = root["tissues"];
  const YAML::Node bodies = root["bodies"];
  // the heaviest free body, for damping bounds
  double m_max = 0;
  if (bodies && bodies.IsSequence())
    for (const YAML::Node& b : bodies) {
      const std::string type = b["type"] ? b["type"].as<std::string>() : "free";
      if (type == "free" && b["mass"] && b["name"])
        m_max = std::max(m_max, number("bodies." + b["name"].as<std::string>() + ".mass"));
    }
  if (tissues && tissues.IsSequence()) {
    // 1. viscous damping in a tissue group (all elements of a type share one coefficient)
    for (const char* group : {"spring_dashpot", "ligament"}) {
      std::vector<std::string> names;
      double k_max = 0, c_now = 0;
      for (const YAML::Node& t : tissues) {
        if (!t["type"] || t["type"].as<std::string>() != group || !t["name"]) continue;
        names.push_back(t["name"].as<std::string>());
        const std::string at = "tissues." + names.back() + ".";
        if (t["stiffness"]) k_max = std::max(k_max, number(at + "stiffness"));
        if (t["law"] && t["law"]["stiffness"])
          k_max = std::max(k_max, number(at + "law.stiffness"));
        if (t["damping"]) c_now = std::max(c_now, number(at + "damping"));
      }
      if (names.empty()) continue;
      Effect e = GroupDamping(group,
                              " elements dissipate energy in proportion to their lengthening rate "
                              "(Kelvin-Voigt), which the model leaves out or underestimates");
      // up to four times critical for the stiffest element on the heaviest body
      const double c_max =
          std::isfinite(k_max) && k_max > 0 && m_max > 0 ? 4 * std::sqrt(k_max * m_max) : 1e3;
      e.parameters.push_back(
          {"damping", "N*s/m", 0.0, std::max(c_max, 2 * c_now), std::max(c_now, 0.01 * c_max)});
      // an element without damping gets the key (at zero) in the structure
      e.structure = [names](YAML::Node r) {
        for (const std::string& n : names) {
          YAML::Node t = studies::FindPath(r, "tissues." + n);
          if (!t.IsDefined()) return "no tissue '" + n + "'";
          if (!t["damping"]) t["damping"] = "0 N*s/m";
        }
        return std::string();
      };
      e.values = [names](const std::vector<double>& th) {
        std::vector<studies::ValueEdit> edits;
        for (const std::string& n : names)
          edits.push_back({"tissues." + n + ".damping", Q(th[0], "N*s/m")});
        return edits;
      };
      out.push_back(e);
    }
    // 1b. the bushings' damping (a disc's, a joint capsule's): their six coefficients, translations
    // [N s/m] and rotations [N m s/rad], scaled by one factor for all bushings of a type, since
    // the two kinds of coefficient have no common unit; bushings without damping are left out
    for (const char* group : {"bushing", "nonlinear_bushing"}) {
      struct Coefficient {
        std::string path;
        double value;  // SI
        const char* unit;
      };
      std::vector<Coefficient> cs;
      for (const YAML::Node& t : tissues) {
        if (!t["type"] || t["type"].as<std::string>() != group || !t["name"]) continue;
        const YAML::Node d = t["damping"];
        if (!d || !d.IsSequence() || d.size() != 6) continue;
        for (size_t i = 0; i < 6; ++i) {
          const std::string at =
              "tissues." + t["name"].as<std::string>() + ".damping." + std::to_string(i);
          const double v = number(at);
          if (std::isfinite(v) && v > 0) cs.push_back({at, v, i < 3 ? "N*s/m" : "N*m*s/rad"});
        }
      }
      if (cs.empty()) continue;
      Effect e = GroupDamping(group,
                              " elements dissipate more (or less) energy in proportion to their "
                              "rates than the case's coefficients say: every coefficient times "
                              "the factor");
      e.parameters.push_back({"factor", "", 0.0, 20.0, 2.0});
      e.values = [cs](const std::vector<double>& th) {
        std::vector<studies::ValueEdit> edits;
        for (const Coefficient& c : cs) edits.push_back({c.path, Q(th[0] * c.value, c.unit)});
        return edits;
      };
      out.push_back(e);
    }
    for (const YAML::Node& t : tissues) {
      if (!t["type"] || !t["name"]) continue;
      const std::string type = t["type"].as<std::string>(), name = t["name"].as<std::string>();
      // 2. toe region of a ligament with a linear law (in strain)
      const YAML::Node law = t["law"];
      if (type == "ligament" && law && law["type"] && law["type"].as<std::string>() == "linear" &&
          law["variable"] && law["variable"].as<std::string>() == "strain") {
        const double k = number("tissues." + name + ".law.stiffness");
        if (std::isfinite(k)) {
          Effect e;
          e.id = "toe_region:" + name;
          e.family = "ligament toe-region nonlinearity";
          e.meaning = "ligament '" + name +
                      "' stiffens gradually as its collagen fibres straighten (Blankevoort "
                      "1991: k e^2/(4 e_l) up to 2 e_l), where the model has it linear from slack";
          e.parameters.push_back({"transition_strain", "", 0.002, 0.2, 0.03});
          e.structure = [name, k, start = e.parameters[0].initial](YAML::Node r) {
            YAML::Node lig = studies::FindPath(r, "tissues." + name);
            if (!lig.IsDefined()) return std::string("no ligament '" + name + "'");
            YAML::Node nl(YAML::NodeType::Map);
            nl["type"] = "blankevoort";
            nl["stiffness"] = Q(k, "N");
            nl["transition_strain"] = studies::ExactNumber(start);
            lig["law"] = nl;
            return std::string();
          };
          e.values = [name](const std::vector<double>& th) {
            return std::vector<studies::ValueEdit>{
                {"tissues." + name + ".law.transition_strain", studies::ExactNumber(th[0])}};
          };
          out.push_back(e);
        }
      }
      // 3. slack length / pre-strain error
      if (type == "spring_dashpot" && t["rest_length"]) {
        const double L0 = number("tissues." + name + ".rest_length");
        if (std::isfinite(L0) && L0 > 0) {
          out.push_back(OneValue("slack:" + name, "slack length / pre-strain error",
                                 "the rest length of '" + name + "' differs from the model's",
                                 {"rest_length", "m", 0.8 * L0, 1.2 * L0, L0},
                                 "tissues." + name + ".rest_length"));
        }
      }
    }
    // a missing compliant degree of freedom at a joint: a stiff axis of a bushing given by six
    // values becomes compliant; fitted as log10 of its stiffness, from the stiff value down 7
    // decades (the stiff end is "no effect", so a fit that stays there is rejected on the bound)
    for (const YAML::Node& t : tissues) {
      if (!t["type"] || t["type"].as<std::string>() != "bushing" || !t["name"]) continue;
      const YAML::Node k = t["stiffness"];
      if (!k || !k.IsSequence() || k.size() != 6) continue;
      const std::string name = t["name"].as<std::string>();
      double kmax[2] = {0, 0};
      std::vector<double> kv;
      for (size_t i = 0; i < 6; ++i) {
        kv.push_back(number("tissues." + name + ".stiffness." + std::to_string(i)));
        if (std::isfinite(kv[i])) kmax[i / 3] = std::max(kmax[i / 3], kv[i]);
      }
      static const char* kAxis[6] = {"x", "y", "z", "rx", "ry", "rz"};
      for (size_t i = 0; i < 6; ++i) {
        if (!(kv[i] > 0) || kv[i] < 0.5 * kmax[i / 3]) continue;  // already compliant
        const bool rot = i >= 3;
        Effect e;
        e.id = "dof:" + name + "." + kAxis[i];
        e.family = "missing compliant degree of freedom at a joint";
        e.meaning = std::string("joint '") + name + "' gives way " +
                    (rot ? "in rotation about " : "in translation along ") + "its " +
                    std::string(kAxis[i]).substr(rot ? 1 : 0) +
                    " axis (the model holds it rigid): stiffness 10^log10_stiffness " +
                    (rot ? "N*m/rad" : "N/m");
        const double top = std::log10(kv[i]);
        e.parameters.push_back({"log10_stiffness", "", top - 7, top, top - 1, true});
        const std::string unit = rot ? "N*m/rad" : "N/m";
        e.values = [name, i, unit](const std::vector<double>& th) {
          return std::vector<studies::ValueEdit>{
              {"tissues." + name + ".stiffness." + std::to_string(i),
               Q(std::pow(10.0, th[0]), unit)}};
        };
        out.push_back(e);
      }
    }
    // a passive joint-limit torque at a joint (Winters & Stark 1985, tissues/joint_limit.hpp),
    // symmetric about the initial pose, for each rotational axis a bushing moves about:
    //   τ = 1 N·m · (exp(−r (θ + θ_lim)) − exp(−r (θ_lim − θ))): θ_lim is the angle at which the
    //   limit torque reaches 1 N·m and r its sharpness (the torque scale and θ_lim are confounded
    //   in an exponential, so the scale is fixed)
    for (const YAML::Node& t : tissues) {
      if (!t["type"] || !t["name"] || !t["body1"] || !t["body2"]) continue;
      const std::string type = t["type"].as<std::string>();
      if (type != "bushing" && type != "nonlinear_bushing") continue;
      const std::string name = t["name"].as<std::string>();
      static const char* kRot[3] = {"rx", "ry", "rz"};
      // only the axes the joint moves about: a 6-value bushing's compliant rotations (below half
      // its stiffest), a nonlinear bushing's axes with a tabulated or polynomial law
      bool moves[3] = {false, false, false};
      if (type == "bushing") {
        const YAML::Node k = t["stiffness"];
        if (!k || !k.IsSequence() || k.size() != 6) continue;
        double kmax = 0;
        double kr[3];
        for (int a = 0; a < 3; ++a)
          kmax = std::max(
              kmax, kr[a] = number("tissues." + name + ".stiffness." + std::to_string(3 + a)));
        for (int a = 0; a < 3; ++a) moves[a] = kr[a] < 0.5 * kmax;
      } else if (const YAML::Node axes = t["axes"]; axes && axes.IsMap()) {
        for (int a = 0; a < 3; ++a) {
          const YAML::Node law = axes[kRot[a]];
          moves[a] = law && law.IsMap() && law["type"] && law["type"].as<std::string>() != "linear";
        }
      }
      // an element between the joint's frames about its axis a (a YAML map to complete). The
      // joint is kept as text and parsed for each call: the fits run on several threads, and
      // yaml-cpp nodes shared between trees share (and merge) their memory.
      const std::string joint_text = YAML::Dump(t);
      auto about_axis = [joint_text](const std::string& element, const std::string& type, int a) {
        const YAML::Node t0 = YAML::Load(joint_text);
        YAML::Node n(YAML::NodeType::Map);
        n["name"] = element;
        n["type"] = type;
        n["body1"] = t0["body1"].as<std::string>();
        if (t0["frame1"]) n["frame1"] = YAML::Clone(t0["frame1"]);
        n["body2"] = t0["body2"].as<std::string>();
        if (t0["frame2"]) n["frame2"] = YAML::Clone(t0["frame2"]);
        YAML::Node axis(YAML::NodeType::Sequence);
        for (int k = 0; k < 3; ++k) axis.push_back(k == a ? 1 : 0);
        n["axis"] = axis;
        return n;
      };
      // dry friction (tissues/joint_friction.hpp): τ = −τ_c tanh(θ̇/ω_s), fitted as log10 τ_c
      // over 10 µN·m … 100 N·m; a fit at the lower end is "no friction", rejected on the bound.
      // ω_s regularises Coulomb's law: 5 % of the joint's peak rate in the baseline, so that
      // the torque is within 4 % of τ_c whenever the joint slides at more than a tenth of its
      // peak rate. Smaller makes the ODE stiff for an explicit integrator (near θ̇ = 0 the law is
      // a damper τ_c/ω_s: the stable step falls as 1/τ_c·ω_s); 0.1 rad/s when the rate is unknown.
      const double peak_rate =
          joint_rate ? joint_rate(t["body1"].as<std::string>(), t["body2"].as<std::string>()) : 0.0;
      const double omega_s = peak_rate > 0 ? 0.05 * peak_rate : 0.1;  // [rad/s]
      char two_digits[32];
      std::snprintf(two_digits, sizeof two_digits, "%.2g rad/s", omega_s);
      const std::string slip = two_digits;
      for (int a = 0; a < 3; ++a) {
        if (!moves[a]) continue;
        Effect f;
        f.id = "friction:" + name + "." + kRot[a];
        f.family = "joint friction";
        f.meaning = "joint '" + name + "' resists rotation about its " +
                    std::string(kRot[a]).substr(1) +
                    " axis with a dry (Coulomb) friction torque 10^log10_torque N*m, "
                    "independent of the speed (regularised at a slip rate of " +
                    slip + "), where the model has none";
        // one scan point per decade: a torque decades below the joint's moments does nothing,
        // and from there LM does not see the way up
        f.parameters.push_back({"log10_torque", "", -5.0, 2.0, -2.0, false, 7});
        const std::string friction = "friction_" + name + "_" + kRot[a];
        AddsElement(f, "tissues", friction, "torque", "N*m", [about_axis, friction, a, slip] {
          YAML::Node fr = about_axis(friction, "joint_friction", a);
          fr["torque"] = Q(std::pow(10.0, -2.0), "N*m");
          fr["slip_rate"] = slip;
          return fr;
        });
        out.push_back(f);
        Effect e;
        e.id = "limit:" + name + "." + kRot[a];
        e.family = "passive joint-limit torque";
        e.meaning = "joint '" + name + "' meets a passive limit in rotation about its " +
                    std::string(kRot[a]).substr(1) +
                    " axis: 1 N*m at +-limit from the initial pose, rising as exp(rate * angle)";
        // the limit scanned first (6 points, 8-82 deg): from the one start the fit can stay
        // where the limit first bites (the NBDL neck's grouped limit, session 30: 27-29 deg from
        // 0.5 rad, where the 9.5 deg of another start fitted the data better)
        e.parameters.push_back({"limit", "rad", 0.5 * kPi / 180, 0.5 * kPi, 0.5, false, 6});
        e.parameters.push_back({"log10_rate", "", 0.0, 2.5, 1.0, false});
        const std::string limit = "limit_" + name + "_" + kRot[a];
        e.structure = [about_axis, limit, a](YAML::Node r) {
          YAML::Node lim = about_axis(limit, "joint_limit", a);
          lim["lower"] = "-0.5";
          lim["upper"] = "0.5";
          lim["k_lower"] = "1 N*m";
          lim["rate_lower"] = "10";
          lim["k_upper"] = "1 N*m";
          lim["rate_upper"] = "10";
          r["tissues"].push_back(lim);
          return std::string();
        };
        e.values = [limit](const std::vector<double>& th) {
          const std::string t = "tissues." + limit + ".",
                            rate = studies::ExactNumber(std::pow(10.0, th[1]));
          return std::vector<studies::ValueEdit>{{t + "lower", studies::ExactNumber(-th[0])},
                                                 {t + "upper", studies::ExactNumber(th[0])},
                                                 {t + "rate_lower", rate},
                                                 {t + "rate_upper", rate}};
        };
        out.push_back(e);
      }
    }
    // pre-strain of ligaments: one offset per ligament when there are few, else one per kind
    // (the Mattucci ligament, or the law's type) shared by every ligament of that kind
    // (a reference strain offset, or a slack-length offset [m] where the case gives lengths)
    std::vector<std::pair<std::string, std::string>> ligs;  // name, kind
    std::set<std::string> by_length;                        // given by slack_length
    for (const YAML::Node& t : tissues) {
      if (!t["type"] || t["type"].as<std::string>() != "ligament" || !t["name"]) continue;
      const char* key = t["reference_strain"] ? "reference_strain"
                        : t["slack_length"]   ? "slack_length"
                                              : nullptr;
      if (!key || !std::isfinite(number("tissues." + t["name"].as<std::string>() + "." + key)))
        continue;
      std::string kind;
      if (const YAML::Node law = t["law"]; law && law.IsMap())
        kind += law["ligament"] ? law["ligament"].as<std::string>()
                                : (law["type"] ? law["type"].as<std::string>() : "ligament");
      else
        kind += "ligament";
      if (key == std::string("slack_length")) kind += ".slack_length";  // not merged with strains
      ligs.push_back({t["name"].as<std::string>(), kind});
      if (key == std::string("slack_length")) by_length.insert(ligs.back().first);
    }
    std::map<std::string, std::vector<std::string>> groups;
    for (const auto& [name, kind] : ligs) groups[ligs.size() <= 6 ? name : kind].push_back(name);
    for (const auto& [group, names] : groups) {
      const bool lengths = by_length.count(names[0]) > 0;
      const std::string key = lengths ? "slack_length" : "reference_strain";
      std::vector<double> e0;
      for (const std::string& n : names) e0.push_back(number("tissues." + n + "." + key));
      Effect e;
      e.id = "slack:" + group;
      e.family = "slack length / pre-strain error";
      const std::string how = lengths ? "slacker or tauter than the model says (one slack-length "
                                        "offset)"
                                      : "pre-strained differently at the reference pose";
      e.meaning = names.size() == 1 ? "ligament '" + group + "' is " + how
                                    : "the " + group + " ligaments (" +
                                          std::to_string(names.size()) + ") are " + how;
      if (lengths) {  // ±10 % of the shortest slack length, in metres
        const double L = *std::min_element(e0.begin(), e0.end());
        e.parameters.push_back({"slack_length_offset", "m", -0.1 * L, 0.1 * L, 0.0});
      } else {
        e.parameters.push_back({"reference_strain_offset", "", -0.1, 0.1, 0.0});
      }
      e.values = [names, e0, key, lengths](const std::vector<double>& th) {
        std::vector<studies::ValueEdit> edits;
        for (size_t i = 0; i < names.size(); ++i)
          edits.push_back({"tissues." + names[i] + "." + key,
                           lengths ? Q(e0[i] + th[0], "m") : studies::ExactNumber(e0[i] + th[0])});
        return edits;
      };
      out.push_back(e);
    }
  }
  // articular contact between two bodies with surface meshes that the case lets pass through
  // each other: a penalty contact p = k·depth (contact/mesh_contact.hpp), fitted as log10 k
  // over 10⁶ … 10¹² Pa/m (a cartilage layer of E ≈ 5 MPa, h ≈ 2 mm is ≈ 10⁹·⁵)
  if (bodies && bodies.IsSequence()) {
    std::set<std::pair<std::string, std::string>> paired;
    if (const YAML::Node cs = root["contacts"]; cs && cs.IsSequence())
      for (const YAML::Node& c : cs)
        if (c["body1"] && c["body2"]) {
          const std::string a = c["body1"].as<std::string>(), b = c["body2"].as<std::string>();
          paired.insert({std::min(a, b), std::max(a, b)});
        }
    std::vector<std::pair<std::string, bool>> meshed;  // name, fixed
    for (const YAML::Node& b : bodies)
      if (b["name"] && b["geometry"] && b["geometry"].IsMap() && b["geometry"]["mesh"])
        meshed.push_back(
            {b["name"].as<std::string>(), b["type"] && b["type"].as<std::string>() == "fixed"});
    for (size_t i = 0; i < meshed.size(); ++i)
      for (size_t j = i + 1; j < meshed.size(); ++j) {
        const std::string& a = meshed[i].first;
        const std::string& b = meshed[j].first;
        if ((meshed[i].second && meshed[j].second) ||
            paired.count({std::min(a, b), std::max(a, b)}))
          continue;
        Effect e;
        e.id = "contact:" + a + "-" + b;
        e.family = "articular contact between two bodies";
        e.meaning = "the surfaces of '" + a + "' and '" + b +
                    "' press on each other (cartilage as a foundation of 10^log10_stiffness "
                    "Pa/m), where the model lets them pass through";
        e.parameters.push_back({"log10_stiffness", "", 6.0, 12.0, 9.0, false});
        const std::string contact = "contact_" + a + "_" + b;
        AddsElement(e, "contacts", contact, "stiffness", "N/m^3", [a, b, contact] {
          YAML::Node c(YAML::NodeType::Map);
          c["name"] = contact;
          c["body1"] = a;
          c["body2"] = b;
          c["law"] = "penalty";
          c["stiffness"] = Q(std::pow(10.0, 9.0), "N/m^3");
          return c;
        });
        out.push_back(e);
      }
  }
  // 4. mass error of a free body
  if (bodies && bodies.IsSequence())
    for (const YAML::Node& b : bodies) {
      const std::string type = b["type"] ? b["type"].as<std::string>() : "free";
      if (type != "free" || !b["mass"] || !b["name"]) continue;
      const double m0 = number("bodies." + b["name"].as<std::string>() + ".mass");
      if (!(m0 > 0)) continue;
      const std::string name = b["name"].as<std::string>();
      out.push_back(OneValue("mass:" + name, "mass error of a body",
                             "body '" + name + "' is heavier or lighter than the model says",
                             {"mass", "kg", 0.5 * m0, 2 * m0, m0}, "bodies." + name + ".mass"));
    }
  // 5. gravity, when the case has none
  bool has_gravity = false;
  for (int i = 0; i < 3; ++i) has_gravity |= std::abs(number.spec().gravity[i]) > 0;
  if (!has_gravity) {
    Effect e;
    e.id = "gravity";
    e.family = "gravity";
    e.meaning = "the bodies' weight (along world -z) acts but the model has no gravity";
    e.parameters.push_back({"g", "m/s^2", 0.0, 20.0, 1.0});
    e.structure = [](YAML::Node r) {
      YAML::Node g(YAML::NodeType::Sequence);
      g.push_back(0);
      g.push_back(0);
      g.push_back(Q(-1.0, "m/s^2"));
      r["gravity"] = g;
      return std::string();
    };
    e.values = [](const std::vector<double>& th) {
      return std::vector<studies::ValueEdit>{{"gravity.2", Q(-th[0], "m/s^2")}};
    };
    out.push_back(e);
  }
  for (const Effect& e : user) out.push_back(e);
  return out;
}

nlohmann::json Diagnose(const YAML::Node& root, const std::string& case_label,
                        const std::string& base_dir, const Measured& measured, const Options& opt,
                        YAML::Node* augmented, nlohmann::json* plots) {
  const auto t_start = std::chrono::steady_clock::now();
  SurfaceCache surfaces;
  Problem pb{&measured, case_label, base_dir, {}, &surfaces};
  pb.columns = measured.columns;
  YAML::Node current = YAML::Clone(root);
  std::vector<Effect> candidates =
      Candidates(root, base_dir, measured.user_effects, BaselineJointRates(pb, root));
  if (!opt.only.empty()) {
    std::vector<Effect> kept;
    for (const Effect& e : candidates)
      for (const std::string& o : opt.only)
        if (e.id == o || e.id.rfind(o + ":", 0) == 0) {
          kept.push_back(e);
          break;
        }
    for (const std::string& o : opt.only)
      if (o.find('+') != std::string::npos) {
        try {
          kept.push_back(GroupedEffect(o, candidates));
        } catch (const std::invalid_argument& e) {
          throw std::runtime_error(case_label + ": --effects " + e.what());
        }
      }
    candidates = kept;
  }
  nlohmann::json j;
  j["format"] = "mjm diagnosis 1";
  j["case"] = case_label;
  j["measured"] = measured.file;
  j["candidates"] = nlohmann::json::array();
  for (const Effect& e : candidates) {
    nlohmann::json ps = nlohmann::json::array();
    for (const auto& p : e.parameters)
      ps.push_back({{"name", p.name}, {"unit", p.unit}, {"min", p.lo}, {"max", p.hi}});
    j["candidates"].push_back(
        {{"id", e.id}, {"family", e.family}, {"meaning", e.meaning}, {"parameters", ps}});
  }
  // after a stop request (studies::RequestStop) every simulation returns at once, interrupted:
  // the result so far is returned as it is, and not written
  const Prediction baseline = Predict(pb, current);
  if (studies::StopRequested()) return j;
  if (baseline.status != "completed") {
    // a column the case does not output (ChannelPicker's and SurrogateSeries' message): said at
    // the measured file's line that asks for it
    for (const Channel& c : measured.channels)
      for (const auto& [col, at] : ChannelColumns(c))
        if (!col.empty() && baseline.message.find("no output channel '" + col + "'") == 0)
          throw std::runtime_error(at + ": " + baseline.message);
    throw std::runtime_error(case_label + ": the case itself does not run: " + baseline.message);
  }
  j["iterations"] = nlohmann::json::array();
  j["added"] = nlohmann::json::array();
  std::set<std::string> used;
  std::vector<const Effect*> added;  // in the order they were added
  std::vector<double> added_theta;   // their parameters, concatenated
  Prediction now = baseline;
  const bool refit = !measured.refit.parameters.empty();
  if (refit) {  // the baseline's own free parameters first, on all the data
    const Fit f0 = FitEffect(pb, root, measured.refit, Part::kAll, nullptr);
    current = YAML::Clone(root);
    Apply(measured.refit, current, f0.theta);
    added.push_back(&measured.refit);
    added_theta = f0.theta;
    now = Predict(pb, current);
    nlohmann::json rj = nlohmann::json::object();
    rj["parameters"] = ParamsJson(f0, 0, f0.theta.size());
    rj["rms_over_noise_before"] = Rms(Residuals(measured, baseline, Part::kAll));
    rj["rms_over_noise_after"] = Rms(Residuals(measured, now, Part::kAll));
    j["refit"] = rj;
  }
  std::mutex progress_mutex;
  auto progress = [&](const std::string& line) {
    if (!opt.progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    opt.progress(line);
  };
  auto elapsed = [&] {
    return FormatNumber(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(),
               3) +
           " s";
  };
  progress("baseline: residual " + FormatNumber(Rms(Residuals(measured, now, Part::kAll)), 3) +
           " x noise; " + std::to_string(candidates.size()) +
           (candidates.size() == 1 ? " candidate on " : " candidates on ") +
           std::to_string(std::max(1, opt.threads)) + " threads (" + elapsed() + ")");
  for (int iter = 0; iter < opt.max_effects; ++iter) {
    nlohmann::json it;
    const Eigen::VectorXd r_all = Residuals(measured, now, Part::kAll);
    const Eigen::VectorXd r_fit = Residuals(measured, now, Part::kFit);
    const Eigen::VectorXd r_held = Residuals(measured, now, Part::kHeldOut);
    it["rms_over_noise"] = Rms(r_all);
    it["located"] = nlohmann::json::array();
    for (size_t c = 0; c < measured.channels.size(); ++c)
      it["located"].push_back(Locate(measured.channels[c], now.y[c]));
    if (!Significant(r_all)) {
      it["verdict"] = "no significant disagreement: the residual is within the noise";
      progress("iteration " + std::to_string(iter + 1) + ": the residual is within the noise");
      j["iterations"].push_back(it);
      break;
    }
    const double aicc0 = Aicc(r_fit.squaredNorm(), static_cast<int>(r_fit.size()), 0);
    const double held0 = Rms(r_held);
    // fit every unused candidate on the first halves, in parallel; the effects added so far are
    // refitted with it (forward selection with a joint refit), from their last values
    std::vector<const Effect*> todo;
    for (const Effect& e : candidates)
      if (!used.count(e.id)) todo.push_back(&e);
    std::vector<Effect> combined;
    std::vector<Fit> fits;
    auto fit_all = [&](const std::vector<const Effect*>& list) {
      combined.assign(list.size(), Effect{});
      std::vector<std::vector<double>> starts(list.size());
      for (size_t i = 0; i < list.size(); ++i) {
        combined[i] = Combine(added, *list[i]);
        starts[i] = added_theta;
        for (const auto& p : list[i]->parameters) starts[i].push_back(p.initial);
      }
      fits.assign(list.size(), Fit{});
      std::atomic<size_t> next{0}, done{0};
      auto report = [&](size_t i) {
        const Fit& f = fits[i];
        std::string values;  // the candidate's own parameters (after those refitted with it)
        const size_t own = list[i]->parameters.size();
        for (size_t k = 0; k < own && f.theta.size() >= own; ++k)
          values += (k ? ", " : " ") + list[i]->parameters[k].name + " " +
                    FormatNumber(f.theta[f.theta.size() - own + k], 4);
        progress("iteration " + std::to_string(iter + 1) + ", " + std::to_string(++done) + "/" +
                 std::to_string(list.size()) + ": " + list[i]->id + values + ": held-out " +
                 FormatNumber(f.heldout_rms, 3) + " x noise (now " + FormatNumber(held0, 3) +
                 "), dAICc " + FormatNumber(f.aicc - aicc0, 3) + ", " +
                 std::to_string(f.evaluations) + " simulations (" + elapsed() + ")");
      };
      auto work = [&] {
        for (size_t i; (i = next.fetch_add(1)) < list.size();) {
          if (!measured.channel_folds) {
            fits[i] = FitEffect(pb, root, combined[i], Part::kFit, &starts[i]);
            // held-out error of the fitted candidate
            const YAML::Node trial = YAML::Clone(root);
            Apply(combined[i], trial, fits[i].theta);
            const Prediction p = Predict(pb, trial);
            fits[i].heldout_rms = Rms(Residuals(measured, p, Part::kHeldOut));
            fits[i].all_rms = Rms(Residuals(measured, p, Part::kAll));
            report(i);
            continue;
          }
          // point data: scored on all of it; held out, each channel predicted by a fit to the
          // others (leave one channel out)
          fits[i] = FitEffect(pb, root, combined[i], Part::kAll, &starts[i]);
          double ss = 0;
          long n = 0;
          for (size_t c = 0; c < measured.channels.size(); ++c) {
            const int fold = static_cast<int>(c);
            const Fit fc = FitEffect(pb, root, combined[i], Part::kFit, &fits[i].theta, fold);
            const YAML::Node trial = YAML::Clone(root);
            Apply(combined[i], trial, fc.theta);
            const Eigen::VectorXd r = Residuals(measured, Predict(pb, trial), Part::kHeldOut, fold);
            ss += r.squaredNorm();
            n += r.size();
          }
          fits[i].heldout_rms = n ? std::sqrt(ss / static_cast<double>(n)) : kNaN;
          fits[i].all_rms = std::sqrt(fits[i].rss_fit / std::max(1, fits[i].n_fit));
          report(i);
        }
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < std::max(1, opt.threads); ++t) pool.emplace_back(work);
      work();
      for (auto& t : pool) t.join();
    };
    fit_all(todo);
    if (studies::StopRequested()) return j;
    // judge
    const Fit* best = nullptr;
    nlohmann::json scored = nlohmann::json::array();
    auto judge = [&] {
      for (Fit& f : fits) {
        std::string verdict = "accepted";
        if (!f.ok)
          verdict = "rejected: the fit failed";
        else if (f.at_bound)
          verdict = "rejected: a parameter sits on its bound";
        else if (!f.identifiable)
          verdict = "rejected: not identifiable (singular, or parameters correlated beyond 0.99)";
        else if (std::isfinite(f.aicc) && std::isfinite(aicc0) && !(f.aicc - aicc0 < -10))
          verdict = "rejected: AICc does not improve by 10";
        else if (!(f.heldout_rms < 0.95 * held0))
          verdict = "rejected: no better on the held-out half";
        f.message = verdict;
        const size_t own = todo[&f - fits.data()]->parameters.size();
        scored.push_back({{"id", todo[&f - fits.data()]->id},
                          {"parameters", ParamsJson(f, f.theta.size() - own, f.theta.size())},
                          {"refitted", ParamsJson(f, 0, f.theta.size() - own)},
                          {"delta_aicc", f.aicc - aicc0},
                          {"heldout_rms_over_noise", f.heldout_rms},
                          {"all_rms_over_noise", f.all_rms},
                          {"simulations", f.evaluations},
                          {"correlation", f.correlation},
                          {"verdict", verdict}});
        if (verdict == "accepted" && (!best || f.heldout_rms < best->heldout_rms)) best = &f;
      }
    };
    judge();
    it["baseline_heldout_rms_over_noise"] = held0;
    it["candidates"] = scored;
    if (!best) {
      it["verdict"] = "the disagreement is significant but no candidate explains it";
      progress("iteration " + std::to_string(iter + 1) + ": no candidate explains it (" +
               elapsed() + ")");
      j["iterations"].push_back(it);
      break;
    }
    // add the winner, refit everything added on all the data from the first-half values
    const size_t w = static_cast<size_t>(best - fits.data());
    const Effect& e = *todo[w];
    Fit final = FitEffect(pb, root, combined[w], Part::kAll, &best->theta);
    current = YAML::Clone(root);
    Apply(combined[w], current, final.theta);
    added.push_back(&e);
    added_theta = final.theta;
    used.insert(e.id);
    now = Predict(pb, current);
    if (studies::StopRequested()) return j;
    const size_t own = e.parameters.size();
    nlohmann::json chosen = {
        {"id", e.id},
        {"family", e.family},
        {"meaning", e.meaning},
        {"parameters", ParamsJson(final, final.theta.size() - own, final.theta.size())},
        {"refitted", ParamsJson(final, 0, final.theta.size() - own)},
        {"rms_over_noise_before", Rms(r_all)},
        {"rms_over_noise_after", Rms(Residuals(measured, now, Part::kAll))},
        // of all the fitted parameters (the refitted ones first), from s² (JᵀJ)⁻¹; null: free
        {"correlation", final.correlation}};
    // why it beats the runners-up
    nlohmann::json runners = nlohmann::json::array();
    for (const Fit& f : fits)
      if (&f != best && f.message == "accepted")
        runners.push_back(
            {{"id", todo[&f - fits.data()]->id}, {"heldout_rms_over_noise", f.heldout_rms}});
    chosen["runners_up"] = runners;
    it["chosen"] = chosen;
    progress("iteration " + std::to_string(iter + 1) + ": added " + e.id + ", residual " +
             FormatNumber(Rms(r_all), 3) + " -> " +
             FormatNumber(chosen["rms_over_noise_after"].get<double>(), 3) + " x noise (" +
             elapsed() + ")");
    j["added"].push_back(chosen);
    j["iterations"].push_back(it);
  }
  // where the disagreement stands at the end (after the effects added, or none: with
  // --max-effects 0 this is the location alone)
  {
    const Eigen::VectorXd r_end = Residuals(measured, now, Part::kAll);
    nlohmann::json fin = {{"rms_over_noise", Rms(r_end)}, {"significant", Significant(r_end)}};
    fin["located"] = nlohmann::json::array();
    for (size_t c = 0; c < measured.channels.size(); ++c)
      fin["located"].push_back(Locate(measured.channels[c], now.y[c]));
    j["final"] = fin;
  }
  // the effects with their final values (each refitted with those added after it)
  {
    size_t at = 0;
    for (size_t a = 0; a < added.size(); ++a) {
      nlohmann::json ps = nlohmann::json::array();
      for (const auto& p : added[a]->parameters) {
        ps.push_back({{"name", p.name}, {"value", added_theta[at]}, {"unit", p.unit}});
        ++at;
      }
      if (refit && a == 0)
        j["refit"]["final_parameters"] = ps;
      else
        j["added"][a - (refit ? 1 : 0)]["final_parameters"] = ps;
    }
  }
  // the gap per channel before and after
  j["gap"] = nlohmann::json::array();
  for (size_t c = 0; c < measured.channels.size(); ++c) {
    const Channel& ch = measured.channels[c];
    auto gap = [&](const std::vector<double>& y) {
      double ss = 0, mx = 0, lo = 1e300, hi = -1e300;
      int in = 0;
      for (size_t i = 0; i < ch.t.size(); ++i) {
        const double d = y[i] - ch.y[i];
        ss += d * d;
        mx = std::max(mx, std::abs(d));
        lo = std::min(lo, ch.y[i]), hi = std::max(hi, ch.y[i]);
        in += std::abs(d) <= 2 * ch.sd[i];
      }
      const double n = static_cast<double>(ch.t.size());
      return nlohmann::json{{"nrmse", hi > lo ? std::sqrt(ss / n) / (hi - lo) : kNaN},
                            {"max_error", mx},
                            {"within_2sd", in / n}};
    };
    j["gap"].push_back({{"channel", ch.name},
                        {"noise", ch.sd[0]},
                        {"before", gap(baseline.y[c])},
                        {"after", gap(now.y[c])}});
    if (plots)
      (*plots)[ch.name] = {
          {"t", ch.t}, {"measured", ch.y}, {"baseline", baseline.y[c]}, {"final", now.y[c]}};
  }
  if (augmented) *augmented = current;
  return j;
}

}  // namespace mjm::diagnose
