// Bone surfaces: mass properties of analytic meshes against closed forms (and converging under
// refinement), seed 001 Appendix A scaling against the properties of the scaled mesh,
// topology errors, reconstruction of noisy clouds with outliers against the known shapes,
// mesh I/O round trips and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "geometry/mass_properties.hpp"
#include "geometry/surface.hpp"
#include "geometry/synthetic.hpp"

using namespace mjm;
using namespace mjm::geometry;
namespace fs = std::filesystem;

namespace {

TriMesh Box(const Vec3& s) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(Vec3((i & 1 ? 0.5 : -0.5) * s.x(), (i & 2 ? 0.5 : -0.5) * s.y(),
                              (i & 4 ? 0.5 : -0.5) * s.z()));
  // outward faces (counter-clockwise seen from outside)
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Regular n-gon prism of circumradius R, height h, axis z.
TriMesh Prism(int n, double R, double h) {
  TriMesh m;
  for (int k = 0; k < n; ++k)
    for (double z : {-h / 2, h / 2})
      m.vertices.push_back(Vec3(R * std::cos(2 * kPi * k / n), R * std::sin(2 * kPi * k / n), z));
  const int cb = static_cast<int>(m.vertices.size());
  m.vertices.push_back(Vec3(0, 0, -h / 2));
  m.vertices.push_back(Vec3(0, 0, h / 2));
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % n);
    m.faces.push_back({a, b, a + 1});
    m.faces.push_back({b, b + 1, a + 1});
    m.faces.push_back({cb, b, a});
    m.faces.push_back({cb + 1, a + 1, b + 1});
  }
  return m;
}

TriMesh Transformed(TriMesh m, const Mat3& R, const Vec3& t) {
  for (Vec3& v : m.vertices) v = R * v + t;
  return m;
}

}  // namespace

TEST(MassProperties, BoxIsExact) {
  const Vec3 s(0.1, 0.06, 0.02);
  const double rho = 1140;
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  const MassProperties p = ComputeMassProperties(Transformed(Box(s), R, Vec3(0.3, -0.1, 0.2)), rho);
  const double m = rho * s.prod();
  EXPECT_NEAR(p.volume, s.prod(), 1e-15);
  EXPECT_NEAR(p.mass, m, 1e-12);
  EXPECT_LT((p.com - Vec3(0.3, -0.1, 0.2)).norm(), 1e-14);
  const Mat3 I_body = (m / 12 *
                       Vec3(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                            s.x() * s.x() + s.y() * s.y()))
                          .asDiagonal();
  EXPECT_LT((p.inertia - R * I_body * R.transpose()).norm(), 1e-14);
}

TEST(MassProperties, PrismAndIcosphereConvergeToCylinderAndSphere) {
  const double R = 0.02, h = 0.1, rho = 1000;
  double prev = 1e9;
  for (int n : {8, 32, 128, 512}) {
    const MassProperties p = ComputeMassProperties(Prism(n, R, h), rho);
    // exact for the prism: area n/2 R² sin(2π/n)
    EXPECT_NEAR(p.volume, n / 2.0 * R * R * std::sin(2 * kPi / n) * h, 1e-15);
    const double err = std::abs(p.volume - kPi * R * R * h) / (kPi * R * R * h);
    EXPECT_LT(err, prev);
    prev = err;
    const double m = rho * kPi * R * R * h;
    if (n == 512) {
      EXPECT_NEAR(p.inertia(2, 2), m * R * R / 2, 1e-4 * m * R * R / 2);
      EXPECT_NEAR(p.inertia(0, 0), m * (3 * R * R + h * h) / 12,
                  1e-4 * m * (3 * R * R + h * h) / 12);
    }
  }
  prev = 1e9;
  for (int l = 1; l <= 5; ++l) {
    const MassProperties p = ComputeMassProperties(Icosphere(l, R), rho);
    const double V = 4.0 / 3 * kPi * R * R * R;
    const double err = std::abs(p.volume - V) / V;
    EXPECT_LT(err, prev) << "level " << l;
    prev = err;
    if (l == 5) {
      EXPECT_LT(err, 1e-3);
      EXPECT_NEAR(p.principal.x(), 0.4 * rho * V * R * R, 2e-3 * 0.4 * rho * V * R * R);
    }
  }
}

TEST(MassProperties, Seed001ScalingMatchesTheScaledMesh) {
  // an irregular, rotated body so that products of inertia are non-zero
  TriMesh m = Icosphere(3, 1.0);
  for (Vec3& v : m.vertices) v = Vec3(0.03 * v.x(), 0.012 * v.y(), 0.13 * v.z());
  m = Transformed(m, Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()).toRotationMatrix(),
                  Vec3(0.01, 0.02, 0.05));
  const MassProperties p = ComputeMassProperties(m, 1100);
  ASSERT_GT(std::abs(p.inertia(0, 1)), 1e-3 * p.inertia.norm());
  const Vec3 e(1.1, 0.9, 1.25);  // a second subject: wider, thinner, longer
  const MassProperties direct = ComputeMassProperties(ScaledMesh(m, e), 1100);
  const MassProperties scaled = ScaleMassProperties(p, e);
  EXPECT_NEAR(scaled.mass, direct.mass, 1e-12 * direct.mass);
  EXPECT_LT((scaled.com - direct.com).norm(), 1e-12);
  EXPECT_LT((scaled.inertia - direct.inertia).norm(), 1e-10 * direct.inertia.norm())
      << scaled.inertia << "\n"
      << direct.inertia;
}

TEST(MassProperties, OpenInconsistentAndInwardMeshes) {
  TriMesh open = Box(Vec3(1, 1, 1));
  open.faces.pop_back();
  try {
    ComputeMassProperties(open, 1000);
    FAIL() << "open mesh accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "the mesh is open (3 boundary edges): mass properties need a closed surface; fill "
              "the holes "
              "(mjm mesh remesh) or reconstruct it from points (mjm mesh reconstruct)");
  }
  TriMesh bad = Box(Vec3(1, 1, 1));
  std::swap(bad.faces[0][1], bad.faces[0][2]);
  EXPECT_THROW(ComputeMassProperties(bad, 1000), std::invalid_argument);
  TriMesh inward = Box(Vec3(1, 2, 3));
  for (auto& f : inward.faces) std::swap(f[1], f[2]);
  const MassProperties p = ComputeMassProperties(inward, 1000);
  EXPECT_TRUE(p.reoriented);
  EXPECT_NEAR(p.volume, 6.0, 1e-12);
  const Topology t = CheckTopology(open);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.boundary_edges, 3);
}

namespace {

struct ShapeCase {
  std::string spec;
  double volume;  // analytic [m³]
  Vec3 half;      // half-extents of the shape
};

}  // namespace

class Reconstruction : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(Reconstruction, NoisyCloudWithOutliersGivesTheShape) {
  const ShapeCase c = GetParam();
  NoiseSpec noise;
  noise.sigma = 0.002 * c.half.maxCoeff();  // 0.2 % of the size
  noise.outlier_fraction = 0.01;
  noise.seed = 7;
  const PointCloud cloud = SyntheticCloud(c.spec, 12000, noise);
  ReconstructReport rep;
  const TriMesh m = Reconstruct(cloud, ReconstructOptions{}, &rep);
  const Topology t = CheckTopology(m);
  EXPECT_TRUE(t.closed()) << c.spec;
  EXPECT_TRUE(t.oriented()) << c.spec;
  EXPECT_EQ(t.components, 1);
  const MassProperties p = ComputeMassProperties(m, 1000);
  EXPECT_FALSE(p.reoriented) << "outward";
  EXPECT_NEAR(p.volume, c.volume, 0.01 * c.volume) << c.spec << " via " << rep.method;
  // clean surface samples lie within a small fraction of the size of the surface
  const PointCloud truth = SyntheticCloud(c.spec, 3000, NoiseSpec{0, 0, 99});
  const QualityReport q = CheckQuality(m, &truth.points);
  EXPECT_EQ(q.self_intersections, 0);
  EXPECT_LT(q.to_points.mean, 0.003 * 2 * c.half.maxCoeff()) << c.spec;
  EXPECT_LT(q.to_points.max, 0.02 * 2 * c.half.maxCoeff()) << c.spec;
  EXPECT_GT(q.min_angle_deg, 15.0);  // isotropic remeshing gives well-shaped triangles
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, Reconstruction,
    ::testing::Values(ShapeCase{"sphere:0.02", 4.0 / 3 * kPi * 8e-6, Vec3(0.02, 0.02, 0.02)},
                      ShapeCase{"ellipsoid:0.03,0.02,0.015", 4.0 / 3 * kPi * 0.03 * 0.02 * 0.015,
                                Vec3(0.03, 0.02, 0.015)},
                      ShapeCase{"capsule:0.01,0.06", kPi * 1e-4 * 0.06 + 4.0 / 3 * kPi * 1e-6,
                                Vec3(0.01, 0.01, 0.04)}),
    [](const auto& info) { return info.param.spec.substr(0, info.param.spec.find(':')); });

TEST(Reconstruction, EllipsoidInertiaWithinOnePercent) {
  NoiseSpec noise;
  noise.sigma = 5e-5;
  noise.outlier_fraction = 0.01;
  const TriMesh m =
      Reconstruct(SyntheticCloud("ellipsoid:0.03,0.02,0.015", 12000, noise), ReconstructOptions{});
  const MassProperties p = ComputeMassProperties(m, 1000);
  const double a = 0.03, b = 0.02, c = 0.015, mass = 1000 * 4.0 / 3 * kPi * a * b * c;
  const Vec3 I(mass / 5 * (b * b + c * c), mass / 5 * (a * a + c * c), mass / 5 * (a * a + b * b));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.principal[i], I[i], 0.01 * I[i]) << i;
  EXPECT_LT(p.com.norm(), 1e-3 * a);
}

// Mean length of the edges of the faces whose centroid lies within r of p [m].
double MeanEdgeNear(const TriMesh& m, const Vec3& p, double r) {
  double sum = 0;
  int n = 0;
  for (const auto& f : m.faces) {
    const Vec3 c = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3;
    if ((c - p).norm() > r) continue;
    for (int k = 0; k < 3; ++k) sum += (m.vertices[f[(k + 1) % 3]] - m.vertices[f[k]]).norm();
    n += 3;
  }
  return n ? sum / n : 0;
}

// The adaptive edge against the ellipsoid's closed-form curvatures. On x²/a² + y²/b² + z²/c² = 1
// the largest principal curvature is a/c² at the x tips and c/b² at the z poles, so the edge
// whose chord stays within ε of the arc, L = √(8 ε / κ), is √(a b² / (c³)) ≈ 1.89 times longer
// at the poles (30, 20, 15 mm: 1.2 mm and 2.3 mm for this cloud's ε = 0.04 spacings). The
// remesher sets edges by levels √2 apart and keeps them within 4/5 to 4/3 of a level, so the
// measured edge lies within (4/5)/√2 to 4/3 of L, and a surface of uniform finest edges has
// more faces.
TEST(Reconstruction, TheAdaptiveEdgeFollowsTheCurvature) {
  const double a = 0.03, b = 0.02, c = 0.015;
  NoiseSpec noise;
  noise.sigma = 5e-5;
  const PointCloud cloud = SyntheticCloud("ellipsoid:0.03,0.02,0.015", 12000, noise);
  ReconstructReport rep;
  const TriMesh m = Reconstruct(cloud, ReconstructOptions{}, &rep);
  ASSERT_TRUE(rep.adaptive);
  const double eps = rep.sagitta;
  EXPECT_NEAR(rep.noise, 0.8 * noise.sigma, 0.2 * noise.sigma);  // E|N(0, σ)| = √(2/π) σ
  const double L_tip = std::sqrt(8 * eps / (a / (c * c))),
               L_pole = std::sqrt(8 * eps / (c / (b * b)));
  const double tip = MeanEdgeNear(m, Vec3(a, 0, 0), 2e-3),
               pole = MeanEdgeNear(m, Vec3(0, 0, c), 2e-3);
  EXPECT_GT(tip, std::max(rep.edge, L_tip) * 0.8 / std::sqrt(2.0));
  EXPECT_LT(tip, std::max(rep.edge, L_tip) * 4 / 3);
  EXPECT_GT(pole, L_pole * 0.8 / std::sqrt(2.0));
  EXPECT_LT(pole, L_pole * 4 / 3);
  EXPECT_GT(pole, 1.4 * tip);
  ReconstructOptions uniform;
  uniform.adaptive = false;
  const TriMesh u = Reconstruct(cloud, uniform);
  EXPECT_LT(m.faces.size(), 0.8 * u.faces.size());
  // the coarser faces cost at most ε of mean distance: a flat equilateral triangle whose edges
  // lie ε (sagitta L²κ/8) inside a sphere lies on average 3ρ²κ/8 = L²κ/8 = ε from it (ρ = L/√3
  // its circumradius; mean r² over it ρ²/4). Measured: 0.31 ε more than the uniform surface.
  const PointCloud truth = SyntheticCloud("ellipsoid:0.03,0.02,0.015", 3000, NoiseSpec{0, 0, 99});
  EXPECT_LT(CheckQuality(m, &truth.points).to_points.mean,
            CheckQuality(u, &truth.points).to_points.mean + eps);
  EXPECT_GT(CheckQuality(m).min_angle_deg, 15.0);
  // a `fine` region keeps the finest edge whatever the curvature: the pole at the floor
  ReconstructOptions fine;
  fine.fine = [&](const Vec3& p) { return p.z() > 0.8 * c; };
  const TriMesh f = Reconstruct(cloud, fine);
  EXPECT_LT(MeanEdgeNear(f, Vec3(0, 0, c), 2e-3), rep.edge * 1.15);
  EXPECT_GT(MeanEdgeNear(f, Vec3(0, 0, -c), 2e-3), 1.3 * rep.edge);  // the other still coarse
}

TEST(Reconstruction, BoneLikeShaftWithCondylesAndEveryMethod) {
  NoiseSpec noise;
  noise.sigma = 5e-5;
  noise.outlier_fraction = 0.01;
  const PointCloud cloud = SyntheticCloud("ulna", 20000, noise);
  const PointCloud truth = SyntheticCloud("ulna", 3000, NoiseSpec{0, 0, 5});
  for (auto method : {ReconstructionMethod::kAdvancingFront, ReconstructionMethod::kScaleSpace,
                      ReconstructionMethod::kPoisson}) {
    ReconstructOptions o;
    o.method = method;
    o.edge_length = 1.5e-3;
    const TriMesh m = Reconstruct(cloud, o);
    const Topology t = CheckTopology(m);
    EXPECT_TRUE(t.closed()) << MethodName(method);
    const QualityReport q = CheckQuality(m, &truth.points);
    EXPECT_LT(q.to_points.mean, 0.25e-3) << MethodName(method);  // 0.1 % of the 269 mm length
    EXPECT_LT(q.to_points.p95, 0.6e-3) << MethodName(method);
  }
}

TEST(MeshIo, RoundTripsInEveryFormat) {
  const TriMesh m = Icosphere(2, 0.02);
  const double V = ComputeMassProperties(m, 1).volume;
  const fs::path dir = fs::temp_directory_path() / ("mjm_geom_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* ext : {".stl", ".obj", ".ply", ".off"}) {
    const std::string path = (dir / (std::string("m") + ext)).string();
    WriteMesh(m, path, 1e-3);  // written in mm
    const TriMesh r = ReadMesh(path, 1e-3);
    EXPECT_EQ(r.faces.size(), m.faces.size()) << ext;
    EXPECT_EQ(r.vertices.size(), m.vertices.size()) << ext;
    EXPECT_NEAR(ComputeMassProperties(r, 1).volume, V, 1e-6 * V)
        << ext;  // float precision in the files
  }
}

TEST(MeshIo, BadInputSaysWhatIsWrong) {
  const fs::path dir = fs::temp_directory_path() / ("mjm_geom_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  auto err = [](auto f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string empty = write("empty.xyz", "");
  EXPECT_EQ(err([&] { ReadPointCloud(empty); }), empty + ": the file is empty");
  const std::string nan = write("nan.xyz", "x y z\n1 2 3\n4 nan 6\n");
  EXPECT_EQ(err([&] { ReadPointCloud(nan); }), nan + ":3: NaN or infinite coordinate");
  const std::string two = write("two.xyz", "1 2 3\n4 5\n");
  EXPECT_EQ(err([&] { ReadPointCloud(two); }),
            two + ":2: expected 3 (x y z) or 6 (x y z nx ny nz) numbers");
  const std::string few = write("few.xyz", "1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_EQ(err([&] { Reconstruct(ReadPointCloud(few), ReconstructOptions{}); }),
            few + ": 3 points are too few to reconstruct a surface (need at least 96)");
  const std::string garbage = write("garbage.stl", "this is not a mesh at all\n");
  EXPECT_NE(err([&] { ReadMesh(garbage); }).find(garbage + ": not a readable mesh"),
            std::string::npos);
  EXPECT_EQ(err([&] { ReadPointCloud((dir / "cloud.las").string()); }),
            (dir / "cloud.las").string() + ": no such file");
  const std::string las = write("cloud.las", "x");
  EXPECT_EQ(err([&] { ReadPointCloud(las); }),
            las + ": unknown point-cloud format '.las' (use .xyz, .txt, .csv, .ply, .off or .igs)");
  // OFF is read by mjm itself (assimp aborted the process on a malformed OFF found by fuzzing)
  const std::string tri = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string bad_index = write("bad_index.off", tri + "3 0 1 7\n");
  EXPECT_EQ(err([&] { ReadMesh(bad_index); }),
            bad_index + ":6: face 1 refers to a vertex that does not exist");
  const std::string short_off = write("short.off", "OFF\n3 1 0\n0 0 0\n1 0\n");
  EXPECT_EQ(err([&] { ReadMesh(short_off); }), short_off + ":4: ends before a vertex coordinate");
  const std::string not_off = write("not.off", "OF F\n");
  EXPECT_EQ(err([&] { ReadMesh(not_off); }), not_off + ":1: does not start with OFF");
  EXPECT_EQ(ReadMesh(write("quad.off",
                           "OFF # a comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                           "4 0 1 2 3 255 0 0\n"))
                .faces.size(),
            2u);  // a quad fanned into two triangles, its colour ignored
  EXPECT_EQ(ReadPointCloud(write("cloud.off", tri + "3 0 1 2\n")).points.size(), 3u);
}

TEST(Reconstruction, SimplificationAndDecimationKeepAClosedSurface) {
  NoiseSpec noise;
  noise.sigma = 2e-5;
  const PointCloud cloud = SyntheticCloud("ellipsoid:0.03,0.02,0.015", 15000, noise);
  const double V = 4.0 / 3 * kPi * 0.03 * 0.02 * 0.015;
  ReconstructOptions grid;
  grid.grid_cell = 1e-3;  // 1 mm cells
  grid.max_triangles = 1500;
  ReconstructReport rep;
  const TriMesh a = Reconstruct(cloud, grid, &rep);
  EXPECT_LT(rep.used_points, 15000);
  EXPECT_LE(static_cast<int>(a.faces.size()), 1500);
  EXPECT_TRUE(CheckTopology(a).closed());
  EXPECT_NEAR(ComputeMassProperties(a, 1).volume, V, 0.02 * V);  // 1500 triangles: 2 %
  ReconstructOptions wlop;
  wlop.wlop_percent = 20;
  const TriMesh b =
      Reconstruct(SyntheticCloud("ellipsoid:0.03,0.02,0.015", 6000, noise), wlop, &rep);
  EXPECT_NEAR(rep.used_points, 0.2 * 0.98 * 6000, 2);  // 20 % of what outlier removal kept
  EXPECT_TRUE(CheckTopology(b).closed());
  // 1 200 points, then jet smoothing on them: the surface shrinks on the curved ends by ~3 %
  // (measured 2.9 %), hence a looser bound than for the dense clouds
  EXPECT_NEAR(ComputeMassProperties(b, 1).volume, V, 0.04 * V);
}

TEST(MeshIo, PointCloudsFromPlyAndCsvWithUnits) {
  const fs::path dir = fs::temp_directory_path() / ("mjm_geom_pc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string ply = (dir / "c.ply").string();
  std::ofstream(ply) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                        "y\nproperty float z\n"
                        "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
                        "10 0 0 1 0 0\n0 20 0 0 1 0\n0 0 30 0 0 1\n";
  const PointCloud a = ReadPointCloud(ply, 1e-3);  // mm
  ASSERT_EQ(a.points.size(), 3u);
  EXPECT_NEAR((a.points[2] - Vec3(0, 0, 0.03)).norm(), 0, 1e-9);
  ASSERT_EQ(a.normals.size(), 3u);
  EXPECT_NEAR(a.normals[1].y(), 1.0, 1e-6);
  const std::string csv = (dir / "c.csv").string();
  std::ofstream(csv) << "x,y,z\n# a comment\n1,2,3\n4,5,6\n";
  const PointCloud b = ReadPointCloud(csv, 1e-3);
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_NEAR(b.points[1].z(), 0.006, 1e-15);
  EXPECT_TRUE(b.normals.empty());
}
