#include "tissues/path.hpp"

#include <cmath>
#include <stdexcept>

namespace mjm {

TissuePath::TissuePath(const Model& model, std::vector<PathPoint> points,
                       std::vector<WrapObstacle> wraps) {
  if (points.size() < 2) throw std::invalid_argument("a path needs at least two points");
  for (const PathPoint& p : points) {
    if (p.body < 0 || p.body >= static_cast<int>(model.bodies.size()))
      throw std::invalid_argument("path point on a body that does not exist");
    pts_.push_back({p.body, p.p_BoP_B - model.bodies[p.body].p_BoBcm_B});
  }
  wrap_of_segment_.assign(points.size() - 1, -1);
  for (const WrapObstacle& w : wraps) {
    if (w.segment < 0 || w.segment >= static_cast<int>(points.size()) - 1)
      throw std::invalid_argument("wrap obstacle on segment " + std::to_string(w.segment) +
                                  ", the path has " + std::to_string(points.size() - 1));
    if (wrap_of_segment_[w.segment] >= 0)
      throw std::invalid_argument("two obstacles on segment " + std::to_string(w.segment) +
                                  " (add a via point between them)");
    if (!(w.radius > 0) || !std::isfinite(w.radius))
      throw std::invalid_argument("wrap obstacle radius must be positive");
    if (w.axis_B.norm() < 1e-12) throw std::invalid_argument("cylinder axis must not be zero");
    wrap_of_segment_[w.segment] = static_cast<int>(wraps_.size());
    wraps_.push_back({w.kind, w.body, w.p_BoC_B - model.bodies[w.body].p_BoBcm_B,
                      w.axis_B.normalized(), w.radius});
  }
}

int TissuePath::Segment(const std::vector<BodyKinematics>& kin, size_t i, Leg legs[2],
                        double& arc) const {
  const P& pa = pts_[i];
  const P& pb = pts_[i + 1];
  const Vec3 A = kin[pa.body].PointW(pa.r), B = kin[pb.body].PointW(pb.r);
  arc = 0;
  legs[0] = {pa.body, pb.body, A, B};
  const int wi = wrap_of_segment_[i];
  if (wi < 0) return 1;
  const W& w = wraps_[wi];
  const BodyKinematics& ko = kin[w.body];
  const Vec3 C = ko.PointW(w.r);
  const double R = w.R;
  Vec3 a = A - C, b = B - C;
  Vec3 k = Vec3::Zero();
  double za = 0, zb = 0;
  if (w.kind == WrapObstacle::Kind::kCylinder) {
    k = ko.R_WB * w.axis;
    za = a.dot(k);
    zb = b.dot(k);
    a -= za * k;
    b -= zb * k;
  }
  const double ra = a.norm(), rb = b.norm();
  if (ra <= R || rb <= R) return 1;  // an end inside the obstacle: no wrapping defined
  const Vec3 e1 = a / ra;
  Vec3 e2;
  if (w.kind == WrapObstacle::Kind::kCylinder) {
    e2 = k.cross(e1);
  } else {
    Vec3 n = a.cross(b);
    if (n.norm() < 1e-14 * ra * rb) n = e1.unitOrthogonal();
    e2 = n.normalized().cross(e1);
  }
  double ab = std::atan2(b.dot(e2), b.dot(e1));  // angle of b from a, in (−π, π]
  if (ab < 0) {  // wrap the shorter way round: mirror the in-plane axis
    e2 = -e2;
    ab = -ab;
  }
  const double ga = std::acos(R / ra), gb = std::acos(R / rb);
  const double phi = ab - ga - gb;  // arc angle; ≤ 0: the straight segment clears the obstacle
  if (phi <= 0) return 1;
  const double ta = ga, tb = ab - gb;  // tangent-point angles
  Vec3 T1 = C + R * (std::cos(ta) * e1 + std::sin(ta) * e2);
  Vec3 T2 = C + R * (std::cos(tb) * e1 + std::sin(tb) * e2);
  arc = R * phi;
  if (w.kind == WrapObstacle::Kind::kCylinder) {
    // unroll: the axial coordinate grows linearly with the planar arc length
    const double l1 = std::sqrt(ra * ra - R * R), l2 = std::sqrt(rb * rb - R * R);
    const double Lp = l1 + arc + l2, dz = zb - za;
    T1 += (za + dz * l1 / Lp) * k;
    T2 += (za + dz * (l1 + arc) / Lp) * k;
    arc *= std::sqrt(Lp * Lp + dz * dz) / Lp;  // helix length
  }
  legs[0] = {pa.body, w.body, A, T1};
  legs[1] = {w.body, pb.body, T2, B};
  return 2;
}

TissuePath::Kinematics TissuePath::Evaluate(const Data& data) const {
  Kinematics out;
  Leg legs[2];
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    double arc;
    const int n = Segment(data.kin, i, legs, arc);
    out.length += arc;
    if (n == 2) ++out.wrapped;
    for (int j = 0; j < n; ++j) {
      const Leg& g = legs[j];
      const Vec3 d = g.p2 - g.p1;
      const double l = d.norm();
      out.length += l;
      if (l < 1e-15) continue;
      const BodyKinematics& k1 = data.kin[g.b1];
      const BodyKinematics& k2 = data.kin[g.b2];
      const Vec3 v1 = k1.v_WBcm + k1.w_WB.cross(g.p1 - k1.p_WBcm);
      const Vec3 v2 = k2.v_WBcm + k2.w_WB.cross(g.p2 - k2.p_WBcm);
      out.rate += d.dot(v2 - v1) / l;
    }
  }
  return out;
}

void TissuePath::ApplyTension(Data& data, double T, WrenchCategory c) const {
  if (T == 0) return;
  Leg legs[2];
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    double arc;
    const int n = Segment(data.kin, i, legs, arc);
    for (int j = 0; j < n; ++j) {
      const Leg& g = legs[j];
      const Vec3 d = g.p2 - g.p1;
      const double l = d.norm();
      if (l < 1e-15) continue;
      const Vec3 f = (T / l) * d;
      data.AddForce(g.b1, c, f, g.p1);
      data.AddForce(g.b2, c, -f, g.p2);
    }
  }
}

double TissuePath::InitialLength(const Model& model) const {
  std::vector<BodyKinematics> kin(model.bodies.size());
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    kin[i].R_WB = b.q_WB0.toRotationMatrix();
    kin[i].p_WBcm = b.p_WBo0 + kin[i].R_WB * b.p_BoBcm_B;
  }
  double L = 0;
  Leg legs[2];
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    double arc;
    const int n = Segment(kin, i, legs, arc);
    L += arc;
    for (int j = 0; j < n; ++j) L += (legs[j].p2 - legs[j].p1).norm();
  }
  return L;
}

}  // namespace mjm
