// The simulated digitiser and the IGES point-cloud files (issue 22, part 1): each against a
// closed form (a sphere's radius, a cup's areas) or against a file written by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "geometry/digitise.hpp"
#include "geometry/iges.hpp"
#include "geometry/mass_properties.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/sampling.hpp"
#include "geometry/synthetic.hpp"
#include "mjm/io/data_path.hpp"

namespace fs = std::filesystem;
using namespace mjm;
using namespace mjm::geometry;

namespace {

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mjm_digitise_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d / name;
}

// An IGES line: body (≤ 72 or ≤ 64 + pointer columns) padded, section letter, sequence.
std::string Line(const std::string& body, char section, int seq) {
  std::string l = body;
  l.resize(72, ' ');
  char tail[16];
  std::snprintf(tail, sizeof tail, "%c%7d", section, seq);
  return l + tail + "\n";
}

// A parameter-data line: 64 columns of data, the entry's D line in 66–72.
std::string PLine(const std::string& data, int de, int seq) {
  std::string l = data;
  l.resize(64, ' ');
  char ptr[16];
  std::snprintf(ptr, sizeof ptr, " %7d", de);
  return Line(l + ptr, 'P', seq);
}

std::string DEntry(int type, int p, int transform, int count, int seq) {
  char l1[80], l2[80];
  std::snprintf(l1, sizeof l1, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", type, p, 0, 0, 0, 0, transform, 0,
                "00000000");
  std::snprintf(l2, sizeof l2, "%8d%8d%8d%8d%8d", type, 0, 0, count, 0);
  return Line(l1, 'D', seq) + Line(l2, 'D', seq + 1);
}

// By hand: two points in cm (unit flag 3, named) at model scale 2 (real = model / 2), the
// second moved by a transformation matrix (a quarter turn about z and a shift), one line entity
// (110) to skip, D exponents.
std::string HandWrittenIges() {
  std::string f = Line("written by hand for mjm's tests", 'S', 1);
  f += Line("1H,,1H;,4Htest,8Hhand.igs,4Htest,4Htest,32,38,6,308,15,4Htest,2.,3,2HCM,", 'G', 1);
  f += Line("1,1.,15H20261218.000000,1.E-06,100.,,,11,0;", 'G', 2);
  f += DEntry(116, 1, 0, 1, 1);  // D1: point
  f += DEntry(124, 2, 0, 2, 3);  // D3: transformation matrix
  f += DEntry(116, 4, 3, 1, 5);  // D5: point, transformed by D3
  f += DEntry(110, 5, 0, 1, 7);  // D7: a line, skipped
  f += PLine("116,2.,4.D0,-6.0E0,0;", 1, 1);
  f += PLine("124,0.,-1.,0.,10.,1.,0.,0.,20.,", 3, 2);
  f += PLine("0.,0.,1.,30.;", 3, 3);
  f += PLine("116,2.,0.,0.,0;", 5, 4);
  f += PLine("110,0.,0.,0.,1.,1.,1.;", 7, 5);
  f += Line("S      1G      2D      8P      5", 'T', 1);
  return f;
}

std::string ReadError(const fs::path& p) {
  try {
    ReadIgesPoints(p.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Iges, AHandWrittenFileGivesItsPointsInMetres) {
  const fs::path p = Scratch("hand.igs");
  std::ofstream(p) << HandWrittenIges();
  const IgesPoints r = ReadIgesPoints(p.string());
  EXPECT_EQ(r.unit_name, "CM");
  EXPECT_DOUBLE_EQ(r.metres_per_unit, 0.01);
  ASSERT_EQ(r.points.size(), 2u);
  // (2, 4, −6) model cm / scale 2 → (1, 2, −3) cm
  EXPECT_NEAR((r.points[0] - Vec3(0.01, 0.02, -0.03)).norm(), 0, 1e-17);
  // (2, 0, 0) turned a quarter about z → (0, 2, 0), shifted by (10, 20, 30) → (10, 22, 30) model
  // cm → (5, 11, 15) cm
  EXPECT_NEAR((r.points[1] - Vec3(0.05, 0.11, 0.15)).norm(), 0, 1e-16);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_EQ(r.skipped.at(110), 1);
  // and as a point cloud, with the note the reconstruction prints
  const PointCloud pc = ReadPointCloud(p.string(), 1.0);
  EXPECT_EQ(pc.points.size(), 2u);
  EXPECT_DOUBLE_EQ(pc.file_unit, 0.01);
  EXPECT_EQ(pc.note, "2 IGES points in CM; skipped 1 entity of type 110");
}

TEST(Iges, WrittenPointsReadBackExactly) {
  // coordinates of every magnitude and sign; each is written with 17 digits in mm and read
  // back as the same double in mm, so the file holds the points exactly
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i) {
    const double a = std::sin(1.7 * i) * std::pow(10.0, i % 7 - 4);
    pts.emplace_back(a, -0.3 * a + 1e-3 * i, std::cos(0.3 * i) * 0.25);
  }
  pts.emplace_back(0, 0, 0);
  const fs::path p = Scratch("round.igs");
  WriteIgesPoints(pts, p.string(), "MM", std::string(150, 'x'));  // a Start section of 3 lines
  std::ifstream in(p);
  int lines = 0;
  for (std::string l; std::getline(in, l); ++lines) ASSERT_EQ(l.size(), 80u) << l;
  const IgesPoints r = ReadIgesPoints(p.string());
  EXPECT_EQ(r.unit_name, "MM");
  ASSERT_EQ(r.points.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.points[i][k], (pts[i][k] / 1e-3) * 1e-3) << i;
  EXPECT_TRUE(r.skipped.empty());
}

TEST(Iges, BadFilesAreOneLineWithTheirLineNumber) {
  const std::string good = HandWrittenIges();
  struct Case {
    std::string name, text, expect;
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  // the file's lines: S 1, G 2–3, D 4–11, P 12–16, T 17
  const std::string s_line = Line("written by hand for mjm's tests", 'S', 1);
  const std::string g2 = Line("1,1.,15H20261218.000000,1.E-06,100.,,,11,0;", 'G', 2);
  std::string moved = good;  // the second G line after the D section: line 11
  moved.erase(moved.find(g2), g2.size());
  moved.insert(moved.find(PLine("116,2.,4.D0,-6.0E0,0;", 1, 1)), g2);
  const std::vector<Case> cases = {
      {"short", replace(s_line, "short line\n"),
       ":1: the line has 10 characters; IGES lines have 80"},
      {"letter", replace(s_line, Line("written by hand for mjm's tests", 'X', 1)),
       ":1: column 73 is 'X'"},
      {"order", moved, ":11: a 'G' line after the 'D' section"},
      {"sequence", replace(g2, Line("1,1.,15H20261218.000000,1.E-06,100.,,,11,0;", 'G', 3)),
       ":3: sequence number '      3', expected 2"},
      {"number", replace(PLine("116,2.,0.,0.,0;", 5, 4), PLine("116,2.,zero,0.,0;", 5, 4)),
       ":15: entity 116: 'zero' is not a number"},
      {"pointer", replace(PLine("0.,0.,1.,30.;", 3, 3), PLine("0.,0.,1.,30.;", 5, 3)),
       ":14: the parameter line points to entry"},
      {"terminate", replace("S      1G      2D      8P      5", "S      1G      2D      8P      6"),
       ":17: the Terminate section counts P lines as 'P      6'; the file has 5"},
      {"cut", good.substr(0, good.rfind("S      1G")), ":16: no Terminate section"},
      {"units", replace("3,2HCM,", "3,2HXX,"),
       ":2: Global section: unit flag 3 names the unit 'XX'"},
      {"string", replace("1H,,1H;,4Htest,8H", "1H,,1H;,44444444H"),
       ":2: Global section: a string's length (44444444H) is too long"},
      {"matrix", replace(DEntry(116, 4, 3, 1, 5), DEntry(116, 4, 1, 1, 5)),
       ":8: the transformation matrix pointer 1 is not a Transformation Matrix entity"},
      {"binary", std::string(72, ' ') + "B      1\n", ":1: binary or compressed IGES"},
      {"empty", "", ": the file is empty"},
  };
  for (const Case& c : cases) {
    const fs::path p = Scratch("bad_" + c.name + ".igs");
    std::ofstream(p) << c.text;
    const std::string e = ReadError(p);
    EXPECT_NE(e.find(p.string() + c.expect), std::string::npos) << c.name << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << c.name << ": " << e;
  }
}

// An icosphere of 20 mm: every point within reach of the stylus (convex), the noise's spread
// against the radius as σ, the outliers off the surface by their range.
TEST(Digitise, ASphereGivesTheNoiseTheOutliersAndEveryPoint) {
  const double R = 0.02, sigma = 0.05e-3;
  const TriMesh sphere = Icosphere(5, R);  // 20480 faces: facet sag 0.0016 mm
  DigitiseOptions o;
  o.points = 20000;
  o.noise = sigma;
  o.outlier_percent = 1;
  o.outlier_distance = 3e-3;
  DigitiseReport rep;
  const PointCloud pc = Digitise(sphere, o, &rep);
  ASSERT_EQ(pc.points.size(), 20000u);
  EXPECT_EQ(rep.kept, 20000);
  EXPECT_EQ(rep.outliers, 200);
  EXPECT_EQ(rep.unreachable, 0);
  int lifted = 0;
  double ss = 0;
  int n = 0;
  for (const Vec3& p : pc.points) {
    const double d = p.norm() - R;
    if (d > 0.4e-3) {  // an outlier: 0.6 … 3 mm out (plus the noise)
      ++lifted;
      EXPECT_LT(d, 3e-3 + 5 * sigma);
      EXPECT_GT(d, 0.6e-3 - 5 * sigma);
    } else {
      ss += d * d, ++n;
    }
  }
  EXPECT_EQ(lifted, 200);
  // the radial part of isotropic noise has the per-coordinate σ (a facet's sag is 3 % of it):
  // its estimate from 19 800 samples is within 1.5 %  (3 standard errors: 3/√(2n))
  EXPECT_NEAR(std::sqrt(ss / n), sigma, 0.03 * sigma);
  // the same seed, the same cloud; another seed, another
  EXPECT_EQ(Digitise(sphere, o).points, pc.points);
  o.seed = 2;
  EXPECT_NE(Digitise(sphere, o).points, pc.points);
}

// A hemispherical cup (inner radius 10 mm, outer 15 mm, a flat rim): a ball of 12 mm cannot
// touch the concave inside, one of 5 mm can. The share left out is the inside's area,
// 2π r_i² / (2π r_i² + 2π r_o² + π (r_o² − r_i²)) = 200 / 775 = 25.8 %.
namespace {
// n points on the surface exactly: no noise, no outliers
DigitiseOptions Exact(int n) {
  DigitiseOptions o;
  o.points = n;
  o.noise = 0;
  o.outlier_percent = 0;
  return o;
}
}  // namespace

TEST(Digitise, TheStylusLeavesOutWhatItsBallCannotReach) {
  const TriMesh cup = HemisphericalCup(0.010, 0.015, 24);
  DigitiseOptions o = Exact(10000);
  o.stylus_radius = 0.012;
  DigitiseReport big;
  const PointCloud pc = Digitise(cup, o, &big);
  EXPECT_NEAR(big.unreachable_area_share, 200.0 / 775.0, 0.012);  // 3 standard errors
  for (const Vec3& p : pc.points)  // none on the inside (r = 10 mm, below the rim)
    EXPECT_FALSE(p.z() < -1e-6 && p.norm() < 0.0105) << p.transpose();
  o.stylus_radius = 0.005;
  DigitiseReport small;
  Digitise(cup, o, &small);
  EXPECT_LT(small.unreachable_area_share, 0.005);
}

TEST(Digitise, AMissedPatchHasNoPoints) {
  DigitiseOptions o = Exact(10000);
  o.missed_patch = 0.006;
  DigitiseReport rep;
  const PointCloud pc = Digitise(Icosphere(4, 0.02), o, &rep);
  EXPECT_NEAR(rep.patch_centre.norm(), 0.02, 1e-4);  // on the surface
  // a cap of the sphere of chord 6 mm: area 2π R h, h = c²/(2R) → 4.5 % of the sphere
  const double share = 0.006 * 0.006 / (2 * 0.02) / (2 * 0.02);
  EXPECT_NEAR(rep.in_patch / static_cast<double>(rep.in_patch + rep.kept), share, 0.01);
  for (const Vec3& p : pc.points) EXPECT_GE((p - rep.patch_centre).norm(), 0.006);
}

TEST(Digitise, AnOpenMeshIsRefused) {
  TriMesh open = Icosphere(2, 0.02);
  open.faces.pop_back();
  open.source = "open.stl";
  try {
    Digitise(open, DigitiseOptions{});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("open.stl: the mesh is open (3 border edges)"),
              std::string::npos)
        << e.what();
  }
}

// The three formats hold the same cloud: to the 9 digits of .xyz (0.05 nm at 20 mm) and to the
// single precision in which assimp keeps a .ply's vertices (2.4 nm at 20 mm: 2⁻²³ × 20 mm).
TEST(Digitise, TheCloudFilesReadBackAsWritten) {
  DigitiseOptions o;
  o.points = 500;
  const PointCloud pc = Digitise(Icosphere(3, 0.02), o);
  for (const char* ext : {".xyz", ".ply", ".igs"}) {
    const fs::path p = Scratch(std::string("cloud") + ext);
    WritePointCloud(pc, p.string(), 1e-3, "mm", "test cloud");
    const PointCloud back = ReadPointCloud(p.string(), 1e-3);
    ASSERT_EQ(back.points.size(), pc.points.size()) << ext;
    for (size_t i = 0; i < pc.points.size(); ++i)
      EXPECT_LT((back.points[i] - pc.points[i]).norm(), std::string(ext) == ".ply" ? 4e-9 : 1e-10)
          << ext << " " << i;
  }
  EXPECT_THROW(WritePointCloud(pc, Scratch("c.igs").string(), 0.0254 / 12, "hand", ""),
               std::invalid_argument);
}

// Two concentric spheres are their radii apart, both ways; a surface is nothing from itself.
TEST(Sampling, ConcentricSpheresAreTheirRadiiApart) {
  const double R = 0.020, dR = 0.5e-3;
  const TriMesh inner = Icosphere(5, R), outer = Icosphere(5, R + dR);
  const SurfaceComparison c = CompareSurfaces(inner, outer, 20000, 3);
  // both inscribed in their spheres: a point is dR from the other up to the chord error
  // e²/(8R) of the level-5 edges (≈ 0.7 mm: 3 µm) of either surface
  for (const DistanceStats* s : {&c.a_to_b, &c.b_to_a}) {
    EXPECT_EQ(s->count, 20000);
    EXPECT_NEAR(s->mean, dR, 6e-6);
    EXPECT_NEAR(s->max, dR, 8e-6);
  }
  EXPECT_TRUE(c.closed_a && c.closed_b);
  EXPECT_NEAR(c.volume_b / c.volume_a, std::pow((R + dR) / R, 3), 1e-3);
  EXPECT_NEAR(c.area_a, 4 * kPi * R * R, 0.002 * 4 * kPi * R * R);
  const SurfaceComparison same = CompareSurfaces(inner, inner, 1000);
  EXPECT_LT(same.a_to_b.max, 1e-12);
  EXPECT_LT(same.b_to_a.max, 1e-12);
}

// Points drawn on a cup: as many on each part as its share of the area (closed forms of the
// inner and outer hemispheres and the rim annulus), with outward normals.
TEST(Sampling, PointsFollowTheArea) {
  const double ri = 0.010, ro = 0.015;
  const TriMesh cup = HemisphericalCup(ri, ro, 48);
  const SurfaceSampler s(cup);
  std::mt19937_64 rng(7);
  int inner = 0, n = 40000;
  for (int i = 0; i < n; ++i) {
    const SurfaceSampler::Sample p = s.Draw(rng);
    const double r = p.p.norm();
    if (p.p.z() < -1e-6 && r < 0.5 * (ri + ro)) {
      ++inner;
      EXPECT_LT(p.n.dot(p.p), 0);  // the inside faces the centre
    }
  }
  const double a_in = 2 * kPi * ri * ri, a_out = 2 * kPi * ro * ro,
               a_rim = kPi * (ro * ro - ri * ri);
  const double share = a_in / (a_in + a_out + a_rim);
  // 3 binomial standard errors, plus 0.01 for the faceted cup's areas against the closed forms
  // (48 rings: the inscribed facets' area falls short by under 1 %)
  EXPECT_NEAR(static_cast<double>(inner) / n, share, 3 * std::sqrt(share * (1 - share) / n) + 0.01);
}

namespace {

// A BodyParts3D bone (../shared, used in place) through the whole chain with every option at its
// default: digitised (30 000 points, 0.05 mm noise, 0.5 % outliers, a 1.5 mm stylus) and
// reconstructed; checked against issue 22's accuracy targets: within 0.05 mm (mean) and
// 0.15 mm (95th percentile) of its source both ways, closed, its volume kept to 1 %.
struct Chain {
  TriMesh source, rec;
  ReconstructReport rep;
  SurfaceComparison c;
};
Chain ThroughTheChain(const std::string& folder, const std::string& bone) {
  Chain ch;
  const std::string file = ResolveDataPath("shared:bones/" + folder + "/" + bone + ".stl", "");
  EXPECT_TRUE(fs::exists(file)) << file << ": the shared data must be beside the project";
  ch.source = ReadMesh(file, 1e-3);
  ch.rec = Reconstruct(Digitise(ch.source, DigitiseOptions{}), ReconstructOptions{}, &ch.rep);
  ch.c = CompareSurfaces(ch.rec, ch.source, 50000);
  for (const DistanceStats* s : {&ch.c.a_to_b, &ch.c.b_to_a}) {
    EXPECT_LT(s->mean, 0.05e-3) << bone;
    EXPECT_LT(s->p95, 0.15e-3) << bone;
  }
  EXPECT_NEAR(ch.c.volume_a / ch.c.volume_b, 1.0, 0.01) << bone;
  EXPECT_TRUE(ch.c.closed_a) << bone;
  return ch;
}

}  // namespace

// The radius and ulna within the targets. Measured with the curvature-following edge
// (docs/user-guide.md): 0.030–0.032 mm, 0.085–0.092 mm, −0.42 % and −0.48 %.
TEST(Digitise, TheDefaultsReconstructTheRealBonesWithinTheTargets) {
  for (const char* bone : {"FMA23464", "FMA23467"}) {
    const Chain ch = ThroughTheChain("bodyparts3d_forearm_right", bone);
    const ReconstructReport& rep = ch.rep;
    EXPECT_NEAR(rep.edge, kEdgePerSpacing * rep.spacing, 1e-12);  // the finest edge
    EXPECT_TRUE(rep.adaptive);
    EXPECT_GT(rep.edge_max, rep.edge);       // and coarser where the bone is flatter
    EXPECT_GT(rep.spacing, 0.4e-3) << bone;  // ~ √(area / points) = 0.64 mm
    EXPECT_LT(rep.spacing, 0.7e-3) << bone;
    // and its inertia: the principal moments of the reconstruction within 2 % of the source's
    // (measured: −0.8 % and −0.9 % about the long axis, −0.3 % and −0.6 % across it)
    const MassProperties pr = ComputeMassProperties(ch.rec, 1850),
                         ps = ComputeMassProperties(ch.source, 1850);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(pr.principal[i] / ps.principal[i], 1.0, 0.02) << bone;
  }
}

// A vertebra's laminae are 1–2 mm thick: with the defaults the reconstructions of C7 and C6
// intersect themselves there (measured 44–59 face pairs before the repair, varying with the
// heap's layout for the second bone of a process: docs/user-guide.md), which the case compiler
// refuses. The repair leaves none and the surfaces meet the targets. It may change the genus:
// the source bones have 3 handles (the canal, two transverse foramina); the reconstructions
// bridge or close some — measured 4 → 2 or 3 (C7) and 6 → 4 (C6) — the canal stays.
TEST(Digitise, AVertebrasThinLaminaeAreRepairedWithinTheTargets) {
  for (const char* bone : {"FMA12525", "FMA12524"}) {
    const Chain ch = ThroughTheChain("bodyparts3d_neck", bone);
    const ReconstructReport& rep = ch.rep;
    EXPECT_GT(rep.self_intersections_found, 0) << bone << ": nothing to repair any more?";
    EXPECT_EQ(rep.self_intersections_left, 0) << bone;
    const QualityReport q = CheckQuality(ch.rec);
    EXPECT_TRUE(q.self_intersection_checked);
    EXPECT_EQ(q.self_intersections, 0) << bone;
    EXPECT_GE(rep.genus, 1) << bone << ": the canal, at least, is a handle";
    std::printf(
        "%s: %d self-intersecting face pairs repaired, genus %d -> %d, mean %.4f mm, volume "
        "%+.2f %%\n",
        bone, rep.self_intersections_found, rep.genus_before_repair, rep.genus,
        1e3 * ch.c.a_to_b.mean, 100 * (ch.c.volume_a / ch.c.volume_b - 1));
  }
}
