// Spatial math: rotations, quaternions, skew matrices, rotation-vector maps.
// Conventions: R_AB maps vectors expressed in frame B to frame A; quaternions are
// Eigen's (w, x, y, z), unit, with q_AB ↔ R_AB.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace mjm {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kStandardGravity = 9.80665;  // [m/s^2], CGPM 1901

// [v]x such that [v]x w = v × w.
inline Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// exp([θ]x) as a quaternion: rotation by |θ| about θ/|θ|.
inline Quat QuatFromRotationVector(const Vec3& theta) {
  const double a = theta.norm();
  if (a < 1e-12) {
    Quat q(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
    return q.normalized();
  }
  return Quat(Eigen::AngleAxisd(a, theta / a));
}

// log(R) as a rotation vector θ with |θ| ≤ π (shortest rotation).
inline Vec3 RotationVectorFromQuat(const Quat& q_in) {
  Quat q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation, angle ≤ π
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // θ ≈ 2 v for small angles
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

// Inverse of the left Jacobian of SO(3): δθ = J_l⁻¹(θ) δφ for a left perturbation
// exp(δφ) exp(θ) = exp(θ + δθ). J_l⁻¹ = I − ½[θ]x + (1/θ² − (1+cosθ)/(2θ sinθ)) [θ]x².
inline Mat3 LeftJacobianInverse(const Vec3& theta) {
  const double a = theta.norm();
  const Mat3 S = Skew(theta);
  double c;
  if (a < 1e-4) {
    c = 1.0 / 12.0 + a * a / 720.0;  // series of the coefficient
  } else {
    c = 1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
  }
  return Mat3::Identity() - 0.5 * S + c * S * S;
}

// Cardan angles of the intrinsic x-y'-z'' sequence: R = Rx(a) Ry(b) Rz(c). [rad]
inline Vec3 CardanXYZFromRotation(const Mat3& R) {
  // R(0,2) = sin b; R(1,2) = −sin a cos b; R(2,2) = cos a cos b; R(0,1) = −cos b sin c; R(0,0) =
  // cos b cos c.
  const double b = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  const double a = std::atan2(-R(1, 2), R(2, 2));
  const double c = std::atan2(-R(0, 1), R(0, 0));
  return Vec3(a, b, c);
}

inline Mat3 RotationFromCardanXYZ(const Vec3& abc) {
  return (Eigen::AngleAxisd(abc.x(), Vec3::UnitX()) * Eigen::AngleAxisd(abc.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(abc.z(), Vec3::UnitZ()))
      .toRotationMatrix();
}

// Smallest principal moment of a symmetric inertia tensor. [kg m^2]
inline double MinPrincipalMoment(const Mat3& I) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(I, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

}  // namespace mjm
