#include "geometry/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

namespace mjm::geometry {

Topology CheckTopology(const TriMesh& m) {
  Topology t;
  t.vertices = static_cast<int>(m.vertices.size());
  t.faces = static_cast<int>(m.faces.size());
  // undirected edge → (count, sum of directions): +1 for (a<b) traversal, −1 for (b<a)
  std::map<std::pair<int, int>, std::pair<int, int>> edges;
  std::vector<int> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& f : m.faces) {
    for (int v : f)
      if (v < 0 || v >= t.vertices)
        throw std::invalid_argument("face refers to a vertex that does not exist");
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
        (m.vertices[f[1]] - m.vertices[f[0]])
                .cross(m.vertices[f[2]] - m.vertices[f[0]])
                .squaredNorm() == 0)
      ++t.degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      ++e.first;
      e.second += a < b ? 1 : -1;
      parent[find(a)] = find(b);
    }
  }
  t.edges = static_cast<int>(edges.size());
  for (const auto& [k, e] : edges) {
    if (e.first == 1)
      ++t.boundary_edges;
    else if (e.first > 2)
      ++t.nonmanifold_edges;
    else if (e.second != 0)
      ++t.inconsistent_edges;
  }
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& f : m.faces)
    for (int v : f) used[v] = 1;
  for (size_t v = 0; v < m.vertices.size(); ++v)
    if (used[v] && find(static_cast<int>(v)) == static_cast<int>(v)) ++t.components;
  return t;
}

MassProperties ComputeMassProperties(const TriMesh& m, double density) {
  if (!(density > 0) || !std::isfinite(density))
    throw std::invalid_argument("density must be positive");
  if (m.faces.empty()) throw std::invalid_argument("the mesh has no faces");
  const Topology t = CheckTopology(m);
  if (t.boundary_edges > 0)
    throw std::invalid_argument(
        "the mesh is open (" + std::to_string(t.boundary_edges) +
        " boundary edges): mass properties need a closed surface; fill the holes "
        "(mjm mesh remesh) or reconstruct it from points (mjm mesh reconstruct)");
  if (t.nonmanifold_edges > 0)
    throw std::invalid_argument("the mesh is not manifold (" + std::to_string(t.nonmanifold_edges) +
                                " edges shared by 3 or more faces): repair it (mjm mesh remesh)");
  if (t.inconsistent_edges > 0)
    throw std::invalid_argument(
        "the mesh is inconsistently oriented (" + std::to_string(t.inconsistent_edges) +
        " edges traversed the same way by both faces): reorient it (mjm mesh remesh)");
  // A centre for numerical conditioning: the vertex centroid.
  Vec3 o = Vec3::Zero();
  for (const Vec3& v : m.vertices) o += v;
  o /= static_cast<double>(m.vertices.size());
  double V = 0;
  Vec3 S = Vec3::Zero();
  Mat3 C = Mat3::Zero();
  for (const auto& f : m.faces) {
    const Vec3 a = m.vertices[f[0]] - o, b = m.vertices[f[1]] - o, c = m.vertices[f[2]] - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Vec3 s = a + b + c;
    V += v;
    S += v * s / 4.0;
    C += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  MassProperties p;
  if (V < 0) {  // consistently inward: the same solid with reversed faces
    V = -V, S = -S, C = -C;
    p.reoriented = true;
  }
  if (!(V > 0)) throw std::invalid_argument("the mesh encloses no volume");
  p.volume = V;
  p.mass = density * V;
  const Vec3 c_o = S / V;  // COM relative to o
  p.com = o + c_o;
  const Mat3 Cc = C - V * c_o * c_o.transpose();  // second moment about the COM
  p.inertia = density * (Cc.trace() * Mat3::Identity() - Cc);
  Eigen::SelfAdjointEigenSolver<Mat3> es(p.inertia);
  p.principal = es.eigenvalues();
  p.axes = es.eigenvectors();
  if (p.axes.determinant() < 0) p.axes.col(2) = -p.axes.col(2);
  return p;
}

MassProperties ScaleMassProperties(const MassProperties& p, const Vec3& e) {
  const double det = e[0] * e[1] * e[2];  // (A.5)
  MassProperties q = p;
  q.volume = std::abs(det) * p.volume;
  q.mass = std::abs(det) * p.mass;  // (A.2)
  q.com = e.cwiseProduct(p.com);    // (A.3)
  const Mat3& J = p.inertia;
  const double E = std::abs(det);
  const Vec3 s = e.cwiseAbs2();
  Mat3 Jp;
  // (A.7) diagonal
  Jp(0, 0) = E / 2 * ((s[1] + s[2]) * J(0, 0) + (-s[1] + s[2]) * J(1, 1) + (s[1] - s[2]) * J(2, 2));
  Jp(1, 1) = E / 2 * ((-s[0] + s[2]) * J(0, 0) + (s[0] + s[2]) * J(1, 1) + (s[0] - s[2]) * J(2, 2));
  Jp(2, 2) = E / 2 * ((-s[0] + s[1]) * J(0, 0) + (s[0] - s[1]) * J(1, 1) + (s[0] + s[1]) * J(2, 2));
  // (A.6) products (the seed prints J_13 in the J'_23 line; J_23 is meant)
  Jp(0, 1) = Jp(1, 0) = e[0] * e[1] * E * J(0, 1);
  Jp(0, 2) = Jp(2, 0) = e[0] * e[2] * E * J(0, 2);
  Jp(1, 2) = Jp(2, 1) = e[1] * e[2] * E * J(1, 2);
  q.inertia = Jp;
  Eigen::SelfAdjointEigenSolver<Mat3> es(Jp);
  q.principal = es.eigenvalues();
  q.axes = es.eigenvectors();
  if (q.axes.determinant() < 0) q.axes.col(2) = -q.axes.col(2);
  return q;
}

TriMesh ScaledMesh(const TriMesh& m, const Vec3& e) {
  TriMesh s = m;
  for (Vec3& v : s.vertices) v = e.cwiseProduct(v);
  if (e[0] * e[1] * e[2] < 0)
    for (auto& f : s.faces) std::swap(f[1], f[2]);  // a reflection flips the orientation
  return s;
}

void FaceAngles(const TriMesh& m, double& min_angle, double& mean_angle) {
  min_angle = 3.14159265358979323846;
  double sum = 0;
  long n = 0;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = m.vertices[f[(k + 1) % 3]] - m.vertices[f[k]];
      const Vec3 w = m.vertices[f[(k + 2) % 3]] - m.vertices[f[k]];
      const double a = std::atan2(u.cross(w).norm(), u.dot(w));
      min_angle = std::min(min_angle, a);
      sum += a;
      ++n;
    }
  mean_angle = n ? sum / n : 0.0;
}

}  // namespace mjm::geometry
