// mjm calibrate: a joint's tabulated bushing law adjusted so that the whole motion segment — the
// bushing with the ligaments and every other tissue across it — follows a measured
// moment–rotation curve under a pure moment (the quasi-static laxity test of mjm/analysis), and
// corridor checks of multi-joint segments (Nightingale et al. 2007's O–C2, say).
//
// Fixed point on the bushing table b(θ_i) at the target's own rotations θ_i:
//   b ← b + (M_target(θ_i) − M_segment(θ_i)),
// exact in one step when the other tissues' moment depends on the rotation alone; a few steps
// absorb the coupling through the bushing's other axes. The law is kept monotone (a floor on its
// slope); where the other tissues alone exceed the target the floor binds and the point is
// reported as clamped — the segment then cannot follow the data with that tissue layout.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "mjm/analysis/laxity.hpp"
#include "mjm/app/cli_util.hpp"
#include "mjm/app/commands.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_reader.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/case/units.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/svg_plot.hpp"
#include "mjm/io/writers.hpp"
#include "mjm/studies/case_variants.hpp"
#include "tissues/ligament.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {

constexpr double kDeg = 180 / kPi;

struct Segment {
  std::string fixed, loaded;      // held body; body loaded by the moment
  std::vector<std::string> free;  // bodies between them, left free
  int axis = 1;                   // 0, 1, 2: rx, ry, rz of the fixed body's frame
};

// Ligaments whose slack is calibrated together: the least slack δ added to their slack_length
// for which they carry at most `share` of the target moment at the target's end on `side`.
struct SlackGroup {
  std::vector<std::string> tissues;
  int side = +1;       // +1: the target's largest rotation (flexion), −1: its smallest
  double share = 0.5;  // [-]
  double max = 5e-3;   // [m] the largest slack tried
};

struct JointSpec {
  std::string tissue, axis_name;
  Segment seg;
  std::vector<SlackGroup> slack;
  double tolerance = 0.25 / kDeg;     // [rad] at the target points
  std::vector<double> theta, moment;  // target [rad], [N·m], sorted by θ
  int line = 0;
};

struct CheckSpec {
  std::string name;
  Segment seg;
  bool required = true;
  double tolerance = 0.05 / kDeg;            // [rad] either side: the digitising resolution
  std::vector<double> moment, lower, upper;  // corridor [N·m], [rad], [rad]
};

struct Spec {
  std::string path, case_path;
  std::vector<JointSpec> joints;
  std::vector<CheckSpec> checks;
};

int AxisIndex(const SpecReader& r, const YAML::Node& n) {
  const std::string a = n.as<std::string>();
  if (a == "rx") return 0;
  if (a == "ry") return 1;
  if (a == "rz") return 2;
  r.Fail(n, "'axis' must be rx, ry or rz (moment–rotation calibration), got '" + a + "'");
}

Segment ReadSegment(const SpecReader& r, const YAML::Node& n) {
  Segment s;
  s.fixed = r.Str(n, "fixed");
  s.loaded = r.Str(n, "loaded");
  if (n["free"]) {
    if (!n["free"].IsSequence()) r.Fail(n["free"], "'free' is a list of body names");
    for (const YAML::Node& b : n["free"]) s.free.push_back(b.as<std::string>());
  }
  if (!n["axis"]) r.Fail(n, "missing 'axis'");
  s.axis = AxisIndex(r, n["axis"]);
  return s;
}

// [[x, f], …] with units: x an angle, f a moment.
void ReadPairs(const SpecReader& r, const YAML::Node& list, const char* what,
               std::vector<std::vector<double>*> cols, std::vector<Dimension> dims) {
  if (!list || !list.IsSequence() || list.size() < 2)
    r.Fail(list ? list : YAML::Node(), std::string("'") + what + "' must list at least 2 points");
  for (const YAML::Node& p : list) {
    if (!p.IsSequence() || p.size() != cols.size())
      r.Fail(p, std::string("each '") + what + "' point has " + std::to_string(cols.size()) +
                    " values");
    for (size_t k = 0; k < cols.size(); ++k) {
      std::string err;
      auto q = ParseQuantity(p[k].as<std::string>(), err);
      if (!q) r.Fail(p[k], std::string("'") + what + "': " + err);
      if (q->dimension != dims[k])
        r.Fail(p[k], std::string("'") + what + "': expected " +
                         (dims[k] == dim::kTorque ? "a moment (N*m)" : "an angle (deg, rad)") +
                         ", got '" + p[k].as<std::string>() + "'");
      cols[k]->push_back(q->value);
    }
  }
}

Spec ReadCalibrationSpec(const std::string& path) {
  SpecReader r(path);
  const YAML::Node root = LoadSpecFile(path, "the calibration file");
  if (!root.IsMap()) r.Fail(root, "a calibration file is a map");
  r.Keys(root, {"mjm_calibration", "description", "case", "joints", "checks"});
  Spec s;
  s.path = path;
  s.case_path = r.DataFile(root, "case");
  if (!root["joints"] || !root["joints"].IsSequence())
    r.Fail(root, "expected 'joints:' with a list of joints");
  for (const YAML::Node& j : root["joints"]) {
    if (!j.IsMap()) r.Fail(j, "a joint is a map");
    r.Keys(j, {"tissue", "axis", "fixed", "loaded", "free", "tolerance", "target", "slack"});
    JointSpec js;
    js.line = j.Mark().line + 1;
    js.tissue = r.Str(j, "tissue");
    js.axis_name = r.Str(j, "axis");
    js.seg = ReadSegment(r, j);
    if (j["tolerance"]) js.tolerance = r.Quantity(j["tolerance"], "tolerance", dim::kNone);
    if (!(js.tolerance > 0)) r.Fail(j["tolerance"], "'tolerance' must be positive");
    if (const YAML::Node sl = j["slack"]) {
      if (!sl.IsSequence()) r.Fail(sl, "'slack' is a list of ligament groups");
      for (const YAML::Node& g : sl) {
        if (!g.IsMap()) r.Fail(g, "a slack group is a map");
        r.Keys(g, {"tissues", "side", "share", "max"});
        SlackGroup sg;
        if (!g["tissues"] || !g["tissues"].IsSequence() || g["tissues"].size() == 0)
          r.Fail(g, "a slack group needs 'tissues: [names]'");
        for (const YAML::Node& t : g["tissues"]) sg.tissues.push_back(t.as<std::string>());
        const std::string side = r.Str(g, "side");
        if (side != "positive" && side != "negative")
          r.Fail(g["side"], "'side' is positive or negative (the target's end that is checked)");
        sg.side = side == "positive" ? 1 : -1;
        if (g["share"]) sg.share = r.Quantity(g["share"], "share", dim::kNone);
        if (!(sg.share > 0 && sg.share < 1)) r.Fail(g["share"], "'share' must lie in (0, 1)");
        if (g["max"]) sg.max = r.Quantity(g["max"], "max", dim::kLength);
        if (!(sg.max > 0)) r.Fail(g["max"], "'max' must be a positive length");
        js.slack.push_back(sg);
      }
    }
    ReadPairs(r, j["target"], "target", {&js.theta, &js.moment}, {dim::kNone, dim::kTorque});
    std::vector<size_t> idx(js.theta.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(),
              [&](size_t a, size_t b) { return js.theta[a] < js.theta[b]; });
    std::vector<double> th, mo;
    for (size_t i : idx) th.push_back(js.theta[i]), mo.push_back(js.moment[i]);
    for (size_t i = 1; i < th.size(); ++i)
      if (!(th[i] > th[i - 1] && mo[i] > mo[i - 1]))
        r.Fail(j["target"], "'target' must rise: moment increasing with rotation");
    js.theta = th;
    js.moment = mo;
    s.joints.push_back(js);
  }
  if (root["checks"]) {
    if (!root["checks"].IsSequence()) r.Fail(root["checks"], "'checks' is a list");
    for (const YAML::Node& c : root["checks"]) {
      if (!c.IsMap()) r.Fail(c, "a check is a map");
      r.Keys(c, {"name", "axis", "fixed", "loaded", "free", "required", "tolerance", "corridor"});
      CheckSpec cs;
      cs.name = r.Str(c, "name");
      cs.seg = ReadSegment(r, c);
      if (c["tolerance"]) cs.tolerance = r.Quantity(c["tolerance"], "tolerance", dim::kNone);
      if (!(cs.tolerance >= 0)) r.Fail(c["tolerance"], "'tolerance' must not be negative");
      if (c["required"]) {
        const std::string v = c["required"].as<std::string>();
        if (v != "true" && v != "false") r.Fail(c["required"], "'required' is true or false");
        cs.required = v == "true";
      }
      ReadPairs(r, c["corridor"], "corridor", {&cs.moment, &cs.lower, &cs.upper},
                {dim::kTorque, dim::kNone, dim::kNone});
      for (size_t i = 0; i < cs.moment.size(); ++i)
        if (cs.lower[i] > cs.upper[i])
          r.Fail(c["corridor"][i], "a corridor point is [moment, lower, upper] with lower ≤ upper");
      s.checks.push_back(cs);
    }
  }
  return s;
}

// Every body a tissue names (keys body, body1, body2 at any depth).
void BodiesNamed(const YAML::Node& n, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if ((k == "body" || k == "body1" || k == "body2") && kv.second.IsScalar())
        out.insert(kv.second.as<std::string>());
      else
        BodiesNamed(kv.second, out);
    }
  } else if (n.IsSequence()) {
    for (const YAML::Node& c : n) BodiesNamed(c, out);
  }
}

// The segment as a case of its own: the fixed body held, the loaded and free bodies free, the
// tissues among them without their damping; loads, contacts, poses and gravity left out (a
// pure-moment test).
YAML::Node SegmentCase(const YAML::Node& root, const Segment& s, const std::string& where) {
  YAML::Node out = YAML::Clone(root);
  for (const char* k : {"loads", "contacts", "poses", "gravity", "output"}) out.remove(k);
  std::set<std::string> kept = {s.fixed, s.loaded};
  kept.insert(s.free.begin(), s.free.end());
  YAML::Node bodies(YAML::NodeType::Sequence);
  std::set<std::string> found;
  for (const YAML::Node& b : root["bodies"]) {
    const std::string name = b["name"] ? b["name"].as<std::string>() : "";
    if (!kept.count(name)) continue;
    found.insert(name);
    YAML::Node nb = YAML::Clone(b);
    if (name == s.fixed) {
      nb["type"] = "fixed";
      for (const char* k : {"motion", "velocity", "angular_velocity"}) nb.remove(k);
    } else if (nb["type"] && nb["type"].as<std::string>() != "free") {
      throw InputError(where + ": body '" + name +
                       "' must be free in the case to be loaded or left free");
    }
    bodies.push_back(nb);
  }
  for (const std::string& k : kept)
    if (!found.count(k)) throw InputError(where + ": the case has no body '" + k + "'");
  out["bodies"] = bodies;
  YAML::Node tissues(YAML::NodeType::Sequence);
  for (const YAML::Node& t : root["tissues"]) {
    std::set<std::string> names;
    BodiesNamed(t, names);
    bool inside = !names.empty();
    for (const std::string& b : names) inside &= kept.count(b) > 0;
    if (!inside) continue;
    // damping does not change a static equilibrium but stiffens dynamic relaxation (40× slower
    // on seed 002's 3.50 kN·s/m ligaments)
    YAML::Node nt = YAML::Clone(t);
    nt.remove("damping");
    tissues.push_back(nt);
  }
  out["tissues"] = tissues;
  return out;
}

YAML::Node TissueAxis(const YAML::Node& root, const std::string& tissue, const std::string& axis) {
  return studies::FindPath(root, "tissues." + tissue + ".axes." + axis);
}

// The law b(θ) as an inline table in the case tree.
void SetTableLaw(YAML::Node root, const std::string& tissue, const std::string& axis,
                 const std::vector<double>& theta, const std::vector<double>& b) {
  YAML::Node axes = studies::FindPath(root, "tissues." + tissue + ".axes");
  YAML::Node law(YAML::NodeType::Map);
  law["type"] = "table";
  YAML::Node pts(YAML::NodeType::Sequence);
  for (size_t i = 0; i < theta.size(); ++i) {
    YAML::Node p(YAML::NodeType::Sequence);
    p.push_back(studies::ExactNumber(theta[i]));
    p.push_back(studies::WithUnit(b[i], "N*m"));
    pts.push_back(p);
  }
  law["points"] = pts;
  axes[axis] = law;
}

// Piecewise-linear y(x) through sorted xs, clamped at the ends.
double Interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const size_t i = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
  const double w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + w * (ys[i] - ys[i - 1]);
}

struct Curve {                        // the segment's moment–rotation, sorted by moment
  std::vector<double> moment, theta;  // [N·m], [rad]
  int unconverged = 0;
  bool monotone = true;
};

// The bone meshes and contact surfaces of the segment cases, read and built once for all the
// fit's evaluations (one calibration per process; a changed file is a new key).
SurfaceCache& SegmentSurfaces() {
  static SurfaceCache cache;
  return cache;
}

Curve SegmentCurve(const YAML::Node& seg_case, const Segment& s, double max_moment, int steps,
                   const std::string& label, const std::string& base_dir) {
  YAML::Emitter emit;
  emit << seg_case;
  const CaseSpec cs = ParseCaseString(emit.c_str(), label, base_dir);
  const Model model = Compile(cs, &SegmentSurfaces());
  LaxitySpec ls;
  ls.body = model.FindBody(s.loaded);
  ls.reference = model.FindBody(s.fixed);
  ls.moment = true;
  ls.direction = Vec3::Unit(s.axis);
  ls.max_load = max_moment;
  ls.steps = steps;
  std::vector<LaxityRow> rows = RunLaxity(model, ls, RelaxOptions{});
  std::sort(rows.begin(), rows.end(),
            [](const LaxityRow& a, const LaxityRow& b) { return a.load < b.load; });
  Curve c;
  for (const LaxityRow& r : rows) {
    c.moment.push_back(r.load);
    c.theta.push_back(r.rotation);
    c.unconverged += r.converged ? 0 : 1;
  }
  for (size_t i = 1; i < c.theta.size(); ++i) c.monotone &= c.theta[i] > c.theta[i - 1];
  return c;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The laxity is stepped at 0.1 N·m or finer.
int StepsFor(double max_moment) {
  return std::max(10, static_cast<int>(std::ceil(max_moment / 0.1)));
}

// Target points that measure the fit: the neutral zone's near-zero moments fix no rotation.
constexpr double kMinFitMoment = 0.05;  // [N·m]

double JointError(const JointSpec& j, const Curve& c) {
  double e = 0;
  for (size_t k = 0; k < j.theta.size(); ++k)
    if (std::abs(j.moment[k]) >= kMinFitMoment)
      e = std::max(e, std::abs(Interp(c.moment, c.theta, j.moment[k]) - j.theta[k]));
  return e;
}

struct JointResult {
  std::vector<double> law;  // bushing b(θ_i) [N·m]
  Curve curve;
  std::vector<double> errors;  // per iteration [rad]
  std::vector<int> clamped;    // indices where the slope floor binds
  std::vector<double> slack;   // added per slack group [m]
};

// slack_length of a ligament in the case [m]
double SlackLength(const YAML::Node& root, const std::string& tissue, const std::string& where) {
  const YAML::Node n = studies::FindPath(root, "tissues." + tissue + ".slack_length");
  if (!n) throw InputError(where + ": ligament '" + tissue + "' needs a slack_length in the case");
  std::string err;
  auto q = ParseQuantity(n.as<std::string>(), err);
  if (!q) throw InputError(where + ": '" + tissue + "' slack_length: " + err);
  return q->value;
}

// The group's path lengths at the initial pose [m] (taut: reference strain 0), so that the
// calibrated slack does not depend on the slack the case had before.
std::vector<double> TautLengths(const YAML::Node& root, const JointSpec& j, const SlackGroup& g,
                                const std::string& label, const std::string& base_dir) {
  YAML::Node seg = SegmentCase(root, j.seg, label);
  for (const std::string& t : g.tissues) {
    SlackLength(root, t, label);  // must be there: --update writes it
    YAML::Node n = studies::FindPath(seg, "tissues." + t);
    if (!n) throw InputError(label + ": ligament '" + t + "' does not span " + j.tissue);
    n.remove("slack_length");
    n["reference_strain"] = "0";
  }
  YAML::Emitter emit;
  emit << seg;
  const Model model = Compile(ParseCaseString(emit.c_str(), label, base_dir), &SegmentSurfaces());
  std::vector<double> out;
  for (const std::string& t : g.tissues) {
    const Ligament* lig = nullptr;
    for (const auto& e : model.elements)
      if (e->name() == t) lig = dynamic_cast<const Ligament*>(e.get());
    if (!lig) throw InputError(label + ": '" + t + "' is not a ligament");
    out.push_back(lig->slack_length());
  }
  return out;
}

void AddSlack(YAML::Node root, const SlackGroup& g, const std::vector<double>& base, double d) {
  for (size_t i = 0; i < g.tissues.size(); ++i)
    studies::SetPath(root, "tissues." + g.tissues[i] + ".slack_length",
                     studies::WithUnit(base[i] + d, "m"));
}

// The least slack δ ∈ [0, max] for which the group carries at most share × M_target at the
// target's points on its side: with the bushing at (1 − share) × target, the segment must reach
// each target rotation at its moment. Bisection (monotone in δ). [m]
double CalibrateSlack(YAML::Node root, const JointSpec& j, const SlackGroup& g,
                      const std::vector<double>& base, const std::string& label,
                      const std::string& base_dir) {
  std::vector<double> soft = j.moment;
  for (double& m : soft) m *= 1 - g.share;
  SetTableLaw(root, j.tissue, j.axis_name, j.theta, soft);
  const double m_end = g.side > 0 ? j.moment.back() : j.moment.front();
  auto reaches = [&](double d) {
    YAML::Node r = YAML::Clone(root);
    AddSlack(r, g, base, d);
    const Curve c = SegmentCurve(SegmentCase(r, j.seg, label), j.seg, std::abs(m_end),
                                 StepsFor(std::abs(m_end)), label, base_dir);
    for (size_t k = 0; k < j.theta.size(); ++k)  // every target point on the group's side
      if (g.side * j.moment[k] >= kMinFitMoment &&
          g.side * Interp(c.moment, c.theta, j.moment[k]) < g.side * j.theta[k])
        return false;
    return true;
  };
  if (reaches(0)) return 0;
  if (!reaches(g.max)) return g.max;
  double lo = 0, hi = g.max;
  for (int it = 0; it < 12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? hi : lo) = mid;
  }
  return hi;
}

JointResult Calibrate(YAML::Node& root, const JointSpec& j, const std::string& label,
                      const std::string& base_dir, int max_iterations) {
  const size_t n = j.theta.size();
  JointResult res;
  for (const SlackGroup& g : j.slack) {
    const std::vector<double> base = TautLengths(root, j, g, label, base_dir);
    const double d = CalibrateSlack(YAML::Clone(root), j, g, base, label, base_dir);
    AddSlack(root, g, base, d);
    res.slack.push_back(d);
  }
  res.law = j.moment;  // start from the target itself
  const double max_m = MaxAbs(j.moment);
  // slope floor: 1 % of the target's mean stiffness
  const double s_min =
      0.01 * (j.moment.back() - j.moment.front()) / (j.theta.back() - j.theta.front());
  size_t i0 = 0;  // the point nearest θ = 0 stays put
  for (size_t i = 1; i < n; ++i)
    if (std::abs(j.theta[i]) < std::abs(j.theta[i0])) i0 = i;
  for (int it = 0;; ++it) {
    YAML::Node r = YAML::Clone(root);
    SetTableLaw(r, j.tissue, j.axis_name, j.theta, res.law);
    res.curve =
        SegmentCurve(SegmentCase(r, j.seg, label), j.seg, max_m, StepsFor(max_m), label, base_dir);
    res.errors.push_back(JointError(j, res.curve));
    if (res.errors.back() < 0.1 * j.tolerance || it + 1 >= max_iterations) break;
    // M_segment(θ_i) from the curve sorted by rotation
    std::vector<size_t> idx(res.curve.theta.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(),
              [&](size_t a, size_t b) { return res.curve.theta[a] < res.curve.theta[b]; });
    std::vector<double> th, mo;
    for (size_t i : idx) th.push_back(res.curve.theta[i]), mo.push_back(res.curve.moment[i]);
    const std::vector<double> old = res.law;
    for (size_t i = 0; i < n; ++i) {
      // beyond the tested range the correction of the nearest end is carried on
      const double t = std::clamp(j.theta[i], th.front(), th.back());
      res.law[i] = old[i] + (Interp(j.theta, j.moment, t) - Interp(th, mo, t));
    }
    res.law[i0] = old[i0] == 0 ? 0 : res.law[i0];
    res.clamped.clear();
    for (size_t i = i0 + 1; i < n; ++i) {
      const double floor = res.law[i - 1] + s_min * (j.theta[i] - j.theta[i - 1]);
      if (res.law[i] < floor) res.law[i] = floor, res.clamped.push_back(static_cast<int>(i));
    }
    for (size_t i = i0; i-- > 0;) {
      const double ceil = res.law[i + 1] - s_min * (j.theta[i + 1] - j.theta[i]);
      if (res.law[i] > ceil) res.law[i] = ceil, res.clamped.push_back(static_cast<int>(i));
    }
  }
  return res;
}

Plot JointPlot(const JointSpec& j, const JointResult& r) {
  Plot p;
  p.title =
      j.tissue + " " + j.axis_name + ": motion segment " + j.seg.loaded + " on " + j.seg.fixed;
  p.x_label = "rotation [deg]";
  p.y_label = "moment [N·m]";
  PlotSeries target{"target (data)", {}, j.moment, "#000000", true, false};
  for (double t : j.theta) target.x.push_back(t * kDeg);
  PlotSeries seg{"segment (model)", {}, r.curve.moment, "#1f77b4", false, false};
  for (double t : r.curve.theta) seg.x.push_back(t * kDeg);
  PlotSeries law{"bushing law alone", {}, r.law, "#d62728", false, true};
  for (double t : j.theta) law.x.push_back(t * kDeg);
  p.series = {target, seg};
  if (std::all_of(r.law.begin(), r.law.end(), [](double v) { return std::isfinite(v); }))
    p.series.push_back(law);  // not in --check: the law is the case's own, not calibrated here
  return p;
}

struct CheckResult {
  Curve curve;
  std::vector<double> model;  // θ at each corridor moment [rad]
  int inside = 0;
  bool pass = false;
};

CheckResult RunCheck(const YAML::Node& root, const CheckSpec& c, const std::string& label,
                     const std::string& base_dir) {
  CheckResult r;
  const double max_m = MaxAbs(c.moment);
  r.curve =
      SegmentCurve(SegmentCase(root, c.seg, label), c.seg, max_m, StepsFor(max_m), label, base_dir);
  for (size_t k = 0; k < c.moment.size(); ++k) {
    const double t = Interp(r.curve.moment, r.curve.theta, c.moment[k]);
    r.model.push_back(t);
    r.inside += (t >= c.lower[k] - c.tolerance && t <= c.upper[k] + c.tolerance) ? 1 : 0;
  }
  r.pass = r.inside == static_cast<int>(c.moment.size()) && r.curve.unconverged == 0;
  return r;
}

Plot CheckPlot(const CheckSpec& c, const CheckResult& r) {
  Plot p;
  p.title = c.name;
  p.x_label = "moment [N·m]";
  p.y_label = "rotation [deg]";
  // the corridor as bands, one per sign so the band does not cross the origin's gap
  for (int sgn : {-1, 1}) {
    PlotBand b{"corridor", {}, {}, {}, "#cccccc"};
    for (size_t k = 0; k < c.moment.size(); ++k)
      if (c.moment[k] * sgn >= 0) {
        b.x.push_back(c.moment[k]);
        b.lower.push_back(c.lower[k] * kDeg);
        b.upper.push_back(c.upper[k] * kDeg);
      }
    if (b.x.size() >= 2) p.bands.push_back(b);
  }
  PlotSeries seg{"segment (model)", r.curve.moment, {}, "#1f77b4", false, false};
  for (double t : r.curve.theta) seg.y.push_back(t * kDeg);
  p.series = {seg};
  return p;
}

nlohmann::json Deg(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(x * kDeg);
  return a;
}

// The calibrated law into the CSV file the case's law names (columns and units as it reads them).
std::string WriteLawFile(const YAML::Node& case_root, const std::string& case_dir,
                         const JointSpec& j, const std::vector<double>& law,
                         const std::string& spec_path) {
  const YAML::Node n = TissueAxis(case_root, j.tissue, j.axis_name);
  if (!n || !n["file"]) return "";
  const std::string rel = n["file"].as<std::string>();
  const std::string xc = n["x_column"] ? n["x_column"].as<std::string>() : "x";
  const std::string fc = n["f_column"] ? n["f_column"].as<std::string>() : "f";
  auto factor = [&](const char* key) {
    if (!n[key]) return 1.0;
    std::string err;
    auto u = ParseUnit(n[key].as<std::string>(), err);
    return u ? u->value : 1.0;
  };
  const double xs = factor("x_unit"), fs = factor("f_unit");
  std::ostringstream out;
  out << "# " << j.tissue << " " << j.axis_name << ": bushing law written by mjm calibrate "
      << spec_path << "\n"
      << xc << "," << fc << "\n";
  for (size_t i = 0; i < law.size(); ++i)
    out << studies::ExactNumber(j.theta[i] / xs) << "," << studies::ExactNumber(law[i] / fs)
        << "\n";
  if (IsSharedPath(rel))  // the shared data are read in place, never written (README "Data")
    throw InputError(spec_path + ": " + j.tissue + " " + j.axis_name + ": its law file '" + rel +
                     "' is in the shared data folder, which mjm calibrate does not write");
  const fs::path p = ResolveDataPath(rel, case_dir);
  fs::create_directories(p.parent_path());
  WriteFileAtomic(p.string(), out.str());
  return p.string();
}

std::string Fixed4(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

int CmdCalibrate(const CalibrateOptions& o) {
  return cli::Guard("", [&]() -> int {
    const Spec spec = ReadCalibrationSpec(o.spec);
    const YAML::Node case_root = LoadSpecFile(spec.case_path, "the file");
    const std::string case_dir = fs::path(spec.case_path).parent_path().string();
    const std::string label = spec.case_path;
    const fs::path out = o.out_dir;
    fs::create_directories(out);
    for (const JointSpec& j : spec.joints) {
      const YAML::Node law = TissueAxis(case_root, j.tissue, j.axis_name);
      if (!law)
        throw InputError(o.spec + ":" + std::to_string(j.line) + ": the case has no tissue '" +
                         j.tissue + "' with an axis '" + j.axis_name + "'");
    }
    nlohmann::json report;
    report["spec"] = o.spec;
    report["case"] = spec.case_path;
    report["mode"] = o.check ? "check" : "calibrate";
    YAML::Node calibrated = YAML::Clone(case_root);
    bool ok = true;
    std::vector<std::pair<size_t, std::string>> slack_edits;  // case-file text edits (--update)
    std::string html =
        "<html><head><meta charset=\"utf-8\"><title>calibration</title></head><body>\n"
        "<h1>Calibration of " +
        spec.case_path + "</h1>\n";
    for (const JointSpec& j : spec.joints) {
      JointResult r;
      if (o.check) {  // the case as written
        const double max_m = MaxAbs(j.moment);
        r.curve = SegmentCurve(SegmentCase(case_root, j.seg, label), j.seg, max_m, StepsFor(max_m),
                               label, case_dir);
        r.errors.push_back(JointError(j, r.curve));
        r.law.assign(j.theta.size(), std::nan(""));
      } else {
        r = Calibrate(calibrated, j, label, case_dir, o.max_iterations);
        SetTableLaw(calibrated, j.tissue, j.axis_name, j.theta, r.law);
      }
      const double err = r.errors.back();
      const bool within = err <= j.tolerance && r.curve.unconverged == 0;
      ok &= within;
      const std::string stem = j.tissue + "_" + j.axis_name;
      WriteFileAtomic((out / (stem + ".svg")).string(), RenderSvg(JointPlot(j, r)));
      std::ostringstream csv;
      csv << "rotation_deg,moment_Nm\n";
      for (size_t i = 0; i < j.theta.size() && !o.check; ++i)
        csv << studies::ExactNumber(j.theta[i] * kDeg) << "," << studies::ExactNumber(r.law[i])
            << "\n";
      if (!o.check) WriteFileAtomic((out / (stem + ".csv")).string(), csv.str());
      std::string written;
      if (o.update && !o.check) written = WriteLawFile(case_root, case_dir, j, r.law, o.spec);
      nlohmann::json jj;
      jj["tissue"] = j.tissue;
      jj["axis"] = j.axis_name;
      jj["fixed"] = j.seg.fixed;
      jj["loaded"] = j.seg.loaded;
      jj["max_error_deg"] = err * kDeg;
      jj["tolerance_deg"] = j.tolerance * kDeg;
      jj["within"] = within;
      jj["iterations"] = Deg(r.errors);
      jj["unconverged_levels"] = r.curve.unconverged;
      jj["clamped_points"] = r.clamped.size();
      jj["target_rotation_deg"] = Deg(j.theta);
      jj["target_moment_Nm"] = j.moment;
      if (!o.check) jj["law_moment_Nm"] = r.law;
      jj["segment_moment_Nm"] = r.curve.moment;
      jj["segment_rotation_deg"] = Deg(r.curve.theta);
      if (!written.empty()) jj["written"] = written;
      for (size_t g = 0; g < r.slack.size(); ++g) {
        nlohmann::json sg;
        sg["tissues"] = j.slack[g].tissues;
        sg["added_slack_mm"] = r.slack[g] * 1e3;
        sg["at_max"] = r.slack[g] >= j.slack[g].max;
        jj["slack"].push_back(sg);
        for (const std::string& t : j.slack[g].tissues)
          slack_edits.push_back(
              {studies::FindPath(case_root, "tissues." + t + ".slack_length").Mark().pos,
               Fixed4(1e3 * SlackLength(calibrated, t, label)) + " mm"});
      }
      report["joints"].push_back(jj);
      std::string slack_text;
      for (size_t g = 0; g < r.slack.size(); ++g) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%.3f mm%s", g ? ", " : "; slack +", r.slack[g] * 1e3,
                      r.slack[g] >= j.slack[g].max ? " (at its max)" : "");
        slack_text += buf;
      }
      std::printf("%-10s %s: max error %.3f deg at the target points (tolerance %.3f) %s%s%s%s\n",
                  j.tissue.c_str(), j.axis_name.c_str(), err * kDeg, j.tolerance * kDeg,
                  within ? "ok" : "NOT WITHIN",
                  o.check ? "" : (", " + std::to_string(r.errors.size()) + " iterations").c_str(),
                  r.clamped.empty()
                      ? ""
                      : (", " + std::to_string(r.clamped.size()) +
                         " points clamped (the other tissues alone exceed the target)")
                            .c_str(),
                  slack_text.c_str());
      html += "<h2>" + stem + "</h2><img src=\"" + stem + ".svg\">\n";
    }
    for (const CheckSpec& c : spec.checks) {
      const CheckResult r = RunCheck(o.check ? case_root : calibrated, c, label, case_dir);
      if (c.required) ok &= r.pass;
      std::string stem;
      for (char ch : c.name) stem += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      WriteFileAtomic((out / ("check_" + stem + ".svg")).string(), RenderSvg(CheckPlot(c, r)));
      nlohmann::json jc;
      jc["name"] = c.name;
      jc["required"] = c.required;
      jc["inside"] = r.inside;
      jc["points"] = c.moment.size();
      jc["pass"] = r.pass;
      jc["tolerance_deg"] = c.tolerance * kDeg;
      jc["moment_Nm"] = c.moment;
      jc["model_rotation_deg"] = Deg(r.model);
      jc["lower_deg"] = Deg(c.lower);
      jc["upper_deg"] = Deg(c.upper);
      report["checks"].push_back(jc);
      std::printf("check %-34s %d/%zu corridor points inside %s\n", ("'" + c.name + "':").c_str(),
                  r.inside, c.moment.size(),
                  r.pass ? "ok" : (c.required ? "FAILED" : "(outside; not required)"));
      html += "<h2>" + c.name + "</h2><img src=\"check_" + stem + ".svg\">\n";
    }
    if (o.update && !slack_edits.empty()) {
      std::ifstream in(spec.case_path, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      WriteFileAtomic(spec.case_path, studies::ReplaceScalars(text.str(), slack_edits));
      std::printf("  updated the ligament slack lengths in %s\n", spec.case_path.c_str());
    }
    report["ok"] = ok;
    WriteFileAtomic((out / "calibration.json").string(), report.dump(1));
    WriteFileAtomic((out / "report.html").string(), html + "</body></html>\n");
    std::printf("  outputs: %s/{calibration.json, report.html, *.svg%s}\n", out.string().c_str(),
                o.check ? "" : ", TISSUE_AXIS.csv");
    return ok ? kExitOk : kExitRegression;
  });
}

}  // namespace mjm
