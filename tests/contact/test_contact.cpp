// Mesh contact (work in progress toward issue 5): signed distances against analytic shapes;
// a sphere pressed into a flat layer against the closed-form elastic-foundation force
// (k × overlap volume) and Hertz (K δ^{3/2}); the result independent of the order of the pair.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "contact/mesh_contact.hpp"
#include "contact/mesh_query.hpp"
#include "geometry/synthetic.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/core/simulator.hpp"
#include "test_util.hpp"

using namespace mjm;
using namespace mjm::contact;
using mjm::geometry::Icosphere;

namespace {

// Closed slab: an n×n grid of spacing s on top (z = 0) and bottom (z = −t), sides joined.
TriMesh Slab(int n, double s, double thick) {
  TriMesh m;
  const double o = -0.5 * (n - 1) * s;
  for (double z : {0.0, -thick})
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) m.vertices.push_back(Vec3(o + i * s, o + j * s, z));
  auto id = [&](int layer, int i, int j) { return layer * n * n + j * n + i; };
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      m.faces.push_back({id(0, i, j), id(0, i + 1, j), id(0, i + 1, j + 1)});
      m.faces.push_back({id(0, i, j), id(0, i + 1, j + 1), id(0, i, j + 1)});
      m.faces.push_back({id(1, i, j), id(1, i + 1, j + 1), id(1, i + 1, j)});
      m.faces.push_back({id(1, i, j), id(1, i, j + 1), id(1, i + 1, j + 1)});
    }
  // boundary loop, counter-clockwise seen from +z
  std::vector<std::pair<int, int>> loop;
  for (int i = 0; i + 1 < n; ++i) loop.push_back({i, 0});
  for (int j = 0; j + 1 < n; ++j) loop.push_back({n - 1, j});
  for (int i = n - 1; i > 0; --i) loop.push_back({i, n - 1});
  for (int j = n - 1; j > 0; --j) loop.push_back({0, j});
  for (size_t k = 0; k < loop.size(); ++k) {
    const auto [i0, j0] = loop[k];
    const auto [i1, j1] = loop[(k + 1) % loop.size()];
    m.faces.push_back({id(0, i1, j1), id(0, i0, j0), id(1, i0, j0)});
    m.faces.push_back({id(0, i1, j1), id(1, i0, j0), id(1, i1, j1)});
  }
  return m;
}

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

// Vertical force on the sphere pressed δ into the slab.
double SphereOnSlab(int level, double spacing, double delta, const ContactLaw& law,
                    bool swapped = false, double* other = nullptr) {
  const double R = 0.02;
  auto sphere = std::make_shared<const TriMesh>(Icosphere(level, R));
  const int n = static_cast<int>(std::round(0.03 / spacing)) * 2 + 1;  // grid through the origin
  auto slab = std::make_shared<const TriMesh>(Slab(n, spacing, 0.01));
  Model m;
  Body s = MeshBody("sphere", BodyKind::kFree, sphere, Vec3(0, 0, R - delta));
  Body p = MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero());
  if (swapped) {
    m.bodies.push_back(p);
    m.bodies.push_back(s);
  } else {
    m.bodies.push_back(s);
    m.bodies.push_back(p);
  }
  m.elements.push_back(std::make_unique<MeshContact>("c", m, 0, 1, law));
  m.Finalize();
  Data d(m);
  InitializeState(m, d);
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
  const TriMesh slab = Slab(11, 0.002, 0.01);
  const MeshQuery qs(slab);
  EXPECT_NEAR(qs.Query(Vec3(0.001, 0.002, -0.0003)).signed_distance, -0.0003, 1e-15);
  EXPECT_NEAR(qs.Query(Vec3(0.001, 0.002, 0.004)).signed_distance, 0.004, 1e-15);
  EXPECT_NEAR(qs.Query(Vec3(0.02, 0.0, 0.0)).signed_distance, 0.01, 1e-15);  // beyond the side
  EXPECT_LT(qs.Query(Vec3(0.0099, 0.0099, -0.0001)).signed_distance, 0);  // near an inside corner
}

TEST(MeshContact, SphereOnElasticFoundationMatchesTheOverlapVolume) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 10e6;
  law.poisson = 0.45;
  law.thickness = 2e-3;
  const double K =
      law.youngs_modulus * (1 - law.poisson) / ((1 + law.poisson) * (1 - 2 * law.poisson));
  const double R = 0.02;
  double prev = 1;
  for (int level : {4, 5}) {
    const double spacing = level == 4 ? 1e-3 : 0.5e-3;
    for (double delta : {0.3e-3, 0.6e-3}) {
      // linear elastic foundation on a flat layer: F = (K/h) ∫ δ dA = (K/h) V_cap
      const double exact = K / law.thickness * kPi * delta * delta * (R - delta / 3);
      const double F = SphereOnSlab(level, spacing, delta, law);
      const double err = std::abs(F - exact) / exact;
      if (level == 5) {
        EXPECT_LT(err, 0.03) << "delta " << delta << " F " << F << " exact " << exact;
      }
      if (delta == 0.6e-3) {
        EXPECT_LT(err, prev + 1e-12) << "refinement must not make it worse";
        prev = err;
      }
    }
  }
}

TEST(MeshContact, HertzSphereOnPlaneWithinTwoPercent) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kHuntCrossley;
  const double R = 0.02, Estar = 5e6;
  law.stiffness = 4.0 / 3 * Estar * std::sqrt(R);  // Hertz: F = (4/3) E* √R δ^{3/2}
  for (double delta : {0.2e-3, 0.5e-3, 1e-3}) {
    double pen;
    const double F = SphereOnSlab(5, 0.5e-3, delta, law, false, &pen);
    const double exact = law.stiffness * std::pow(delta, 1.5);
    EXPECT_NEAR(F, exact, 0.02 * exact) << delta;
    EXPECT_NEAR(pen, delta,
                0.01 * delta);  // the slab vertex under the centre sees the full approach
  }
}

TEST(MeshContact, SwappingTheBodiesGivesTheSameForce) {
  ContactLaw law;
  law.kind = ContactLaw::Kind::kElasticFoundationNonlinear;
  law.youngs_modulus = 10e6;
  law.thickness = 2e-3;
  const double f1 = SphereOnSlab(4, 1e-3, 0.5e-3, law, false);
  const double f2 = SphereOnSlab(4, 1e-3, 0.5e-3, law, true);
  EXPECT_NEAR(f1, f2, 1e-9 * std::abs(f1));  // both directions, each weighted ½
  EXPECT_GT(f1, 0);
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
  auto slab = std::make_shared<const TriMesh>(Slab(31, 2e-3, 0.01));
  Model m;
  Body ball = MeshBody("ball", BodyKind::kFree, sphere, Vec3(0, 0, R + 0.2e-3));
  ball.mass = 0.3;
  ball.I_Bcm_B = Mat3::Identity() * 0.4 * 0.3 * R * R;
  ball.I_Bcm_B_inv = ball.I_Bcm_B.inverse();
  ball.I_min = 0.4 * 0.3 * R * R;
  m.bodies.push_back(ball);
  m.bodies.push_back(MeshBody("slab", BodyKind::kFixed, slab, Vec3::Zero()));
  m.elements.push_back(std::make_unique<MeshContact>("c", m, 0, 1, law));
  m.gravity = Vec3(0, 0, -kStandardGravity);
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.rtol = 1e-7;
  m.settings.atol = 1e-10;
  m.settings.dt_max = 1e-3;
  m.settings.t_end = 0.6;
  m.settings.output_dt = 5e-3;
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
