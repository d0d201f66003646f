// CaseSpec → Model, in one place that checks the physics: positive masses, valid inertia
// tensors (symmetric, positive definite, triangle inequality), existing and distinct bodies,
// unique names, parameters the elements accept.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "geometry/digitise.hpp"
#include "geometry/mass_properties.hpp"
#include "geometry/surface.hpp"
#include "mjm/analysis/equilibrium.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/case/reconstruction_store.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/case/tissue_types.hpp"

#include "mjm/core/dynamics.hpp"
#include "mjm/core/format.hpp"
#include "mjm/core/integrator.hpp"
#include "mjm/core/stability.hpp"

namespace mjm {

namespace {

void CheckInertia(const CaseSpec& spec, const BodySpec& b, const Mat3& I) {
  auto fail = [&](const std::string& m) { throw InputError(spec.file, b.inertia_mark, b.path, m); };
  if (!I.allFinite()) fail("inertia has non-finite entries");
  if ((I - I.transpose()).norm() > 1e-12 * I.norm()) fail("inertia tensor must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> es(I, Eigen::EigenvaluesOnly);
  const Vec3 p = es.eigenvalues();
  if (!(p(0) > 0))
    fail("inertia tensor is not positive definite (principal moments " + FormatNumber(p(0)) + ", " +
         FormatNumber(p(1)) + ", " + FormatNumber(p(2)) + " kg*m^2)");
  // Triangle inequality of principal moments: I3 ≤ I1 + I2 (equality: a flat lamina).
  if (p(2) > (p(0) + p(1)) * (1 + 1e-9))
    fail("principal moments " + FormatNumber(p(0)) + ", " + FormatNumber(p(1)) + ", " +
         FormatNumber(p(2)) +
         " kg*m^2 violate the triangle inequality (largest > sum of the other two): no rigid "
         "body has this inertia");
}

}  // namespace

int LookupBody(const CaseSpec& spec, const Model& m, const BodyRef& ref, const std::string& path,
               const std::string& key) {
  const int b = m.FindBody(ref.name);
  if (b < 0) {
    std::string known;
    for (const auto& body : m.bodies) known += " " + body.name;
    throw InputError(
        spec.file, ref.mark, path,
        "'" + key + "' names body '" + ref.name + "', which does not exist (bodies:" + known + ")");
  }
  return b;
}

TimeFunctionPtr BuildTimeFunction(const TimeFunctionSpec& f, const std::string& file) {
  using K = TimeFunctionSpec::Kind;
  try {
    switch (f.kind) {
      case K::kNone:
        return nullptr;
      case K::kConstant:
        return MakeConstant(f.value);
      case K::kRamp:
        return MakeRamp(f.start, f.end, f.from, f.to);
      case K::kSmoothStep:
        return MakeSmoothStep(f.start, f.end, f.from, f.to);
      case K::kSine:
        return std::make_shared<Sine>(f.amplitude, f.frequency, f.phase, f.offset);
      case K::kHalfSine:
        return std::make_shared<HalfSinePulse>(f.amplitude, f.start, f.duration);
      case K::kTable:
        return MakeTable(f.t, f.y, f.interpolation, f.label);
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(file, f.mark, f.element, "'" + f.key + "': " + e.what());
  }
  return nullptr;
}

namespace {

// A contact pair that starts deep inside itself is a placement mistake, not a state to integrate
// from: its first forces would be those of a crushed layer. "Deep": at or beyond the thinnest
// layer for the elastic-foundation laws (δ/h ≥ 1, where the nonlinear law is clamped), and a tenth
// of the smaller surface's size for the penalty and Hunt–Crossley laws, which have no layer.
// Found by one evaluation at the initial state (the pair's penetration and centre of pressure).
void RefuseDeepInitialContact(const CaseSpec& spec, const Model& m) {
  Data d(m);
  InitializeState(m, d);  // the initial state, evaluated at t = 0
  for (size_t e = 0; e < m.elements.size(); ++e) {
    if (m.elements[e]->kind() != ElementKind::kContact) continue;
    const auto& c = static_cast<const contact::MeshContact&>(*m.elements[e]);
    const ContactSpec* cs = nullptr;
    for (const ContactSpec& x : spec.contacts)
      if (x.name == c.name()) cs = &x;
    if (!cs) continue;
    const double* out = d.element_out.data() + m.element_output_offset[e];
    const double depth = out[13];  // OutputNames(): fx … cop_x (7) … penetration (13)
    double limit;
    std::string what;
    if (cs->law.UsesThickness()) {
      limit = cs->law.ThinnestLayer();
      what = "its layer (" + FormatNumber(limit * 1e3, 3) + " mm)";
    } else {
      double size = 1e300;
      for (int b : {c.body_a(), c.body_b()}) {
        Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
        for (const Vec3& v : m.bodies[b].mesh->vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
        size = std::min(size, (hi - lo).maxCoeff());
      }
      limit = 0.1 * size;
      what = "a tenth of the smaller surface (" + FormatNumber(limit * 1e3, 3) + " mm)";
    }
    if (depth >= limit)
      throw InputError(spec.file, cs->mark, cs->path,
                       "the surfaces start " + FormatNumber(depth * 1e3, 3) +
                           " mm into each other, around (" + FormatNumber(out[7] * 1e3, 4) + ", " +
                           FormatNumber(out[8] * 1e3, 4) + ", " + FormatNumber(out[9] * 1e3, 4) +
                           ") mm in the world, deeper than " + what +
                           ": place the bodies apart (their position, the meshes' "
                           "placement or units)");
  }
}

}  // namespace

namespace {

// `tone:` the named muscles' (or all) activations solved at the pose given (BalanceWithStates:
// the least activations that balance the loads there), set as their tone before the bodies'
// equilibrium is solved with it.
void SolveTone(const CaseSpec& spec, Model& m, Data& d) {
  const InitialEquilibriumSpec& E = spec.initial_equilibrium;
  std::vector<HillMuscle*> muscles;
  std::vector<int> states;
  for (size_t e = 0; e < m.elements.size(); ++e) {
    auto* mu = dynamic_cast<HillMuscle*>(m.elements[e].get());
    if (!mu) continue;
    const bool named =
        std::find(E.tone_muscles.begin(), E.tone_muscles.end(), mu->name()) != E.tone_muscles.end();
    if (!E.tone_all && !named) continue;
    muscles.push_back(mu);
    states.push_back(m.num_body_states + m.element_state_offset[e]);  // its activation
  }
  for (const std::string& name : E.tone_muscles) {
    bool found = false;
    for (const HillMuscle* mu : muscles) found |= mu->name() == name;
    if (!found)
      throw InputError(spec.file, E.tone_mark, "initial_equilibrium.tone",
                       "no muscle '" + name + "' in tissues");
  }
  if (muscles.empty())
    throw InputError(spec.file, E.tone_mark, "initial_equilibrium.tone",
                     "the case has no muscles to hold a tone");
  // below a muscle's min_activation its force does not follow its activation state: the floor
  // of the tone is the largest of those and the tone's own minimum
  double floor = E.tone_minimum;
  for (const HillMuscle* mu : muscles) floor = std::max(floor, mu->params().min_activation);
  StateBalanceResult b;
  Model::InitialEquilibrium& out = m.initial_equilibrium;
  if (E.tone_with_pose) {
    const PoseStateBalanceResult bp =
        BalanceWithStatesAndPose(m, d, states, floor, 1.0, E.Options(0), PoseHoldWeights{});
    b = bp;
    out.tone_pose_solved = true;
    out.tone_iterations = bp.iterations;
    out.tone_moved = bp.moved;
    out.tone_turned = bp.turned;
  } else {
    b = BalanceWithStates(m, d, states, floor, 1.0, E.Options(0));
  }
  out.tone_force_before = b.force_before;
  out.tone_force_after = b.force_after;
  for (size_t k = 0; k < muscles.size(); ++k) {
    muscles[k]->SetTone(b.states[k]);
    out.tone.emplace_back(muscles[k]->name(), b.states[k]);
  }
}

// initial_equilibrium: the free bodies moved from the pose given to their static equilibrium at
// t = 0 (SolveEquilibrium: drivers, loads and gravity at t = 0), which becomes the model's
// initial state, velocities zero. Tissues keep what they took from the pose given (slack lengths,
// bushing frames): the equilibrium is where the run starts, not a new reference — except what
// refers to the run's start itself (ForceElement::StartFrom: a muscle reflex's unstretched
// length).
void StartAtEquilibrium(const CaseSpec& spec, Model& m) {
  const InitialEquilibriumSpec& E = spec.initial_equilibrium;
  Data d(m);
  InitializeState(m, d);
  if (E.tone) SolveTone(spec, m, d);
  const EquilibriumResult r = SolveEquilibrium(m, d, E.Options(0));
  if (!r.converged) {
    // what the tone's solve left, which the equilibrium started from: a tone solved with the
    // pose that stalled at once leaves the pose given and no tone (the anatomical neck with three
    // added flexion stops did, 0 iterations, before the solve retried with a central Jacobian)
    const Model::InitialEquilibrium& t = m.initial_equilibrium;
    std::string tone;
    if (E.tone)
      tone = "; the tone" + std::string(t.tone_pose_solved ? " solved with the pose" : "") +
             " left " + FormatNumber(t.tone_force_after, 4) + " N of " +
             FormatNumber(t.tone_force_before, 4) + " N" +
             (t.tone_pose_solved ? " after " + std::to_string(t.tone_iterations) + " iterations"
                                 : std::string());
    throw InputError(spec.file, E.mark, "initial_equilibrium",
                     "no static equilibrium at t = 0 from the pose given: largest residual " +
                         FormatNumber(r.residual_force, 4) + " N, " +
                         FormatNumber(r.residual_torque, 4) + " N·m after " +
                         std::to_string(r.iterations) +
                         " iterations (a free body that nothing holds, or a load beyond what its "
                         "tissues carry?)" +
                         tone);
  }
  Model::InitialEquilibrium& out = m.initial_equilibrium;
  out.solved = true;
  out.iterations = r.iterations;
  out.residual_force = r.residual_force;
  out.residual_torque = r.residual_torque;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    Body& b = m.bodies[i];
    if (b.kind != BodyKind::kFree) continue;
    const Vec3 p_WBo = OriginPosition(b, d.kin[i]);
    const Quat q_WB = Quat(d.kin[i].R_WB).normalized();
    out.moved = std::max(out.moved, (p_WBo - b.p_WBo0).norm());
    out.turned = std::max(out.turned, q_WB.angularDistance(b.q_WB0));
    b.p_WBo0 = p_WBo;
    b.q_WB0 = q_WB;
    b.v_WBo0.setZero();
    b.w_WB0.setZero();
  }
  for (const std::unique_ptr<ForceElement>& e : m.elements) e->StartFrom(m, d);
}

}  // namespace

Model Compile(const CaseSpec& spec, SurfaceCache* surfaces) {
  // Without a study's cache, one for this compile: a bone in several contact pairs (a
  // vertebra's two facets above and two below) gets one surface per layer, not one per pair.
  SurfaceCache own;
  if (!surfaces) surfaces = &own;
  Model m;
  m.name = spec.name;
  m.gravity = spec.gravity;
  m.settings = spec.settings;
  const Settings& s = m.settings;
  if (s.integrator == IntegratorKind::kDormandPrince && s.adaptive && s.dt_min > s.dt_max)
    throw InputError(spec.file, spec.settings_mark, "settings", "dt_min is larger than dt_max");

  // Output sampling. Fixed steps are shortened (never lengthened) so that samples fall on
  // exact times; a sampling interval below the fixed step would silently shrink the step.
  const bool fixed_step = s.integrator != IntegratorKind::kDormandPrince || !s.adaptive;
  if (spec.output_dt_mark.line == 0) {
    const double target = s.t_end / 1000;  // about 1000 samples by default
    m.settings.output_dt = fixed_step ? std::max(1.0, std::round(target / s.dt)) * s.dt : target;
  } else if (fixed_step && s.output_dt < s.dt * (1 - 1e-9)) {
    throw InputError(spec.file, spec.output_dt_mark, "output",
                     "dt = " + FormatNumber(s.output_dt) +
                         " s is shorter than the fixed step settings.dt = " + FormatNumber(s.dt) +
                         " s: sample at dt or longer, or reduce settings.dt");
  }

  std::map<std::string, std::string> names;  // name → path of the first use
  for (const BodySpec& bs : spec.bodies) {
    if (auto it = names.find(bs.name); it != names.end())
      throw InputError(spec.file, bs.mark, bs.path,
                       "duplicate body name '" + bs.name + "' (first used by " + it->second + ")");
    names[bs.name] = bs.path;
    Body b;
    b.name = bs.name;
    b.kind = bs.kind;
    std::optional<geometry::MassProperties> from_geometry;
    if (bs.geometry) {
      const GeometrySpec& g = *bs.geometry;
      auto fail = [&](const std::string& what) {
        throw InputError(spec.file, g.mark, bs.path, "geometry: " + what);
      };
      try {
        auto load = [&] {
          TriMesh mesh;
          if (g.points || g.digitise) {  // a cloud read, or a source surface digitised
            geometry::ReconstructOptions ro;
            ro.edge_length = g.edge;
            if (!g.fine.empty())  // the boxes are in the body frame: p_B = R_BM (s ⊙ p_M) + p_BM
              ro.fine = [&g, R_BM = Mat3(g.orientation.toRotationMatrix())](const Vec3& p_M) {
                return geometry::InAnyBox(g.fine, R_BM * g.scale.cwiseProduct(p_M) + g.position);
              };
            // seconds a bone: kept across runs (mjm/case/reconstruction_store.hpp)
            const auto store = ReconstructionStoreDir();
            const auto start = std::chrono::steady_clock::now();
            bool read = false;
            mesh = StoredReconstruction(
                store, SurfaceKey(g),
                [&] {
                  return geometry::Reconstruct(
                      g.points
                          ? geometry::ReadPointCloud(g.path, g.unit)
                          : geometry::Digitise(geometry::ReadMesh(g.path, g.unit), *g.digitise),
                      ro);
                },
                &read);
            Model::Reconstructions& rec = m.reconstructions;
            rec.store = store ? store->string() : "";
            if (read) {
              ++rec.read;
            } else {
              ++rec.made;
              rec.made_s +=
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            }
          } else {
            mesh = geometry::ReadMesh(g.path, g.unit);
          }
          mesh.source = g.file;
          mesh.attribution = geometry::SourceAttribution(g.path);
          const Mat3 R_BM = g.orientation.toRotationMatrix();
          for (Vec3& v : mesh.vertices) v = R_BM * g.scale.cwiseProduct(v) + g.position;
          // a bone is between a millimetre and a metre: anything else is a unit mistake
          Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
          for (const Vec3& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
          const double size = mesh.vertices.empty() ? 0.0 : (hi - lo).maxCoeff();
          if (g.display) return mesh;  // shown only: several bones, a floor
          if (size > 2.0 || size < 1e-3)
            throw std::invalid_argument("is " + FormatNumber(size, 4) +
                                        " m across in the case's units: is 'geometry.unit' "
                                        "right? (mm: unit: mm)");
          // a self-intersecting surface has no well-defined inside (mass, contact)
          const geometry::QualityReport q = geometry::CheckQuality(mesh);
          if (q.self_intersection_checked && q.self_intersections > 0)
            throw std::invalid_argument("intersects itself (" +
                                        std::to_string(q.self_intersections) +
                                        " face pairs): repair it, e.g. mjm mesh remesh");
          return mesh;
        };
        b.mesh = surfaces->Mesh(g, load);
        if (g.density) from_geometry = geometry::ComputeMassProperties(*b.mesh, *g.density);
        if (g.mass) {  // a uniform solid of the given mass: density m / V
          geometry::MassProperties unit = geometry::ComputeMassProperties(*b.mesh, 1.0);
          const double k = *g.mass / unit.volume;  // [kg/m³]
          unit.mass = *g.mass;
          unit.inertia *= k;
          unit.principal *= k;
          from_geometry = unit;
        }
      } catch (const std::invalid_argument& e) {
        fail(g.file + ": " + e.what());
      } catch (const std::runtime_error& e) {
        fail(e.what());
      }
    }
    if (from_geometry) {
      b.mass = from_geometry->mass;
      b.I_Bcm_B = from_geometry->inertia;
    } else if (bs.kind == BodyKind::kFree) {
      if (!(*bs.mass > 0))
        throw InputError(spec.file, bs.mass_mark, bs.path,
                         "mass must be positive, got " + FormatNumber(*bs.mass) + " kg");
      CheckInertia(spec, bs, *bs.inertia);
      b.mass = *bs.mass;
      b.I_Bcm_B = *bs.inertia;
    } else {
      if (bs.mass && !(*bs.mass > 0))
        throw InputError(spec.file, bs.mass_mark, bs.path,
                         "mass must be positive, got " + FormatNumber(*bs.mass) + " kg");
      if (bs.inertia) CheckInertia(spec, bs, *bs.inertia);
      b.mass = bs.mass.value_or(1.0);
      b.I_Bcm_B = bs.inertia.value_or(Mat3::Identity());
    }
    if (bs.kind == BodyKind::kPrescribed && !bs.has_motion)
      throw InputError(spec.file, bs.mark, bs.path,
                       "a prescribed body needs 'motion' (or use type: fixed)");
    b.I_Bcm_B_inv = b.I_Bcm_B.inverse();
    b.I_min = MinPrincipalMoment(b.I_Bcm_B);
    b.p_BoBcm_B = from_geometry ? from_geometry->com : bs.com;
    b.p_WBo0 = bs.position;
    b.q_WB0 = bs.orientation;
    b.v_WBo0 = bs.velocity;
    b.w_WB0 = bs.angular_velocity;
    for (int a = 0; a < 6; ++a)
      b.motion[a] = {bs.motion[a].kind, BuildTimeFunction(bs.motion[a].f, spec.file)};
    m.bodies.push_back(std::move(b));
  }

  names.clear();
  for (const TissueSpec& t : spec.tissues) {
    const std::string& tp = t.path_text;
    if (auto it = names.find(t.name); it != names.end())
      throw InputError(spec.file, t.mark, tp,
                       "duplicate tissue name '" + t.name + "' (first used by " + it->second + ")");
    names[t.name] = tp;
    const int a = LookupBody(spec, m, t.body1, tp, "body1");
    const int b = LookupBody(spec, m, t.body2, tp, "body2");
    if (a == b && !t.may_close)
      throw InputError(spec.file, t.body2.mark, tp,
                       "body1 and body2 are both '" + t.body1.name + "'");
    try {
      m.elements.push_back(FindTissueType(t.type)->build({spec, m, t, a, b}));
    } catch (const std::invalid_argument& e) {
      throw InputError(spec.file, t.mark, tp, e.what());
    }
  }

  for (const ContactSpec& c : spec.contacts) {
    if (auto it = names.find(c.name); it != names.end())
      throw InputError(
          spec.file, c.mark, c.path,
          "duplicate element name '" + c.name + "' (first used by " + it->second + ")");
    names[c.name] = c.path;
    const int a = LookupBody(spec, m, c.body1, c.path, "body1");
    const int b = LookupBody(spec, m, c.body2, c.path, "body2");
    for (const BodyRef* ref : {&c.body1, &c.body2}) {
      for (const BodySpec& bs : spec.bodies)
        if (bs.name == ref->name && bs.geometry && bs.geometry->display)
          throw InputError(
              spec.file, ref->mark, c.path,
              "body '" + ref->name + "' has a display surface (geometry.display): not for contact");
      if (!m.bodies[m.FindBody(ref->name)].mesh)
        throw InputError(
            spec.file, ref->mark, c.path,
            "body '" + ref->name +
                "' has no mesh: a contact pair needs 'geometry: {mesh: …}' on both bodies");
    }
    try {
      const std::shared_ptr<const TriMesh>&ma = m.bodies[a].mesh, &mb = m.bodies[b].mesh;
      auto surface = [&](const std::shared_ptr<const TriMesh>& mesh,
                         const contact::ContactLaw::Layer& layer) {
        return c.law.layers_on_bone ? surfaces->Articular(mesh, layer) : surfaces->Contact(mesh);
      };
      m.elements.push_back(std::make_unique<contact::MeshContact>(
          c.name, m, a, b, c.law, surface(ma, c.law.layer_a), surface(mb, c.law.layer_b)));
    } catch (const std::invalid_argument& e) {
      throw InputError(spec.file, c.mark, c.path, e.what());
    }
  }

  names.clear();
  for (const LoadSpec& l : spec.loads) {
    if (auto it = names.find(l.name); it != names.end())
      throw InputError(spec.file, l.mark, l.path,
                       "duplicate load name '" + l.name + "' (first used by " + it->second + ")");
    names[l.name] = l.path;
    Load L;
    L.name = l.name;
    L.kind = l.type == "force" ? Load::Kind::kForce : Load::Kind::kTorque;
    L.body = LookupBody(spec, m, l.body, l.path, "body");
    L.p_BoP_B = l.point;
    if (l.direction.norm() < 1e-12)
      throw InputError(spec.file, l.direction_mark, l.path, "direction must not be zero");
    L.direction = l.direction.normalized();
    L.direction_in_body = l.direction_in_body;
    L.magnitude = BuildTimeFunction(l.magnitude, spec.file);
    m.loads.push_back(std::move(L));
  }
  m.Finalize();
  if (!spec.contacts.empty()) RefuseDeepInitialContact(spec, m);
  if (spec.initial_equilibrium.present) StartAtEquilibrium(spec, m);
  return m;
}

namespace {
bool FixedStep(const Settings& s) {
  return s.integrator != IntegratorKind::kDormandPrince || !s.adaptive;
}
}  // namespace

StabilityEstimate CheckStability(const CaseSpec& spec, const Model& model,
                                 std::vector<std::string>& warnings) {
  const Settings& s = model.settings;
  const StabilityEstimate est = EstimateCriticalStep(model, s.integrator);
  if (!FixedStep(s) || !(s.dt > est.dt_critical)) return est;
  const std::string msg =
      "dt = " + FormatNumber(s.dt, 4) + " s exceeds the critical step " +
      FormatNumber(est.dt_critical, 4) + " s of " + IntegratorName(s.integrator) + " (body '" +
      est.body + "', element '" + est.element + "', omega = " + FormatNumber(est.omega_max, 4) +
      " rad/s, zeta = " + FormatNumber(est.zeta, 4) +
      "): use dt <= " + FormatNumber(est.dt_critical, 4) + " s or integrator dopri5";
  if (s.stability == StabilityPolicy::kRefuse)
    throw InputError(spec.file, spec.settings_mark, "settings",
                     msg + " (or set stability: warn to run anyway)");
  warnings.push_back(msg);
  return est;
}

}  // namespace mjm
