// Double Sphere camera (Usenko et al. 2018; Kalibr "ds", intrinsics [xi alpha fu fv pu pv]).
//
//   d1 = ‖p‖, k = ξ d1 + z, d2 = √(x² + y² + k²), den = α d2 + (1 − α) k, m = (x, y)/den.
// Valid for z > −w2·d1 with w1 = α/(1 − α) (α ≤ 0.5) or (1 − α)/α (α > 0.5) and
// w2 = (w1 + ξ)/√(2 w1 ξ + ξ² + 1). Closed-form lift, liftable iff α ≤ 0.5 or r² < 1/(2α − 1):
//   mz = (1 − α² r²)/(α √(1 − (2α − 1) r²) + 1 − α),
//   c = (mz ξ + √(mz² + (1 − ξ²) r²))/(mz² + r²), bearing = (c mx, c my, c mz − ξ).
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "spherebench/core/camera/model_params.h"

namespace sb {

class DoubleSphere {
 public:
  static constexpr const char* kName = "ds-none";
  static constexpr const char* kKalibrCameraModel = "ds";
  static constexpr const char* kKalibrDistortionModel = "none";

  DoubleSphere(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 6, kName, "xi alpha fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 0, kName, "");
    params::expect_range(intrinsics[0], -1.0, 1.0, false, "intrinsics", 0, "xi");
    params::expect_range(intrinsics[1], 0.0, 1.0, true, "intrinsics", 1, "alpha");
    xi_ = intrinsics[0];
    alpha_ = intrinsics[1];
    k_ = params::focal_center(intrinsics, 2);
    const double w1 = alpha_ <= 0.5 ? alpha_ / (1.0 - alpha_) : (1.0 - alpha_) / alpha_;
    w2_ = (w1 + xi_) / std::sqrt(2.0 * w1 * xi_ + xi_ * xi_ + 1.0);
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    const double x = p.x(), y = p.y(), z = p.z();
    const double d1 = p.norm();
    if (!(z > -w2_ * d1) || !(d1 > 0.0)) return false;
    const double k = xi_ * d1 + z;
    const double d2 = std::sqrt(x * x + y * y + k * k);
    const double den = alpha_ * d2 + (1.0 - alpha_) * k;
    if (!(den > 0.0)) return false;
    const double iden = 1.0 / den;
    *uv = k_.to_pixel(Vec2(x * iden, y * iden));
    if (d_uv_d_p != nullptr) {
      const Eigen::RowVector3d dk(xi_ * x / d1, xi_ * y / d1, xi_ * z / d1 + 1.0);
      const Eigen::RowVector3d dd2 = (Eigen::RowVector3d(x, y, 0.0) + k * dk) / d2;
      const Eigen::RowVector3d dden = alpha_ * dd2 + (1.0 - alpha_) * dk;
      d_uv_d_p->row(0) = -k_.fx() * x * iden * iden * dden;
      d_uv_d_p->row(1) = -k_.fy() * y * iden * iden * dden;
      (*d_uv_d_p)(0, 0) += k_.fx() * iden;
      (*d_uv_d_p)(1, 1) += k_.fy() * iden;
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    const Vec2 m = k_.to_model_plane(uv);
    const double r2 = m.squaredNorm();
    const double q = 1.0 - (2.0 * alpha_ - 1.0) * r2;
    if (!(q > 0.0)) return false;
    const double mz = (1.0 - alpha_ * alpha_ * r2) / (alpha_ * std::sqrt(q) + 1.0 - alpha_);
    const double disc = mz * mz + (1.0 - xi_ * xi_) * r2;
    if (!(disc >= 0.0)) return false;
    const double c = (mz * xi_ + std::sqrt(disc)) / (mz * mz + r2);
    const Vec3 b(c * m.x(), c * m.y(), c * mz - xi_);
    // The lift is onto the sphere only inside the projection domain; outside it the round trip
    // would not hold, so such pixels are not liftable.
    if (!(b.z() > -w2_ * b.norm())) return false;
    *bearing = b.normalized();
    return true;
  }

  double xi() const { return xi_; }
  double alpha() const { return alpha_; }
  double max_angle_rad() const { return std::acos(std::max(-1.0, -w2_)); }
  const FocalCenter& focal_center() const { return k_; }
  std::vector<double> intrinsics() const { return {xi_, alpha_, k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {}; }

 private:
  double xi_ = 0.0, alpha_ = 0.5, w2_ = 1.0;
  FocalCenter k_;
};

}  // namespace sb
