// The seed 000 forearm as a 6-DOF multibody model (layer B): humerus fixed; ulna, wrist link
// and radius free rigid bodies with seed 001's Table 1 segment masses; every joint of the
// PR-H-R-S mechanism a tissue element, no kinematic constraint:
//   humero-ulnar: linear bushing, c_s along the ulna axis y, c_ϑ about z (the surrogate's
//     springs), k_t / k_r (penalty) in the other four directions;
//   H (distal ulna D): universal penalty joint, ulna y ⟂ wrist-link x;
//   R₂ (virtual centre C): revolute penalty joint about z, wrist link ↔ radius;
//   S (humero-radial): spherical penalty joint;
//   control spring c_φ (φ − φ*): a bushing about the ulna's y between ulna and wrist link.
// Body frames at the pose of Solve(g, s, φ) (surrogate.hpp): ulna at the elbow, wrist link at
// D, radius at C, all with the humeral axes in supination.
#pragma once

#include "mjm/core/model.hpp"
#include "mjm/forearm/surrogate.hpp"

namespace mjm::forearm {

// Seed 001 Table 1 (the ulnar and radial segments of a young adult male forearm) in their
// anatomical frames (z from distal to proximal): mass [kg], centre of mass [m], principal axes
// (columns), principal moments [kg m²].
struct Segment {
  double mass;
  Vec3 com;
  Mat3 axes;
  Vec3 moments;
};
Segment UlnarSegment();   // 0.970 kg
Segment RadialSegment();  // 0.205 kg

struct MultibodyOptions {
  double k_t = 1e6;          // penalty stiffness of the joints' points and of the locked
                             // humero-ulnar translations [N/m]
  double k_r = 1e3;          // penalty stiffness of locked rotations [N m/rad]
  double c_phi = 1.0;        // control spring [N m/rad]
  double wrist_mass = 0.02;  // the mechanism's wrist link (between H and R₂) [kg]
};

// Moments of inertia about the pronation–supination axis (the line from the humero-radial
// centre S to the distal ulna D at supination) [kg m²], I = nᵀ I_cm n + m d² per segment.
// Seed 001's point: a single merged forearm segment turning about this axis carries the
// ulna's inertia too, which the two-segment model leaves on the (non-rotating) ulna.
struct PronationInertia {
  double radius, ulna, merged;
};
PronationInertia PronationAxisInertia(const Geometry& g);

// Indices of the bodies in the built model.
enum ForearmBody { kHumerus = 0, kUlna = 1, kWrist = 2, kRadius = 3 };

// The model at the initial pose `start` with the control spring's rest at φ*.
Model BuildMultibody(const Geometry& g, const Springs& k, const MultibodyOptions& o,
                     double phi_star, const Pose& start);

// Sway ϑ [rad], axial displacement s [m] and pronation φ [rad] of a multibody state, in the
// surrogate's terms (the ulna's pose relative to the humerus, the wrist link's relative to the
// ulna).
struct MultibodyAngles {
  double s, theta, phi;
};
MultibodyAngles Measure(const Model& m, const Data& d);

}  // namespace mjm::forearm
