#include "geometry/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

namespace mjm::geometry {

namespace {

// smooth union of two implicit values, blending radius k [m]
double SmoothMin(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1 - h);
}

// tapered capsule from a (radius ra) to b (radius rb): distance to the axis minus the local radius
double Tapered(const Vec3& p, const Vec3& a, const Vec3& b, double ra, double rb) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
}

double Ellipsoid(const Vec3& p, const Vec3& c, const Vec3& r) {
  return ((p - c).cwiseQuotient(r).norm() - 1) * r.minCoeff();
}

// smooth subtraction of solid g from solid f (blending radius k [m])
double SmoothCut(double f, double g, double k) {
  return -SmoothMin(-f, g, k);
}

// infinite cylinder along z through (cx, cy), radius r [m]: signed distance
double CylinderZ(const Vec3& p, double cx, double cy, double r) {
  return std::hypot(p.x() - cx, p.y() - cy) - r;
}

// cylinder along z centred at c, radius R, half-height H, edges rounded by rho [m] (exact
// signed distance of the rounded solid)
double RoundedDisc(const Vec3& p, const Vec3& c, double R, double H, double rho) {
  const Vec3 q = p - c;
  const double dr = std::hypot(q.x(), q.y()) - (R - rho), dz = std::abs(q.z()) - (H - rho);
  return std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) - rho;
}

}  // namespace

Implicit SphereShape(double r) {
  return [r](const Vec3& p) { return p.norm() - r; };
}
Implicit EllipsoidShape(const Vec3& r) {
  return [r](const Vec3& p) { return Ellipsoid(p, Vec3::Zero(), r); };
}
Implicit CapsuleShape(double r, double L) {
  return [r, L](const Vec3& p) { return Tapered(p, Vec3(0, 0, -L / 2), Vec3(0, 0, L / 2), r, r); };
}

Implicit BoneShape(const std::string& name) {
  if (name == "ulna") {
    // z from the distal head (0) to the olecranon (0.269 m); shaft 14 → 9 mm diameter; the
    // radius lies on the −x side
    return [](const Vec3& p) {
      double f = Tapered(p, Vec3(0, 0, 0.02), Vec3(0, 0, 0.24), 0.0045, 0.007);
      f = SmoothMin(f, Ellipsoid(p, Vec3(0, 0.004, 0.250), Vec3(0.012, 0.016, 0.022)),
                    0.006);  // olecranon
      f = SmoothMin(f, Ellipsoid(p, Vec3(0.0, 0.0, 0.012), Vec3(0.008, 0.008, 0.010)),
                    0.004);  // ulnar head
      // coronoid's lateral face with the radial notch: a concave cylinder of radius 12 mm for
      // a radial head of 11 mm centred 23.2 mm from the ulna's axis (on the pronation axis
      // from the capitulum, 25 mm away, to the ulnar head), at the level the forearm case
      // places it (z = 233 mm)
      f = SmoothMin(f, Ellipsoid(p, Vec3(-0.008, 0.0, 0.233), Vec3(0.009, 0.009, 0.010)), 0.003);
      f = SmoothCut(f, CylinderZ(p, -0.0242, 0.0, 0.012), 0.001);
      return f;
    };
  }
  if (name == "radius") {
    // z from the distal end (0) to the radial head (0.248 m); shaft 9 → 12 mm diameter; the
    // ulna lies on the +x side
    return [](const Vec3& p) {
      double f = Tapered(p, Vec3(0, 0, 0.03), Vec3(0, 0, 0.235), 0.006, 0.0045);
      f = SmoothMin(f, RoundedDisc(p, Vec3(0, 0, 0.243), 0.011, 0.005, 0.002),
                    0.003);  // radial head: a disc 22 mm across and 10 mm high
      f = SmoothMin(f, Ellipsoid(p, Vec3(0.004, 0, 0.014), Vec3(0.017, 0.011, 0.014)),
                    0.006);  // distal radius
      // sigmoid notch on the ulnar (+x) side: concave, radius of curvature 18 mm against the
      // ulnar head's 8 mm (Omokawa et al. 2017, J Wrist Surg 6:88), its bottom 17 mm from the
      // radius' axis, where an ulnar head 25 mm away touches it
      f = SmoothCut(f, CylinderZ(p, 0.035, 0.0, 0.018), 0.001);
      return f;
    };
  }
  throw std::invalid_argument("unknown bone shape '" + name + "' (ulna, radius)");
}

PointCloud SampleSurface(const Implicit& f, const Vec3& lo, const Vec3& hi, int n,
                         const NoiseSpec& noise, const std::string& label) {
  std::mt19937 rng(noise.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  PointCloud pc;
  pc.source = label;
  const double h = 1e-7 * (hi - lo).norm();
  auto grad = [&](const Vec3& p) {
    Vec3 g;
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      g[i] = (f(p + e) - f(p - e)) / (2 * h);
    }
    return g;
  };
  long tries = 0;
  while (static_cast<int>(pc.points.size()) < n && tries < 200L * n) {
    ++tries;
    Vec3 p = lo + Vec3(U(rng), U(rng), U(rng)).cwiseProduct(hi - lo);
    bool ok = false;
    for (int it = 0; it < 60; ++it) {  // Newton projection onto f = 0
      const double v = f(p);
      const Vec3 g = grad(p);
      if (g.squaredNorm() < 1e-20) break;
      p -= v * g / g.squaredNorm();
      if (std::abs(v) < 1e-12 * (hi - lo).norm()) {
        ok = true;
        break;
      }
    }
    // keep a point only with probability ∝ local density of its basin (uniform-ish sampling
    // is not needed for reconstruction; keep every converged point inside the box)
    if (!ok || (p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    pc.points.push_back(p);
  }
  for (Vec3& p : pc.points) p += noise.sigma * Vec3(N(rng), N(rng), N(rng));
  const int n_out = static_cast<int>(noise.outlier_fraction * n);
  const Vec3 c = 0.5 * (lo + hi), half = 0.6 * (hi - lo);
  for (int i = 0; i < n_out; ++i)
    pc.points.push_back(c +
                        Vec3(2 * U(rng) - 1, 2 * U(rng) - 1, 2 * U(rng) - 1).cwiseProduct(half));
  return pc;
}

TriMesh Icosphere(int levels, double R) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriMesh m;
  for (auto v : std::vector<Vec3>{{-1, t, 0},
                                  {1, t, 0},
                                  {-1, -t, 0},
                                  {1, -t, 0},
                                  {0, -1, t},
                                  {0, 1, t},
                                  {0, -1, -t},
                                  {0, 1, -t},
                                  {t, 0, -1},
                                  {t, 0, 1},
                                  {-t, 0, -1},
                                  {-t, 0, 1}})
    m.vertices.push_back(v.normalized());
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> f2;
    for (auto f : m.faces) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      f2.push_back({f[0], a, c});
      f2.push_back({f[1], b, a});
      f2.push_back({f[2], c, b});
      f2.push_back({a, b, c});
    }
    m.faces = f2;
  }
  for (Vec3& v : m.vertices) v *= R;
  return m;
}

TriMesh HemisphericalCup(double r_inner, double r_outer, int rings) {
  if (!(r_inner > 0 && r_outer > r_inner) || rings < 1)
    throw std::invalid_argument("a cup needs 0 < r_inner < r_outer and at least one ring");
  TriMesh m;
  const int seg = 4 * rings;
  // vertex of surface s (0 inner, 1 outer) on ring k (0 = pole) and segment j
  auto id = [&](int s, int k, int j) {
    return k == 0 ? s : 2 + s * rings * seg + (k - 1) * seg + j % seg;
  };
  for (double r : {r_inner, r_outer}) m.vertices.push_back(Vec3(0, 0, -r));
  for (double r : {r_inner, r_outer})
    for (int k = 1; k <= rings; ++k) {
      const double th = 0.5 * kPi * k / rings;  // polar angle from the bottom pole
      for (int j = 0; j < seg; ++j) {
        const double ph = 2 * kPi * j / seg;
        m.vertices.push_back(
            r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), -std::cos(th)));
      }
    }
  // each triangle oriented so that its normal points along `out` (outward of the solid)
  auto add = [&](int a, int b, int c, const Vec3& out) {
    const Vec3 n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
    if (n.dot(out) < 0) std::swap(b, c);
    m.faces.push_back({a, b, c});
  };
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? -1.0 : 1.0;  // inner surface faces the centre
    for (int k = 0; k < rings; ++k)
      for (int j = 0; j < seg; ++j) {
        const int a = id(s, k, j), b = id(s, k, j + 1), c = id(s, k + 1, j),
                  d = id(s, k + 1, j + 1);
        if (k == 0) {
          add(a, c, d, sign * (m.vertices[c] + m.vertices[d]));
        } else {
          add(a, b, d, sign * (m.vertices[a] + m.vertices[d]));
          add(a, d, c, sign * (m.vertices[a] + m.vertices[d]));
        }
      }
  }
  for (int j = 0; j < seg; ++j) {  // flat rim between the two last rings
    const int a = id(0, rings, j), b = id(0, rings, j + 1), c = id(1, rings, j),
              d = id(1, rings, j + 1);
    add(a, b, d, Vec3::UnitZ());
    add(a, d, c, Vec3::UnitZ());
  }
  return m;
}

TriMesh GridPlate(int n, double s, double thick) {
  if (n < 2 || !(s > 0) || !(thick > 0))
    throw std::invalid_argument("a grid plate needs n >= 2, spacing > 0, thickness > 0");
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

namespace {
// "name:a,b,c" → name and the numbers
std::pair<std::string, std::vector<double>> ParseShapeSpec(const std::string& spec) {
  const auto colon = spec.find(':');
  std::vector<double> a;
  if (colon != std::string::npos) {
    std::string rest = spec.substr(colon + 1);
    for (char& c : rest)
      if (c == ',') c = ' ';
    std::istringstream in(rest);
    for (double v; in >> v;) a.push_back(v);
  }
  return {spec.substr(0, colon), a};
}
}  // namespace

TriMesh SyntheticMesh(const std::string& spec, double edge) {
  const auto [name, a] = ParseShapeSpec(spec);
  if (!(edge > 0)) throw std::invalid_argument("the edge length must be positive");
  if (name == "sphere" && a.size() == 1) {
    // icosphere edges are ≈ 1.05 R / 2^levels
    int levels = 0;
    while (1.05 * a[0] / (1 << levels) > edge && levels < 9) ++levels;
    return Icosphere(levels, a[0]);
  }
  if (name == "cup" && a.size() == 2) {
    const int rings = std::max(1, static_cast<int>(std::ceil(0.5 * kPi * a[0] / edge)));
    return HemisphericalCup(a[0], a[1], rings);
  }
  throw std::invalid_argument("no exact mesh for shape '" + spec +
                              "' (sphere:R, cup:r_inner,r_outer)");
}

PointCloud SyntheticCloud(const std::string& spec, int n, const NoiseSpec& noise) {
  const auto parsed = ParseShapeSpec(spec);  // (no structured binding: the lambda captures it)
  const std::string& name = parsed.first;
  const std::vector<double>& a = parsed.second;
  auto need = [&](size_t k) {
    if (a.size() != k)
      throw std::invalid_argument("shape '" + spec + "' needs " + std::to_string(k) + " numbers");
  };
  if (name == "sphere") {
    need(1);
    const Vec3 r = Vec3::Constant(1.2 * a[0]);
    return SampleSurface(SphereShape(a[0]), -r, r, n, noise, spec);
  }
  if (name == "ellipsoid") {
    need(3);
    const Vec3 r = 1.2 * Vec3(a[0], a[1], a[2]);
    return SampleSurface(EllipsoidShape(Vec3(a[0], a[1], a[2])), -r, r, n, noise, spec);
  }
  if (name == "capsule") {
    need(2);
    const Vec3 r(1.2 * a[0], 1.2 * a[0], 0.6 * a[1] + 1.2 * a[0]);
    return SampleSurface(CapsuleShape(a[0], a[1]), -r, r, n, noise, spec);
  }
  if (name == "ulna" || name == "radius") {
    need(0);
    return SampleSurface(BoneShape(name), Vec3(-0.03, -0.03, -0.01), Vec3(0.03, 0.03, 0.285), n,
                         noise, spec);
  }
  throw std::invalid_argument("unknown synthetic shape '" + spec +
                              "' (sphere:R, ellipsoid:a,b,c, capsule:r,L, ulna, radius)");
}

}  // namespace mjm::geometry
