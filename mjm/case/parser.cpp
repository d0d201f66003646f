// YAML case file → CaseSpec. Strict: unknown keys are errors, every message carries
// file:line:col and the element path.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/tissue_types.hpp"
#include "mjm/case/units.hpp"
#include "mjm/case/yaml_reader.hpp"
#include "mjm/core/format.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/data_path.hpp"

namespace mjm {

namespace {

using Reader = YamlReader;

void ParseSettings(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string path = "settings";
  r.RequireMap(n, path, "'settings'");
  r.CheckKeys(n, path,
              {"t_end", "integrator", "dt", "adaptive", "rtol", "atol", "dt_min", "dt_max",
               "stability", "energy_tolerance", "max_speed", "max_angular_speed"});
  Settings& s = spec.settings;
  spec.settings_mark = MarkOf(n);
  s.t_end = r.Positive(r.Required(n, "t_end", path), dim::kTime, path, "t_end");
  const std::string integ = r.Choice(r.Required(n, "integrator", path), path, "integrator",
                                     {"symplectic_euler", "rk4", "dopri5"});
  s.integrator = integ == "symplectic_euler" ? IntegratorKind::kSymplecticEuler
                 : integ == "rk4"            ? IntegratorKind::kRk4
                                             : IntegratorKind::kDormandPrince;
  s.dt = r.Positive(r.Required(n, "dt", path), dim::kTime, path, "dt");
  if (n["adaptive"]) s.adaptive = r.Bool(n["adaptive"], path, "adaptive");
  if (n["rtol"]) s.rtol = r.Positive(n["rtol"], dim::kNone, path, "rtol");
  if (n["atol"]) s.atol = r.Positive(n["atol"], dim::kNone, path, "atol");
  if (n["dt_min"]) s.dt_min = r.Positive(n["dt_min"], dim::kTime, path, "dt_min");
  if (n["dt_max"]) s.dt_max = r.Positive(n["dt_max"], dim::kTime, path, "dt_max");
  if (n["stability"])
    s.stability = r.Choice(n["stability"], path, "stability", {"refuse", "warn"}) == "warn"
                      ? StabilityPolicy::kWarn
                      : StabilityPolicy::kRefuse;
  if (n["energy_tolerance"])
    s.energy_growth_tolerance =
        r.Positive(n["energy_tolerance"], dim::kNone, path, "energy_tolerance");
  if (n["max_speed"]) s.max_speed = r.Positive(n["max_speed"], dim::kVelocity, path, "max_speed");
  if (n["max_angular_speed"])
    s.max_angular_speed =
        r.Positive(n["max_angular_speed"], dim::kAngularVelocity, path, "max_angular_speed");
}

void ParseOutput(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string path = "output";
  r.RequireMap(n, path, "'output'");
  r.CheckKeys(n, path, {"dt", "wrenches"});
  if (n["dt"]) {
    spec.settings.output_dt = r.Positive(n["dt"], dim::kTime, path, "dt");
    spec.output_dt_mark = MarkOf(n["dt"]);
  }
  if (n["wrenches"]) spec.settings.output_wrenches = r.Bool(n["wrenches"], path, "wrenches");
}

// A count: a plain whole number in [lo, hi], else one line naming the key.
double WholeNumber(const Reader& r, const YAML::Node& n, const std::string& p,
                   const std::string& key, double lo, double hi) {
  const double v = r.Quantity(n, dim::kNone, p, key);
  if (!(v >= lo && v <= hi && v == std::floor(v)))
    r.Fail(n, p, "'" + key + "' must be a whole number >= " + FormatNumber(lo));
  return v;
}

// geometry.digitise: the simulated arm's settings (mjm mesh digitise's options, same defaults).
geometry::DigitiseOptions ParseDigitise(const Reader& r, const YAML::Node& d, bool points,
                                        const std::string& p) {
  const std::string k = "geometry.digitise.";
  if (points) r.Fail(d, p, "'geometry.digitise' digitises a mesh: give 'mesh', not 'points'");
  geometry::DigitiseOptions o;
  if (d.IsScalar() && d.as<std::string>() == "true") return o;
  r.RequireMap(d, p, "'geometry.digitise' (true, or a map of the arm's settings)");
  r.CheckKeys(
      d, p, {"points", "noise", "outliers", "outlier_distance", "stylus", "missed_patch", "seed"});
  auto whole = [&](const char* key, double lo) {
    return WholeNumber(r, d[key], p, k + key, lo, 1e9);
  };
  auto length = [&](const char* key) {
    const double v = r.Quantity(d[key], dim::kLength, p, k + key);
    if (!(v >= 0)) r.Fail(d[key], p, "'" + k + key + "' must be >= 0");
    return v;
  };
  if (d["points"]) o.points = static_cast<int>(whole("points", 1));
  if (d["noise"]) o.noise = length("noise");
  if (d["outliers"]) {  // a percentage of the points
    o.outlier_percent = r.Quantity(d["outliers"], dim::kNone, p, k + "outliers");
    if (!(o.outlier_percent >= 0 && o.outlier_percent <= 100))
      r.Fail(d["outliers"], p, "'" + k + "outliers' is a percentage, 0 to 100");
  }
  if (d["outlier_distance"]) o.outlier_distance = length("outlier_distance");
  if (d["stylus"]) o.stylus_radius = length("stylus");
  if (d["missed_patch"]) o.missed_patch = length("missed_patch");
  if (d["seed"]) o.seed = static_cast<std::uint64_t>(whole("seed", 0));
  return o;
}

BodySpec ParseBody(const Reader& r, const YAML::Node& n, size_t i) {
  BodySpec b;
  StartElement(r, n, "bodies", i, "a body", b.mark, b.path);
  const std::string& p = b.path;
  r.CheckKeys(n, p,
              {"name", "type", "mass", "com", "inertia", "position", "orientation", "velocity",
               "angular_velocity", "motion", "geometry"});
  b.name = r.String(r.Required(n, "name", p), p, "name");
  const std::string type =
      n["type"] ? r.Choice(n["type"], p, "type", {"free", "fixed", "prescribed"}) : "free";
  b.kind = type == "free"    ? BodyKind::kFree
           : type == "fixed" ? BodyKind::kFixed
                             : BodyKind::kPrescribed;
  if (const YAML::Node g = n["geometry"]) {
    r.RequireMap(g, p, "'geometry'");
    r.CheckKeys(g, p,
                {"mesh", "points", "unit", "density", "mass", "edge", "fine", "digitise", "scale",
                 "position", "orientation", "display"});
    GeometrySpec gs;
    gs.mark = MarkOf(g);
    if (g["mesh"] && g["points"]) r.Fail(g, p, "'geometry' takes either 'mesh' or 'points'");
    if (!g["mesh"] && !g["points"]) r.Fail(g, p, "'geometry' needs 'mesh' or 'points'");
    gs.points = static_cast<bool>(g["points"]);
    gs.file = r.String(g[gs.points ? "points" : "mesh"], p,
                       gs.points ? "geometry.points" : "geometry.mesh");
    gs.path = r.DataFile(g[gs.points ? "points" : "mesh"], p,
                         gs.points ? "geometry.points" : "geometry.mesh");
    if (g["unit"]) {
      std::string err;
      auto u = ParseUnit(r.String(g["unit"], p, "geometry.unit"), err);
      if (!u) r.Fail(g["unit"], p, "'geometry.unit': " + err);
      if (u->dimension != dim::kLength)
        r.Fail(g["unit"], p, "'geometry.unit' must be a length unit (m, mm, …)");
      gs.unit = u->value;
    }
    if (g["density"]) gs.density = r.Positive(g["density"], dim::kDensity, p, "geometry.density");
    if (g["mass"]) {
      if (gs.density)
        r.Fail(g["mass"], p, "'geometry' takes 'density' or 'mass' (the solid's mass), not both");
      gs.mass = r.Positive(g["mass"], dim::kMass, p, "geometry.mass");
    }
    if (g["display"]) gs.display = r.Bool(g["display"], p, "geometry.display");
    if (gs.display && (gs.density || gs.mass || gs.points))
      r.Fail(g["display"], p,
             "'geometry.display' is a surface to show: no 'density', 'mass' or 'points' with it");
    if (g["edge"]) gs.edge = r.Positive(g["edge"], dim::kLength, p, "geometry.edge");
    if (const YAML::Node d = g["digitise"]) gs.digitise = ParseDigitise(r, d, gs.points, p);
    if (const YAML::Node f = g["fine"]) {  // boxes in the body frame
      if (!gs.points && !gs.digitise)
        r.Fail(f, p,
               "'geometry.fine' refines a reconstructed surface: give 'points' or 'digitise'");
      if (!f.IsSequence())
        r.Fail(f, p, "'geometry.fine' is a list of boxes {min: [...], max: [...]}");
      for (std::size_t i = 0; i < f.size(); ++i) {
        const std::string what = "geometry.fine[" + std::to_string(i) + "]";
        r.RequireMap(f[i], p, "'" + what + "'");
        r.CheckKeys(f[i], p, {"min", "max"});
        const Vec3 lo = r.Vector3(r.Required(f[i], "min", p), dim::kLength, p, what + ".min");
        const Vec3 hi = r.Vector3(r.Required(f[i], "max", p), dim::kLength, p, what + ".max");
        if (!(hi.array() > lo.array()).all())
          r.Fail(f[i], p, "'" + what + "' needs max > min in every coordinate");
        gs.fine.push_back({lo, hi});
      }
    }
    if (g["scale"]) {
      gs.scale = r.Vector3(g["scale"], dim::kNone, p, "geometry.scale");
      if (!(gs.scale.minCoeff() > 0))
        r.Fail(g["scale"], p, "'geometry.scale' needs three positive factors");
    }
    if (g["position"]) gs.position = r.Vector3(g["position"], dim::kLength, p, "geometry.position");
    if (g["orientation"])
      gs.orientation = r.Orientation(g["orientation"], p, "geometry.orientation");
    if ((gs.density || gs.mass) && (n["mass"] || n["inertia"] || n["com"]))
      r.Fail(g, p,
             std::string("mass, com and inertia come from the geometry when '") +
                 (gs.density ? "density" : "mass") + "' is given; remove them or the geometry's " +
                 (gs.density ? "density" : "mass"));
    b.geometry = gs;
  }
  if (b.kind == BodyKind::kFree && !(b.geometry && (b.geometry->density || b.geometry->mass))) {
    r.Required(n, "mass", p);
    r.Required(n, "inertia", p);
  }
  if (n["mass"]) {
    b.mass = r.Quantity(n["mass"], dim::kMass, p, "mass");
    b.mass_mark = MarkOf(n["mass"]);
  }
  if (n["com"]) b.com = r.Vector3(n["com"], dim::kLength, p, "com");
  if (n["inertia"]) {
    b.inertia = r.Inertia(n["inertia"], p);
    b.inertia_mark = MarkOf(n["inertia"]);
  }
  if (n["position"]) b.position = r.Vector3(n["position"], dim::kLength, p, "position");
  if (n["orientation"]) b.orientation = r.Orientation(n["orientation"], p, "orientation");
  if (n["velocity"]) b.velocity = r.Vector3(n["velocity"], dim::kVelocity, p, "velocity");
  if (n["angular_velocity"])
    b.angular_velocity =
        r.Vector3(n["angular_velocity"], dim::kAngularVelocity, p, "angular_velocity");
  if (n["motion"]) {
    const YAML::Node m = n["motion"];
    b.has_motion = true;
    b.motion_mark = MarkOf(m);
    if (b.kind != BodyKind::kPrescribed)
      r.Fail(m, p, "'motion' is only for bodies of type prescribed");
    r.RequireMap(m, p, "'motion'");
    const std::vector<std::string> axes = {"x", "y", "z", "rx", "ry", "rz"};
    r.CheckKeys(m, p, axes);
    for (int a = 0; a < 6; ++a) {
      const YAML::Node ax = m[axes[a]];
      if (!ax) continue;
      const std::string key = "motion." + axes[a];
      r.RequireMap(ax, p, "'" + key + "'");
      r.CheckKeys(ax, p, {"position", "velocity", "acceleration"});
      if (ax.size() != 1)
        r.Fail(ax, p, "'" + key + "' needs exactly one of position, velocity, acceleration");
      const bool rot = a >= 3;
      const std::string kind = ax.begin()->first.as<std::string>();
      MotionSpec& ms = b.motion[a];
      Dimension d;
      if (kind == "position") {
        ms.kind = PrescribedKind::kPosition;
        d = rot ? dim::kNone : dim::kLength;
      } else if (kind == "velocity") {
        ms.kind = PrescribedKind::kVelocity;
        d = rot ? dim::kAngularVelocity : dim::kVelocity;
      } else {
        ms.kind = PrescribedKind::kAcceleration;
        d = rot ? dim::kAngularAcceleration : dim::kAcceleration;
      }
      ms.f = r.Function(ax.begin()->second, d, p, key + "." + kind);
    }
  }
  return b;
}

// The common keys, then the type's own from its table entry (tissue_types.hpp).
TissueSpec ParseTissue(const Reader& r, const YAML::Node& n, size_t i) {
  TissueSpec t;
  StartElement(r, n, "tissues", i, "a tissue element", t.mark, t.path_text);
  const std::string& p = t.path_text;
  t.name = r.String(r.Required(n, "name", p), p, "name");
  std::vector<std::string> names;
  for (const TissueType& type : TissueTypes()) names.push_back(type.name);
  t.type = r.Choice(r.Required(n, "type", p), p, "type", names);
  const TissueType& type = *FindTissueType(t.type);
  r.CheckKeys(n, p, type.Keys());
  type.parse(r, n, t);
  return t;
}

LoadSpec ParseLoad(const Reader& r, const YAML::Node& n, size_t i) {
  LoadSpec l;
  StartElement(r, n, "loads", i, "a load", l.mark, l.path);
  const std::string& p = l.path;
  r.CheckKeys(n, p, {"name", "type", "body", "point", "direction", "frame", "magnitude"});
  l.name = r.String(r.Required(n, "name", p), p, "name");
  l.type = r.Choice(r.Required(n, "type", p), p, "type", {"force", "torque"});
  l.body = Ref(r, n, "body", p);
  if (n["point"]) {
    if (l.type == "torque") r.Fail(n["point"], p, "a torque has no point of application");
    l.point = r.Vector3(n["point"], dim::kLength, p, "point");
  }
  const YAML::Node dn = r.Required(n, "direction", p);
  l.direction = r.Vector3(dn, dim::kNone, p, "direction");
  l.direction_mark = MarkOf(dn);
  if (n["frame"])
    l.direction_in_body = r.Choice(n["frame"], p, "frame", {"world", "body"}) == "body";
  l.magnitude = r.Function(r.Required(n, "magnitude", p),
                           l.type == "force" ? dim::kForce : dim::kTorque, p, "magnitude");
  return l;
}

// A surface's cartilage layer: "1.5 mm", or {file: t.csv, column: thickness, unit: mm} with one
// row per mesh vertex (checked against the mesh when the case is compiled).
contact::ContactLaw::Layer ParseLayer(const Reader& r, const YAML::Node& n, const std::string& p,
                                      const std::string& key) {
  contact::ContactLaw::Layer l;
  if (!n.IsMap()) {
    l.thickness = r.Quantity(n, dim::kLength, p, key);
    if (!(l.thickness >= 0)) r.Fail(n, p, "'" + key + "' must be >= 0");
    return l;
  }
  r.CheckKeys(n, p, {"file", "column", "unit"});
  const std::string rel = r.String(r.Required(n, "file", p), p, key + ".file");
  double unit = 1.0;
  if (n["unit"]) {
    std::string err;
    auto u = ParseUnit(r.String(n["unit"], p, key + ".unit"), err);
    if (!u) r.Fail(n["unit"], p, key + ".unit: " + err);
    if (u->dimension != dim::kLength) r.Fail(n["unit"], p, "'" + key + ".unit' must be a length");
    unit = u->value;
  }
  const CsvTable table = ReadCsv(r.DataFile(n["file"], p, key + ".file"), rel);
  const std::vector<double>* col = &table.columns.at(0);
  if (n["column"]) {
    const std::string name = r.String(n["column"], p, key + ".column");
    col = table.Find(name);
    if (!col)
      r.Fail(n["column"], p,
             "'" + key + ".column': " + rel + " has no column '" + name +
                 "' (columns: " + table.NameList() + ")");
  }
  for (size_t i = 0; i < col->size(); ++i) {
    if (!((*col)[i] >= 0))
      r.Fail(
          n["file"], p,
          "'" + key + "': " + rel + " row " + std::to_string(i + 1) + " is a negative thickness");
    l.per_vertex.push_back((*col)[i] * unit);
  }
  return l;
}

ContactSpec ParseContact(const Reader& r, const YAML::Node& n, size_t i) {
  ContactSpec c;
  StartElement(r, n, "contacts", i, "a contact pair", c.mark, c.path);
  const std::string& p = c.path;
  r.CheckKeys(n, p,
              {"name", "body1", "body2", "law", "stiffness", "youngs_modulus", "poisson",
               "thickness", "thickness1", "thickness2", "radius", "dissipation", "friction",
               "slip_velocity", "moment_point", "region", "surfaces", "coherence_margin"});
  c.name = r.String(r.Required(n, "name", p), p, "name");
  c.body1 = Ref(r, n, "body1", p);
  c.body2 = Ref(r, n, "body2", p);
  using K = contact::ContactLaw::Kind;
  const std::string law =
      r.Choice(r.Required(n, "law", p), p, "law",
               {"penalty", "elastic_foundation", "elastic_foundation_nonlinear", "hunt_crossley"});
  contact::ContactLaw& L = c.law;
  L.kind = law == "penalty"              ? K::kPenalty
           : law == "elastic_foundation" ? K::kElasticFoundation
           : law == "hunt_crossley"      ? K::kHuntCrossley
                                         : K::kElasticFoundationNonlinear;
  if (L.kind == K::kPenalty)
    L.stiffness =
        r.Positive(r.Required(n, "stiffness", p), Dimension{1, -2, -2}, p, "stiffness");  // Pa/m
  if (L.kind ==
      K::kHuntCrossley) {  // Hertz: K_H = (4/3) E* √R from the effective modulus and radius
    const double E =
        r.Positive(r.Required(n, "youngs_modulus", p), Dimension{1, -1, -2}, p, "youngs_modulus");
    const double R = r.Positive(r.Required(n, "radius", p), dim::kLength, p, "radius");
    L.stiffness = 4.0 / 3.0 * E * std::sqrt(R);
  }
  if (L.kind != K::kHuntCrossley && n["radius"])
    r.Fail(n["radius"], p, "'radius' is for the hunt_crossley law");
  for (const char* k : {"thickness", "thickness1", "thickness2"})
    if (!L.UsesThickness() && n[k])
      r.Fail(n[k], p, std::string("'") + k + "' is for the elastic-foundation laws");
  if (n["moment_point"]) L.p_AoM_A = r.Vector3(n["moment_point"], dim::kLength, p, "moment_point");
  if (const YAML::Node g = n["region"]) {  // a box in body1's frame
    r.RequireMap(g, p, "'region'");
    r.CheckKeys(g, p, {"min", "max", "fade"});
    L.region.active = true;
    L.region.lo_A = r.Vector3(r.Required(g, "min", p), dim::kLength, p, "region.min");
    L.region.hi_A = r.Vector3(r.Required(g, "max", p), dim::kLength, p, "region.max");
    if (!(L.region.hi_A.array() > L.region.lo_A.array()).all())
      r.Fail(g, p, "'region' needs max > min in every coordinate");
    if (const YAML::Node f = g["fade"]) {
      L.region.fade = r.Quantity(f, dim::kLength, p, "region.fade");
      if (!(L.region.fade >= 0) || !std::isfinite(L.region.fade))
        r.Fail(f, p, "'region.fade' must be a length >= 0, got '" + f.as<std::string>() + "'");
    }
  }
  if (L.kind == K::kElasticFoundation || L.kind == K::kElasticFoundationNonlinear) {
    L.youngs_modulus =
        r.Positive(r.Required(n, "youngs_modulus", p), Dimension{1, -1, -2}, p, "youngs_modulus");
    if (n["thickness1"]) L.layer_a = ParseLayer(r, n["thickness1"], p, "thickness1");
    if (n["thickness2"]) L.layer_b = ParseLayer(r, n["thickness2"], p, "thickness2");
    if (L.layer_a.empty() && L.layer_b.empty())
      L.thickness = r.Positive(r.Required(n, "thickness", p), dim::kLength, p, "thickness");
    else if (n["thickness"])
      L.thickness = r.Quantity(n["thickness"], dim::kLength, p, "thickness");
    if (n["poisson"]) L.poisson = r.Quantity(n["poisson"], dim::kNone, p, "poisson");
    // bone: the meshes are subchondral bone, the layers thickness1/thickness2 lie outside them
    if (n["surfaces"] && r.Choice(n["surfaces"], p, "surfaces", {"articular", "bone"}) == "bone") {
      if (L.layer_a.empty() && L.layer_b.empty())
        r.Fail(n["surfaces"], p,
               "'surfaces: bone' needs the cartilage each bone carries: thickness1, thickness2");
      L.layers_on_bone = true;
    }
  } else if (n["surfaces"]) {
    r.Fail(n["surfaces"], p, "'surfaces' is for the elastic-foundation laws");
  }
  if (n["dissipation"])
    L.dissipation = r.Quantity(n["dissipation"], Dimension{0, -1, 1}, p, "dissipation");
  if (n["friction"]) L.friction = r.Quantity(n["friction"], dim::kNone, p, "friction");
  if (n["slip_velocity"])
    L.slip_velocity = r.Positive(n["slip_velocity"], dim::kVelocity, p, "slip_velocity");
  if (n["coherence_margin"]) {
    L.coherence_margin = r.Quantity(n["coherence_margin"], dim::kLength, p, "coherence_margin");
    if (!(L.coherence_margin >= 0))
      r.Fail(n["coherence_margin"], p, "'coherence_margin' must be >= 0 (0: off)");
  }
  return c;
}

template <class T, class F>
std::vector<T> ParseList(const Reader& r, const YAML::Node& n, const std::string& section, F f) {
  std::vector<T> out;
  if (!n) return out;
  if (!n.IsSequence()) r.Fail(n, section, "'" + section + "' must be a list");
  for (size_t i = 0; i < n.size(); ++i) out.push_back(f(r, n[i], i));
  return out;
}

void ParseSurrogate(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string p = "surrogate";
  SurrogateSpec& S = spec.surrogate;
  S.present = true;
  S.mark = MarkOf(n);
  r.RequireMap(n, p, "'surrogate'");
  r.CheckKeys(n, p,
              {"model", "r1", "r2", "r3", "r4", "c_s", "c_theta", "c_phi", "l0", "gap0", "sweep",
               "reference", "measured"});
  r.Choice(r.Required(n, "model", p), p, "model", {"forearm_pr_h_r_s"});
  double* lengths[] = {&S.geometry.r1, &S.geometry.r2, &S.geometry.r3, &S.geometry.r4};
  const char* names[] = {"r1", "r2", "r3", "r4"};
  for (int i = 0; i < 4; ++i)
    *lengths[i] = r.Positive(r.Required(n, names[i], p), dim::kLength, p, names[i]);
  S.springs.c_s = r.Positive(r.Required(n, "c_s", p), Dimension{1, 0, -2}, p, "c_s");
  S.springs.c_theta = r.Positive(r.Required(n, "c_theta", p), dim::kTorque, p, "c_theta");
  if (n["c_phi"]) S.springs.c_phi = r.Positive(n["c_phi"], dim::kTorque, p, "c_phi");
  if (n["l0"]) S.l0 = r.Quantity(n["l0"], dim::kLength, p, "l0");
  if (n["gap0"]) S.gap0 = r.Quantity(n["gap0"], dim::kLength, p, "gap0");
  if (const YAML::Node w = n["sweep"]) {
    r.RequireMap(w, p, "'sweep'");
    r.CheckKeys(w, p, {"from", "to", "step"});
    if (w["from"]) S.phi_from = r.Quantity(w["from"], dim::kNone, p, "sweep.from");
    if (w["to"]) S.phi_to = r.Quantity(w["to"], dim::kNone, p, "sweep.to");
    if (w["step"]) S.phi_step = r.Positive(w["step"], dim::kNone, p, "sweep.step");
    if (!(S.phi_to > S.phi_from)) r.Fail(w, p, "'sweep.to' must be larger than 'sweep.from'");
  }
  if (const YAML::Node ref = n["reference"]) {
    r.RequireMap(ref, p, "'reference'");
    r.CheckKeys(ref, p, {"theta_max", "gap_max"});
    if (ref["theta_max"])
      S.theta_max_ref = r.Quantity(ref["theta_max"], dim::kNone, p, "reference.theta_max");
    if (ref["gap_max"])
      S.gap_max_ref = r.Quantity(ref["gap_max"], dim::kLength, p, "reference.gap_max");
  }
  if (const YAML::Node m = n["measured"]) {
    r.RequireMap(m, p, "'measured'");
    r.CheckKeys(m, p,
                {"file", "phi_column", "theta_column", "gap_column", "angle_unit", "gap_unit",
                 "sigma_theta", "sigma_gap", "fit_gap0"});
    const std::string rel = r.String(r.Required(m, "file", p), p, "measured.file");
    S.measured_file = rel;
    const CsvTable t = ReadCsv(r.DataFile(m["file"], p, "measured.file"), rel);
    auto unit = [&](const char* key, const Dimension& d, double def) {
      if (!m[key]) return def;
      std::string err;
      auto u = ParseUnit(r.String(m[key], p, std::string("measured.") + key), err);
      if (!u) r.Fail(m[key], p, std::string("measured.") + key + ": " + err);
      if (u->dimension != d)
        r.Fail(m[key], p, std::string("'measured.") + key + "' must be " + DimensionName(d));
      return u->value;
    };
    const double au = unit("angle_unit", dim::kNone, kPi / 180),
                 gu = unit("gap_unit", dim::kLength, 1e-3);
    auto col = [&](const char* key, const char* def) -> const std::vector<double>& {
      const std::string name = m[key] ? r.String(m[key], p, std::string("measured.") + key) : def;
      if (const std::vector<double>* c = t.Find(name)) return *c;
      r.Fail(m[key] ? m[key] : m["file"], p,
             rel + " has no column '" + name + "' (columns: " + t.NameList() + ")");
    };
    for (double v : col("phi_column", "phi")) S.measured.phi.push_back(v * au);
    for (double v : col("theta_column", "theta")) S.measured.theta.push_back(v * au);
    for (double v : col("gap_column", "gap")) S.measured.gap.push_back(v * gu);
    if (m["sigma_theta"])
      S.sigma_theta = r.Positive(m["sigma_theta"], dim::kNone, p, "measured.sigma_theta");
    if (m["sigma_gap"])
      S.sigma_gap = r.Positive(m["sigma_gap"], dim::kLength, p, "measured.sigma_gap");
    if (m["fit_gap0"]) S.fit_gap0 = r.Bool(m["fit_gap0"], p, "measured.fit_gap0");
  }
}

// The equilibrium solver's keys of `static:` and `initial_equilibrium:`.
void ParseTolerances(const Reader& r, const YAML::Node& n, const std::string& p,
                     EquilibriumTolerances& t) {
  if (n["max_iterations"])
    t.max_iterations =
        static_cast<int>(WholeNumber(r, n["max_iterations"], p, "max_iterations", 1, 1e6));
  if (n["force_tol"]) t.force_tol = r.Positive(n["force_tol"], dim::kForce, p, "force_tol");
  if (n["torque_tol"]) t.torque_tol = r.Positive(n["torque_tol"], dim::kTorque, p, "torque_tol");
  if (n["translation_tol"] || n["rotation_tol"]) {
    t.translation_tol =
        r.Positive(r.Required(n, "translation_tol", p), dim::kLength, p, "translation_tol");
    t.rotation_tol = r.Positive(r.Required(n, "rotation_tol", p), dim::kNone, p, "rotation_tol");
  }
}

void ParseStatic(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string p = "static";
  r.RequireMap(n, p, "'static'");
  r.CheckKeys(n, p,
              {"steps", "force_tol", "torque_tol", "translation_tol", "rotation_tol",
               "max_iterations", "abscissa", "helical_axes"});
  if (spec.cyclic) r.Fail(n, p, "a case is either a cyclic protocol or a static analysis");
  StaticSpec& S = spec.statics;
  S.present = true;
  S.mark = MarkOf(n);
  if (n["steps"]) S.steps = static_cast<int>(WholeNumber(r, n["steps"], p, "steps", 1, 1e6));
  ParseTolerances(r, n, p, S);
  if (const YAML::Node a = n["abscissa"]) {
    r.RequireMap(a, p, "'abscissa'");
    r.CheckKeys(a, p, {"label", "from", "to"});
    S.has_abscissa = true;
    S.abscissa_label = r.String(r.Required(a, "label", p), p, "abscissa.label");
    S.abscissa_from = r.Quantity(r.Required(a, "from", p), dim::kNone, p, "abscissa.from");
    S.abscissa_to = r.Quantity(r.Required(a, "to", p), dim::kNone, p, "abscissa.to");
  }
  if (const YAML::Node h = n["helical_axes"]) {
    if (!h.IsSequence()) r.Fail(h, p, "'helical_axes' must be a list");
    for (size_t i = 0; i < h.size(); ++i) {
      const YAML::Node e = h[i];
      HelicalAxisSpec a;
      a.path = "static.helical_axes[" + std::to_string(i) + "]";
      a.mark = MarkOf(e);
      r.RequireMap(e, a.path, "a helical axis ({name, body, relative_to, reference})");
      r.CheckKeys(e, a.path, {"name", "body", "relative_to", "reference"});
      a.name = r.String(r.Required(e, "name", a.path), a.path, "name");
      a.body = Ref(r, e, "body", a.path);
      if (e["relative_to"]) a.relative_to = Ref(r, e, "relative_to", a.path);
      if (const YAML::Node ref = e["reference"]) {  // a line in relative_to's frame
        r.RequireMap(ref, a.path, "'reference' ({from, to})");
        r.CheckKeys(ref, a.path, {"from", "to"});
        a.has_reference = true;
        a.from = r.Vector3(r.Required(ref, "from", a.path), dim::kLength, a.path, "reference.from");
        a.to = r.Vector3(r.Required(ref, "to", a.path), dim::kLength, a.path, "reference.to");
        if ((a.to - a.from).norm() < 1e-9)
          r.Fail(ref, a.path, "'reference' needs two different points");
      }
      S.helical_axes.push_back(a);
    }
  }
}

// `initial_equilibrium: true`, or a map of the solver's tolerances (those of `static:`).
void ParseInitialEquilibrium(const Reader& r, const YAML::Node& n, CaseSpec& spec) {
  const std::string p = "initial_equilibrium";
  InitialEquilibriumSpec& E = spec.initial_equilibrium;
  E.present = true;
  E.mark = MarkOf(n);
  if (spec.statics.present)
    r.Fail(n, p, "a static analysis is all equilibria: 'initial_equilibrium' is for time runs");
  if (spec.cyclic)
    r.Fail(n, p, "a cyclic protocol tunes its own start: remove 'initial_equilibrium'");
  if (n.IsScalar() && n.as<std::string>() == "true") return;
  r.RequireMap(n, p, "'initial_equilibrium' (true, or {force_tol, torque_tol, …})");
  r.CheckKeys(
      n, p,
      {"force_tol", "torque_tol", "max_iterations", "translation_tol", "rotation_tol", "tone"});
  ParseTolerances(r, n, p, E);
  if (const YAML::Node t = n["tone"]) {
    const std::string tp = p + ".tone";
    r.RequireMap(t, tp, "'tone' ({muscles: all or [names], minimum, pose})");
    r.CheckKeys(t, tp, {"muscles", "minimum", "pose"});
    if (const YAML::Node pose = t["pose"]) {
      const std::string v = r.String(pose, tp, "pose");
      if (v != "given" && v != "solved")
        r.Fail(pose, tp, "'pose' is given (the tone at the pose given) or solved (with the pose)");
      E.tone_with_pose = v == "solved";
    }
    E.tone = true;
    E.tone_mark = MarkOf(t);
    const YAML::Node m = r.Required(t, "muscles", tp);
    if (m.IsScalar() && m.as<std::string>() == "all") {
      E.tone_all = true;
    } else if (m.IsSequence() && m.size() > 0) {
      for (const YAML::Node& name : m) E.tone_muscles.push_back(r.String(name, tp, "muscles"));
    } else {
      r.Fail(m, tp, "'muscles' is all or a list of muscle names");
    }
    if (t["minimum"]) {
      E.tone_minimum = r.Quantity(t["minimum"], dim::kNone, tp, "minimum");
      if (!(E.tone_minimum >= 0 && E.tone_minimum < 1))
        r.Fail(t["minimum"], tp, "'minimum' must be in [0, 1)");
    }
  }
}

CaseSpec ParseRoot(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  Reader r(file, base_dir);
  CaseSpec spec;
  spec.file = file;
  if (!root || root.IsNull()) throw InputError(file, {}, "", "the case file is empty");
  r.RequireMap(root, "", "the case file");
  r.CheckKeys(root, "",
              {"mjm", "name", "description", "gravity", "settings", "output", "bodies", "tissues",
               "loads", "poses", "contacts", "surrogate", "diagnose_effects", "cyclic", "static",
               "initial_equilibrium"});
  // `diagnose_effects:` is the user's own candidate effects for mjm diagnose (read there) and
  // `cyclic:` the protocol of a cyclic-movement study (read by mjm run, cyclic.cpp); neither is
  // part of the model
  if (root["mjm"]) {
    const double v = r.Quantity(root["mjm"], dim::kNone, "", "mjm");
    if (v != 1) r.Fail(root["mjm"], "", "unsupported case format version (this mjm reads 1)");
  }
  spec.name = root["name"] ? r.String(root["name"], "", "name") : "";
  if (root["description"]) spec.description = r.String(root["description"], "", "description");
  if (root["gravity"]) spec.gravity = r.Vector3(root["gravity"], dim::kAcceleration, "", "gravity");
  spec.cyclic = root["cyclic"].IsDefined();
  if (const YAML::Node sn = root["surrogate"]) {  // a closed-form analysis, no multibody model
    for (const char* k : {"settings", "output", "bodies", "tissues", "loads", "poses", "contacts"})
      if (root[k]) r.Fail(root[k], "", std::string("'") + k + "' is not used by a surrogate case");
    ParseSurrogate(r, sn, spec);
    return spec;
  }
  ParseSettings(r, r.Required(root, "settings", ""), spec);
  if (root["output"]) ParseOutput(r, root["output"], spec);
  spec.bodies = ParseList<BodySpec>(r, r.Required(root, "bodies", ""), "bodies", ParseBody);
  spec.tissues = ParseList<TissueSpec>(r, root["tissues"], "tissues", ParseTissue);
  spec.loads = ParseList<LoadSpec>(r, root["loads"], "loads", ParseLoad);
  spec.contacts = ParseList<ContactSpec>(r, root["contacts"], "contacts", ParseContact);
  if (const YAML::Node sn = root["static"]) ParseStatic(r, sn, spec);
  if (const YAML::Node en = root["initial_equilibrium"]) ParseInitialEquilibrium(r, en, spec);
  if (const YAML::Node pn = root["poses"]) {
    r.RequireMap(pn, "poses", "'poses'");
    for (const auto& kv : pn) {
      PoseSpec ps;
      ps.name = kv.first.as<std::string>();
      ps.mark = MarkOf(kv.first);
      const std::string path = "poses." + ps.name;
      r.RequireMap(kv.second, path, "a pose (body: {position, orientation})");
      for (const auto& bkv : kv.second)
        ps.bodies.push_back({{bkv.first.as<std::string>(), MarkOf(bkv.first)},
                             r.Frame(bkv.second, path, bkv.first.as<std::string>())});
      spec.poses.push_back(ps);
    }
  }
  return spec;
}

}  // namespace

CaseSpec ParseCaseString(const std::string& yaml_text, const std::string& file_label,
                         const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file_label, {e.mark.line + 1, e.mark.column + 1}, "",
                     "malformed YAML: " + e.msg);
  }
  try {
    return ParseRoot(root, file_label, base_dir);
  } catch (const YAML::Exception& e) {
    throw InputError(file_label, {e.mark.line + 1, e.mark.column + 1}, "", e.msg);
  }
}

CaseSpec ParseCaseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, {}, "", "cannot open the case file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string base = std::filesystem::path(path).parent_path().string();
  return ParseCaseString(ss.str(), path, base.empty() ? "." : base);
}

}  // namespace mjm
