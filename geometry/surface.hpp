// Point cloud → closed, 2-manifold, outward-oriented, remeshed surface (CGAL), and mesh
// quality reports. CGAL types stay inside geometry/surface.cpp.
//
// Pipeline (each stage optional where it says so):
//   1. outlier removal: drop the given percentage of points with the largest mean distance to
//      their k nearest neighbours (CGAL remove_outliers)
//   2. simplification: grid clustering (cell size) or WLOP (Huang et al. 2009, percentage)
//   3. smoothing: jet fitting (CGAL jet_smooth_point_set), which removes digitiser noise
//   4. reconstruction:
//        advancing_front — interpolating, needs no normals, keeps detail (Cohen-Steiner &
//          Da 2004); the default for dense digitised bones (tens of thousands of points)
//        scale_space — advancing front on a scale-space–smoothed copy (Digne et al. 2011),
//          for very noisy clouds
//        poisson — approximating and watertight by construction, needs oriented normals
//          (estimated by jet fitting + minimum-spanning-tree orientation when absent); for
//          clouds with gaps (Kazhdan et al. 2006)
//        auto — advancing front; Poisson if that does not give a closed surface after hole
//          filling
//   5. repair: keep the largest component, fill holes (triangulate, refine and fair),
//      orient outward
//   6. isotropic remeshing — by default with an edge that follows the cloud's curvature, from
//      kEdgePerSpacing times its mean point spacing (after smoothing), which the cloud resolves
//      and no finer, where it is curved, to kMaxEdgePerSpacing where it is flat, the finest kept
//      wherever `fine` says (articular surfaces); one given length overrides it — and optional
//      decimation to a triangle budget
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/mass_properties.hpp"
#include "geometry/mesh_io.hpp"

namespace mjm::geometry {

enum class ReconstructionMethod { kAuto, kAdvancingFront, kScaleSpace, kPoisson };
ReconstructionMethod ParseMethod(const std::string& name);  // throws std::invalid_argument
const char* MethodName(ReconstructionMethod m);

// The default remeshing edge per mean point spacing (the mean distance to the 6 nearest
// neighbours, CGAL compute_average_spacing). Measured on the BodyParts3D radius digitised with
// 30 000 points and 0.05 mm noise (docs/user-guide.md): edges 0.6 to 1.3 mm all lie within
// 0.035 mm (mean) and 0.10 mm (95th percentile) of the source both ways and keep its volume to
// 0.7 %; the coarser, the faster (4.4 s to 2.1 s). 1.5 spacings is near 1 mm there.
inline constexpr double kEdgePerSpacing = 1.5;
// The default (adaptive) remeshing: the edge follows the cloud's curvature, from
// kEdgePerSpacing spacings where it is curved to kMaxEdgePerSpacing where it is flat, with the
// chords kept within kSagittaPerNoise times the cloud's noise of the arcs they span (what the
// cloud cannot show; its noise: the mean distance jet smoothing moved the points), and the size
// growing by at most kSizeGrading per unit length (surface.cpp, SizingField). Without smoothing
// the noise is not known and the edge is the finest everywhere.
inline constexpr double kMaxEdgePerSpacing = 6.0;
inline constexpr double kSagittaPerNoise = 0.5;
inline constexpr double kSizeGrading = 0.5;

// Whether p lies in any of the boxes {lo, hi} (faces included), for ReconstructOptions::fine.
inline bool InAnyBox(const std::vector<std::pair<Vec3, Vec3>>& boxes, const Vec3& p) {
  for (const auto& [lo, hi] : boxes)
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) return true;
  return false;
}

struct ReconstructOptions {
  ReconstructionMethod method = ReconstructionMethod::kAuto;
  int neighbours = 24;           // k of the k-nearest-neighbour steps
  double outlier_percent = 2.0;  // share of points removed as outliers [%]; 0: none
  double grid_cell = 0;          // grid simplification cell [m]; 0: none
  double wlop_percent = 0;       // WLOP keeps this share of the points [%]; 0: none
  bool smooth = true;            // jet smoothing
  double edge_length = 0;        // uniform remeshing target [m]; 0: from the cloud (below)
  bool adaptive = true;          // with edge_length 0: the edge follows the curvature;
                                 // false: kEdgePerSpacing × the spacing everywhere
  // adaptive: where the edge stays the finest whatever the curvature (articular surfaces), a
  // predicate on the cloud's coordinates [m]; empty: the curvature alone decides
  std::function<bool(const Vec3& p)> fine;
  int remesh_iterations = 3;
  int max_triangles = 0;  // decimation budget; 0: none
  std::function<void(const std::string& stage)> progress;
};

struct ReconstructReport {
  std::string method;  // the method that produced the surface
  int input_points = 0, used_points = 0;
  int holes_filled = 0, components_removed = 0;
  bool flipped = false;  // faces were reversed to point outward
  double spacing = 0;    // the cloud's mean point spacing after smoothing [m]
  double edge = 0;       // the remeshing edge used (adaptive: the finest) [m]
  double edge_max = 0;   // the coarsest edge level used (uniform: edge) [m]
  double noise = 0;      // the mean distance jet smoothing moved the points (0: not smoothed) [m]
  double sagitta = 0;    // adaptive: the chords' tolerance, kSagittaPerNoise × noise [m]
  bool adaptive = false;
  int self_intersections_found = 0;        // intersecting face pairs after remeshing
  int self_intersections_left = 0;         // after the repair (remove_self_intersections)
  int genus_before_repair = 0, genus = 0;  // handles, (2 − (V − E + F)) / 2, before and after it
};

TriMesh Reconstruct(const PointCloud& cloud, const ReconstructOptions& options,
                    ReconstructReport* report = nullptr);

struct RemeshOptions {
  double edge_length = 0;  // [m]; 0: 2 % of the bounding-box diagonal (a mesh has no spacing)
  int iterations = 3;
  bool fill_holes = true;
  int max_triangles = 0;
};
// Repairs (orientation, components, holes) and remeshes an existing mesh.
TriMesh Remesh(const TriMesh& mesh, const RemeshOptions& options,
               ReconstructReport* report = nullptr);

struct DistanceStats {
  double mean = 0, p95 = 0, max = 0;  // [m]
  int count = 0;
};
// mean, 95th percentile and maximum of d (sorted here; sampling.cpp)
DistanceStats Summarise(std::vector<double> d);

struct QualityReport {
  Topology topology;
  bool self_intersection_checked = false;
  int self_intersections = 0;  // intersecting face pairs
  double min_angle_deg = 0, mean_angle_deg = 0;
  double mean_edge = 0;  // [m]
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();
  DistanceStats to_points;  // from the given points to the surface
};
// points: optional (distance statistics).
QualityReport CheckQuality(const TriMesh& mesh, const std::vector<Vec3>* points = nullptr);

// The unsigned distance from each point to the surface [m] (CGAL AABB tree; infinite for a mesh
// without faces).
std::vector<double> DistancesToSurface(const TriMesh& mesh, const std::vector<Vec3>& points);

}  // namespace mjm::geometry
