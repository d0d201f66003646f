#include "mjm/studies/cyclic.hpp"

#include <algorithm>
#include <cstdio>

#include "mjm/case/tissue_types.hpp"
#include "mjm/studies/case_variants.hpp"

namespace mjm::studies::cyclic {

Protocol ReadProtocol(const SpecReader& r, const YAML::Node& c, const CaseSpec& spec) {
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

void AngleProbe::Sample(const Model&, const Data& d) {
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

// Burst levels (supinators, pronators) at a position for the base level: with `balance`, the
// stronger group's level is scaled down so that both groups' capacities Σ F_max |r| at the
// middle of the range are equal (seed 003 after Winter & Kleweno 1993: harmonic movement
// needs equal torques both ways).
std::pair<double, double> Runner::Levels(const Position& q, double level) const {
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

CaseSpec Runner::WithoutProtocol(const YAML::Node& base, const std::string& label,
                                 const std::string& base_dir) {
  YAML::Node plain = YAML::Clone(base);
  plain.remove("cyclic");
  YAML::Emitter emit;
  emit << plain;
  return ParseCaseString(emit.c_str(), label, base_dir);
}

std::vector<std::pair<double, double>> Runner::Bursts(double level, const std::vector<double>& sw,
                                                      bool on, double t_end) const {
  std::vector<std::pair<double, double>> pts;
  pts.push_back({0, on ? level : 0});
  for (double s : sw) {
    pts.push_back({s, on ? level : 0});
    on = !on;
    pts.push_back({s + P_.ramp, on ? level : 0});
  }
  pts.push_back({std::max(t_end, sw.empty() ? 0.0 : sw.back() + P_.ramp) + 1, on ? level : 0});
  return pts;
}

// The case with the bursts of the given switch times and t_end.
YAML::Node Runner::Variant(std::pair<double, double> levels, const std::vector<double>& sw,
                           int first, double t_end, const std::string& name) const {
  YAML::Node root = YAML::Clone(base_);
  root.remove("cyclic");
  root["name"] = name;
  root["settings"]["t_end"] = studies::WithUnit(t_end, "s");
  // group g (+1 supinators, −1 pronators) is on during movement k when Direction(k) == g
  for (int g : {1, -1}) {
    YAML::Node pts(YAML::NodeType::Sequence);
    for (const auto& [t, u] : Bursts(g > 0 ? levels.first : levels.second, sw, first == g, t_end)) {
      YAML::Node p(YAML::NodeType::Sequence);
      p.push_back(studies::WithUnit(t, "s"));
      p.push_back(studies::ExactNumber(u));
      p.SetStyle(YAML::EmitterStyle::Flow);
      pts.push_back(p);
    }
    YAML::Node f;
    f["type"] = "table";
    f["points"] = pts;
    for (const std::string& m : g > 0 ? P_.supinators : P_.pronators)
      studies::FindPath(root, "tissues." + m)["excitation"] = f;
  }
  return root;
}

// As Variant, in the spec: the reader reads "t s" as t·1 and the exact number u as u, so the
// table's doubles are the points' own.
CaseSpec Runner::VariantSpec(std::pair<double, double> levels, const std::vector<double>& sw,
                             int first, double t_end, const std::string& name) const {
  CaseSpec cs = base_spec_;
  cs.name = name;
  cs.settings.t_end = t_end;
  for (int g : {1, -1}) {
    TimeFunctionSpec f;
    f.kind = TimeFunctionSpec::Kind::kTable;
    for (const auto& [t, u] : Bursts(g > 0 ? levels.first : levels.second, sw, first == g, t_end))
      f.t.push_back(t + 0.0), f.y.push_back(u * 1.0);
    f.label = "table(points)";
    f.key = "excitation";
    for (const std::string& m : g > 0 ? P_.supinators : P_.pronators)
      for (TissueSpec& t : cs.tissues)
        if (t.name == m) {
          TimeFunctionSpec fm = f;
          fm.element = t.path_text;
          t.Params<MuscleSpec>().excitation = fm;
        }
  }
  return cs;
}

// Runs a variant, stopping at the end of the movement in direction dir that started at
// t_from once its burst has stopped at t_watch (t_watch < 0: to the end). Throws on a refused or
// failed run.
AngleProbe Runner::Run(const CaseSpec& variant, double t_from, double t_watch, int dir) const {
  AngleProbe probe(b1_, b2_, P_.axis);
  std::atomic<bool> stop{false};
  if (t_watch >= 0) probe.Watch(t_from, t_watch, dir, &stop);
  const studies::YamlRun run = studies::RunSpec(
      variant, [&](const Model&) -> SampleSink& { return probe; }, &stop, surfaces_);
  if (run.status == "refused" || run.status == "failed")
    throw std::runtime_error(run.status + ": " + run.message);
  return probe;
}

Tuned Runner::Tune(const Position& q, double level) const {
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
      const AngleProbe p = Run(VariantSpec(levels, sw, q.first, s + 1.0, "tune"), t0, s, d);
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

std::string Runner::FormatAngle(double a) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f deg", a / kDeg);
  return b;
}

// Mean duration [s] of the supinations (s = +1) or pronations (−1) after the first movement.
double MeanDuration(const Tuned& T, int s) {
  double sum = 0;
  int n = 0;
  for (size_t k = 1; k < T.reversals.size(); ++k)
    if (T.dirs[k] == s) sum += T.reversals[k] - T.reversals[k - 1], ++n;
  return n ? sum / n : std::nan("");
}

LevelFit FitLevel(const Runner& runner, const Protocol& P) {
  LevelFit fit;
  const Position* q = nullptr;
  for (const Position& p : P.positions)
    if (p.name == P.fit_position) q = &p;
  auto f = [&](double lu) {
    ++fit.iterations;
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
    fit.full_too_slow = true;
    fit.full_duration = fa + P.fit_duration;
    fit.level = 1;
    return fit;
  }
  if (fb < 0) throw std::runtime_error("even 2 % excitation is faster than the fit target");
  fit.level = std::exp(Illinois(f, a, fa, b, fb, 0.05e-3, 0, 40).first);  // to 0.05 ms
  return fit;
}

}  // namespace mjm::studies::cyclic
