#include "tissues/path.hpp"

#include <Eigen/Eigenvalues>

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
    Mat3 Q = Mat3::Zero();
    if (w.kind == WrapObstacle::Kind::kEllipsoid) {
      if (!(w.radii.minCoeff() > 0) || !w.radii.allFinite())
        throw std::invalid_argument("ellipsoid radii must be positive");
      const Mat3 R = w.q_BE.normalized().toRotationMatrix();
      Q = R * w.radii.cwiseInverse().cwiseAbs2().asDiagonal() * R.transpose();
    } else if (!(w.radius > 0) || !std::isfinite(w.radius)) {
      throw std::invalid_argument("wrap obstacle radius must be positive");
    }
    if (w.axis_B.norm() < 1e-12) throw std::invalid_argument("cylinder axis must not be zero");
    wrap_of_segment_[w.segment] = static_cast<int>(wraps_.size());
    wraps_.push_back({w.kind, w.body, w.p_BoC_B - model.bodies[w.body].p_BoBcm_B,
                      w.axis_B.normalized(), w.radius, Q});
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
  if (w.kind == WrapObstacle::Kind::kEllipsoid)
    return EllipsoidSegment(ko, w, pa.body, pb.body, A, B, C, legs, arc);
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

namespace {
// Arc length of the ellipse (α cos φ, β sin φ) from φ0 to φ1 > φ0: 16-point Gauss–Legendre
// on 8 panels (relative error < 1e-12 for axis ratios up to ~10).
double EllipseArc(double al, double be, double f0, double f1) {
  static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                              0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                              0.9445750230732326, 0.9894009349916499};
  static const double wts[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                0.0622535239386479, 0.0271524594117541};
  const int panels = 8;
  const double h = (f1 - f0) / panels;
  double L = 0;
  for (int p = 0; p < panels; ++p) {
    const double mid = f0 + (p + 0.5) * h;
    for (int i = 0; i < 8; ++i)
      for (int sg : {-1, 1}) {
        const double f = mid + sg * x[i] * h / 2;
        L += wts[i] * h / 2 * std::hypot(al * std::sin(f), be * std::cos(f));
      }
  }
  return L;
}
}  // namespace

int TissuePath::EllipsoidSegment(const BodyKinematics& ko, const W& w, int body_a, int body_b,
                                 const Vec3& A, const Vec3& B, const Vec3& C, Leg legs[2],
                                 double& arc) const {
  const Vec3 a = A - C, b = B - C;
  const Mat3 Q = ko.R_WB * w.Q_B * ko.R_WB.transpose();  // world axes
  if (a.dot(Q * a) <= 1 || b.dot(Q * b) <= 1) return 1;  // an end inside
  // in-plane orthonormal basis (e1, e2) with b on the positive side of e2
  const Vec3 e1 = a.normalized();
  Vec3 n = a.cross(b);
  if (n.norm() < 1e-14 * a.norm() * b.norm()) n = e1.unitOrthogonal();
  const Vec3 e2 = n.normalized().cross(e1);
  // section ellipse [s t] M [s t]ᵀ = 1, principal axes f1, f2 (right-handed in the plane)
  Eigen::Matrix2d M;
  M << e1.dot(Q * e1), e1.dot(Q * e2), e2.dot(Q * e1), e2.dot(Q * e2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(M);
  Eigen::Matrix2d V = es.eigenvectors();
  if (V.determinant() < 0) V.col(1) = -V.col(1);
  const double al = 1 / std::sqrt(es.eigenvalues()(0)), be = 1 / std::sqrt(es.eigenvalues()(1));
  const Eigen::Vector2d a2 = V.transpose() * Eigen::Vector2d(a.dot(e1), a.dot(e2));
  const Eigen::Vector2d b2 = V.transpose() * Eigen::Vector2d(b.dot(e1), b.dot(e2));
  // tangent parameter from p: (p_x/α) cos φ + (p_y/β) sin φ = 1 → φ = atan2(B, A) ± acos(1/r)
  const double Aa = a2.x() / al, Ba = a2.y() / be, Ab = b2.x() / al, Bb = b2.y() / be;
  const double psi_a = std::atan2(Ba, Aa);
  double dpsi = std::atan2(Bb, Ab) - psi_a;  // orientation kept by the map: in (0, π)
  while (dpsi < 0) dpsi += 2 * kPi;
  const double ga = std::acos(1 / std::hypot(Aa, Ba)), gb = std::acos(1 / std::hypot(Ab, Bb));
  const double fa = psi_a + ga, fb = psi_a + dpsi - gb;
  if (fb <= fa) return 1;  // the straight segment clears the section
  auto point = [&](double f) {
    const Eigen::Vector2d q = V * Eigen::Vector2d(al * std::cos(f), be * std::sin(f));
    return Vec3(C + q.x() * e1 + q.y() * e2);
  };
  arc = EllipseArc(al, be, fa, fb);
  legs[0] = {body_a, w.body, A, point(fa)};
  legs[1] = {w.body, body_b, point(fb), B};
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
  ApplyTensions(data, T, c, 0.0, c);
}

void TissuePath::ApplyTensions(Data& data, double T1, WrenchCategory c1, double T2,
                               WrenchCategory c2) const {
  if (T1 == 0 && T2 == 0) return;
  Leg legs[2];
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    double arc;
    const int n = Segment(data.kin, i, legs, arc);
    for (int j = 0; j < n; ++j) {
      const Leg& g = legs[j];
      const Vec3 d = g.p2 - g.p1;
      const double l = d.norm();
      if (l < 1e-15) continue;
      const Vec3 u = d / l;
      for (auto [T, c] : {std::pair{T1, c1}, std::pair{T2, c2}}) {
        if (T == 0) continue;
        data.AddForce(g.b1, c, T * u, g.p1);
        data.AddForce(g.b2, c, -T * u, g.p2);
      }
    }
  }
}

double TissuePath::InitialLength(const Model& model) const {
  std::vector<Vec3> p;
  std::vector<Quat> q;
  for (const Body& b : model.bodies) p.push_back(b.p_WBo0), q.push_back(b.q_WB0);
  return LengthAtPose(model, p, q);
}

double TissuePath::LengthAtPose(const Model& model, const std::vector<Vec3>& p_WBo,
                                const std::vector<Quat>& q_WB) const {
  std::vector<BodyKinematics> kin(model.bodies.size());
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    kin[i].R_WB = q_WB[i].normalized().toRotationMatrix();
    kin[i].p_WBcm = p_WBo[i] + kin[i].R_WB * model.bodies[i].p_BoBcm_B;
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
