// SO(3) helpers: the hat operator, the exponential and logarithm maps, and a few small Lie-group
// identities the filter needs. Rotations are 3×3 matrices; Exp/Log follow the Rodrigues formula with
// Taylor expansions near the identity (exact to double precision for ‖φ‖ < 1e-5).
#pragma once

#include <cmath>

#include "spherebench/core/common/types.h"

namespace sb {

// [v]× such that [v]× w = v × w.
inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Exp(φ) = I + sin θ/θ [φ]× + (1 − cos θ)/θ² [φ]×², θ = ‖φ‖.
inline Mat3 so3_exp(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 S = skew(phi);
  double a, b;
  if (theta2 < 1e-10) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Mat3::Identity() + a * S + b * S * S;
}

// Log(R) ∈ ℝ³ with ‖Log(R)‖ ≤ π (through the quaternion: accurate near 0 and near π).
inline Vec3 so3_log(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // θ ≈ 2 s
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

}  // namespace sb
