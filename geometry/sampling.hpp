// Points drawn uniformly on a triangle mesh's surface, and two surfaces compared by the
// distances between them (the accuracy of a reconstruction against its source).
//
//   sampling: a triangle drawn in proportion to its area, a point in it by uniform barycentric
//     coordinates (√r₁ trick, Turk 1990), with the face's outward normal (the mesh's
//     orientation from the sign of its volume)
//   comparison: n points drawn on each surface, each one's unsigned distance to the other
//     (CGAL AABB tree, surface.hpp), both ways: area-weighted, so a finely meshed region counts
//     by its area and not by its vertices
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "geometry/surface.hpp"

namespace mjm::geometry {

class SurfaceSampler {
 public:
  // Throws std::runtime_error "where: what" for a mesh without area.
  explicit SurfaceSampler(const TriMesh& mesh);
  struct Sample {
    Vec3 p, n;  // point [m], outward unit normal of its face
  };
  Sample Draw(std::mt19937_64& rng) const;
  double area() const { return area_; }      // [m²]
  double volume() const { return volume_; }  // [m³], of the closed surface, ≥ 0

 private:
  const TriMesh& mesh_;
  std::vector<double> cumulative_;  // running face area [m²]
  std::vector<Vec3> normal_;        // outward face normals
  double area_ = 0, volume_ = 0, outward_ = 1;
};

struct SurfaceComparison {
  DistanceStats a_to_b, b_to_a;       // from points on a to b, and back [m]
  double area_a = 0, area_b = 0;      // [m²]
  double volume_a = 0, volume_b = 0;  // [m³] (closed surfaces)
  bool closed_a = false, closed_b = false;
};
// samples points on each surface, seeded.
SurfaceComparison CompareSurfaces(const TriMesh& a, const TriMesh& b, int samples = 100000,
                                  std::uint64_t seed = 1);

}  // namespace mjm::geometry
