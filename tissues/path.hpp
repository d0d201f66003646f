// Multi-segment tissue paths: points fixed on bodies (origin, via points, insertion), and
// wrapping of a segment over an analytic obstacle fixed on a body (sphere or cylinder) — the
// path finding and wrapping of seed 002. Tension T acts along every straight leg; a wrapped
// segment passes its load to the obstacle's body at the two tangent points.
//   L = Σ |legs| + arcs,  L̇ = Σ_legs û·(v_end − v_start)  (tangent points as material points of
//   the obstacle body; the sliding terms cancel by tangency), so the wrench is exactly −T ∂L.
// Sphere: the great circle in the plane of the centre and the two points (the shortest path).
// Cylinder (infinite): the circle in the plane normal to the axis, unrolled into a helix; the
// shorter side. Ellipsoid: the path in the plane through the centre and the two points
// (tangent lines to the section ellipse, closed form, plus its arc, Gauss–Legendre); this is
// the geodesic when the ends lie in a symmetry plane and a close upper bound otherwise — there
// the legs' forces are not the exact gradient of L (documented approximation).
// Contact starts when the straight segment touches the obstacle: L and its gradient are
// continuous there.
#pragma once

#include <vector>

#include "mjm/core/model.hpp"

namespace mjm {

struct PathPoint {
  int body = -1;
  Vec3 p_BoP_B = Vec3::Zero();  // [m] in the body frame
};

struct WrapObstacle {
  enum class Kind { kSphere, kCylinder, kEllipsoid };
  Kind kind = Kind::kSphere;
  int body = -1;
  Vec3 p_BoC_B = Vec3::Zero();   // centre [m]
  Vec3 axis_B = Vec3::UnitZ();   // cylinder axis, unit, body frame
  double radius = 0;             // [m] sphere, cylinder
  Vec3 radii = Vec3::Zero();     // [m] ellipsoid semi-axes along its frame's x, y, z
  Quat q_BE = Quat::Identity();  // ellipsoid frame in the body frame
  int segment = 0;               // wraps the segment from point `segment` to `segment + 1`
};

class TissuePath {
 public:
  TissuePath(const Model& model, std::vector<PathPoint> points, std::vector<WrapObstacle> wraps);

  struct Kinematics {
    double length = 0;  // [m]
    double rate = 0;    // dL/dt [m/s]
    int wrapped = 0;    // number of obstacles in contact
  };
  Kinematics Evaluate(const Data& data) const;
  // Applies tension T [N] (positive pulls the ends together) in category c.
  void ApplyTension(Data& data, double T, WrenchCategory c) const;
  // Two tensions in two categories (e.g. elastic and damping) in one pass over the geometry.
  void ApplyTensions(Data& data, double T1, WrenchCategory c1, double T2, WrenchCategory c2) const;
  // Length at the model's initial pose.
  double InitialLength(const Model& model) const;
  // Length with every body's frame at the given pose (origin position [m], orientation).
  double LengthAtPose(const Model& model, const std::vector<Vec3>& p_WBo,
                      const std::vector<Quat>& q_WB) const;
  // Bodies the path touches (for stiffness links): first and last points.
  int first_body() const { return pts_.front().body; }
  int last_body() const { return pts_.back().body; }
  Vec3 first_offset() const { return pts_.front().r; }
  Vec3 last_offset() const { return pts_.back().r; }
  size_t num_points() const { return pts_.size(); }

 private:
  struct P {
    int body;
    Vec3 r;  // offset from the body's centre of mass, body axes
  };
  struct W {
    WrapObstacle::Kind kind;
    int body;
    Vec3 r;     // centre offset from the COM, body axes
    Vec3 axis;  // body axes
    double R;
    Mat3 Q_B;  // ellipsoid: xᵀ Q x = 1 in body axes (centre at the origin)
  };
  struct Leg {
    int b1, b2;
    Vec3 p1, p2;  // world points
  };
  // Legs and arc length of segment i at the given kinematics.
  int Segment(const std::vector<BodyKinematics>& kin, size_t i, Leg legs[2], double& arc) const;
  int EllipsoidSegment(const BodyKinematics& ko, const W& w, int body_a, int body_b, const Vec3& A,
                       const Vec3& B, const Vec3& C, Leg legs[2], double& arc) const;
  std::vector<P> pts_;
  std::vector<int> wrap_of_segment_;  // −1 or index into wraps_
  std::vector<W> wraps_;
};

}  // namespace mjm
