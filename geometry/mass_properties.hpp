// Mesh topology checks and mass properties of closed triangle meshes.
//   Volume, centre of mass and inertia by the divergence theorem on signed tetrahedra
//   (origin, a, b, c): V = a·(b×c)/6, ∫x dV = V (a+b+c)/4,
//   ∫x xᵀ dV = V/20 (aaᵀ + bbᵀ + ccᵀ + (a+b+c)(a+b+c)ᵀ); inertia I = tr(C) 1 − C about the origin,
//   then shifted to the centre of mass. Exact for any closed, consistently oriented polyhedron.
// Seed 001 Appendix A: scaling of mass, centre of mass and inertia along the body axes.
#pragma once

#include <string>

#include "mjm/core/trimesh.hpp"

namespace mjm::geometry {

struct Topology {
  int vertices = 0, faces = 0, edges = 0;
  int boundary_edges = 0;      // edges with one face: holes
  int nonmanifold_edges = 0;   // edges with three or more faces
  int inconsistent_edges = 0;  // edges whose two faces traverse them in the same direction
  int degenerate_faces = 0;    // repeated vertex or zero area
  int components = 0;
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
  bool oriented() const { return inconsistent_edges == 0; }
};
Topology CheckTopology(const TriMesh& mesh);

struct MassProperties {
  double volume = 0;              // [m³]
  double mass = 0;                // [kg]
  Vec3 com = Vec3::Zero();        // [m], mesh frame
  Mat3 inertia = Mat3::Zero();    // about the COM, mesh axes [kg m²]
  Vec3 principal = Vec3::Zero();  // principal moments, ascending [kg m²]
  Mat3 axes = Mat3::Identity();   // columns: principal axes in mesh axes (right-handed)
  bool reoriented = false;        // faces were inward and have been read reversed
};

// Throws std::invalid_argument, saying how to fix it, for an open, non-manifold or
// inconsistently oriented mesh. density [kg/m³] > 0.
MassProperties ComputeMassProperties(const TriMesh& mesh, double density);

// Seed 001 eqs. A.2–A.7: properties of a body scaled by r' = E r, E = diag(e), about its COM
// (m' = |E| m, r'_cm = E r_cm, J' from J component-wise).
MassProperties ScaleMassProperties(const MassProperties& p, const Vec3& e);

// Vertices scaled by E = diag(e) about the origin.
TriMesh ScaledMesh(const TriMesh& mesh, const Vec3& e);

// Smallest and mean interior angle of the faces [rad].
void FaceAngles(const TriMesh& mesh, double& min_angle, double& mean_angle);

}  // namespace mjm::geometry
