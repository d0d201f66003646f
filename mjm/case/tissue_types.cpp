// The tissue types' table (tissue_types.hpp): each type's keys, parse and build side by side.
// A type's parse reads the keys its table row lists (the reader has checked there are no
// others) into its spec; its build makes the force element from the spec and the bodies.
#include "mjm/case/tissue_types.hpp"

#include <algorithm>
#include <cctype>

#include "mjm/case/units.hpp"
#include "mjm/case/yaml_reader.hpp"
#include "mjm/io/csv.hpp"
#include "tissues/bushing_frames.hpp"
#include "tissues/force_law.hpp"
#include "tissues/joint_friction.hpp"
#include "tissues/joint_limit.hpp"
#include "tissues/ligament.hpp"
#include "tissues/linear_bushing.hpp"
#include "tissues/muscle.hpp"
#include "tissues/nonlinear_bushing.hpp"
#include "tissues/penalty_joint.hpp"
#include "tissues/spring_dashpot.hpp"

namespace mjm {

namespace {

// Path: `path: [{body, point}, …]` or the two-point shorthand body1/point1/body2/point2; wraps.
TissuePathSpec ParsePath(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  TissuePathSpec path;
  if (n["path"]) {
    if (n["body1"] || n["body2"] || n["point1"] || n["point2"])
      r.Fail(n["path"], p, "give either 'path' or body1/point1/body2/point2, not both");
    const YAML::Node pn = n["path"];
    if (!pn.IsSequence() || pn.size() < 2)
      r.Fail(pn, p, "'path' must be a list of at least 2 points");
    for (size_t k = 0; k < pn.size(); ++k) {
      const std::string key = "path[" + std::to_string(k) + "]";
      r.RequireMap(pn[k], p, "'" + key + "'");
      r.CheckKeys(pn[k], p, {"body", "point"});
      PathPointSpec pt;
      pt.body = Ref(r, pn[k], "body", p);
      if (pn[k]["point"]) pt.point = r.Vector3(pn[k]["point"], dim::kLength, p, key + ".point");
      path.points.push_back(pt);
    }
  } else {
    PathPointSpec a, b;
    a.body = Ref(r, n, "body1", p);
    b.body = Ref(r, n, "body2", p);
    if (n["point1"]) a.point = r.Vector3(n["point1"], dim::kLength, p, "point1");
    if (n["point2"]) b.point = r.Vector3(n["point2"], dim::kLength, p, "point2");
    path.points = {a, b};
  }
  t.body1 = path.points.front().body;
  t.body2 = path.points.back().body;
  t.may_close = path.points.size() > 2;
  if (const YAML::Node wn = n["wrap"]) {
    if (!wn.IsSequence()) r.Fail(wn, p, "'wrap' must be a list of obstacles");
    for (size_t k = 0; k < wn.size(); ++k) {
      const std::string key = "wrap[" + std::to_string(k) + "]";
      r.RequireMap(wn[k], p, "'" + key + "'");
      r.CheckKeys(wn[k], p,
                  {"type", "body", "center", "axis", "radius", "radii", "orientation", "segment"});
      WrapSpec w;
      w.mark = MarkOf(wn[k]);
      const std::string kind = r.Choice(r.Required(wn[k], "type", p), p, key + ".type",
                                        {"sphere", "cylinder", "ellipsoid"});
      w.kind = kind == "sphere"     ? WrapObstacle::Kind::kSphere
               : kind == "cylinder" ? WrapObstacle::Kind::kCylinder
                                    : WrapObstacle::Kind::kEllipsoid;
      w.body = Ref(r, wn[k], "body", p);
      if (wn[k]["center"]) w.center = r.Vector3(wn[k]["center"], dim::kLength, p, key + ".center");
      if (wn[k]["axis"]) {
        if (w.kind == WrapObstacle::Kind::kSphere) r.Fail(wn[k]["axis"], p, "a sphere has no axis");
        w.axis = r.Vector3(wn[k]["axis"], dim::kNone, p, key + ".axis");
      }
      if (w.kind == WrapObstacle::Kind::kEllipsoid) {
        if (wn[k]["radius"])
          r.Fail(wn[k]["radius"], p, "an ellipsoid takes 'radii' (three semi-axes)");
        w.radii = r.Vector3(r.Required(wn[k], "radii", p), dim::kLength, p, key + ".radii");
        if (wn[k]["orientation"])
          w.orientation = r.Orientation(wn[k]["orientation"], p, key + ".orientation");
      } else {
        if (wn[k]["radii"] || wn[k]["orientation"])
          r.Fail(wn[k], p, "'radii' and 'orientation' are for ellipsoids");
        w.radius = r.Positive(r.Required(wn[k], "radius", p), dim::kLength, p, key + ".radius");
      }
      w.segment =
          wn[k]["segment"]
              ? static_cast<int>(r.Quantity(wn[k]["segment"], dim::kNone, p, key + ".segment"))
              : 0;
      path.wraps.push_back(w);
    }
  }
  return path;
}

// Dimension of the i-th polynomial coefficient (i ≥ 1): force per xⁱ.
Dimension CoefficientDim(const Dimension& force, bool length_variable, int i) {
  return length_variable ? Dimension{force.M, force.L - i, force.T} : force;
}

// ---- The types' values for studies (spec_value.hpp), beside each parse: the key as the case
// file gives it, the dimension and sign rule the parse reads it with, its place in the spec. ----

using Keys = std::vector<std::string>;
using Rule = SpecValue::Rule;

// One key of keys naming one number: {key, dimension, rule, place}; the first that matches.
struct Scalar {
  const char* key;
  Dimension dim;
  Rule rule;
  double* at;  // null: the spec does not hold it (an optional key not given)
};
SpecValue Match(const Keys& keys, std::initializer_list<Scalar> scalars) {
  if (keys.size() != 1) return {};
  for (const Scalar& c : scalars)
    if (keys[0] == c.key && c.at) return {c.at, c.dim, c.rule};
  return {};
}
double* Opt(std::optional<double>& v) {
  return v ? &*v : nullptr;
}

// A six-axis entry's index in a typed path ("4" of "stiffness.4"); −1 when the key is none.
int AxisIndex(const std::string& key) {
  return key.size() == 1 && key[0] >= '0' && key[0] <= '5' ? key[0] - '0' : -1;
}

// Entry i of a 6×6 matrix given as six diagonal values ("stiffness.4"), with the block's
// dimension (translation, rotation); the matrix form {matrix: …} is not typed.
SpecValue Diagonal(const Keys& keys, const char* key, Mat6& m, Dimension translation,
                   Dimension rotation) {
  const int i = keys.size() == 2 && keys[0] == key ? AxisIndex(keys[1]) : -1;
  if (i < 0) return {};
  return {&m(i, i), i < 3 ? translation : rotation, Rule::kAny};
}

// A law's numbers (ParseLaw): linear stiffness (one- or two-sided), polynomial coefficients,
// Blankevoort's stiffness and transition strain, an inline table's points ("points.3.1": f of
// the fourth point); Mattucci's curve is not typed.
SpecValue LawValue(ForceLawSpec& l, const Keys& keys, Dimension force, bool length_variable) {
  using K = ForceLawSpec::Kind;
  auto index = [](const std::string& k) {
    return !k.empty() && std::all_of(k.begin(), k.end(), ::isdigit) ? std::stol(k) : -1L;
  };
  if (keys.size() == 3 && keys[0] == "points" && l.kind == K::kTable &&
      (keys[2] == "0" || keys[2] == "1")) {
    const long i = index(keys[1]);
    if (i < 0 || i >= static_cast<long>(l.x.size())) return {};
    return keys[2] == "0" ? SpecValue{&l.x[i], length_variable ? dim::kLength : dim::kNone}
                          : SpecValue{&l.f[i], force};
  }
  if (keys.size() == 2 && keys[0] == "coefficients" && l.kind == K::kPolynomial &&
      std::all_of(keys[1].begin(), keys[1].end(), ::isdigit) && !keys[1].empty()) {
    const size_t i = std::stoul(keys[1]);
    if (i >= l.coefficients.size()) return {};
    return {&l.coefficients[i], CoefficientDim(force, length_variable, static_cast<int>(i) + 1)};
  }
  const bool linear2 = l.kind == K::kPolynomial && l.coefficients.size() == 1;  // two-sided
  return Match(keys, {{"stiffness", CoefficientDim(force, length_variable, 1), Rule::kAny,
                       l.kind == K::kLinearTension ? &l.stiffness
                       : linear2                   ? &l.coefficients[0]
                                                   : nullptr},
                      {"stiffness", dim::kForce, Rule::kAny,
                       l.kind == K::kBlankevoort ? &l.stiffness : nullptr},
                      {"transition_strain", dim::kNone, Rule::kPositive,
                       l.kind == K::kBlankevoort ? &l.transition_strain : nullptr},
                      {"slope_below", CoefficientDim(force, length_variable, 1), Rule::kAny,
                       l.kind == K::kTable ? &l.slope_below : nullptr},
                      {"slope_above", CoefficientDim(force, length_variable, 1), Rule::kAny,
                       l.kind == K::kTable ? &l.slope_above : nullptr}});
}

// A force law. `force` is the dimension of the law's output (force or torque);
// length_variable: x is a length (deflection) rather than a strain or angle.
// two_sided: bushing axes (linear means f = k x for all x).
LawSpec ParseLaw(const YamlReader& r, const YAML::Node& n, const std::string& p,
                 const std::string& key, Dimension force, bool allow_strain, bool two_sided,
                 bool rotational) {
  LawSpec ls;
  ls.law.mark = MarkOf(n);
  ls.law.key = key;
  using K = ForceLawSpec::Kind;
  r.RequireMap(n, p, "'" + key + "'");
  std::vector<std::string> types = {"linear", "polynomial", "table"};
  if (!two_sided) types.insert(types.end(), {"blankevoort", "mattucci"});
  const std::string type = r.Choice(r.Required(n, "type", p), p, key + ".type", types);
  const std::string k = key + ".";
  // variable: strain (ligaments, optional) or deflection; bushing rotation axes: angle
  bool strain = false;
  auto read_variable = [&]() {
    if (!n["variable"]) return;
    if (!allow_strain) r.Fail(n["variable"], p, "'" + k + "variable' only applies to ligaments");
    strain = r.Choice(n["variable"], p, k + "variable", {"strain", "deflection"}) == "strain";
  };
  // a table's extrapolation slopes (f per x: N*m/deg, N/mm, N per unit strain)
  auto read_slopes = [&]() {
    const bool len = !(rotational || strain);
    for (const auto& [side, slope] : {std::pair{"slope_below", &ls.law.slope_below},
                                      std::pair{"slope_above", &ls.law.slope_above}})
      if (n[side]) *slope = r.Quantity(n[side], CoefficientDim(force, len, 1), p, k + side);
  };
  if (type == "linear") {
    r.CheckKeys(n, p, {"type", "stiffness", "variable"});
    read_variable();
    const bool len = !(rotational || strain);
    const double kk = r.Quantity(r.Required(n, "stiffness", p), CoefficientDim(force, len, 1), p,
                                 k + "stiffness");
    if (two_sided) {
      ls.law.kind = K::kPolynomial;
      ls.law.coefficients = {kk};
    } else {
      ls.law.kind = K::kLinearTension;
      ls.law.stiffness = kk;
    }
  } else if (type == "polynomial") {
    r.CheckKeys(n, p, {"type", "coefficients", "variable"});
    read_variable();
    const bool len = !(rotational || strain);
    const YAML::Node cn = r.Required(n, "coefficients", p);
    if (!cn.IsSequence() || cn.size() == 0)
      r.Fail(cn, p, "'" + k + "coefficients' must be a list c1, c2, …");
    std::vector<double> c;
    for (size_t i = 0; i < cn.size(); ++i)
      c.push_back(r.Quantity(cn[i], CoefficientDim(force, len, static_cast<int>(i) + 1), p,
                             k + "coefficients[" + std::to_string(i) + "]"));
    ls.law.kind = K::kPolynomial;
    ls.law.coefficients = c;
  } else if (type == "table" && n["file"]) {
    // the points from two columns of a CSV file (e.g. a calibrated law, `mjm calibrate`)
    r.CheckKeys(n, p,
                {"type", "file", "x_column", "f_column", "x_unit", "f_unit", "variable",
                 "slope_below", "slope_above"});
    read_variable();
    const Dimension xd = (rotational || strain) ? dim::kNone : dim::kLength;
    const std::string rel = r.String(n["file"], p, k + "file");
    const CsvTable table = ReadCsv(r.DataFile(n["file"], p, k + "file"), rel);
    auto column = [&](const char* field) -> const std::vector<double>& {
      const std::string name = r.String(r.Required(n, field, p), p, k + field);
      if (const std::vector<double>* col = table.Find(name)) return *col;
      r.Fail(n[field], p,
             "'" + k + field + "': " + rel + " has no column '" + name +
                 "' (columns: " + table.NameList() + ")");
    };
    const std::vector<double>& xc = column("x_column");
    const std::vector<double>& fc = column("f_column");
    const double xs = r.UnitFactor(n, p, k, "x_unit", xd);
    const double fs = r.UnitFactor(n, p, k, "f_unit", force);
    if (xc.size() < 2) r.Fail(n["file"], p, "'" + k + "file': " + rel + " has fewer than 2 rows");
    std::vector<double> x(xc.size()), f(fc.size());
    for (size_t i = 0; i < x.size(); ++i) x[i] = xc[i] * xs;
    for (size_t i = 0; i < f.size(); ++i) f[i] = fc[i] * fs;
    ls.law.kind = K::kTable;
    ls.law.x = x;
    ls.law.f = f;
    ls.law.label = p + " " + key + " (" + rel + ")";
    read_slopes();
  } else if (type == "table") {
    r.CheckKeys(n, p, {"type", "points", "variable", "slope_below", "slope_above"});
    read_variable();
    const Dimension xd = (rotational || strain) ? dim::kNone : dim::kLength;
    const YAML::Node pts = r.Required(n, "points", p);
    if (!pts.IsSequence() || pts.size() < 2)
      r.Fail(pts, p, "'" + k + "points' must list at least 2 [x, f] pairs");
    std::vector<double> xs, fs;
    for (size_t i = 0; i < pts.size(); ++i) {
      if (!pts[i].IsSequence() || pts[i].size() != 2)
        r.Fail(pts[i], p, "'" + k + "points[" + std::to_string(i) + "]' must be [x, f]");
      xs.push_back(r.Quantity(pts[i][0], xd, p, k + "points[" + std::to_string(i) + "][0]"));
      fs.push_back(r.Quantity(pts[i][1], force, p, k + "points[" + std::to_string(i) + "][1]"));
    }
    ls.law.kind = K::kTable;
    ls.law.x = xs;
    ls.law.f = fs;
    ls.law.label = p + " " + key;
    read_slopes();
  } else if (type == "blankevoort") {
    r.CheckKeys(n, p, {"type", "stiffness", "transition_strain"});
    strain = true;
    ls.law.kind = K::kBlankevoort;
    ls.law.stiffness = r.Quantity(r.Required(n, "stiffness", p), dim::kForce, p, k + "stiffness");
    if (n["transition_strain"])
      ls.law.transition_strain =
          r.Positive(n["transition_strain"], dim::kNone, p, k + "transition_strain");
  } else {  // mattucci
    r.CheckKeys(n, p, {"type", "ligament", "failure"});
    const MattucciParams mp = MattucciCervical(r.Choice(
        r.Required(n, "ligament", p), p, k + "ligament", {"ALL", "PLL", "LF", "CL", "ISL"}));
    ls.law.kind = K::kMattucci;
    ls.law.mattucci = mp;
    // failure: false keeps d_fail to report the crossing; the force holds past it
    ls.fail_deflection = mp.d_fail * 1e-3;
    if (!(n["failure"] && r.Bool(n["failure"], p, k + "failure")))
      ls.past_failure = PastFailure::kHolds;
  }
  ls.variable = strain ? LawVariable::kStrain : LawVariable::kDeflection;
  return ls;
}

BushingFramesSpec ParseBushingFrames(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  t.body1 = Ref(r, n, "body1", p);
  t.body2 = Ref(r, n, "body2", p);
  BushingFramesSpec f;
  if (n["frame1"]) f.frame1 = r.Frame(n["frame1"], p, "frame1");
  if (n["frame2"]) f.frame2 = r.Frame(n["frame2"], p, "frame2");
  return f;
}

// body1/point1 and body2/point2 of a two-point element (spring-dashpot, joint).
void ParseAttachmentPoints(const YamlReader& r, const YAML::Node& n, TissueSpec& t, Vec3& point1,
                           Vec3& point2) {
  const std::string& p = t.path_text;
  t.body1 = Ref(r, n, "body1", p);
  t.body2 = Ref(r, n, "body2", p);
  if (n["point1"]) point1 = r.Vector3(n["point1"], dim::kLength, p, "point1");
  if (n["point2"]) point2 = r.Vector3(n["point2"], dim::kLength, p, "point2");
}

// Table C of seed 004 (Yamaguchi et al. 1990) or any CSV with the same columns.
void LoadMuscleRow(const YamlReader& r, const YAML::Node& n, const std::string& p,
                   MuscleParams& m) {
  r.RequireMap(n, p, "'parameters'");
  r.CheckKeys(n, p, {"file", "muscle"});
  const std::string rel = r.String(r.Required(n, "file", p), p, "parameters.file");
  const std::string want = r.String(r.Required(n, "muscle", p), p, "parameters.muscle");
  const CsvText t = ReadCsvText(r.DataFile(n["file"], p, "parameters.file"), rel);
  auto col = [&](const char* name) {
    for (size_t c = 0; c < t.names.size(); ++c)
      if (t.names[c] == name) return c;
    r.Fail(n["file"], p, rel + " has no column '" + name + "'");
  };
  const size_t cm = col("muscle"), cf = col("max_force_N"), cl = col("fiber_length_cm"),
               ct = col("tendon_length_cm"), ca = col("pcsa_cm2");
  for (size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][cm] != want) continue;
    auto num = [&](size_t c) {
      std::string err;
      auto q = ParseQuantity(t.rows[i][c], err);
      if (!q) throw InputError(rel, {t.line[i], static_cast<int>(c) + 1}, "", err);
      return q->value;
    };
    m.max_force = num(cf);
    m.optimal_length = num(cl) * 1e-2;
    m.tendon_slack = num(ct) * 1e-2;
    m.pe_area = num(ca) * 1e-4;
    return;
  }
  r.Fail(n["muscle"], p, "muscle '" + want + "' is not in " + rel);
}

// Frame on body b coinciding with frame1 on body a at the initial pose: X_BM = X_WB0⁻¹ X_WA0 X_AF.
FrameSpec CoincidentFrame(const Model& m, int a, const FrameSpec& f1, int b) {
  const Body& A = m.bodies[a];
  const Body& B = m.bodies[b];
  const Vec3 p_WFo = A.p_WBo0 + A.q_WB0 * f1.position;
  const Quat q_WF = A.q_WB0 * f1.orientation;
  FrameSpec f2;
  f2.position = B.q_WB0.conjugate() * (p_WFo - B.p_WBo0);
  f2.orientation = B.q_WB0.conjugate() * q_WF;
  return f2;
}

// frame2 of a bushing-like element: as given, or coincident with frame1 at the initial pose.
FrameSpec Frame2(const TissueBuild& b, const BushingFramesSpec& f) {
  return f.frame2 ? *f.frame2 : CoincidentFrame(b.model, b.body1, f.frame1, b.body2);
}

// The two frames of a bushing-like element.
BushingFrames Frames(const TissueBuild& b, const BushingFramesSpec& f) {
  const FrameSpec f2 = Frame2(b, f);
  return BushingFrames(b.model, b.body1, f.frame1.position, f.frame1.orientation, b.body2,
                       f2.position, f2.orientation);
}

TissuePath BuildPath(const TissueBuild& b, const TissuePathSpec& s) {
  std::vector<PathPoint> pts;
  for (size_t k = 0; k < s.points.size(); ++k)
    pts.push_back(
        {b.Body(s.points[k].body, "path[" + std::to_string(k) + "].body"), s.points[k].point});
  std::vector<WrapObstacle> wraps;
  for (size_t k = 0; k < s.wraps.size(); ++k) {
    const WrapSpec& w = s.wraps[k];
    WrapObstacle o;
    o.kind = w.kind;
    o.body = b.Body(w.body, "wrap[" + std::to_string(k) + "].body");
    o.p_BoC_B = w.center;
    o.axis_B = w.axis;
    o.radius = w.radius;
    o.radii = w.radii;
    o.q_BE = w.orientation;
    o.segment = w.segment;
    wraps.push_back(o);
  }
  return TissuePath(b.model, pts, wraps);
}

// A bushing's 6×6 stiffness at node: N/m, N (= N·m/m), N·m/rad blocks.
Mat6 Stiffness6(const YamlReader& r, const YAML::Node& node, const std::string& p,
                const std::string& key) {
  return r.Matrix6(node, dim::kStiffness, dim::kForce, dim::kTorque, p, key);
}

// Its 6×6 `damping`: N·s/m, N·s, N·m·s/rad blocks; zero when not given.
Mat6 Damping6(const YamlReader& r, const YAML::Node& n, const std::string& p) {
  if (!n["damping"]) return Mat6::Zero();
  return r.Matrix6(n["damping"], dim::kDamping, Dimension{1, 1, -1}, dim::kRotDamping, p,
                   "damping");
}

// ---- spring_dashpot: T = k (L − L₀) + c L̇ along the line, tension and compression ----

void ParseSpringDashpot(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  SpringDashpotSpec s;
  ParseAttachmentPoints(r, n, t, s.point1, s.point2);
  s.stiffness = r.Quantity(r.Required(n, "stiffness", p), dim::kStiffness, p, "stiffness");
  if (n["damping"]) s.damping = r.Quantity(n["damping"], dim::kDamping, p, "damping");
  if (n["rest_length"])
    s.rest_length = r.Quantity(n["rest_length"], dim::kLength, p, "rest_length");
  t.params = s;
}

SpecValue SpringDashpotValue(TissueSpec& t, const Keys& k) {
  auto& s = t.Params<SpringDashpotSpec>();
  return Match(k, {{"stiffness", dim::kStiffness, Rule::kAny, &s.stiffness},
                   {"damping", dim::kDamping, Rule::kAny, &s.damping},
                   {"rest_length", dim::kLength, Rule::kAny, Opt(s.rest_length)}});
}

std::unique_ptr<ForceElement> BuildSpringDashpot(const TissueBuild& b) {
  const auto& s = b.tissue.Params<SpringDashpotSpec>();
  const double L0 = s.rest_length ? *s.rest_length
                                  : InitialDistance(b.model, b.body1, s.point1, b.body2, s.point2);
  return std::make_unique<SpringDashpot>(b.tissue.name, b.model, b.body1, s.point1, b.body2,
                                         s.point2, s.stiffness, s.damping, L0);
}

// ---- bushing: f = k u + c u̇, u = [d; θ] of frame2 in frame1 (seed 002 eq. 8) ----

void ParseLinearBushing(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  LinearBushingSpec s;
  s.frames = ParseBushingFrames(r, n, t);
  s.stiffness = Stiffness6(r, r.Required(n, "stiffness", p), p, "stiffness");
  s.damping = Damping6(r, n, p);
  t.params = s;
}

SpecValue LinearBushingValue(TissueSpec& t, const Keys& k) {
  auto& s = t.Params<LinearBushingSpec>();
  if (SpecValue v = Diagonal(k, "stiffness", s.stiffness, dim::kStiffness, dim::kTorque)) return v;
  return Diagonal(k, "damping", s.damping, dim::kDamping, dim::kRotDamping);
}

std::unique_ptr<ForceElement> BuildLinearBushing(const TissueBuild& b) {
  const auto& s = b.tissue.Params<LinearBushingSpec>();
  const FrameSpec& f1 = s.frames.frame1;
  const FrameSpec f2 = Frame2(b, s.frames);
  return std::make_unique<LinearBushing>(b.tissue.name, b.model, b.body1, f1.position,
                                         f1.orientation, b.body2, f2.position, f2.orientation,
                                         s.stiffness, s.damping);
}

// ---- ligament: tension only, T = max(0, f(x) + c L̇) while x > 0 ----

void ParseLigament(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  LigamentSpec s;
  s.path = ParsePath(r, n, t);
  s.law = ParseLaw(r, r.Required(n, "law", p), p, "law", dim::kForce, true, false, false);
  const int given = (n["slack_length"] ? 1 : 0) + (n["reference_strain"] ? 1 : 0) +
                    (n["reference_force"] ? 1 : 0);
  if (given > 1) r.Fail(n, p, "give one of slack_length, reference_strain, reference_force");
  if (n["slack_length"])
    s.slack_length = r.Positive(n["slack_length"], dim::kLength, p, "slack_length");
  if (n["reference_strain"])
    s.reference_strain = r.Quantity(n["reference_strain"], dim::kNone, p, "reference_strain");
  if (n["reference_force"])
    s.reference_force = r.Positive(n["reference_force"], dim::kForce, p, "reference_force");
  if (n["damping"]) s.damping = r.Quantity(n["damping"], dim::kDamping, p, "damping");
  if (n["reference_pose"]) {
    s.reference_pose = r.String(n["reference_pose"], p, "reference_pose");
    s.reference_pose_mark = MarkOf(n["reference_pose"]);
  }
  t.params = s;
}

SpecValue LigamentValue(TissueSpec& t, const Keys& k) {
  auto& s = t.Params<LigamentSpec>();
  if (!k.empty() && k[0] == "law")
    return LawValue(s.law.law, Keys(k.begin() + 1, k.end()), dim::kForce,
                    s.law.variable != LawVariable::kStrain);
  return Match(k, {{"slack_length", dim::kLength, Rule::kPositive, Opt(s.slack_length)},
                   {"reference_strain", dim::kNone, Rule::kAny, Opt(s.reference_strain)},
                   {"reference_force", dim::kForce, Rule::kPositive, Opt(s.reference_force)},
                   {"damping", dim::kDamping, Rule::kAny, &s.damping}});
}

// The path length at the ligament's reference pose (the initial pose if none is named).
double ReferenceLength(const TissueBuild& b, const LigamentSpec& s, const TissuePath& path) {
  if (s.reference_pose.empty()) return path.InitialLength(b.model);
  const PoseSpec* pose = nullptr;
  for (const PoseSpec& ps : b.spec.poses)
    if (ps.name == s.reference_pose) pose = &ps;
  if (!pose) {
    std::string known;
    for (const PoseSpec& ps : b.spec.poses) known += " " + ps.name;
    throw InputError(b.spec.file, s.reference_pose_mark, b.tissue.path_text,
                     "'reference_pose' names pose '" + s.reference_pose +
                         "', which is not in 'poses' (poses:" + (known.empty() ? " none" : known) +
                         ")");
  }
  std::vector<Vec3> p_WBo;
  std::vector<Quat> q_WB;
  for (const Body& body : b.model.bodies) p_WBo.push_back(body.p_WBo0), q_WB.push_back(body.q_WB0);
  for (const auto& [ref, frame] : pose->bodies) {
    const int bi = LookupBody(b.spec, b.model, ref, "poses." + pose->name, "body");
    p_WBo[bi] = frame.position;
    q_WB[bi] = frame.orientation;
  }
  return path.LengthAtPose(b.model, p_WBo, q_WB);
}

std::unique_ptr<ForceElement> BuildLigament(const TissueBuild& b) {
  const auto& s = b.tissue.Params<LigamentSpec>();
  TissuePath path = BuildPath(b, s.path);
  const ForceLawPtr law = b.Law(s.law.law);
  const double L_ref = ReferenceLength(b, s, path);
  double L0;
  if (s.slack_length) {
    L0 = *s.slack_length;
  } else if (s.reference_strain) {
    L0 = L_ref / (1 + *s.reference_strain);
  } else if (s.reference_force) {
    L0 = SlackLengthForReferenceForce(*law, s.law.variable, L_ref, *s.reference_force);
  } else {
    L0 = L_ref;  // taut but unloaded at the initial pose
  }
  return std::make_unique<Ligament>(b.tissue.name, std::move(path), law, s.law.variable, L0,
                                    s.damping, s.law.fail_deflection, s.law.past_failure);
}

// ---- nonlinear_bushing: f_i = law_i(u_i) + (k_c u)_i + (c u̇)_i ----

void ParseNonlinearBushing(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  NonlinearBushingSpec s;
  s.frames = ParseBushingFrames(r, n, t);
  const YAML::Node an = r.Required(n, "axes", p);
  r.RequireMap(an, p, "'axes'");
  const std::vector<std::string> axes = {"x", "y", "z", "rx", "ry", "rz"};
  r.CheckKeys(an, p, axes);
  for (int a = 0; a < 6; ++a)
    if (an[axes[a]])
      s.axis_laws[a] = ParseLaw(r, an[axes[a]], p, "axes." + axes[a],
                                a < 3 ? dim::kForce : dim::kTorque, false, true, a >= 3)
                           .law;
  if (n["coupling"]) s.coupling = Stiffness6(r, n["coupling"], p, "coupling");
  s.damping = Damping6(r, n, p);
  if (const YAML::Node rn = n["relaxation"]) {
    const std::string rp = p + ".relaxation";
    r.RequireMap(rn, p, "'relaxation'");
    r.CheckKeys(rn, rp, {"stiffness", "time"});
    const YAML::Node kn = r.Required(rn, "stiffness", rp);
    const Mat6 k = Stiffness6(r, kn, rp, "stiffness");
    if (!(k - Mat6(k.diagonal().asDiagonal())).isZero(0))
      r.Fail(kn, rp, "'stiffness' takes 6 diagonal entries, one branch per axis");
    if ((k.diagonal().array() < 0).any()) r.Fail(kn, rp, "'stiffness' entries must be >= 0");
    s.relaxation_stiffness = k.diagonal();
    s.relaxation_time = r.Positive(r.Required(rn, "time", rp), dim::kTime, rp, "time");
  }
  t.params = s;
}

SpecValue NonlinearBushingValue(TissueSpec& t, const Keys& k) {
  auto& s = t.Params<NonlinearBushingSpec>();
  static const char* kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  if (k.size() >= 3 && k[0] == "axes")
    for (int a = 0; a < 6; ++a)
      if (k[1] == kAxes[a])
        return LawValue(s.axis_laws[a], Keys(k.begin() + 2, k.end()),
                        a < 3 ? dim::kForce : dim::kTorque, a < 3);
  if (SpecValue v = Diagonal(k, "coupling", s.coupling, dim::kStiffness, dim::kTorque)) return v;
  if (k.size() == 2 && k[0] == "relaxation" && k[1] == "time")
    return {&s.relaxation_time, dim::kTime, Rule::kPositive};
  if (const int i =
          k.size() == 3 && k[0] == "relaxation" && k[1] == "stiffness" ? AxisIndex(k[2]) : -1;
      i >= 0)
    return {&s.relaxation_stiffness[i], i < 3 ? dim::kStiffness : dim::kTorque, Rule::kNonNegative};
  return Diagonal(k, "damping", s.damping, dim::kDamping, dim::kRotDamping);
}

std::unique_ptr<ForceElement> BuildNonlinearBushing(const TissueBuild& b) {
  const auto& s = b.tissue.Params<NonlinearBushingSpec>();
  std::array<ForceLawPtr, 6> laws;
  for (int a = 0; a < 6; ++a)
    if (s.axis_laws[a].kind != ForceLawSpec::Kind::kNone) laws[a] = b.Law(s.axis_laws[a]);
  return std::make_unique<NonlinearBushing>(b.tissue.name, Frames(b, s.frames), laws, s.coupling,
                                            s.damping, s.relaxation_stiffness, s.relaxation_time);
}

// ---- joint_limit: Winters & Stark (1985), seed 003 ----

// The frames and the axis (in frame1) of an element acting about one axis.
template <class Spec>
Spec ParseAboutAxis(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  Spec s;
  s.frames = ParseBushingFrames(r, n, t);
  if (n["axis"]) s.axis = r.Vector3(n["axis"], dim::kNone, t.path_text, "axis");
  return s;
}

// Element(name, frames, axis, its parameters) of an element acting about one axis.
template <class Element, class Spec, auto kParameters>
std::unique_ptr<ForceElement> BuildAboutAxis(const TissueBuild& b) {
  const auto& s = b.tissue.Params<Spec>();
  return std::make_unique<Element>(b.tissue.name, Frames(b, s.frames), s.axis, s.*kParameters);
}

void ParseJointLimit(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  auto s = ParseAboutAxis<JointLimitSpec>(r, n, t);
  JointLimitParams& L = s.limit;
  L.theta_lo = r.Quantity(r.Required(n, "lower", p), dim::kNone, p, "lower");
  L.theta_hi = r.Quantity(r.Required(n, "upper", p), dim::kNone, p, "upper");
  L.k1 = r.Quantity(r.Required(n, "k_lower", p), dim::kTorque, p, "k_lower");
  L.k2 = r.Quantity(r.Required(n, "rate_lower", p), dim::kNone, p, "rate_lower");
  L.k3 = r.Quantity(r.Required(n, "k_upper", p), dim::kTorque, p, "k_upper");
  L.k4 = r.Quantity(r.Required(n, "rate_upper", p), dim::kNone, p, "rate_upper");
  if (n["damping"]) L.damping = r.Quantity(n["damping"], dim::kRotDamping, p, "damping");
  t.params = s;
}

SpecValue JointLimitValue(TissueSpec& t, const Keys& k) {
  JointLimitParams& L = t.Params<JointLimitSpec>().limit;
  return Match(k, {{"lower", dim::kNone, Rule::kAny, &L.theta_lo},
                   {"upper", dim::kNone, Rule::kAny, &L.theta_hi},
                   {"k_lower", dim::kTorque, Rule::kAny, &L.k1},
                   {"rate_lower", dim::kNone, Rule::kAny, &L.k2},
                   {"k_upper", dim::kTorque, Rule::kAny, &L.k3},
                   {"rate_upper", dim::kNone, Rule::kAny, &L.k4},
                   {"damping", dim::kRotDamping, Rule::kAny, &L.damping}});
}

// ---- joint_friction: τ = −τ_c tanh(θ̇/ω_s) − c θ̇ ----

void ParseJointFriction(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  auto s = ParseAboutAxis<JointFrictionSpec>(r, n, t);
  JointFrictionParams& F = s.friction;
  F.torque = r.Quantity(r.Required(n, "torque", p), dim::kTorque, p, "torque");
  if (!(F.torque >= 0)) r.Fail(n["torque"], p, "'torque' must be >= 0");
  if (n["slip_rate"])
    F.slip_rate = r.Positive(n["slip_rate"], dim::kAngularVelocity, p, "slip_rate");
  if (n["viscous"]) F.viscous = r.Quantity(n["viscous"], dim::kRotDamping, p, "viscous");
  if (!(F.viscous >= 0)) r.Fail(n["viscous"], p, "'viscous' must be >= 0");
  t.params = s;
}

SpecValue JointFrictionValue(TissueSpec& t, const Keys& k) {
  JointFrictionParams& F = t.Params<JointFrictionSpec>().friction;
  return Match(k, {{"torque", dim::kTorque, Rule::kNonNegative, &F.torque},
                   {"slip_rate", dim::kAngularVelocity, Rule::kPositive, &F.slip_rate},
                   {"viscous", dim::kRotDamping, Rule::kNonNegative, &F.viscous}});
}

// ---- muscle: Hill type (seeds 003, 004) ----

// `reflex: {length_gain, velocity_gain, threshold, delay, stages, vestibular: {body, gain,
// threshold, washout, delay}}` (tissues/muscle.hpp)
void ParseReflex(const YamlReader& r, const YAML::Node& n, const std::string& p, MuscleSpec& s) {
  MuscleParams& m = s.muscle;
  r.RequireMap(n, p, "'reflex'");
  r.CheckKeys(n, p, {"length_gain", "velocity_gain", "threshold", "delay", "stages", "vestibular"});
  if (!n["length_gain"] && !n["velocity_gain"] && !n["vestibular"])
    r.Fail(n, p, "a reflex needs 'length_gain', 'velocity_gain' or 'vestibular'");
  auto non_negative = [&](const char* key, Dimension d, double& v) {
    if (!n[key]) return;
    v = r.Quantity(n[key], d, p, key);
    if (!(v >= 0)) r.Fail(n[key], p, std::string("'") + key + "' must be >= 0");
  };
  non_negative("length_gain", dim::kNone, m.reflex_length_gain);
  non_negative("velocity_gain", dim::kTime, m.reflex_velocity_gain);
  non_negative("threshold", dim::kNone, m.reflex_threshold);
  m.reflex_delay = r.Positive(r.Required(n, "delay", p), dim::kTime, p, "delay");
  m.reflex_stages = 8;
  if (n["stages"]) {
    const double k = r.Quantity(n["stages"], dim::kNone, p, "stages");
    if (!(k >= 1 && k <= 64 && k == std::floor(k)))
      r.Fail(n["stages"], p, "'stages' must be a whole number from 1 to 64");
    m.reflex_stages = static_cast<int>(k);
  }
  if (const YAML::Node v = n["vestibular"]) {
    const std::string vp = p + ".vestibular";
    r.RequireMap(v, vp, "'vestibular'");
    r.CheckKeys(v, vp, {"body", "gain", "threshold", "washout", "delay"});
    const YAML::Node body = r.Required(v, "body", vp);
    s.vestibular_body = {r.String(body, vp, "body"), MarkOf(body)};
    m.vestibular_gain = r.Quantity(r.Required(v, "gain", vp), dim::kNone, vp, "gain");
    if (!(m.vestibular_gain >= 0)) r.Fail(v["gain"], vp, "'gain' must be >= 0");
    if (v["threshold"]) {
      m.vestibular_threshold = r.Quantity(v["threshold"], Dimension{0, 1, -2}, vp, "threshold");
      if (!(m.vestibular_threshold >= 0)) r.Fail(v["threshold"], vp, "'threshold' must be >= 0");
    }
    if (v["washout"]) m.vestibular_washout = r.Positive(v["washout"], dim::kTime, vp, "washout");
    m.vestibular_delay = r.Positive(r.Required(v, "delay", vp), dim::kTime, vp, "delay");
  }
}

void ParseMuscle(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  MuscleSpec s;
  s.path = ParsePath(r, n, t);
  MuscleParams& m = s.muscle;
  if (n["parameters"]) LoadMuscleRow(r, n["parameters"], p, m);
  if (!n["parameters"]) {
    r.Required(n, "max_force", p);
    r.Required(n, "optimal_length", p);
  }
  if (n["max_force"]) m.max_force = r.Positive(n["max_force"], dim::kForce, p, "max_force");
  // 'initial': the path length at the initial pose less the tendon slack (seed 003: the
  // distance between the attachments in the neutral posture is the resting length)
  if (n["optimal_length"] && n["optimal_length"].IsScalar() &&
      n["optimal_length"].Scalar() == "initial")
    m.optimal_length_initial = true;
  else if (n["optimal_length"])
    m.optimal_length = r.Positive(n["optimal_length"], dim::kLength, p, "optimal_length");
  if (n["tendon_slack"])
    m.tendon_slack = r.Quantity(n["tendon_slack"], dim::kLength, p, "tendon_slack");
  if (n["max_velocity"])
    m.max_velocity = r.Positive(n["max_velocity"], dim::kNone, p, "max_velocity");
  if (n["pe_area"]) m.pe_area = r.Quantity(n["pe_area"], Dimension{0, 2, 0}, p, "pe_area");
  if (n["passive_strain"])
    m.pe_strain = r.Positive(n["passive_strain"], dim::kNone, p, "passive_strain");
  if (n["passive_shape"])
    m.pe_shape = r.Positive(n["passive_shape"], dim::kNone, p, "passive_shape");
  if (n["passive_strain"] && n["pe_area"])
    r.Fail(n["passive_strain"], p,
           "'passive_strain' (Thelen 2003's parallel element) and 'pe_area' (seed 003's) are "
           "exclusive: give one");
  if (n["passive_strain"]) m.pe_area = 0;  // Thelen's replaces a parameters row's seed 003 area
  if (n["elastic_tendon"]) m.elastic_tendon = r.Bool(n["elastic_tendon"], p, "elastic_tendon");
  if (n["tendon_strain"])
    m.tendon_strain_at_fmax = r.Positive(n["tendon_strain"], dim::kNone, p, "tendon_strain");
  if (n["tau_act"]) m.tau_act = r.Positive(n["tau_act"], dim::kTime, p, "tau_act");
  if (n["tau_deact"]) m.tau_deact = r.Positive(n["tau_deact"], dim::kTime, p, "tau_deact");
  if (n["min_activation"])
    m.min_activation = r.Quantity(n["min_activation"], dim::kNone, p, "min_activation");
  if (n["fiber_damping"])
    m.fiber_damping = r.Positive(n["fiber_damping"], dim::kNone, p, "fiber_damping");
  if (n["srs_gamma"]) m.srs_gamma = r.Positive(n["srs_gamma"], dim::kNone, p, "srs_gamma");
  if (n["initial_activation"])
    m.initial_activation = r.Quantity(n["initial_activation"], dim::kNone, p, "initial_activation");
  if (n["excitation"]) s.excitation = r.Function(n["excitation"], dim::kNone, p, "excitation");
  if (const YAML::Node rn = n["reflex"]) ParseReflex(r, rn, p + ".reflex", s);
  t.params = s;
}

SpecValue MuscleValue(TissueSpec& t, const Keys& k) {
  MuscleParams& m = t.Params<MuscleSpec>().muscle;
  return Match(k, {{"max_force", dim::kForce, Rule::kPositive, &m.max_force},
                   {"optimal_length", dim::kLength, Rule::kPositive,
                    m.optimal_length_initial ? nullptr : &m.optimal_length},
                   {"tendon_slack", dim::kLength, Rule::kAny, &m.tendon_slack},
                   {"max_velocity", dim::kNone, Rule::kPositive, &m.max_velocity},
                   {"pe_area", Dimension{0, 2, 0}, Rule::kAny, &m.pe_area},
                   {"passive_strain", dim::kNone, Rule::kPositive, &m.pe_strain},
                   {"passive_shape", dim::kNone, Rule::kPositive, &m.pe_shape},
                   {"tendon_strain", dim::kNone, Rule::kPositive, &m.tendon_strain_at_fmax},
                   {"tau_act", dim::kTime, Rule::kPositive, &m.tau_act},
                   {"tau_deact", dim::kTime, Rule::kPositive, &m.tau_deact},
                   {"min_activation", dim::kNone, Rule::kAny, &m.min_activation},
                   {"fiber_damping", dim::kNone, Rule::kPositive, &m.fiber_damping},
                   {"srs_gamma", dim::kNone, Rule::kPositive, &m.srs_gamma},
                   {"initial_activation", dim::kNone, Rule::kAny, &m.initial_activation}});
}

std::unique_ptr<ForceElement> BuildMuscle(const TissueBuild& b) {
  const auto& s = b.tissue.Params<MuscleSpec>();
  MuscleParams m = s.muscle;
  if (!s.vestibular_body.name.empty())
    m.vestibular_body = b.Body(s.vestibular_body, "reflex.vestibular.body");
  return std::make_unique<HillMuscle>(b.tissue.name, b.model, BuildPath(b, s.path), m,
                                      BuildTimeFunction(s.excitation, b.spec.file));
}

// ---- joint: a penalty joint (spherical, revolute, universal) ----

void ParsePenaltyJoint(const YamlReader& r, const YAML::Node& n, TissueSpec& t) {
  const std::string& p = t.path_text;
  PenaltyJointSpec s;
  using K = PenaltyJoint::Kind;
  const std::string kind =
      r.Choice(r.Required(n, "kind", p), p, "kind", {"spherical", "revolute", "universal"});
  s.kind = kind == "spherical" ? K::kSpherical : kind == "revolute" ? K::kRevolute : K::kUniversal;
  ParseAttachmentPoints(r, n, t, s.point1, s.point2);
  s.stiffness = r.Positive(r.Required(n, "stiffness", p), dim::kStiffness, p, "stiffness");
  if (n["damping"]) s.damping = r.Quantity(n["damping"], dim::kDamping, p, "damping");
  if (s.kind != K::kSpherical) {
    s.axis1 = r.Vector3(r.Required(n, "axis1", p), dim::kNone, p, "axis1");
    s.axis2 = r.Vector3(r.Required(n, "axis2", p), dim::kNone, p, "axis2");
    s.rotational_stiffness = r.Quantity(r.Required(n, "rotational_stiffness", p), dim::kTorque, p,
                                        "rotational_stiffness");
    if (n["rotational_damping"])
      s.rotational_damping =
          r.Quantity(n["rotational_damping"], dim::kRotDamping, p, "rotational_damping");
  } else {
    for (const char* k : {"axis1", "axis2", "rotational_stiffness", "rotational_damping"})
      if (n[k]) r.Fail(n[k], p, std::string("'") + k + "' is not used by a spherical joint");
  }
  t.params = s;
}

SpecValue PenaltyJointValue(TissueSpec& t, const Keys& k) {
  auto& s = t.Params<PenaltyJointSpec>();
  const bool axes = s.kind != PenaltyJoint::Kind::kSpherical;
  return Match(k, {{"stiffness", dim::kStiffness, Rule::kPositive, &s.stiffness},
                   {"damping", dim::kDamping, Rule::kAny, &s.damping},
                   {"rotational_stiffness", dim::kTorque, Rule::kAny,
                    axes ? &s.rotational_stiffness : nullptr},
                   {"rotational_damping", dim::kRotDamping, Rule::kAny,
                    axes ? &s.rotational_damping : nullptr}});
}

std::unique_ptr<ForceElement> BuildPenaltyJoint(const TissueBuild& b) {
  const auto& s = b.tissue.Params<PenaltyJointSpec>();
  return std::make_unique<PenaltyJoint>(b.tissue.name, b.model, s.kind, b.body1, s.point1, s.axis1,
                                        b.body2, s.point2, s.axis2, s.stiffness,
                                        s.rotational_stiffness, s.damping, s.rotational_damping);
}

std::vector<TissueField> With(std::vector<TissueField> head, std::vector<TissueField> rest) {
  head.insert(head.end(), rest.begin(), rest.end());
  return head;
}

// Keys shared by several types: body1/point1 … body2/point2, frames, paths, 6×6 damping.
TissueField BodyKey(int i) {
  return {"body" + std::to_string(i), "body name", "required"};
}
TissueField PointKey(int i) {
  const std::string n = std::to_string(i);
  return {"point" + n, "vector, length (m)", "attachment on body" + n + ", body frame (origin)"};
}
const std::vector<TissueField> kPoints = {BodyKey(1), PointKey(1), BodyKey(2), PointKey(2)};
const std::vector<TissueField> kFrames = {
    BodyKey(1),
    {"frame1", "{position, orientation}",
     "the element's frame on body1, body frame (body1's frame)"},
    BodyKey(2),
    {"frame2", "{position, orientation}",
     "the element's frame on body2 (coincident with frame1 at the initial pose)"}};
const std::vector<TissueField> kPathKeys =
    With(With({{"path", "list of {body, point}",
                "origin, via points, insertion (>= 2); or body1/point1/body2/point2"}},
              kPoints),
         {{"wrap", "list of obstacles",
           "sphere, cylinder or ellipsoid wrapped by a segment (see Wrapping)"}});
const TissueField kAxis{"axis", "vector", "the joint axis in frame1 (z)"};
const TissueField kDamping6{"damping", "6 diagonal entries or {matrix}",
                            "N*s/m, N*s, N*m*s/rad blocks (zero)"};

std::vector<TissueType> MakeTypes() {
  std::vector<TissueType> types;
  types.push_back({"spring_dashpot",
                   "T = k (L - L0) + c dL/dt along the line, in tension and compression",
                   With(kPoints, {{"stiffness", "stiffness (N/m)", "k, required"},
                                  {"damping", "damping (N*s/m)", "c (0)"},
                                  {"rest_length", "length (m)", "L0 (the initial distance)"}}),
                   ParseSpringDashpot, BuildSpringDashpot, SpringDashpotValue});
  types.push_back(
      {"bushing",
       "V = 1/2 u^T k u, f = k u + c du/dt, u = [d; theta] of frame2 in frame1 (seed 002 eq. 8)",
       With(kFrames, {{"stiffness", "6 diagonal entries or {matrix}",
                       "k: N/m, N/rad, N*m/rad blocks, symmetric positive semi-definite; required"},
                      kDamping6}),
       ParseLinearBushing, BuildLinearBushing, LinearBushingValue});
  types.push_back(
      {"ligament",
       "tension only: T = max(0, f(x) + c dL/dt) while x > 0, x the strain or deflection",
       With(kPathKeys, {{"law", "force law",
                         "f(x): linear, polynomial, table, blankevoort, mattucci; required"},
                        {"slack_length", "length (m)", "L0"},
                        {"reference_strain", "number", "L0 = L_ref / (1 + strain)"},
                        {"reference_force", "force (N)", "L0 such that f = F at L_ref"},
                        {"reference_pose", "pose name", "where L_ref is taken (the initial pose)"},
                        {"damping", "damping (N*s/m)", "c (0)"}}),
       ParseLigament, BuildLigament, LigamentValue});
  types.push_back(
      {"nonlinear_bushing",
       "f_i = law_i(u_i) + (k_c u)_i + (c du/dt)_i, V = sum of the laws' integrals + 1/2 u^T k_c u",
       With(kFrames,
            {{"axes", "{x, y, z, rx, ry, rz: force law}", "two-sided laws; a missing axis is free"},
             {"coupling", "6 diagonal entries or {matrix}", "k_c, as a bushing's stiffness (zero)"},
             kDamping6,
             {"relaxation", "{stiffness: 6 diagonal entries, time}",
              "a Maxwell branch k_m in series with a dashpot k_m tau per axis (none)"}}),
       ParseNonlinearBushing, BuildNonlinearBushing, NonlinearBushingValue});
  types.push_back(
      {"joint_limit",
       "tau = k_lower e^(-rate_lower (theta - lower)) - k_upper e^(-rate_upper (upper - theta)) - "
       "c dtheta/dt (Winters & Stark 1985, seed 003)",
       With(kFrames, {kAxis,
                      {"lower", "angle", "required"},
                      {"upper", "angle", "required"},
                      {"k_lower", "torque (N*m)", "required"},
                      {"rate_lower", "number (1/rad)", "required"},
                      {"k_upper", "torque (N*m)", "required"},
                      {"rate_upper", "number (1/rad)", "required"},
                      {"damping", "rotational damping (N*m*s/rad)", "c (0)"}}),
       ParseJointLimit, BuildAboutAxis<JointLimit, JointLimitSpec, &JointLimitSpec::limit>,
       JointLimitValue});
  types.push_back(
      {"joint_friction",
       "regularised Coulomb friction: tau = -tau_c tanh(omega/omega_s) - c omega about the axis",
       With(kFrames, {kAxis,
                      {"torque", "torque (N*m)", "tau_c >= 0, required"},
                      {"slip_rate", "angular velocity (rad/s)", "omega_s (0.1 rad/s)"},
                      {"viscous", "rotational damping (N*m*s/rad)", "c >= 0 (0)"}}),
       ParseJointFriction,
       BuildAboutAxis<JointFriction, JointFrictionSpec, &JointFrictionSpec::friction>,
       JointFrictionValue});
  types.push_back(
      {"muscle",
       "Hill type (seeds 003, 004): F_CE = F_max a f_L f_V, parallel elastic element, activation "
       "dynamics, rigid or elastic tendon",
       With(kPathKeys,
            {{"parameters", "{file, muscle}", "a row of seed 004 Table C (or a CSV like it)"},
             {"max_force", "force (N)", "F_max; required without parameters"},
             {"optimal_length", "length (m) or initial",
              "l_opt; initial: the initial path length less tendon_slack; required without "
              "parameters"},
             {"tendon_slack", "length (m)", "l_ts (0)"},
             {"max_velocity", "number (l_opt/s)", "v_max (10)"},
             {"pe_area", "area (m^2)", "cross-section of the seed 003 parallel element (0: none)"},
             {"passive_strain", "number",
              "epsilon0 of Thelen 2003's parallel element F_PE = F_max (exp(k eps/epsilon0) - 1)/"
              "(exp(k) - 1), the fibre strain at F_max: 0.6 young, 0.5 older adults (none; "
              "exclusive with pe_area; replaces a parameters row's area)"},
             {"passive_shape", "number", "k of Thelen 2003's parallel element (4)"},
             {"elastic_tendon", "true or false", "(false)"},
             {"tendon_strain", "number", "tendon strain at F_max (0.04)"},
             {"tau_act", "time (s)", "activation time constant (10 ms)"},
             {"tau_deact", "time (s)", "deactivation time constant (40 ms)"},
             {"min_activation", "number", "lower bound of the activation (0.01)"},
             {"fiber_damping", "number",
              "beta, fibre damping of the elastic-tendon equilibrium (0.1)"},
             {"srs_gamma", "number", "short-range stiffness factor (23.4)"},
             {"initial_activation", "number", "a(0) (0.01)"},
             {"excitation", "time function",
              "u_ff(t); u = u_ff + the reflex's r, clamped to [0, 1] (0)"},
             {"reflex", "map: gains, threshold, delay, stages",
              "stretch reflex: r = spindle signal k_l max(0, stretch/l_opt - threshold) + k_v "
              "max(0, v/l_opt) after a chain of stages (8) first-order lags of mean latency "
              "delay (required); vestibular: {body, gain, threshold, washout, delay} adds gain "
              "max(0, abs(a) - threshold)/g of the body's acceleration after its own delay; none "
              "without it"}}),
       ParseMuscle, BuildMuscle, MuscleValue});
  types.push_back(
      {"joint",
       "penalty joint: a stiff spring-damper on the points' separation and, for revolute and "
       "universal, on the axes' misalignment",
       {{"kind", "spherical, revolute or universal", "required"},
        BodyKey(1),
        PointKey(1),
        {"axis1", "vector", "joint axis on body1 (revolute, universal; required there)"},
        BodyKey(2),
        PointKey(2),
        {"axis2", "vector", "joint axis on body2 (revolute, universal; required there)"},
        {"stiffness", "stiffness (N/m)", "> 0, required"},
        {"rotational_stiffness", "rotational stiffness (N*m/rad)",
         "revolute, universal; required there"},
        {"damping", "damping (N*s/m)", "(0)"},
        {"rotational_damping", "rotational damping (N*m*s/rad)", "(0)"}},
       ParsePenaltyJoint,
       BuildPenaltyJoint,
       PenaltyJointValue});
  return types;
}

}  // namespace

std::vector<std::string> TissueType::Keys() const {
  std::vector<std::string> keys = {"name", "type"};
  for (const TissueField& f : fields) keys.push_back(f.key);
  return keys;
}

const std::vector<TissueType>& TissueTypes() {
  static const std::vector<TissueType> types = MakeTypes();
  return types;
}

const TissueType* FindTissueType(const std::string& name) {
  for (const TissueType& t : TissueTypes())
    if (t.name == name) return &t;
  return nullptr;
}

// ForceLawSpec → the runtime law (tissues/force_law.hpp).
ForceLawPtr TissueBuild::Law(const ForceLawSpec& l) const {
  using K = ForceLawSpec::Kind;
  try {
    switch (l.kind) {
      case K::kLinearTension:
        return MakeLinearTensionLaw(l.stiffness);
      case K::kPolynomial:
        return MakePolynomialLaw(l.coefficients);
      case K::kTable:
        return MakeTabulatedLaw(l.x, l.f, l.label, l.slope_below, l.slope_above);
      case K::kBlankevoort:
        return MakeBlankevoortLaw(l.stiffness, l.transition_strain);
      case K::kMattucci:
        return MakeMattucciLaw(l.mattucci);
      case K::kNone:
        break;
    }
    throw std::invalid_argument("no law");
  } catch (const std::invalid_argument& e) {
    throw InputError(spec.file, l.mark, tissue.path_text, "'" + l.key + "': " + e.what());
  }
}

int TissueBuild::Body(const BodyRef& ref, const std::string& key) const {
  return LookupBody(spec, model, ref, tissue.path_text, key);
}

}  // namespace mjm
