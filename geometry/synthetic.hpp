// Synthetic bone-like surfaces for tests and examples, as point clouds sampled on the zero set
// of an implicit function (a smooth union of primitives), deterministic for a given seed.
//   sphere, ellipsoid, capsule: analytic surfaces (known volume and inertia)
//   ulna, radius: tapered shafts with end bulges (olecranon / ulnar head; radial head /
//     distal radius), lengths and diameters of an adult forearm (ulna 269 mm as in seed 000),
//     and the radio-ulnar articular notches (the ulna's radial notch, the radius' sigmoid
//     notch) placed for bones 25 mm apart (seed 000's r2 = r4)
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "geometry/mesh_io.hpp"

namespace mjm::geometry {

struct NoiseSpec {
  double sigma = 0;             // Gaussian noise on every coordinate [m]
  double outlier_fraction = 0;  // extra points uniform in the enlarged bounding box
  unsigned seed = 1;
};

// Implicit solid: f(p) < 0 inside, f = 0 on the surface (not necessarily a distance).
using Implicit = std::function<double(const Vec3&)>;

Implicit SphereShape(double r);
Implicit EllipsoidShape(const Vec3& radii);
Implicit CapsuleShape(double r, double length);  // axis z, from −length/2 to +length/2
Implicit BoneShape(const std::string& name);     // "ulna" or "radius"

// n points on the zero set of f inside the box [lo, hi], by projecting random points onto it.
PointCloud SampleSurface(const Implicit& f, const Vec3& lo, const Vec3& hi, int n,
                         const NoiseSpec& noise, const std::string& label);

// Icosahedral sphere mesh of radius R [m] after `levels` midpoint subdivisions (20·4^levels
// faces), closed and outward.
TriMesh Icosphere(int levels, double R);

// Hemispherical cup (an acetabulum-like socket): the solid shell between radii r_inner and
// r_outer [m] below z = 0, centred at the origin and open towards +z, closed by a flat rim;
// `rings` latitude rings from the pole to the rim, 4·rings segments around. Closed, outward.
TriMesh HemisphericalCup(double r_inner, double r_outer, int rings);

// Closed plate: an n×n vertex grid of spacing s [m] on top (z = 0, centred on the origin) and
// on the bottom (z = −thick), the sides joined; 4(n−1)² + 8(n−1) triangles, outward.
TriMesh GridPlate(int n, double s, double thick);

// Exact tessellation of a named shape with edges of about `edge` [m]: "sphere:R" (icosphere)
// or "cup:r_inner,r_outer" (HemisphericalCup), lengths in m.
TriMesh SyntheticMesh(const std::string& spec, double edge);

// Convenience: a named shape ("sphere:R", "ellipsoid:a,b,c", "capsule:r,L", "ulna", "radius",
// lengths in m) sampled with n points.
PointCloud SyntheticCloud(const std::string& spec, int n, const NoiseSpec& noise);

}  // namespace mjm::geometry
