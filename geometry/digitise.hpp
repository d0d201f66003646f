// A simulated digitising arm (issue 22; seed 002 digitised its bones with a FARO arm: point
// clouds of more than 30 000 points per bone, with imperfect surface conditions): points on a
// closed mesh where a ball-tipped stylus can touch it, with the arm's noise, stray points and a
// patch the operator missed. Deterministic for a seed.
//
//   sampling: area-weighted triangles, uniform barycentric coordinates (√r₁ trick, Turk 1990)
//   reach: a point p with outward normal n is touched when the stylus ball, centred at
//     p + r n, does not cut the surface elsewhere: distance(p + r n, surface) ≥ 0.98 r (the 2 %
//     tolerates the facets of a smooth concave region; 0.03 mm for r = 1.5 mm). Deep concavities
//     narrower than the ball are left out, as with a real stylus.
//   noise: isotropic Gaussian, σ per coordinate
//   outliers: a share of the points lifted off the surface along n by a uniform distance in
//     [0.2, 1] × outlier_distance (the stylus triggered before touching; it cannot go inside)
//   missed patch: every point within a radius of a random surface point is left out
#pragma once

#include <cstdint>

#include "geometry/mesh_io.hpp"

namespace mjm::geometry {

struct DigitiseOptions {
  int points = 30000;              // touched points kept
  double noise = 0.05e-3;          // σ per coordinate [m]
  double outlier_percent = 0.5;    // share of the points that are outliers [%]
  double outlier_distance = 3e-3;  // their largest distance off the surface [m]
  double stylus_radius = 1.5e-3;   // ball tip (a 3 mm ball, FARO's standard probe) [m]; 0: all
  double missed_patch = 0;         // radius of the patch left out [m]; 0: none
  std::uint64_t seed = 1;
};

struct DigitiseReport {
  int kept = 0;
  int unreachable = 0;                // samples the stylus could not touch, left out
  int in_patch = 0;                   // samples inside the missed patch, left out
  int outliers = 0;                   // of the kept points
  Vec3 patch_centre = Vec3::Zero();   // [m]
  double unreachable_area_share = 0;  // of the surface's area (unreachable / all samples)
};

// Throws std::runtime_error "mesh: what" for an open or empty mesh, or when the stylus reaches
// too little of it to give the points.
PointCloud Digitise(const TriMesh& mesh, const DigitiseOptions& options,
                    DigitiseReport* report = nullptr);

// Writes a cloud by its extension: .xyz (x y z per line), .ply (ASCII vertices) or .igs/.iges
// (IGES Point entities); coordinates divided by unit [m per file unit], which for IGES must be
// one of its units (mm, m, cm, in, …). header: a comment for the file.
void WritePointCloud(const PointCloud& cloud, const std::string& path, double unit,
                     const std::string& unit_name, const std::string& header);

}  // namespace mjm::geometry
