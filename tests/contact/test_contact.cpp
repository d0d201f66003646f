// Mesh contact against analytic answers: signed distances to analytic shapes; a sphere pressed
// into a flat layer (elastic foundation: (K/h) × overlap volume; Hertz: K δ^{3/2}) and into a
// concentric cup (closed-form elastic-foundation integral); uniform, per-surface and per-vertex
// layers; resting contact; impacts (energy conserved without damping, Hunt–Crossley restitution
// against its exact relation); a block on an incline (sticks below atan μ, slides above with
// a = g(sin θ − μ cos θ)); the result independent of the order of the pair.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <thread>

#include "contact/mesh_contact.hpp"
#include "contact/mesh_query.hpp"
#include "geometry/synthetic.hpp"
#include "mjm/core/body_state.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/core/simulator.hpp"
#include "test_util.hpp"

using namespace mjm;
using namespace mjm::contact;
using mjm::geometry::GridPlate;
using mjm::geometry::HemisphericalCup;
using mjm::geometry::Icosphere;

namespace {

Body MeshBody(const std::string& name, BodyKind kind, std::shared_ptr<const TriMesh> mesh,
              const Vec3& p) {
  Body b;
  b.name = name;
  b.kind = kind;
  b.mass = 0.1;
  b.I_Bcm_B = Mat3::Identity() * 1e-5;
  b.I_Bcm_B_inv = b.I_Bcm_B.inverse();
  b.I_min = 1e-5;
  b.p_WBo0 = p;
  b.mesh = std::move(mesh);
  return b;
}

// The foundation's aggregate modulus K = (1−ν)E / ((1+ν)(1−2ν)) [Pa].
// A measured agreement, printed and recorded in the test's XML: the numbers of
// docs/validation-contact.md come from these lines (ctest -R MeshContact -V).
void Measured(const std::string& what, double value) {
  std::printf("[measured] %s = %.4g\n", what.c_str(), value);
  ::testing::Test::RecordProperty(what, std::to_string(value));
}

double AggregateModulus(const ContactLaw& law) {
  return law.youngs_modulus * (1 - law.poisson) / ((1 + law.poisson) * (1 - 2 * law.poisson));
}

// A solid ball of mass m [kg] and radius R [m] (I = 2/5 m R²) at p.
Body Ball(std::shared_ptr<const TriMesh> mesh, double mass, double R, const Vec3& p) {
  Body ball = MeshBody("ball", BodyKind::kFree, std::move(mesh), p);
  ball.mass = mass;
  ball.I_Bcm_B = Mat3::Identity() * 0.4 * mass * R * R;
  ball.I_Bcm_B_inv = ball.I_Bcm_B.inverse();
  ball.I_min = 0.4 * mass * R * R;
  return ball;
}

// Adaptive Dormand–Prince settings.
void Dopri(Model& m, double rtol, double atol, double dt_max, double t_end, double output_dt) {
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.rtol = rtol;
  m.settings.atol = atol;
  m.settings.dt_max = dt_max;
  m.settings.t_end = t_end;
  m.settings.output_dt = output_dt;
}

// Bodies a (index 0) and b (index 1) in contact by `law`; not yet finalised.
Model ContactPair(Body a, Body b, const ContactLaw& law) {
  Model m;
  m.bodies.push_back(std::move(a));
  m.bodies.push_back(std::move(b));
  m.elements.push_back(std::make_unique<MeshContact>("c", m, 0, 1, law));
  return m;
}

// A linear elastic foundation of modulus E [Pa] and layer h [m].
ContactLaw Foundation(double E, double h) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = E;
  law.thickness = h;
  return law;
}

// The model finalised and evaluated once at its initial pose.
Data EvaluateAtStart(Model& m) {
  m.Finalize();
  Data d(m);
  InitializeState(m, d);
  return d;
}

// Vertical force on the sphere pressed δ into the slab.
double SphereOnGridPlate(int level, double spacing, double delta, const ContactLaw& law,
                         bool swapped = false, double* other = nullptr) {
  const double R = 0.02;
  auto sphere = std::make_shared<const TriMesh>(Icosphere(level, R));
  const int n = static_cast<int>(std::round(0.03 / spacing)) * 2 + 1;  // grid through the origin
  auto slab = std::make_shared<const TriMesh>(GridPlate(n, spacing, 0.01));
  Body s = MeshBody("sphere", BodyKind::kFree, sphere, Vec3(0, 0, R - delta));
  Body p = MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero());
  Model m = swapped ? ContactPair(p, s, law) : ContactPair(s, p, law);
  const Data d = EvaluateAtStart(m);
  const int sphere_index = swapped ? 1 : 0;
  if (other) *other = d.element_out[13];  // max penetration
  return d.wrench[sphere_index].f_W[kContact].z();
}

}  // namespace

TEST(MeshQuery, SignedDistanceToASphereAndASlab) {
  const double R = 0.02;
  const TriMesh sphere = Icosphere(4, R);
  const MeshQuery q(sphere);
  for (const Vec3& p :
       {Vec3(0.03, 0.001, -0.002), Vec3(0.001, -0.005, 0.003), Vec3(-0.012, 0.0, 0.0155)}) {
    // the polyhedron lies inside the sphere by at most the sagitta (edge²/8R)
    EXPECT_NEAR(q.Query(p).signed_distance, p.norm() - R, 3e-5) << p.transpose();
  }
  const TriMesh slab = GridPlate(11, 0.002, 0.01);
  const MeshQuery qs(slab);
  EXPECT_NEAR(qs.Query(Vec3(0.001, 0.002, -0.0003)).signed_distance, -0.0003, 1e-15);
  EXPECT_NEAR(qs.Query(Vec3(0.001, 0.002, 0.004)).signed_distance, 0.004, 1e-15);
  EXPECT_NEAR(qs.Query(Vec3(0.02, 0.0, 0.0)).signed_distance, 0.01, 1e-15);  // beyond the side
  EXPECT_LT(qs.Query(Vec3(0.0099, 0.0099, -0.0001)).signed_distance, 0);  // near an inside corner
}

// A closest point on an edge or at a vertex is the feature's, not the face's the search reached
// it from: queried from every face around the feature as the hint, points 0.1 mm outside each
// vertex and each edge's midpoint of a sphere (whose closest feature they are, the polyhedron
// being convex) give the same answer bit for bit —
// the vertex itself, or the edge's own projection, on the lowest-index face holding it. (A
// coherent contact evaluation starts from other faces than a full detection, and the two must
// agree exactly for a resumed run to equal one that never stopped.)
TEST(MeshQuery, TheClosestPointOfAnEdgeOrVertexDoesNotDependOnTheHint) {
  const TriMesh mesh = Icosphere(3, 0.02);
  const MeshQuery q(mesh);
  const int nf = static_cast<int>(mesh.faces.size());
  std::vector<std::vector<int>> faces_of(mesh.vertices.size());
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.faces[f]) faces_of[v].push_back(f);
  auto same = [](const MeshQuery::Closest& a, const MeshQuery::Closest& b) {
    return a.face == b.face && a.signed_distance == b.signed_distance && a.point == b.point &&
           a.normal == b.normal;
  };
  int queries = 0;
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
    const Vec3& x = mesh.vertices[v];
    {
      const Vec3 p = x + 1e-4 * q.vertex_normal()[v];
      const MeshQuery::Closest c = q.Query(p);
      ASSERT_TRUE(c.point == x) << "vertex " << v;
      ASSERT_EQ(c.face, *std::min_element(faces_of[v].begin(), faces_of[v].end()));
      for (int f : faces_of[v]) {
        ASSERT_TRUE(same(q.Query(p, 1e300, f), c)) << v << " " << f;
        ++queries;
      }
    }
    for (int w : q.vertex_neighbours()[v]) {  // the edge (v, w), from each of its two faces
      if (w < v) continue;
      const Vec3 mid = 0.5 * (x + mesh.vertices[w]);
      const Vec3 n = (q.vertex_normal()[v] + q.vertex_normal()[w]).normalized();
      {
        const Vec3 p = mid + 1e-4 * n;
        const MeshQuery::Closest c = q.Query(p);
        const Vec3 e = mesh.vertices[w] - x;
        EXPECT_LT((c.point - (x + (p - x).dot(e) / e.squaredNorm() * e)).norm(), 1e-18);
        for (int f : faces_of[v]) {
          if (!std::count(mesh.faces[f].begin(), mesh.faces[f].end(), w)) continue;
          ASSERT_TRUE(same(q.Query(p, 1e300, f), c)) << v << "-" << w << " " << f;
          ++queries;
        }
      }
    }
  }
  EXPECT_GT(queries, 3000);
}

TEST(MeshContact, SphereOnElasticFoundationMatchesTheOverlapVolume) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 10e6;
  law.poisson = 0.45;
  law.thickness = 2e-3;
  const double K = AggregateModulus(law);
  const double R = 0.02;
  double prev = 1;
  for (int level : {4, 5}) {
    const double spacing = level == 4 ? 1e-3 : 0.5e-3;
    for (double delta : {0.3e-3, 0.6e-3}) {
      // linear elastic foundation on a flat layer: F = (K/h) ∫ δ dA = (K/h) V_cap
      const double exact = K / law.thickness * kPi * delta * delta * (R - delta / 3);
      const double F = SphereOnGridPlate(level, spacing, delta, law);
      const double err = std::abs(F - exact) / exact;
      if (level == 5) {
        EXPECT_LT(err, 0.03) << "delta " << delta << " F " << F << " exact " << exact;
        Measured("overlap-volume relative error at delta " + std::to_string(delta), err);
      }
      if (delta == 0.6e-3) {
        EXPECT_LT(err, prev + 1e-12) << "refinement must not make it worse";
        prev = err;
      }
    }
  }
}

TEST(MeshContact, HertzSphereOnPlaneWithinTwoPercentAndConvergent) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kHuntCrossley;
  const double R = 0.02, Estar = 5e6;
  law.stiffness = 4.0 / 3 * Estar * std::sqrt(R);  // Hertz: F = (4/3) E* √R δ^{3/2}
  // stated resolution: icosphere level 5 (0.66 mm edges) on a 0.5 mm grid; the error shrinks
  // from level 3 (2.6 mm edges) on a 2 mm grid
  double prev = 1;
  for (int level : {3, 4, 5}) {
    const double spacing = 0.5e-3 * (1 << (5 - level));
    double worst = 0;
    for (double delta : {0.2e-3, 0.5e-3, 1e-3}) {
      double pen;
      const double F = SphereOnGridPlate(level, spacing, delta, law, false, &pen);
      const double exact = law.stiffness * std::pow(delta, 1.5);
      worst = std::max(worst, std::abs(F - exact) / exact);
      if (level == 5) {
        EXPECT_NEAR(F, exact, 0.02 * exact) << delta;
        EXPECT_NEAR(pen, delta, 0.01 * delta);  // the approach, from the fitted peak
      }
    }
    EXPECT_LT(worst, prev) << "level " << level << ": refinement must make it better";
    prev = worst;
    Measured("Hertz sphere-plane worst relative error, level " + std::to_string(level), worst);
  }
}

TEST(MeshContact, SwappingTheBodiesGivesTheSameForce) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundationNonlinear;
  law.youngs_modulus = 10e6;
  law.thickness = 2e-3;
  const double f1 = SphereOnGridPlate(4, 1e-3, 0.5e-3, law, false);
  const double f2 = SphereOnGridPlate(4, 1e-3, 0.5e-3, law, true);
  EXPECT_NEAR(f1, f2, 1e-9 * std::abs(f1));  // both directions, each weighted ½
  EXPECT_GT(f1, 0);
  law.kind = ContactLaw::Kind::kHuntCrossley;  // the deepest point of either surface
  law.stiffness = 4.0 / 3 * 5e6 * std::sqrt(0.02);
  const double h1 = SphereOnGridPlate(4, 1e-3, 0.5e-3, law, false);
  EXPECT_NEAR(SphereOnGridPlate(4, 1e-3, 0.5e-3, law, true), h1, 1e-9 * h1);
  EXPECT_GT(h1, 0);
}

TEST(MeshContact, RestingBallCarriesItsWeightWithoutChatter) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 2e6;
  law.thickness = 2e-3;
  // α = 100 s/m damps the ball's bounce on the layer within the first 0.4 s (with α = 5 s/m it
  // still rings by ±6 % at 0.6 s); at rest the damping adds nothing to the static force
  law.dissipation = 100.0;  // [s/m]
  const double R = 0.02;
  auto sphere = std::make_shared<const TriMesh>(Icosphere(3, R));
  auto slab = std::make_shared<const TriMesh>(GridPlate(31, 2e-3, 0.01));
  Model m = ContactPair(Ball(sphere, 0.3, R, Vec3(0, 0, R + 0.2e-3)),
                        MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero()), law);
  m.gravity = Vec3(0, 0, -kStandardGravity);
  Dopri(m, 1e-7, 1e-10, 1e-3, 0.6, 5e-3);
  m.Finalize();
  Data d(m);
  mjm::test::Recorder rec(
      [](const Model&, const Data& data) { return std::vector<double>{data.element_out[2]}; });
  const RunResult r = Simulate(m, d, rec, {});
  ASSERT_EQ(r.status, "completed") << r.message;
  const double W = 0.3 * kStandardGravity;
  double fmin = 1e9, fmax = -1e9;
  for (size_t i = 0; i < rec.t.size(); ++i)
    if (rec.t[i] > 0.4)
      fmin = std::min(fmin, rec.rows[i][0]), fmax = std::max(fmax, rec.rows[i][0]);
  EXPECT_NEAR(0.5 * (fmin + fmax), W, 0.005 * W);  // carries its weight
  EXPECT_LT(fmax - fmin, 0.005 * W);               // and has settled: no chatter
}

TEST(MeshContact, NonlinearFoundationRisesPastItsCapAndStoresItsIntegral) {
  // p = −K ln(1 − δ/h) (Blankevoort et al. 1991) to δ/h = 0.99, then its tangent (100 K per unit
  // δ/h): against the closed form, continuous in value and slope at the cap, still rising as
  // the bones meet (until session 34 it stayed at 4.6 K), and the energy its integral
  // (composite Simpson, a second method)
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundationNonlinear;
  law.youngs_modulus = 5e6;
  law.poisson = 0.45;
  const double K = AggregateModulus(law), h = 0.8e-3;
  EXPECT_NEAR(law.Elastic(0.5 * h, h), K * std::log(2.0), 1e-9 * K);
  const double xc = 0.99, at = law.Elastic(xc * h, h), eps = 1e-7;
  EXPECT_NEAR(at, -K * std::log(0.01), 1e-9 * K);
  EXPECT_NEAR(law.Elastic((xc + eps) * h, h), at, 1e-4 * K);
  const double slope_in = (at - law.Elastic((xc - eps) * h, h)) / eps;
  const double slope_out = (law.Elastic((xc + eps) * h, h) - at) / eps;
  EXPECT_NEAR(slope_in, 100 * K, 1e-3 * 100 * K);
  EXPECT_NEAR(slope_out, 100 * K, 1e-9 * 100 * K);
  EXPECT_NEAR(law.Elastic(1.2 * h, h), K * (-std::log(0.01) + 0.21 / 0.01), 1e-9 * K);
  for (const double x : {0.3, 0.9, 0.99, 1.05, 1.3}) {
    const int n = 20000;  // even; the integrand's log singularity lies beyond x = 1
    const double d = x * h, step = d / n;
    double integral = law.Elastic(0, h) + law.Elastic(d, h);
    for (int i = 1; i < n; ++i) integral += (i % 2 ? 4 : 2) * law.Elastic(i * step, h);
    integral *= step / 3;
    EXPECT_NEAR(law.Energy(d, h), integral, 1e-6 * integral) << x;
  }
}

TEST(MeshContact, PerSurfaceLayersAddUpToTheCombinedThickness) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundationNonlinear;
  law.youngs_modulus = 10e6;
  law.thickness = 2e-3;
  const double combined = SphereOnGridPlate(4, 1e-3, 0.5e-3, law);
  law.thickness = 0;
  law.layer_a.thickness = 0.5e-3;  // the sphere's cartilage
  law.layer_b.thickness = 1.5e-3;  // the slab's
  EXPECT_NEAR(SphereOnGridPlate(4, 1e-3, 0.5e-3, law), combined, 1e-12 * combined);
  law.layer_b.per_vertex.assign(2 * 61 * 61, 1.5e-3);  // the same, given per vertex
  EXPECT_NEAR(SphereOnGridPlate(4, 1e-3, 0.5e-3, law), combined, 1e-12 * combined);
  law.layer_b.per_vertex.assign(7, 1.5e-3);
  EXPECT_THROW(SphereOnGridPlate(4, 1e-3, 0.5e-3, law), std::invalid_argument);  // wrong count
}

TEST(MeshContact, PerVertexLayerThicknessMatchesTheFoundationIntegral) {
  // the slab's cartilage thins along x: h(x) = h0 exp(−x / 10 mm); a sphere pressed
  // δ0 = 0.6 mm into it. Reference: F = ∫ K δ(x, y) / h(x) dA over the footprint, δ the depth
  // of the sphere below the plane, by 2-D Simpson quadrature (a second method).
  const double R = 0.02, d0 = 0.6e-3, h0 = 2e-3, L = 0.01;
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 10e6;
  law.poisson = 0.45;
  const double K = AggregateModulus(law);
  const TriMesh slab = GridPlate(121, 0.5e-3, 0.01);
  for (const Vec3& v : slab.vertices) law.layer_b.per_vertex.push_back(h0 * std::exp(-v.x() / L));
  auto sphere = std::make_shared<const TriMesh>(Icosphere(5, R));
  Model m = ContactPair(
      MeshBody("sphere", BodyKind::kFree, sphere, Vec3(0, 0, R - d0)),
      MeshBody("slab", BodyKind::kFixed, std::make_shared<const TriMesh>(slab), Vec3::Zero()), law);
  const Data d = EvaluateAtStart(m);
  const double a = std::sqrt(2 * R * d0 - d0 * d0);  // footprint radius
  const int n = 400;
  double F = 0, Fx = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = -a + 2 * a * i / n;
    const double b = std::sqrt(std::max(0.0, a * a - x * x));
    auto depth = [&](double y) {
      return std::max(0.0, std::sqrt(std::max(0.0, R * R - x * x - y * y)) - (R - d0));
    };
    const double line = mjm::test::Simpson(depth, -b, b, 200);  // ∫ δ dy
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double p = K / (h0 * std::exp(-x / L)) * line;
    F += w * p;
    Fx += w * p * x;
  }
  F *= 2 * a / n / 3;
  Fx *= 2 * a / n / 3;
  const double Fz = d.wrench[0].f_W[kContact].z();
  EXPECT_NEAR(Fz, F, 0.03 * F);  // the uniform layer's tolerance at this resolution
  Measured("graded layer force relative error", std::abs(Fz - F) / F);
  Measured("graded layer centre-of-pressure relative error",
           std::abs(d.element_out[7] - Fx / F) / (Fx / F));
  // the centre of pressure moves towards the thinner, stiffer side by the integral's amount
  EXPECT_NEAR(d.element_out[7], Fx / F, 0.05 * Fx / F);
  EXPECT_GT(Fx / F, 0.3e-3);  // and the shift (≈ 0.4 mm) is large enough to tell
}

TEST(MeshContact, SphereInAConcentricCupMatchesTheClosedFormFoundation) {
  // A ball of radius R in a socket of radius R + c, displaced by d along −z (d > c). To first
  // order in d/R the layer's penetration at angle ψ from the displacement is δ = d cos ψ − c,
  // so F = (K/h) 2π R² ∫ (d u − c) u du over u = cos ψ ∈ [c/d, 1]
  //      = (K/h) 2π R² [d/3 (1 − (c/d)³) − c/2 (1 − (c/d)²)]   (Blankevoort et al. 1991).
  const double R = 0.02, c = 0.05e-3, d = 0.3e-3;
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 10e6;
  law.poisson = 0.45;
  law.thickness = 2e-3;
  const double K = AggregateModulus(law);
  const double r = c / d;
  const double exact =
      K / law.thickness * 2 * kPi * R * R * (d / 3 * (1 - r * r * r) - c / 2 * (1 - r * r));
  double prev = 1;
  for (int level : {4, 5}) {
    auto ball = std::make_shared<const TriMesh>(Icosphere(level, R));
    const int rings = level == 4 ? 24 : 48;  // edges about as long as the ball's
    auto cup = std::make_shared<const TriMesh>(HemisphericalCup(R + c, R + 0.006, rings));
    Model m = ContactPair(MeshBody("ball", BodyKind::kFree, ball, Vec3(0, 0, -d)),
                          MeshBody("cup", BodyKind::kFixed, cup, Vec3::Zero()), law);
    const Data data = EvaluateAtStart(m);
    const Vec3 f = data.wrench[0].f_W[kContact];
    const double err = std::abs(f.z() - exact) / exact;
    // the polyhedra lie inside their spheres by the sagitta (edge²/8R ≈ 3 µm at level 5), which
    // narrows the clearance c = 50 µm: a few per cent, shrinking with the square of the edge
    if (level == 5) {
      EXPECT_LT(err, 0.04) << "F " << f.z() << " exact " << exact;
    }
    EXPECT_LT(err, prev) << "refinement must make it better";
    prev = err;
    EXPECT_LT(std::hypot(f.x(), f.y()), 0.01 * f.z());  // concentric: no side force
    Measured("concentric cup relative error, level " + std::to_string(level), err);
  }
}

namespace {

// A ball of mass m [kg] starting just above a slab with downward speed v0 [m/s], no gravity;
// its vertical speed once it has left the layer again.
double ReboundSpeed(const ContactLaw& law, double v0, double* energy_drift = nullptr) {
  const double R = 0.02, mass = 0.3;
  auto sphere = std::make_shared<const TriMesh>(Icosphere(4, R));
  auto slab = std::make_shared<const TriMesh>(GridPlate(41, 1e-3, 0.01));
  Body ball = Ball(sphere, mass, R, Vec3(0, 0, R + 0.05e-3));
  ball.v_WBo0 = Vec3(0, 0, -v0);
  Model m = ContactPair(ball, MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero()), law);
  Dopri(m, 1e-9, 1e-12, 1e-4, 0.03, 1e-3);
  m.Finalize();
  Data d(m);
  mjm::test::Recorder rec([](const Model&, const Data&) { return std::vector<double>{}; });
  const RunResult r = Simulate(m, d, rec, {});
  EXPECT_EQ(r.status, "completed") << r.message;
  EXPECT_LT(d.kin[0].p_WBcm.z(), R + 0.015) << "the test must end with the ball near the slab";
  EXPECT_EQ(d.element_out[14], 0) << "and out of contact";
  if (energy_drift) *energy_drift = r.energy.max_drift / (0.5 * mass * v0 * v0);
  return d.kin[0].v_WBcm.z();
}

}  // namespace

TEST(MeshContact, FrictionlessElasticImpactConservesEnergy) {
  for (auto kind : {ContactLaw::Kind::kHuntCrossley, ContactLaw::Kind::kElasticFoundation}) {
    ContactLaw law;
    law.kind = kind;
    law.stiffness = 4.0 / 3 * 5e6 * std::sqrt(0.02);
    law.youngs_modulus = 5e6;
    law.thickness = 3e-3;
    double drift = 0;
    const double v1 = ReboundSpeed(law, 0.5, &drift);
    EXPECT_NEAR(v1, 0.5, 0.005 * 0.5);  // e = 1 within 0.5 %
    EXPECT_LT(drift, 1e-3);             // E + D − W constant through the impact
    const std::string law_name = kind == ContactLaw::Kind::kHuntCrossley ? "Hertz" : "foundation";
    Measured("elastic impact " + law_name + " restitution - 1", v1 / 0.5 - 1);
    Measured("elastic impact " + law_name + " energy drift / initial energy", drift);
  }
}

TEST(MeshContact, HuntCrossleyRestitutionFollowsTheLaw) {
  // F = K δ^{3/2} (1 + 3/2 α δ̇). With D = 3/2 α, m δ̈ = −K δ^{3/2} (1 + D δ̇) has the first
  // integral m ∫ v dv / (1 + D v) = −K ∫ δ^{3/2} dδ, which vanishes over the whole impact, so
  // the restitution e solves  x − ln(1 + x) = −e x − ln(1 − e x),  x = D v0, whatever K and m
  // (exact; e ≈ 1 − α v0 to first order, Hunt & Crossley 1975).
  auto restitution = [](double x) {
    auto g = [&](double e) { return (x - std::log1p(x)) - (-e * x - std::log1p(-e * x)); };
    double lo = 0, hi = std::min(1.0, 0.999999 / x);  // g(0) > 0, g decreasing in e
    for (int i = 0; i < 200; ++i) ((g(0.5 * (lo + hi)) > 0) ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  };
  const double v0 = 0.5;
  for (double alpha : {0.2, 0.6}) {  // [s/m]
    ContactLaw law;
    law.kind = ContactLaw::Kind::kHuntCrossley;
    law.stiffness = 4.0 / 3 * 5e6 * std::sqrt(0.02);
    law.dissipation = alpha;
    const double e = ReboundSpeed(law, v0) / v0;
    const double e_law = restitution(1.5 * alpha * v0);
    EXPECT_NEAR(e, e_law, 0.005) << "alpha " << alpha;
    Measured("Hunt-Crossley restitution minus the law's, alpha " + std::to_string(alpha),
             e - e_law);
    EXPECT_NEAR(e, 1 - alpha * v0, std::pow(alpha * v0, 2)) << "first-order estimate";
  }
}

namespace {

// A 8 × 8 × 4 mm block of 20 g on a fixed 120 mm plate, gravity tilted by θ about y (the same
// as a plate inclined by θ): its downhill speed [m/s] at t1 and t2, and its acceleration
// [m/s²] from t1 to t2.
struct InclineRun {
  double v1 = 0, v2 = 0, slope = 0;
};
InclineRun BlockOnIncline(double theta, double mu, double alpha, double t1, double t2) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 2e6;
  law.thickness = 2e-3;
  law.dissipation = alpha;  // [s/m]
  law.friction = mu;
  law.slip_velocity = 1e-3;
  Body block =
      MeshBody("block", BodyKind::kFree, std::make_shared<const TriMesh>(GridPlate(5, 2e-3, 4e-3)),
               Vec3(0, 0, 4e-3));  // bottom face on the plate
  block.mass = 0.02;
  block.I_Bcm_B = Mat3::Identity() * block.mass * (64e-6 + 16e-6) / 12;
  block.I_Bcm_B(2, 2) = block.mass * (128e-6) / 12;
  block.I_Bcm_B_inv = block.I_Bcm_B.inverse();
  block.I_min = block.I_Bcm_B.diagonal().minCoeff();
  block.p_BoBcm_B = Vec3(0, 0, -2e-3);
  Model m = ContactPair(
      block,
      MeshBody("plate", BodyKind::kFixed,
               std::make_shared<const TriMesh>(GridPlate(61, 2e-3, 0.01)), Vec3::Zero()),
      law);
  m.gravity = kStandardGravity * Vec3(std::sin(theta), 0, -std::cos(theta));
  Dopri(m, 1e-6, 1e-9, 1e-3, t2, 1e-3);
  m.Finalize();
  Data d(m);
  mjm::test::Recorder rec(
      [](const Model&, const Data& data) { return std::vector<double>{data.kin[0].v_WBcm.x()}; });
  const RunResult r = Simulate(m, d, rec, {});
  EXPECT_EQ(r.status, "completed") << r.message;
  // the speed at t1 and t2, and its least-squares slope over [t1, t2] (1 ms samples): the
  // block's normal ringing modulates the friction, so that two samples alone scatter by ±3 %
  // with the step sequence (measured over rtol 5e-8 … 1e-6), the slope by ±0.6 %
  InclineRun out;
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  for (size_t i = 0; i < rec.t.size(); ++i) {
    if (std::abs(rec.t[i] - t1) < 1e-9) out.v1 = rec.rows[i][0];
    if (rec.t[i] < t1 - 1e-9) continue;
    st += rec.t[i], sv += rec.rows[i][0], stt += rec.t[i] * rec.t[i];
    stv += rec.t[i] * rec.rows[i][0], ++n;
  }
  out.v2 = d.kin[0].v_WBcm.x();
  out.slope = (n * stv - st * sv) / (n * stt - st * st);
  return out;
}

}  // namespace

TEST(MeshContact, BlockOnAnInclineSticksBelowAtanMuAndSlidesAbove) {
  const double mu = 0.5, g = kStandardGravity, vs = 1e-3;
  {  // θ = 0.8 atan μ: sticks. Regularised Coulomb creeps at the speed where
     // μ N v / √(v² + v_s²) = m g sin θ, i.e. v = v_s r / √(1 − r²), r = tan θ / μ.
     // α = 50 s/m settles the layer's normal bounce (a ringing normal force makes the block
     // walk down the slope: friction is nonlinear in N through the creep law).
    const double theta = 0.8 * std::atan(mu);
    const auto [v1, v2, slope] = BlockOnIncline(theta, mu, 50, 0.1, 0.2);
    const double r = std::tan(theta) / mu, creep = vs * r / std::sqrt(1 - r * r);
    EXPECT_NEAR(v2, creep, 0.05 * creep);
    Measured("incline below atan mu: creep speed relative error", v2 / creep - 1);
    EXPECT_NEAR(v1, v2, 0.02 * creep) << "steady: no acceleration";
  }
  {  // θ = 1.2 atan μ: slides with a = g (sin θ − μ cos θ). Light damping, α = 5 s/m: plate
     // vertices entering the block's leading side face are penetrating at δ̇ = v, and the
     // damping term pe (1 + α v) there adds a drag of ≈ 2 % of the friction at α = 50 s/m.
    const double theta = 1.2 * std::atan(mu);
    const InclineRun run = BlockOnIncline(theta, mu, 5, 0.1, 0.2);
    const double a = g * (std::sin(theta) - mu * std::cos(theta));
    EXPECT_NEAR(run.slope, a, 0.02 * a);
    Measured("incline above atan mu: acceleration relative error", run.slope / a - 1);
  }
}

TEST(MeshContact, HertzSphereOnSphereWithinTwoPercentAndConvergent) {
  // Hertz for two spheres: F = (4/3) E* √R* δ^{3/2}, 1/R* = 1/R1 + 1/R2, δ the approach of the
  // centres. The meshes are turned so that no vertex lies on the line of centres; the error
  // (the deepest vertex missing the true deepest point, and the sagitta) shrinks as the
  // icospheres are refined.
  const double R1 = 0.02, R2 = 0.04, Estar = 5e6;
  const double Rs = R1 * R2 / (R1 + R2);
  ContactLaw law;
  law.kind = ContactLaw::Kind::kHuntCrossley;
  law.stiffness = 4.0 / 3 * Estar * std::sqrt(Rs);
  double prev = 1;
  for (int level : {3, 4, 5, 6}) {
    auto a = std::make_shared<const TriMesh>(Icosphere(level, R1));
    auto b = std::make_shared<const TriMesh>(Icosphere(level, R2));
    double worst = 0;
    for (double delta : {0.2e-3, 0.5e-3, 1e-3}) {
      Body A = MeshBody("a", BodyKind::kFree, a, Vec3::Zero());
      A.q_WB0 = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
      Body B = MeshBody("b", BodyKind::kFixed, b, Vec3(0, 0, R1 + R2 - delta));
      B.q_WB0 = Quat(Eigen::AngleAxisd(0.3, Vec3(-2, 1, 1).normalized()));
      Model m = ContactPair(A, B, law);
      const Data d = EvaluateAtStart(m);
      const double F = -d.wrench[0].f_W[kContact].z();
      const double exact = law.stiffness * std::pow(delta, 1.5);
      const double err = std::abs(F - exact) / exact;
      worst = std::max(worst, err);
      // stated resolution: level 6, edges 0.33 mm (R1) and 0.66 mm (R2); the polyhedra's
      // sagittae (≤ 0.7 and 1.4 µm) are then ≤ 1 % of the smallest approach
      if (level == 6) {
        EXPECT_LT(err, 0.02) << "delta " << delta << " F " << F << " exact " << exact;
      }
    }
    EXPECT_LT(worst, prev) << "level " << level << ": refinement must make it better";
    prev = worst;
    Measured("Hertz sphere-sphere worst relative error, level " + std::to_string(level), worst);
  }
}

TEST(MeshContact, FullEnclosureIsFoundAndApartIsNothing) {
  // A 5 mm ball entirely inside a 30 mm ball, centres 10 mm apart: no triangles cross, every
  // vertex of the small ball is in contact at depth Rb − ρ (ρ: its distance from the big
  // centre), pushed along the big surface's normal. Reference, by Simpson quadrature over the
  // small sphere (axisymmetric): F_z = (K/h) ∫ (Rb − ρ) (z/ρ) 2π r² sin θ dθ.
  const double r = 0.005, Rb = 0.03, e = 0.01;
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 1e6;
  law.thickness = 2e-3;
  const double K = AggregateModulus(law);
  auto run = [&](double offset, double* elements) {
    Model m =
        ContactPair(MeshBody("small", BodyKind::kFree,
                             std::make_shared<const TriMesh>(Icosphere(4, r)), Vec3(0, 0, offset)),
                    MeshBody("big", BodyKind::kFixed,
                             std::make_shared<const TriMesh>(Icosphere(5, Rb)), Vec3::Zero()),
                    law);
    const Data d = EvaluateAtStart(m);
    *elements = d.element_out[14];
    return d.wrench[0].f_W[kContact];
  };
  double n_elements = 0;
  const Vec3 F = run(e, &n_elements);
  const double exact = K / law.thickness *
                       mjm::test::Simpson(
                           [&](double th) {
                             const double z = e + r * std::cos(th), x = r * std::sin(th);
                             const double rho = std::hypot(x, z);
                             return (Rb - rho) * (z / rho) * 2 * kPi * r * r * std::sin(th);
                           },
                           0, kPi, 400);
  EXPECT_NEAR(F.z(), exact, 0.01 * exact);  // the inscribed polyhedra: ≤ 1 %
  Measured("full enclosure force relative error", std::abs(F.z() - exact) / exact);
  EXPECT_LT(std::hypot(F.x(), F.y()), 1e-3 * F.z());
  EXPECT_EQ(n_elements, 2562);  // every vertex of the level-4 icosphere
  // the small ball outside the big one: nothing
  EXPECT_EQ(run(0.05, &n_elements).norm(), 0.0);
  EXPECT_EQ(n_elements, 0);
}

// One const Model, several threads: the contact pair's working memory (broad phase poses,
// search stacks, per-vertex fields) lives in each Data, so two runs of one Model in two threads
// at once give, bit for bit, what each gives alone. The runs differ (a lateral push on the
// ball in one of them) so that the threads' contact patches differ at every step.
TEST(MeshContact, OneModelRunsInTwoThreadsAsInOne) {
  ContactLaw law = Foundation(5e6, 3e-3);
  law.friction = 0.3;
  law.dissipation = 0.5;
  const double R = 0.02;
  Body ball =
      Ball(std::make_shared<const TriMesh>(Icosphere(3, R)), 0.3, R, Vec3(0, 0, R + 0.2e-3));
  ball.v_WBo0 = Vec3(0.05, 0, -0.3);
  ball.w_WB0 = Vec3(0, 2, 0);
  Model m = ContactPair(
      ball,
      MeshBody("slab", BodyKind::kFixed, std::make_shared<const TriMesh>(GridPlate(31, 2e-3, 0.01)),
               Vec3::Zero()),
      law);
  m.gravity = Vec3(0, 0, -9.81);
  Dopri(m, 1e-7, 1e-10, 1e-4, 0.02, 1e-3);
  m.Finalize();
  const Model& shared = m;
  struct Run {
    std::vector<std::vector<double>> rows;  // state and the summed vertex pressure, per sample
    std::string status;
  };
  auto run = [&](double push) {
    Data d(shared);
    d.applied_f_W[0] = Vec3(push, 0, 0);
    const auto& c = static_cast<const MeshContact&>(*shared.elements[0]);
    mjm::test::Recorder rec([&](const Model&, const Data& dd) {
      std::vector<double> row(dd.x.data(), dd.x.data() + dd.x.size());
      double p = 0;
      for (double v : c.VertexPressure(dd, 0)) p += v;
      for (double v : c.VertexPressure(dd, 1)) p += v;
      row.push_back(p);
      return row;
    });
    const RunResult r = Simulate(shared, d, rec, {});
    return Run{rec.rows, r.status};
  };
  const Run alone0 = run(0.0), alone1 = run(1.5);
  ASSERT_EQ(alone0.status, "completed");
  ASSERT_EQ(alone1.status, "completed");
  ASSERT_NE(alone0.rows.back(), alone1.rows.back()) << "the two runs must differ";
  double pressure_seen = 0;
  for (const auto& row : alone0.rows) pressure_seen = std::max(pressure_seen, row.back());
  ASSERT_GT(pressure_seen, 0) << "the ball must touch the slab";
  // A third thread makes Datas of the Model all the while, as a study's workers do when they
  // start: making one must not write anything the running ones read (FCL's CollisionObject
  // constructor rewrote the shared tree's bounding radius in place; ContactSurface::Tree).
  std::atomic<bool> running{true};
  int made = 0;
  std::thread maker([&] {
    while (running.load()) {
      Data d(shared);
      ++made;
    }
  });
  Run both0, both1;
  std::thread t0([&] { both0 = run(0.0); });
  std::thread t1([&] { both1 = run(1.5); });
  t0.join();
  t1.join();
  running = false;
  maker.join();
  EXPECT_GT(made, 10) << "the Datas must be made while the runs go";
  EXPECT_EQ(both0.rows, alone0.rows);  // exact: the same operations on the same numbers
  EXPECT_EQ(both1.rows, alone1.rows);
}

// A copy of Data has its own contact working memory, holding what the original held.
TEST(MeshContact, ACopyOfDataEvaluatesAlikeAndApart) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 1e6;
  law.thickness = 2e-3;
  const double R = 0.02;
  Model m = ContactPair(
      MeshBody("ball", BodyKind::kFree, std::make_shared<const TriMesh>(Icosphere(3, R)),
               Vec3(0, 0, R - 1e-3)),
      MeshBody("slab", BodyKind::kFixed, std::make_shared<const TriMesh>(GridPlate(31, 2e-3, 0.01)),
               Vec3::Zero()),
      law);
  Data d = EvaluateAtStart(m);
  const auto& c = static_cast<const MeshContact&>(*m.elements[0]);
  Data copy = d;
  EXPECT_EQ(c.VertexPressure(copy, 0), c.VertexPressure(d, 0));
  // the copy pressed deeper: its fields change, the original's do not
  const std::vector<double> before = c.VertexPressure(d, 0);
  Eigen::VectorXd x = copy.x, xdot(x.size());
  x[2] -= 0.5e-3;  // the ball's centre of mass z [m]
  Evaluate(m, copy, 0.0, x, xdot);
  EXPECT_EQ(c.VertexPressure(d, 0), before);
  EXPECT_GT(copy.element_out[3], d.element_out[3]);  // |F|
}

namespace {

// `surfaces: bone` (ContactLaw::layers_on_bone): two bone balls 1.5 mm apart, each carrying a
// 1 mm layer outside it, touch as the articular balls 1 mm larger do with the same layers taken
// as theirs (an icosphere's vertex normals are radial, so its ArticularSurface is the larger
// icosphere's vertices): the same force, element for element, and none when the layers do not
// reach across the gap.
TEST(MeshContact, LayersOnBoneTouchAsTheArticularSurfacesOutsideThem) {
  const double R = 0.02, gap = 1.5e-3, h = 1e-3;
  ContactLaw bone;
  bone.kind = ContactLaw::Kind::kElasticFoundation;
  bone.youngs_modulus = 5e6;
  bone.layer_a.thickness = bone.layer_b.thickness = h;
  bone.layers_on_bone = true;
  ContactLaw articular = bone;
  articular.layers_on_bone = false;
  auto ball = [](double r) { return std::make_shared<const TriMesh>(Icosphere(4, r)); };
  auto force = [&](const ContactLaw& law, double r, double centres) {
    Model m = ContactPair(MeshBody("a", BodyKind::kFree, ball(r), Vec3::Zero()),
                          MeshBody("b", BodyKind::kFixed, ball(r), Vec3(0, 0, centres)), law);
    const Data d = EvaluateAtStart(m);
    return std::pair{d.wrench[0].f_W[kContact], d.element_out[14]};
  };
  const auto [f_bone, n_bone] = force(bone, R, 2 * R + gap);
  const auto [f_art, n_art] = force(articular, R + h, 2 * R + gap);
  EXPECT_GT(f_art.norm(), 1.0);  // the layers overlap by 0.5 mm
  // an icosphere's angle-weighted vertex normals are radial only to within ε (its triangles
  // are not all alike): the offset vertices then sit h ε aside on the larger sphere, which
  // moves the force by the order of ε
  double eps = 0;
  const TriMesh small = Icosphere(4, R);
  const mjm::contact::MeshQuery q(small);
  for (size_t v = 0; v < small.vertices.size(); ++v)
    eps = std::max(
        eps, std::acos(std::min(1.0, q.vertex_normal()[v].dot(small.vertices[v].normalized()))));
  EXPECT_LT(eps, 0.01);
  EXPECT_LT((f_bone - f_art).norm(), 2 * eps * f_art.norm());
  std::printf("[measured] bone vs articular surfaces: force differs by %.3g of it (eps %.3g)\n",
              (f_bone - f_art).norm() / f_art.norm(), eps);
  EXPECT_EQ(n_bone, n_art);
  const auto [f_apart, n_apart] = force(bone, R, 2 * R + 2 * h + 0.2e-3);
  EXPECT_EQ(f_apart.norm(), 0.0);
  EXPECT_EQ(n_apart, 0.0);
  // a per-vertex layer of another mesh is refused before any vertex is moved
  ContactLaw::Layer wrong;
  wrong.per_vertex = {1e-3, 1e-3, 1e-3};
  EXPECT_THROW(mjm::contact::ArticularSurface(small, wrong), std::invalid_argument);
  // the law refuses bone surfaces without the layers they carry
  ContactLaw bare = bone;
  bare.layer_a = bare.layer_b = {};
  bare.thickness = 2e-3;
  EXPECT_THROW(bare.Check(), std::invalid_argument);
}

}  // namespace

namespace {
// A sphere (level-4 icosphere, R = 20 mm) over a 60 mm slab, evaluated along a path of poses
// by two models of the same pair: temporal coherence at its default margin, and off (every
// evaluation a full detection). Per pose: the force on the sphere of each, and the elements.
struct CoherenceRun {
  std::vector<Vec3> coherent, full;
  std::vector<double> elements_coherent, elements_full, cop_x;  // cop_x: full detection's [m]
  long detections = 0, evaluations = 0;
  double margin = 0;
};
CoherenceRun AlongAPath(std::shared_ptr<const TriMesh> sphere,
                        const std::function<void(int, Vec3&, Quat&)>& pose, int steps,
                        const ContactLaw::Region& region = {}) {
  ContactLaw law;
  law.region = region;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 1e7;
  law.thickness = 2e-3;
  auto slab = std::make_shared<const TriMesh>(GridPlate(121, 0.5e-3, 0.01));
  CoherenceRun r;
  for (int on = 0; on < 2; ++on) {
    ContactLaw l = law;
    if (!on) l.coherence_margin = 0;
    Model m = ContactPair(MeshBody("sphere", BodyKind::kFree, sphere, Vec3(0, 0, 0.03)),
                          MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero()), l);
    Data d = EvaluateAtStart(m);
    const auto& c = static_cast<const MeshContact&>(*m.elements[0]);
    for (int k = 0; k < steps; ++k) {
      Vec3 p;
      Quat q;
      pose(k, p, q);
      FreeBodyState<Eigen::VectorXd> state(d.x, m.bodies[0]);
      state.p_WBcm() = p;
      state.q_coeffs() << q.w(), q.x(), q.y(), q.z();
      Evaluate(m, d, 0.0, d.x, d.xdot);
      (on ? r.coherent : r.full).push_back(d.wrench[0].f_W[kContact]);
      (on ? r.elements_coherent : r.elements_full).push_back(d.element_out[14]);
      if (!on) r.cop_x.push_back(d.element_out[7]);
    }
    if (on) r.detections = c.Detections(d), r.evaluations = steps, r.margin = c.coherence_margin();
  }
  return r;
}
}  // namespace

// Temporal coherence (mesh_contact.hpp) finds, pose by pose, the elements a full detection
// finds, and the same forces bit for bit (the same closest points, summed in vertex order): here on
// a sphere pressed into a slab, rolling and sliding along a path in 2 µm / 0.1 mrad steps (an
// integration step's motion), with a full detection only when the motion since the last one reaches
// the margin.
TEST(MeshContact, TemporalCoherenceGivesTheForcesOfFullDetectionOnAMovingContact) {
  const double R = 0.02;
  auto sphere = std::make_shared<const TriMesh>(Icosphere(4, R));
  const int steps = 600;
  const CoherenceRun r = AlongAPath(
      sphere,
      [&](int k, Vec3& p, Quat& q) {
        const double s = k * 2e-6;  // [m] along x, pressing from 0.2 to 0.8 mm and back
        p = Vec3(s, 0.3 * s, R - 0.2e-3 - 0.6e-3 * std::sin(kPi * k / steps));
        q = Quat(Eigen::AngleAxisd(1e-4 * k, Vec3(0.3, 1, 0.1).normalized()));
      },
      steps);
  EXPECT_NEAR(r.margin, 0.02 * std::sqrt(3.0) * R, 1e-4 * R);  // 1 % of the box diagonal
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(r.elements_coherent[k], r.elements_full[k]) << "pose " << k;
    ASSERT_GT(r.elements_full[k], 10) << "pose " << k;
    EXPECT_TRUE(r.coherent[k] == r.full[k]) << "pose " << k << ": " << r.coherent[k].transpose()
                                            << " against " << r.full[k].transpose();
  }
  // 1.2 mm of travel in all and 0.06 rad, against a margin of 0.69 mm: a few detections
  EXPECT_LT(r.detections, 40);
  EXPECT_GE(r.detections, 2);
  Measured("full detections of 600 coherent evaluations", static_cast<double>(r.detections));
}

// With a region the lists keep what the box leaves out: a box in the sphere's frame that cuts
// the contact patch (x < 1 mm, while the slab slides 1.2 mm under the sphere and the sphere
// rolls), so that slab vertices inside the sphere, deeper than the margin, enter the box at
// every few poses: the elements and forces of full detection, pose by pose.
// With a fade (1 mm) the lists keep the vertices beyond it, and the weighted elements are full
// detection's too.
TEST(MeshContact, TemporalCoherenceWithARegionCountsWhatFullDetectionCounts) {
  for (const double fade : {0.0, 1e-3}) {
    SCOPED_TRACE("fade " + std::to_string(fade));
    const double R = 0.02;
    auto sphere = std::make_shared<const TriMesh>(Icosphere(4, R));
    const int steps = 600;
    ContactLaw::Region box;
    box.active = true;
    box.lo_A = Vec3(-1, -1, -1);
    box.hi_A = Vec3(1e-3, 1, 1);
    box.fade = fade;
    const CoherenceRun r = AlongAPath(
        sphere,
        [&](int k, Vec3& p, Quat& q) {
          const double s = k * 2e-6;
          // pressed from 0.2 to 6 mm: the middle of the patch deeper than the margin and than
          // the trees' leaf boxes reach (what NearFaces lists)
          p = Vec3(s, 0.3 * s, R - 0.2e-3 - 5.8e-3 * std::sin(kPi * k / steps));
          q = Quat(Eigen::AngleAxisd(1e-4 * k, Vec3(0.3, 1, 0.1).normalized()));
        },
        steps, box);
    int changed = 0;  // poses at which the box holds another count of elements than before
    for (int k = 0; k < steps; ++k) {
      ASSERT_EQ(r.elements_coherent[k], r.elements_full[k]) << "pose " << k;
      ASSERT_GT(r.elements_full[k], 5) << "pose " << k;
      EXPECT_TRUE(r.coherent[k] == r.full[k]) << "pose " << k << ": " << r.coherent[k].transpose()
                                              << " against " << r.full[k].transpose();
      changed += k > 0 && r.elements_full[k] != r.elements_full[k - 1];
    }
    EXPECT_GT(changed, 20);       // the box's edge sweeps through the patch
    EXPECT_LT(r.detections, 60);  // coherence still works: 7 mm of travel, a 0.69 mm margin
    Measured(fade > 0 ? "full detections of 600 coherent evaluations with a faded region"
                      : "full detections of 600 coherent evaluations with a region",
             static_cast<double>(r.detections));
  }
}

// A region's fade (ContactLaw::Region): w = 0 outside the box, on its faces and its corners,
// S(e/fade) = s²(3 − 2s) at the distance e inside from the nearest face, 1 deeper; without a
// fade the box's indicator. Hand values.
TEST(MeshContact, ARegionsFadeWeightsByTheDistanceFromTheBoxsFaces) {
  ContactLaw::Region box;
  box.active = true;
  box.lo_A = Vec3(0, 0, 0);
  box.hi_A = Vec3(2e-3, 4e-3, 6e-3);
  box.fade = 0.5e-3;
  EXPECT_EQ(box.Weight(Vec3(1e-3, 2e-3, 3e-3)), 1.0);
  EXPECT_EQ(box.Weight(Vec3(0.5e-3, 2e-3, 3e-3)), 1.0);                 // a fade deep
  EXPECT_NEAR(box.Weight(Vec3(1.9e-3, 2e-3, 3e-3)), 0.104, 1e-12);      // 0.1 mm inside a face
  EXPECT_NEAR(box.Weight(Vec3(1e-3, 0.3e-3, 3e-3)), 0.648, 1e-12);      // the other side
  EXPECT_NEAR(box.Weight(Vec3(1.8e-3, 0.1e-3, 5.9e-3)), 0.104, 1e-12);  // the nearest face
  EXPECT_NEAR(box.Weight(Vec3(1.75e-3, 2e-3, 3e-3)), 0.5, 1e-12);       // half way
  EXPECT_EQ(box.Weight(Vec3(2e-3, 2e-3, 3e-3)), 0.0);                   // on a face
  EXPECT_EQ(box.Weight(Vec3(2.1e-3, 2e-3, 3e-3)), 0.0);
  box.fade = 0;
  EXPECT_EQ(box.Weight(Vec3(2e-3, 2e-3, 3e-3)), 1.0);  // a hard box holds its faces
  EXPECT_EQ(box.Weight(Vec3(2.0001e-3, 2e-3, 3e-3)), 0.0);
}

namespace {
// The force on a sphere (R = 20 mm, level 4) pressed 1 mm into a slab (0.5 mm grid), its
// region a half-space x ≤ edge of the sphere's frame (the other faces 1 m away), fade f.
// The surfaces and their trees are built once and shared by every pair made here.
struct HalfSpaceRegion {
  std::shared_ptr<const TriMesh> sphere = std::make_shared<const TriMesh>(Icosphere(4, 0.02)),
                                 slab =
                                     std::make_shared<const TriMesh>(GridPlate(121, 0.5e-3, 0.01));
  std::shared_ptr<const ContactSurface> sa = std::make_shared<const ContactSurface>(sphere),
                                        sb = std::make_shared<const ContactSurface>(slab);
  // The pair with the edge at `edge` [m] and fade f [m] (or no region).
  Model Pair(double edge, double f, bool region = true) const {
    ContactLaw law;
    law.kind = ContactLaw::Kind::kElasticFoundation;
    law.youngs_modulus = 1e7;
    law.thickness = 2e-3;
    law.coherence_margin = 0;
    law.region.active = region;
    law.region.lo_A = Vec3(-1, -1, -1);
    law.region.hi_A = Vec3(edge, 1, 1);
    law.region.fade = f;
    Model m;
    m.bodies.push_back(MeshBody("sphere", BodyKind::kFree, sphere, Vec3(0, 0, 0.02 - 1e-3)));
    m.bodies.push_back(MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero()));
    m.elements.push_back(std::make_unique<MeshContact>("c", m, 0, 1, law, sa, sb));
    m.Finalize();
    return m;
  }
  // The force on the sphere with its centre at x_s along x [m].
  static Vec3 Force(const Model& m, Data& d, double x_s) {
    InitializeState(m, d);
    FreeBodyState<Eigen::VectorXd>(d.x, m.bodies[0]).p_WBcm().x() = x_s;
    Evaluate(m, d, 0.0, d.x, d.xdot);
    return d.wrench[0].f_W[kContact];
  }
  Vec3 Force(double edge, double f, bool region = true) const {
    const Model m = Pair(edge, f, region);
    Data d(m);
    return Force(m, d, 0);
  }
};
}  // namespace

// A faded edge is a mean of hard edges: for a half-space x ≤ x₀ each element's weight
//   S(min(1, (x₀ − x)/f)) = ∫_{x₀−f}^{x₀} H(s − x) S'((x₀ − s)/f) ds/f,
// so the faded force is the mean of the forces with a hard edge at s over [x₀ − f, x₀], weighted
// by S' — here by the midpoint rule over 400 edges (each element's weight then within
// max S'/800 = 1/533 of its integral's). The fade reaches from 2 mm off the 6.3 mm patch's
// centre to 1 mm past it. A box holding the whole patch deeper than its fade gives the force
// without a region bit for bit.
TEST(MeshContact, AFadedRegionEdgeIsTheMeanOfHardEdgesAcrossTheFade) {
  const HalfSpaceRegion pair;
  const double x0 = 1e-3, f = 3e-3;
  const int n = 400;
  const Vec3 faded = pair.Force(x0, f);
  Vec3 mean = Vec3::Zero();
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;  // (x₀ − s)/f
    mean += pair.Force(x0 - u * f, 0) * 6 * u * (1 - u) / n;
  }
  const Vec3 lo = pair.Force(x0 - f, 0), hi = pair.Force(x0, 0);
  ASSERT_GT(hi.z(), 1.5 * lo.z());  // the fade holds a good part of the patch
  EXPECT_GT(faded.z(), lo.z());
  EXPECT_LT(faded.z(), hi.z());
  EXPECT_LT((faded - mean).norm(), 1.9e-3 * faded.norm())
      << faded.transpose() << " against " << mean.transpose();
  Measured("faded edge against the S'-weighted mean of 400 hard edges (relative)",
           (faded - mean).norm() / faded.norm());
  const Vec3 none = pair.Force(0, 0, false);
  EXPECT_TRUE(pair.Force(0.1, 3e-3) == none);
  EXPECT_TRUE(pair.Force(0.1, 0) == none);
}

// Sliding the sphere 2 mm along x across the edge in 4 µm steps. With a hard edge the force
// jumps as the slab's grid columns (0.5 mm apart, aligned with the edge) cross it: 4 jumps in the
// slide, each a column's whole force. With a 1 mm fade no step changes it by more than the
// weights' slope gives, max S' F_fade |Δx| / f = 1.5 F_fade |Δx| / f (F_fade: the force of the
// elements in the fade, the hard force with the edge at 0 less the one at −f), plus what the same
// step changes without a region (the depths under the moving sphere).
TEST(MeshContact, AFadedRegionEdgeChangesTheForceContinuously) {
  const HalfSpaceRegion pair;
  const int n = 500;
  const double dx = 2e-3 / n, f = 1e-3;
  const Model hard = pair.Pair(0, 0), faded = pair.Pair(0, f), none = pair.Pair(0, 0, false),
              edge_inside = pair.Pair(-f, 0);
  Data dh(hard), df(faded), dn(none), de(edge_inside);
  double jump_hard = 0, jump_faded = 0, jump_none = 0, in_fade = 0;
  int jumps = 0;
  // set at k = 0 (zero here only for the compiler: -Wmaybe-uninitialized)
  Vec3 prev_hard = Vec3::Zero(), prev_faded = Vec3::Zero(), prev_none = Vec3::Zero();
  for (int k = 0; k <= n; ++k) {
    const double x = -1e-3 + dx * k;  // the sphere's centre; the edge fixed in it at 0
    const Vec3 fh = HalfSpaceRegion::Force(hard, dh, x), ff = HalfSpaceRegion::Force(faded, df, x),
               fn = HalfSpaceRegion::Force(none, dn, x);
    in_fade = std::max(in_fade, (fh - HalfSpaceRegion::Force(edge_inside, de, x)).norm());
    if (k > 0) {
      const double jh = (fh - prev_hard).norm();
      jump_hard = std::max(jump_hard, jh);
      jumps += jh > 10;  // [N]
      jump_faded = std::max(jump_faded, (ff - prev_faded).norm());
      jump_none = std::max(jump_none, (fn - prev_none).norm());
    }
    prev_hard = fh, prev_faded = ff, prev_none = fn;
  }
  EXPECT_EQ(jumps, 4);
  EXPECT_LT(jump_faded, jump_hard / 10);
  EXPECT_LE(jump_faded, 1.5 * in_fade * dx / f + jump_none);
  Measured("largest change of the force in a 4 um step, hard edge [N]", jump_hard);
  Measured("largest change of the force in a 4 um step, 1 mm fade [N]", jump_faded);
  Measured("largest change of the force in a 4 um step, no region [N]", jump_none);
  Measured("the fade's bound 1.5 F_fade dx/f + the change without a region [N]",
           1.5 * in_fade * dx / f + jump_none);
}

// A contact that appears elsewhere is not missed: a body of two balls, one resting in the
// slab, the other 0.2 mm above it (within the margin) and then 3 mm above (beyond it) in a
// second body, both lowered until the second touches: the elements and forces follow full
// detection at every pose, the second ball's contact included from its first element.
TEST(MeshContact, TemporalCoherenceCatchesAContactThatAppearsElsewhere) {
  const double R = 0.01;
  for (const double gap : {0.2e-3, 3e-3}) {
    TriMesh two = Icosphere(3, R), other = Icosphere(3, R);
    const int n0 = static_cast<int>(two.vertices.size());
    for (Vec3& v : other.vertices) v += Vec3(0.025, 0, gap);
    two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
    for (auto f : other.faces) two.faces.push_back({f[0] + n0, f[1] + n0, f[2] + n0});
    auto mesh = std::make_shared<const TriMesh>(two);
    const int steps = 400;
    const double drop = gap + 0.6e-3;  // lowered by this over the path [m]
    const CoherenceRun r = AlongAPath(
        mesh,
        [&](int k, Vec3& p, Quat& q) {
          p = Vec3(0, 0, R - 0.3e-3 - drop * k / steps);
          q = Quat::Identity();
        },
        steps);
    bool second = false;  // the second ball (x = 25 mm) in contact: the centre of pressure moves
    for (int k = 0; k < steps; ++k) {
      ASSERT_EQ(r.elements_coherent[k], r.elements_full[k]) << "gap " << gap << ", pose " << k;
      EXPECT_TRUE(r.coherent[k] == r.full[k])
          << "gap " << gap << ", pose " << k << " diff " << (r.coherent[k] - r.full[k]).transpose()
          << " f " << r.full[k].transpose();
      second |= r.cop_x[k] > 1e-3;
    }
    EXPECT_TRUE(second) << "the second ball never touched (gap " << gap << ")";
    EXPECT_LT(r.detections, steps / 4) << gap;
  }
}

namespace {
// An L-shaped prism, 20 × 20 × 20 mm about the origin less the quadrant x > 0, y > 0: a
// closed, outward mesh of 12 vertices whose reentrant (concave) edge runs along z.
TriMesh LPrism() {
  const double s = 0.01;                                                         // [m]
  const double xy[6][2] = {{-s, -s}, {s, -s}, {s, 0}, {0, 0}, {0, s}, {-s, s}};  // CCW from +z
  TriMesh m;
  for (const double z : {-s, s})
    for (const auto& p : xy) m.vertices.push_back(Vec3(p[0], p[1], z));
  const int top = 6;
  for (const auto& [i, j] : std::vector<std::pair<int, int>>{{4, 5}, {5, 0}, {0, 1}, {1, 2}}) {
    m.faces.push_back({top + 3, top + i, top + j});  // fans from the reflex vertex 3
    m.faces.push_back({3, j, i});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.faces.push_back({i, j, top + j});
    m.faces.push_back({i, top + j, top + i});
  }
  return m;
}
}  // namespace

// The contact's force and torque are the negative gradient of its elastic energy
// V = Σ w a U(δ) (a second method: central differences of V over the body's pose), also where
// the elements' closest points lie on an edge: a ball pressed into the reentrant edge of an
// L-shaped block, its vertices inside the block's corner quadrant nearest to the edge itself.
// There the direction to the closest point, the distance's gradient, differs from the edge's
// pseudonormal (the mean of its faces' normals) by up to 45°; with the pseudonormal as the
// force's direction (before session 28) a vertex passing from a face's region into the edge's
// turned its force at once, and the Newton solves of the anatomical neck stalled at 0.06 N.
TEST(MeshContact, TheForceIsTheEnergysGradientAtAConcaveEdge) {
  ContactLaw law = Foundation(1e7, 5e-3);
  law.coherence_margin = 0;
  const Vec3 centre(0.8e-3, 0.8e-3, 0.1e-3);  // [m] the ball's, in the empty quadrant
  Model m = ContactPair(
      MeshBody("ball", BodyKind::kFree, std::make_shared<const TriMesh>(Icosphere(4, 2e-3)),
               centre),
      MeshBody("block", BodyKind::kFixed, std::make_shared<const TriMesh>(LPrism()), Vec3::Zero()),
      law);
  m.Finalize();
  Data d(m);
  // the energy and the wrench with the ball moved by dp [m] and turned by dtheta [rad]
  auto at = [&](const Vec3& dp, const Vec3& dtheta, Vec3* f = nullptr, Vec3* t = nullptr) {
    InitializeState(m, d);
    FreeBodyState<Eigen::VectorXd> state(d.x, m.bodies[0]);
    state.p_WBcm() = centre + dp;
    const Quat q = QuatFromRotationVector(dtheta);
    state.q_coeffs() << q.w(), q.x(), q.y(), q.z();
    Evaluate(m, d, 0.0, d.x, d.xdot);
    if (f) *f = d.wrench[0].f_W[kContact];
    if (t) *t = d.wrench[0].t_W[kContact];
    return d.element_energy[0].potential;
  };
  Vec3 F, T;
  at(Vec3::Zero(), Vec3::Zero(), &F, &T);
  const double elements = d.element_out[14];
  const double h = 1e-8, a = 1e-6;  // [m], [rad]
  Vec3 F_fd, T_fd;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = Vec3::Unit(k);
    F_fd[k] = -(at(h * e, Vec3::Zero()) - at(-h * e, Vec3::Zero())) / (2 * h);
    T_fd[k] = -(at(Vec3::Zero(), a * e) - at(Vec3::Zero(), -a * e)) / (2 * a);
  }
  EXPECT_GT(elements, 100);
  EXPECT_GT(F.norm(), 1.0);  // [N]
  // central differences of V are O(h²) from its gradient; 1e-6 of the force bounds that and the
  // round-off of V's differences (V ~ 1e-3 J, h = 1e-8 m)
  EXPECT_LT((F - F_fd).norm(), 1e-6 * F.norm()) << F.transpose() << " / " << F_fd.transpose();
  EXPECT_LT((T - T_fd).norm(), 1e-6 * F.norm() * 2e-3)
      << T.transpose() << " / " << T_fd.transpose();
  Measured("elements", elements);
  Measured("force [N]", F.norm());
  Measured("|F + dV/dx| / |F|", (F - F_fd).norm() / F.norm());
  Measured("|T + dV/dtheta| / (|F| R)", (T - T_fd).norm() / (F.norm() * 2e-3));
}
