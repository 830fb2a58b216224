// FOV (Devernay-Faugeras) camera, Kalibr pinhole/fov with one coefficient w (rad).
//
//   φ = atan2(2·tan(w/2)·r, z),  m = (x, y)·φ/(w·r),  uv = (fx·mx + cx, fy·my + cy).
// On the axis m → (x, y)·2 tan(w/2)/(w z). Valid everywhere except the back pole (φ < π), so rays
// past 90° off-axis project. Unprojection is closed form: φ = w·‖m‖, ray ∝ (m sin φ/(t‖m‖), cos φ)
// with t = 2 tan(w/2).
#pragma once

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "spherebench/core/camera/model_params.h"

namespace sb {

class PinholeFov {
 public:
  static constexpr const char* kName = "pinhole-fov";
  static constexpr const char* kKalibrCameraModel = "pinhole";
  static constexpr const char* kKalibrDistortionModel = "fov";

  PinholeFov(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 4, kName, "fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 1, kName, "w");
    k_ = params::focal_center(intrinsics, 0);
    params::expect_range(distortion[0], 1e-6, std::numbers::pi, true, "distortion_coeffs", 0, "w");
    w_ = distortion[0];
    t_ = 2.0 * std::tan(0.5 * w_);
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    const double x = p.x(), y = p.y(), z = p.z();
    const double r2 = x * x + y * y;
    const double r = std::sqrt(r2);
    if (!(r > 1e-8 * std::abs(z))) {
      if (!(z > 0.0)) return false;
      const double s = t_ / (w_ * z);
      *uv = k_.to_pixel(Vec2(s * x, s * y));
      if (d_uv_d_p != nullptr) {
        const double ds_dz = -s / z;
        *d_uv_d_p << k_.fx() * s, 0.0, k_.fx() * x * ds_dz, 0.0, k_.fy() * s, k_.fy() * y * ds_dz;
      }
      return true;
    }
    const double phi = std::atan2(t_ * r, z);
    const double s = phi / (w_ * r);
    *uv = k_.to_pixel(Vec2(s * x, s * y));
    if (d_uv_d_p != nullptr) {
      const double q = t_ * t_ * r2 + z * z;
      const double dphi_dr = t_ * z / q, dphi_dz = -t_ * r / q;
      const double a = (dphi_dr - phi / r) / (w_ * r2);  // multiplies x·x, x·y, y·y
      const double dz = dphi_dz / (w_ * r);
      *d_uv_d_p << k_.fx() * (s + x * x * a), k_.fx() * x * y * a, k_.fx() * x * dz,
          k_.fy() * x * y * a, k_.fy() * (s + y * y * a), k_.fy() * y * dz;
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    const Vec2 m = k_.to_model_plane(uv);
    const double rd = m.norm();
    const double phi = rd * w_;
    if (!(phi < std::numbers::pi)) return false;
    const double s = rd > 1e-14 ? std::sin(phi) / (t_ * rd) : w_ / t_;
    *bearing = Vec3(s * m.x(), s * m.y(), std::cos(phi)).normalized();
    return true;
  }

  double max_angle_rad() const { return std::numbers::pi; }
  const FocalCenter& focal_center() const { return k_; }
  std::vector<double> intrinsics() const { return {k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {w_}; }

 private:
  FocalCenter k_;
  double w_ = 1.0, t_ = 1.0;
};

}  // namespace sb
