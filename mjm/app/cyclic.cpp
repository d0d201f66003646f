// `mjm run` on a case with a `cyclic:` protocol (seed 003, issue 6 layer C): cyclic rotations
// of a joint driven by two antagonistic muscle groups with alternating excitation bursts.
// For each position (an angle range) the burst switch times are found by shooting so that
// every movement reverses at the range's ends; the tuned case is written and run as a plain
// case, and the movement durations (reversal to reversal) are reported beside a reference
// table (seed 003 Table 3).
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "mjm/app/commands.hpp"
#include "mjm/app/yaml_reader.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"
#include "mjm/studies/case_variants.hpp"
#include "tissues/muscle.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {
constexpr double kDeg = kPi / 180;

struct Position {
  std::string name;
  double lo = 0, hi = 0;  // [rad]
  int first = -1;         // direction of the first movement: +1 supination, −1 pronation
};

struct Reference {
  std::string position;
  std::vector<std::pair<std::string, std::array<double, 2>>> rows;  // label → (sup, pro) [ms]
};

struct Protocol {
  std::string body1, body2;
  Vec3 axis = Vec3::UnitX();  // in body 1's frame; rotation of body 2 about it, + = supination
  std::vector<std::string> supinators, pronators;
  double excitation = 1;     // burst level
  std::string fit_position;  // non-empty: fit the level to fit_duration at this position
  double fit_duration = 0;   // [s]
  double ramp = 1e-3;        // [s]
  bool balance = false;      // the stronger group's bursts scaled to the weaker's capacity
  int movements = 4;         // after the first
  std::vector<Position> positions;
  std::vector<Reference> reference;
};

Protocol ReadProtocol(const cli::SpecReader& r, const YAML::Node& c, const CaseSpec& spec) {
  Protocol P;
  if (!c.IsMap()) r.Fail(c, "'cyclic' must be a map");
  r.Keys(c, {"angle", "supinators", "pronators", "excitation", "balance", "ramp", "movements",
             "positions", "reference"});
  auto body = [&](const YAML::Node& n, const char* key) {
    const std::string b = r.Str(n, key);
    for (const BodySpec& bs : spec.bodies)
      if (bs.name == b) return b;
    r.Fail(n[key], std::string("'") + key + "': no body '" + b + "'");
  };
  const YAML::Node a = c["angle"];
  if (!a || !a.IsMap()) r.Fail(c, "missing 'angle: {body1, body2, axis}'");
  r.Keys(a, {"body1", "body2", "axis"});
  P.body1 = body(a, "body1");
  P.body2 = body(a, "body2");
  if (a["axis"]) {
    const YAML::Node ax = a["axis"];
    if (!ax.IsSequence() || ax.size() != 3) r.Fail(ax, "'axis' must be three numbers");
    for (int i = 0; i < 3; ++i) P.axis[i] = r.Quantity(ax[i], "axis", dim::kNone);
    if (!(P.axis.norm() > 0)) r.Fail(ax, "'axis' must not be zero");
    P.axis.normalize();
  }
  auto muscles = [&](const char* key, std::vector<std::string>& out) {
    const YAML::Node l = c[key];
    if (!l || !l.IsSequence() || l.size() == 0)
      r.Fail(l ? l : c, std::string("'") + key + "' must be a list of muscle names");
    for (const auto& m : l) {
      if (!m.IsScalar()) r.Fail(m, std::string("'") + key + "': a muscle name, not a list or map");
      const std::string name = m.Scalar();
      bool ok = false;
      for (const TissueSpec& t : spec.tissues) ok |= t.name == name && t.type == "muscle";
      if (!ok) r.Fail(m, std::string("'") + key + "': no muscle '" + name + "' in tissues");
      out.push_back(name);
    }
  };
  muscles("supinators", P.supinators);
  muscles("pronators", P.pronators);
  if (const YAML::Node e = c["excitation"]) {
    if (e.IsMap()) {
      r.Keys(e, {"fit", "duration"});
      P.fit_position = r.Str(e, "fit");
      if (!e["duration"]) r.Fail(e, "missing 'duration'");
      P.fit_duration = r.Quantity(e["duration"], "duration", dim::kTime);
      if (!(P.fit_duration > 0)) r.Fail(e["duration"], "'duration' must be positive");
    } else {
      P.excitation = r.Quantity(e, "excitation", dim::kNone);
      if (!(P.excitation > 0 && P.excitation <= 1))
        r.Fail(e, "'excitation' must be in (0, 1] or {fit: POSITION, duration: T}");
    }
  }
  if (const YAML::Node b = c["balance"]) {
    if (!b.IsScalar() || (b.Scalar() != "true" && b.Scalar() != "false"))
      r.Fail(b, "'balance' must be true or false");
    P.balance = b.Scalar() == "true";
  }
  if (c["ramp"]) {
    P.ramp = r.Quantity(c["ramp"], "ramp", dim::kTime);
    if (!(P.ramp > 0 && P.ramp < 0.05)) r.Fail(c["ramp"], "'ramp' must be in (0, 50 ms)");
  }
  if (c["movements"]) {
    const double m = r.Quantity(c["movements"], "movements", dim::kNone);
    if (!(m >= 1 && m <= 20 && m == std::floor(m)))
      r.Fail(c["movements"], "'movements' must be a whole number from 1 to 20");
    P.movements = static_cast<int>(m);
  }
  const YAML::Node ps = c["positions"];
  if (!ps || !ps.IsSequence() || ps.size() == 0)
    r.Fail(ps ? ps : c, "'positions' must be a list of {name, range, first}");
  for (const auto& p : ps) {
    if (!p.IsMap()) r.Fail(p, "a position is {name, range: [lower, upper], first}");
    r.Keys(p, {"name", "range", "first"});
    Position q;
    q.name = r.Str(p, "name");
    const YAML::Node rg = p["range"];
    if (!rg || !rg.IsSequence() || rg.size() != 2)
      r.Fail(rg ? rg : p, "'range' must be [lower, upper] angles");
    q.lo = r.Quantity(rg[0], "range", dim::kNone);
    q.hi = r.Quantity(rg[1], "range", dim::kNone);
    if (!(q.hi > q.lo)) r.Fail(rg, "'range': upper must exceed lower");
    const std::string f = r.Str(p, "first");
    if (f != "pronation" && f != "supination")
      r.Fail(p["first"], "'first' must be pronation or supination");
    q.first = f == "supination" ? 1 : -1;
    for (const Position& o : P.positions)
      if (o.name == q.name) r.Fail(p["name"], "position '" + q.name + "' is given twice");
    P.positions.push_back(q);
  }
  if (!P.fit_position.empty()) {
    bool ok = false;
    for (const Position& q : P.positions) ok |= q.name == P.fit_position;
    if (!ok) r.Fail(c["excitation"]["fit"], "'fit': no position '" + P.fit_position + "'");
  }
  if (const YAML::Node refs = c["reference"]) {
    if (!refs.IsSequence()) r.Fail(refs, "'reference' must be a list");
    for (const auto& row : refs) {
      if (!row.IsMap()) r.Fail(row, "a reference row is {position, LABEL: [sup, pro], ...}");
      Reference ref;
      ref.position = r.Str(row, "position");
      for (const auto& kv : row) {
        const std::string k = kv.first.as<std::string>();
        if (k == "position") continue;
        if (!kv.second.IsSequence() || kv.second.size() != 2)
          r.Fail(kv.second, "'" + k + "' must be [supination, pronation] durations in ms");
        ref.rows.push_back({k,
                            {r.Quantity(kv.second[0], k.c_str(), dim::kTime),
                             r.Quantity(kv.second[1], k.c_str(), dim::kTime)}});
      }
      ref.rows.shrink_to_fit();
      P.reference.push_back(ref);
    }
  }
  return P;
}

// Rotation of body 2 relative to body 1 about the axis (fixed in body 1), continuous in time:
// the twist angle 2 atan2(q·â, q_w) of q_12 = q_W1⁻¹ q_W2, unwrapped between samples. [rad]
class AngleProbe final : public SampleSink {
 public:
  AngleProbe(int b1, int b2, const Vec3& axis) : b1_(b1), b2_(b2), axis_(axis) {}
  // Stop at the first sample after t_watch that moves against dir, and report the extremum
  // in direction dir since t_from (refined by a parabola through its neighbours): the end of
  // a movement that started at t_from and whose burst stopped at t_watch.
  void Watch(double t_from, double t_watch, int dir, std::atomic<bool>* stop) {
    t_from_ = t_from;
    t_watch_ = t_watch;
    dir_ = dir;
    stop_ = stop;
  }
  void Sample(const Model&, const Data& d) override {
    const Quat q = d.kin[b1_].q_WB.conjugate() * d.kin[b2_].q_WB;
    double a = 2 * std::atan2(q.vec().dot(axis_), q.w());
    if (!theta.empty()) {  // unwrap
      while (a - theta.back() > kPi) a -= 2 * kPi;
      while (a - theta.back() < -kPi) a += 2 * kPi;
    }
    t.push_back(d.t);
    theta.push_back(a);
    const size_t n = theta.size();
    if (!stop_ || found || n < 2) return;
    if (d.t >= t_from_ && (best_ < 0 || dir_ * (a - theta[best_]) > 0)) best_ = n - 1;
    if (d.t <= t_watch_ || (theta[n - 1] - theta[n - 2]) * dir_ >= 0) return;
    const size_t i = static_cast<size_t>(best_);
    t_ext = t[i];
    theta_ext = theta[i];
    if (i > 0 && i + 1 < n && t[i - 1] >= t_from_) {
      const double y0 = theta[i - 1], y1 = theta[i], y2 = theta[i + 1];
      const double den = y0 - 2 * y1 + y2;
      const double delta = den != 0 ? std::clamp(0.5 * (y0 - y2) / den, -1.0, 1.0) : 0.0;
      t_ext = t[i] + delta * (t[i + 1] - t[i]);
      theta_ext = y1 - 0.25 * (y0 - y2) * delta;
    }
    found = true;
    stop_->store(true);
  }
  std::vector<double> t, theta;
  bool found = false;
  double t_ext = 0, theta_ext = 0;

 private:
  int b1_, b2_;
  Vec3 axis_;
  double t_from_ = 0, t_watch_ = 0;
  int dir_ = 1;
  long best_ = -1;
  std::atomic<bool>* stop_ = nullptr;
};

// Root of f between a and b, f(a) < 0 < f(b), by the Illinois variant of regula falsi (Dowell
// & Jarratt 1971): the retained end's value is halved when the same end is kept twice. Stops
// when |f| < f_tol or the bracket is narrower than x_tol (a > b is allowed); returns the last
// point and its f.
template <class F>
std::pair<double, double> Illinois(F&& f, double a, double fa, double b, double fb, double f_tol,
                                   double x_tol, int max_iterations) {
  double x = a, fx = fa;
  int side = 0;
  for (int it = 0; it < max_iterations && std::abs(b - a) > x_tol; ++it) {
    x = (a * fb - b * fa) / (fb - fa);
    fx = f(x);
    if (std::abs(fx) < f_tol) break;
    if (fx < 0) {
      a = x, fa = fx;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = x, fb = fx;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return {x, fx};
}

struct TooWeak : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Tuned {
  double level_sup = 1, level_pro = 1;  // burst levels of the two groups
  std::vector<double> switches;         // burst switch times [s]
  std::vector<double> reversals;        // times of the movements' ends [s]
  std::vector<double> angles;           // angles there [rad]
  std::vector<int> dirs;                // each movement's direction
};

// Moment arm r = −dL/dφ [m] of a muscle about the axis (body 1's frame) through body 2's
// origin, body 2 turned by φ from the initial pose (central differences of the path length).
double MomentArm(const Model& model, const HillMuscle& m, int b1, int b2, const Vec3& axis,
                 double phi) {
  std::vector<Vec3> p0;
  std::vector<Quat> q0;
  for (const Body& b : model.bodies) p0.push_back(b.p_WBo0), q0.push_back(b.q_WB0);
  const Vec3 a_W = q0[b1] * axis;
  auto length = [&](double f) {
    std::vector<Quat> q = q0;
    q[b2] = Quat(Eigen::AngleAxisd(f, a_W)) * q0[b2];
    return m.path().LengthAtPose(model, p0, q);
  };
  const double h = 1e-4;
  return -(length(phi + h) - length(phi - h)) / (2 * h);
}

// Direction of movement k at a position.
int Direction(const Position& q, int k) {
  return k % 2 == 0 ? q.first : -q.first;
}

class Runner {
 public:
  Runner(const YAML::Node& base, const Protocol& P, std::string label, std::string base_dir,
         const Model& model, int b1, int b2, SurfaceCache* surfaces)
      : base_(base),
        P_(P),
        label_(std::move(label)),
        dir_(std::move(base_dir)),
        model_(model),
        b1_(b1),
        b2_(b2),
        surfaces_(surfaces) {}

  // Burst levels (supinators, pronators) at a position for the base level: with `balance`, the
  // stronger group's level is scaled down so that both groups' capacities Σ F_max |r| at the
  // middle of the range are equal (seed 003 after Winter & Kleweno 1993: harmonic movement
  // needs equal torques both ways).
  std::pair<double, double> Levels(const Position& q, double level) const {
    if (!P_.balance) return {level, level};
    const double mid = 0.5 * (q.lo + q.hi);
    double cap_sup = 0, cap_pro = 0;
    for (const auto& e : model_.elements) {
      const auto* m = dynamic_cast<const HillMuscle*>(e.get());
      if (!m) continue;
      const double r = MomentArm(model_, *m, b1_, b2_, P_.axis, mid);
      const auto in = [&](const std::vector<std::string>& g) {
        return std::find(g.begin(), g.end(), m->name()) != g.end();
      };
      if (in(P_.supinators)) cap_sup += m->params().max_force * std::max(0.0, r);
      if (in(P_.pronators)) cap_pro += m->params().max_force * std::max(0.0, -r);
    }
    if (!(cap_sup > 0 && cap_pro > 0))
      throw std::runtime_error(q.name + ": 'balance': a group has no moment arm in its direction");
    return cap_sup > cap_pro ? std::pair{level * cap_pro / cap_sup, level}
                             : std::pair{level, level * cap_sup / cap_pro};
  }

  // The case with the bursts of the given switch times and t_end.
  YAML::Node Variant(std::pair<double, double> levels, const std::vector<double>& sw, int first,
                     double t_end, const std::string& name) const {
    YAML::Node root = YAML::Clone(base_);
    root.remove("cyclic");
    root["name"] = name;
    root["settings"]["t_end"] = studies::WithUnit(t_end, "s");
    // group g (+1 supinators, −1 pronators) is on during movement k when Direction(k) == g
    for (int g : {1, -1}) {
      const double level = g > 0 ? levels.first : levels.second;
      YAML::Node pts(YAML::NodeType::Sequence);
      auto add = [&](double t, double u) {
        YAML::Node p(YAML::NodeType::Sequence);
        p.push_back(studies::WithUnit(t, "s"));
        p.push_back(studies::ExactNumber(u));
        p.SetStyle(YAML::EmitterStyle::Flow);
        pts.push_back(p);
      };
      bool on = first == g;
      add(0, on ? level : 0);
      for (double s : sw) {
        add(s, on ? level : 0);
        on = !on;
        add(s + P_.ramp, on ? level : 0);
      }
      add(std::max(t_end, sw.empty() ? 0.0 : sw.back() + P_.ramp) + 1, on ? level : 0);
      YAML::Node f;
      f["type"] = "table";
      f["points"] = pts;
      for (const std::string& m : g > 0 ? P_.supinators : P_.pronators)
        studies::FindPath(root, "tissues." + m)["excitation"] = f;
    }
    return root;
  }

  // Runs a variant, stopping at the end of the movement in direction dir that started at
  // t_from once its burst has stopped at t_watch (t_watch < 0: to the end). Throws on a refused or
  // failed run.
  AngleProbe Run(const YAML::Node& root, double t_from, double t_watch, int dir) const {
    AngleProbe probe(b1_, b2_, P_.axis);
    std::atomic<bool> stop{false};
    if (t_watch >= 0) probe.Watch(t_from, t_watch, dir, &stop);
    const studies::YamlRun run = studies::RunVariant(
        root, label_, dir_, [&](const Model&) -> SampleSink& { return probe; }, &stop, surfaces_);
    if (run.status == "refused" || run.status == "failed")
      throw std::runtime_error(run.status + ": " + run.message);
    return probe;
  }

  // Shooting: switch k is placed so that movement k reverses at its end of the range
  // (bracketed root of the overshoot by the Illinois method, to 0.01° or 10 µs).
  Tuned Tune(const Position& q, double level) const {
    Tuned T;
    const std::pair<double, double> levels = Levels(q, level);
    T.level_sup = levels.first, T.level_pro = levels.second;
    double t0 = 0;            // start of movement k: its predecessor's reversal
    const double span = 1.6;  // longest burst tried [s]
    for (int k = 0; k <= P_.movements; ++k) {
      const int d = Direction(q, k);
      const double target = d > 0 ? q.hi : q.lo;
      auto overshoot = [&](double s, double* t_rev) {
        std::vector<double> sw = T.switches;
        sw.push_back(s);
        const AngleProbe p = Run(Variant(levels, sw, q.first, s + 1.0, "tune"), t0, s, d);
        if (!p.found)  // no reversal: held at a limit
          return *t_rev = s + 1.0, 10.0;
        *t_rev = p.t_ext;
        return d * (p.theta_ext - target);
      };
      double a = t0 + P_.ramp, ta = 0, tb = 0;
      double fa = overshoot(a, &ta);
      if (fa > 0)
        throw std::runtime_error(q.name + ": movement " + std::to_string(k) +
                                 " overshoots its end even when its burst stops at once");
      // the bracket's late end: a burst of 0.1 s, doubled until the movement overshoots
      double b = t0 + 0.1, fb = overshoot(b, &tb);
      for (double len = 0.2; fb < 0 && len <= span; len *= 2) {
        a = b, fa = fb, ta = tb;
        b = t0 + len, fb = overshoot(b, &tb);
      }
      if (fb < 0)
        throw TooWeak(q.name + ": movement " + std::to_string(k) + " cannot reach " +
                      FormatAngle(target) + " (the excitation is too weak)");
      double ts = ta, t_last = a;
      const auto [s, fs] = Illinois(
          [&](double x) {
            t_last = x;
            return overshoot(x, &ts);
          },
          a, fa, b, fb, 0.01 * kDeg, 1e-5, 60);
      if (t_last != s) overshoot(s, &ts);  // the reversal time of the switch returned
      T.switches.push_back(s);
      T.reversals.push_back(ts);
      T.angles.push_back(target + d * fs);
      T.dirs.push_back(d);
      t0 = ts;
    }
    return T;
  }

  static std::string FormatAngle(double a) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f deg", a / kDeg);
    return b;
  }

 private:
  YAML::Node base_;
  const Protocol& P_;
  std::string label_, dir_;
  const Model& model_;
  int b1_, b2_;
  SurfaceCache* surfaces_;  // shared by every run of the tuning and the final runs
};

// Mean duration [s] of the supinations (s = +1) or pronations (−1) after the first movement.
double MeanDuration(const Tuned& T, int s) {
  double sum = 0;
  int n = 0;
  for (size_t k = 1; k < T.reversals.size(); ++k)
    if (T.dirs[k] == s) sum += T.reversals[k] - T.reversals[k - 1], ++n;
  return n ? sum / n : std::nan("");
}

std::string Fixed(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
}  // namespace

int RunCyclic(const std::string& case_path, const std::string& out_dir) {
  const std::string base_dir = fs::path(case_path).parent_path().string();
  CaseSpec spec;
  Protocol P;
  YAML::Node root;
  Model model;
  try {
    spec = ParseCaseFile(case_path);
    model = Compile(spec);
    root = cli::LoadSpecFile(case_path, "the file");
    P = ReadProtocol(cli::SpecReader(case_path), root["cyclic"], spec);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  } catch (const YAML::Exception& e) {  // a value of the wrong kind in the protocol
    std::fprintf(stderr, "%s:%d:%d: cyclic: %s\n", case_path.c_str(), e.mark.line + 1,
                 e.mark.column + 1, e.msg.c_str());
    return kExitBadInput;
  }
  const int b1 = model.FindBody(P.body1), b2 = model.FindBody(P.body2);
  SurfaceCache surfaces;  // the bone meshes and contact surfaces of every run below
  Runner runner(root, P, case_path + " (cyclic variant)", base_dir, model, b1, b2, &surfaces);

  std::vector<Tuned> tuned(P.positions.size());
  double level = P.excitation;
  int fit_iterations = 0;
  try {
    if (!P.fit_position.empty()) {  // burst level whose mean duration at that position is T
      const Position* q = nullptr;
      for (const Position& p : P.positions)
        if (p.name == P.fit_position) q = &p;
      auto f = [&](double lu) {  // a level too weak to reach the ends counts as 1 s
        ++fit_iterations;
        try {
          const Tuned T = runner.Tune(*q, std::exp(lu));
          return 0.5 * (MeanDuration(T, 1) + MeanDuration(T, -1)) - P.fit_duration;
        } catch (const TooWeak&) {
          return 1.0;
        }
      };
      double a = std::log(1.0), b = std::log(0.02);  // f(a) < 0 (fast) < f(b)
      double fa = f(a), fb = f(b);
      if (fa > 0) {
        std::fprintf(stderr,
                     "%s: cyclic: even full excitation takes %.1f ms at '%s' (> %.1f ms): "
                     "using full excitation\n",
                     case_path.c_str(), 1e3 * (fa + P.fit_duration), q->name.c_str(),
                     1e3 * P.fit_duration);
        level = 1;
      } else {
        if (fb < 0) throw std::runtime_error("even 2 % excitation is faster than the fit target");
        level = std::exp(Illinois(f, a, fa, b, fb, 0.05e-3, 0, 40).first);  // to 0.05 ms
      }
    }
    for (size_t i = 0; i < P.positions.size(); ++i) tuned[i] = runner.Tune(P.positions[i], level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: cyclic: %s\n", case_path.c_str(), e.what());
    return kExitRunFailed;
  }

  // Each position as a plain case: written, then run to the standard outputs.
  nlohmann::json positions = nlohmann::json::array();
  std::string durations =
      "position,movement,direction,from_deg,to_deg,start_s,end_s,duration_ms,burst_switch_s\n";
  Plot angles{
      "Cyclic pronation-supination (seed 003)", "time [s]", "angle [deg] (supination +)", {}, {}};
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  for (size_t i = 0; i < P.positions.size(); ++i) {
    const Position& q = P.positions[i];
    const Tuned& T = tuned[i];
    const double t_end = T.reversals.back() + 0.05;
    const YAML::Node v = runner.Variant({T.level_sup, T.level_pro}, T.switches, q.first, t_end,
                                        spec.name + "_" + q.name);
    const fs::path dir = fs::path(out_dir) / q.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    YAML::Emitter em;
    em << v;
    AngleProbe probe(b1, b2, P.axis);
    std::unique_ptr<CsvRunWriter> writer;
    struct Both final : SampleSink {
      SampleSink* a = nullptr;
      SampleSink* b = nullptr;
      void Sample(const Model& m, const Data& d) override {
        a->Sample(m, d);
        b->Sample(m, d);
      }
    } both;
    studies::YamlRun run;
    try {
      WriteFileAtomic((dir / "case.yaml").string(),
                      "# " + q.name + " position of " + case_path +
                          ", bursts tuned by mjm run (cyclic); relative paths as from " +
                          (base_dir.empty() ? std::string(".") : base_dir) + "\n" + em.c_str() +
                          "\n");
      run = studies::RunVariant(
          v, (dir / "case.yaml").string(), base_dir,
          [&](const Model& m) -> SampleSink& {
            writer = std::make_unique<CsvRunWriter>(m, dir.string());
            both.a = writer.get();
            both.b = &probe;
            return both;
          },
          nullptr, &surfaces);
      if (writer) writer->Finish();
      nlohmann::json js = ToJson(run.result);
      js["case"] = (dir / "case.yaml").string();
      js["outputs"] = {"bodies.csv", "tissues.csv"};
      WriteFileAtomic((dir / "summary.json").string(), js.dump(2) + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", dir.string().c_str(), e.what());
      return kExitRunFailed;
    }
    if (run.status != "completed") {
      std::fprintf(stderr, "%s: %s: %s\n", dir.string().c_str(), run.status.c_str(),
                   run.message.c_str());
      return kExitRunFailed;
    }
    nlohmann::json moves = nlohmann::json::array();
    for (size_t k = 0; k < T.reversals.size(); ++k) {
      const double start = k == 0 ? 0.0 : T.reversals[k - 1];
      const double from = k == 0 ? 0.0 : T.angles[k - 1];
      const char* dn = T.dirs[k] > 0 ? "supination" : "pronation";
      durations += q.name + "," + std::to_string(k) + "," + dn + "," + Fixed(from / kDeg, 3) + "," +
                   Fixed(T.angles[k] / kDeg, 3) + "," + Fixed(start, 6) + "," +
                   Fixed(T.reversals[k], 6) + "," + Fixed(1e3 * (T.reversals[k] - start), 2) + "," +
                   Fixed(T.switches[k], 6) + "\n";
      moves.push_back({{"movement", k},
                       {"direction", dn},
                       {"from_deg", from / kDeg},
                       {"to_deg", T.angles[k] / kDeg},
                       {"start_s", start},
                       {"end_s", T.reversals[k]},
                       {"duration_ms", 1e3 * (T.reversals[k] - start)},
                       {"burst_switch_s", T.switches[k]}});
    }
    positions.push_back(
        {{"name", q.name},
         {"range_deg", {q.lo / kDeg, q.hi / kDeg}},
         {"supinator_level", T.level_sup},
         {"pronator_level", T.level_pro},
         {"supination_ms", 1e3 * MeanDuration(T, 1)},
         {"pronation_ms", 1e3 * MeanDuration(T, -1)},
         {"movements", moves},
         {"outputs", q.name + "/{case.yaml, bodies.csv, tissues.csv, summary.json}"}});
    PlotSeries s{q.name, probe.t, probe.theta, colors[i % 5]};
    for (double& a : s.y) a /= kDeg;
    angles.series.push_back(s);
    for (double lim : {q.lo, q.hi})
      angles.series.push_back(
          {"", {0, t_end}, {lim / kDeg, lim / kDeg}, colors[i % 5], false, true});
  }

  // The durations beside the reference table.
  std::string table = "position,model_supination_ms,model_pronation_ms";
  std::vector<std::string> labels;
  for (const Reference& ref : P.reference)
    for (const auto& [k, v] : ref.rows)
      if (std::find(labels.begin(), labels.end(), k) == labels.end()) labels.push_back(k);
  for (const std::string& l : labels) table += "," + l + "_supination_ms," + l + "_pronation_ms";
  table += "\n";
  std::printf("%s: cyclic pronation-supination, burst excitation %.4g%s%s\n", spec.name.c_str(),
              level, P.fit_position.empty() ? "" : (" (fitted at " + P.fit_position + ")").c_str(),
              P.balance ? ", the stronger group balanced to the weaker at each position" : "");
  std::printf("  %-10s %18s", "position", "model sup/pro [ms]");
  for (const std::string& l : labels) std::printf(" %22s", (l + " sup/pro").c_str());
  std::printf("\n");
  for (size_t i = 0; i < P.positions.size(); ++i) {
    const double su = 1e3 * MeanDuration(tuned[i], 1), pr = 1e3 * MeanDuration(tuned[i], -1);
    table += P.positions[i].name + "," + Fixed(su, 2) + "," + Fixed(pr, 2);
    std::printf("  %-10s %8.1f / %-8.1f", P.positions[i].name.c_str(), su, pr);
    for (const std::string& l : labels) {
      std::string cell = ",,";
      char buf[64] = "";
      for (const Reference& ref : P.reference)
        if (ref.position == P.positions[i].name)
          for (const auto& [k, v] : ref.rows)
            if (k == l) {
              cell = "," + Fixed(v[0], 1) + "," + Fixed(v[1], 1);
              std::snprintf(buf, sizeof buf, "%6.0f / %-6.0f", v[0], v[1]);
            }
      table += cell;
      std::printf(" %22s", buf);
    }
    table += "\n";
    std::printf("\n");
  }
  // middle-is-faster: the central cycle (the position whose range holds 0) quicker than both
  // others, by the mean of its supination and pronation
  nlohmann::json effects = nlohmann::json::object();
  int central = -1;
  for (size_t i = 0; i < P.positions.size(); ++i)
    if (P.positions[i].lo < 0 && P.positions[i].hi > 0) central = static_cast<int>(i);
  auto cycle = [&](size_t i) {
    return 0.5 * (MeanDuration(tuned[i], 1) + MeanDuration(tuned[i], -1));
  };
  if (central >= 0 && P.positions.size() > 1) {
    bool faster = true;
    for (size_t i = 0; i < P.positions.size(); ++i)
      if (static_cast<int>(i) != central) faster &= cycle(central) < cycle(i);
    effects["middle_is_faster"] = faster;
    std::printf("  middle-is-faster: %s (mean movement: %s)\n", faster ? "yes" : "no",
                [&] {
                  std::string s;
                  for (size_t i = 0; i < P.positions.size(); ++i)
                    s += (i ? ", " : "") + P.positions[i].name + " " + Fixed(1e3 * cycle(i), 1) +
                         " ms";
                  return s;
                }()
                    .c_str());
  }
  nlohmann::json pron = nlohmann::json::object();
  for (size_t i = 0; i < P.positions.size(); ++i)
    pron[P.positions[i].name] = MeanDuration(tuned[i], -1) < MeanDuration(tuned[i], 1);
  effects["pronation_faster_than_supination"] = pron;

  // Moment arms of the muscles about the axis through body 2's origin, r = −dL/dφ, over the
  // positions' span ±10° (+: supinating).
  std::string arms_csv = "angle_deg";
  Plot arms{"Muscle moment arms about the rotation axis",
            "angle [deg] (supination +)",
            "moment arm [mm] (+ supinates)",
            {},
            {}};
  std::vector<const HillMuscle*> ms;
  for (const auto& e : model.elements)
    if (const auto* m = dynamic_cast<const HillMuscle*>(e.get())) {
      ms.push_back(m);
      arms_csv += "," + m->name() + "_mm";
    }
  arms_csv += "\n";
  {
    double lo = 0, hi = 0;
    for (const Position& q : P.positions) lo = std::min(lo, q.lo), hi = std::max(hi, q.hi);
    lo -= 10 * kDeg, hi += 10 * kDeg;
    std::vector<PlotSeries> series(ms.size());
    for (size_t j = 0; j < ms.size(); ++j) series[j] = {ms[j]->name(), {}, {}, colors[j % 5]};
    for (double deg = std::round(lo / kDeg); deg <= hi / kDeg + 1e-9; deg += 1) {
      arms_csv += Fixed(deg, 0);
      for (size_t j = 0; j < ms.size(); ++j) {
        const double r = MomentArm(model, *ms[j], b1, b2, P.axis, deg * kDeg);
        arms_csv += "," + Fixed(1e3 * r, 4);
        series[j].x.push_back(deg);
        series[j].y.push_back(1e3 * r);
      }
      arms_csv += "\n";
    }
    for (size_t j = 5; j < series.size(); ++j) series[j].dashed = true;
    arms.series = series;
  }

  nlohmann::json j;
  j["status"] = "completed";
  j["case"] = case_path;
  j["name"] = spec.name;
  j["analysis"] = "cyclic";
  j["excitation"] = level;
  j["balance"] = P.balance;
  if (!P.fit_position.empty())
    j["excitation_fit"] = {{"position", P.fit_position},
                           {"duration_ms", 1e3 * P.fit_duration},
                           {"iterations", fit_iterations}};
  j["positions"] = positions;
  j["effects"] = effects;
  j["outputs"] = {"durations.csv", "table3.csv", "angles.svg", "moment_arms.csv",
                  "moment_arms.svg"};
  try {
    WriteFileAtomic((fs::path(out_dir) / "durations.csv").string(), durations);
    WriteFileAtomic((fs::path(out_dir) / "table3.csv").string(), table);
    WriteFileAtomic((fs::path(out_dir) / "angles.svg").string(), RenderSvg(angles));
    WriteFileAtomic((fs::path(out_dir) / "moment_arms.csv").string(), arms_csv);
    WriteFileAtomic((fs::path(out_dir) / "moment_arms.svg").string(), RenderSvg(arms));
    WriteFileAtomic((fs::path(out_dir) / "summary.json").string(), j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitRunFailed;
  }
  std::printf(
      "  outputs: %s/{summary.json, durations.csv, table3.csv, angles.svg, moment_arms.csv, "
      "moment_arms.svg, POSITION/}\n",
      out_dir.c_str());
  return kExitOk;
}

}  // namespace mjm
