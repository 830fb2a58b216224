// Pinhole camera, without distortion (Kalibr pinhole/none) and with radial-tangential distortion
// (Kalibr pinhole/radtan, OpenCV cv::projectPoints with 4 coefficients).
//
//   m = (x/z, y/z), m_d = radtan(m), uv = (fx·m_d.x + cx, fy·m_d.y + cy).
// Valid for z > 0 and, with distortion, inside the fold radius of the radial profile.
// Unprojection of radtan is a damped Newton iteration (see radtan_distortion.h).
#pragma once

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "spherebench/core/camera/model_params.h"
#include "spherebench/core/camera/radtan_distortion.h"

namespace sb {

// d(x/z, y/z)/dp.
inline Mat23 pinhole_plane_jacobian(const Vec3& p) {
  const double iz = 1.0 / p.z();
  Mat23 J;
  J << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  return J;
}

inline Vec3 bearing_from_plane(const Vec2& m) { return Vec3(m.x(), m.y(), 1.0).normalized(); }

class Pinhole {
 public:
  static constexpr const char* kName = "pinhole-none";
  static constexpr const char* kKalibrCameraModel = "pinhole";
  static constexpr const char* kKalibrDistortionModel = "none";

  Pinhole(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 4, kName, "fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 0, kName, "");
    k_ = params::focal_center(intrinsics, 0);
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    if (!(p.z() > 0.0)) return false;
    *uv = k_.to_pixel(Vec2(p.x() / p.z(), p.y() / p.z()));
    if (d_uv_d_p != nullptr) {
      *d_uv_d_p = pinhole_plane_jacobian(p);
      d_uv_d_p->row(0) *= k_.fx();
      d_uv_d_p->row(1) *= k_.fy();
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    *bearing = bearing_from_plane(k_.to_model_plane(uv));
    return true;
  }

  double max_angle_rad() const { return 0.5 * std::numbers::pi; }
  const FocalCenter& focal_center() const { return k_; }
  std::vector<double> intrinsics() const { return {k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {}; }

 private:
  FocalCenter k_;
};

class PinholeRadtan {
 public:
  static constexpr const char* kName = "pinhole-radtan";
  static constexpr const char* kKalibrCameraModel = "pinhole";
  static constexpr const char* kKalibrDistortionModel = "radtan";

  PinholeRadtan(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 4, kName, "fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 4, kName, "k1 k2 p1 p2");
    k_ = params::focal_center(intrinsics, 0);
    d_ = RadtanDistortion(distortion[0], distortion[1], distortion[2], distortion[3]);
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    if (!(p.z() > 0.0)) return false;
    Vec2 m_d;
    Mat2 J_d;
    if (!d_.distort(Vec2(p.x() / p.z(), p.y() / p.z()), &m_d, d_uv_d_p ? &J_d : nullptr)) {
      return false;
    }
    *uv = k_.to_pixel(m_d);
    if (d_uv_d_p != nullptr) {
      *d_uv_d_p = J_d * pinhole_plane_jacobian(p);
      d_uv_d_p->row(0) *= k_.fx();
      d_uv_d_p->row(1) *= k_.fy();
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    Vec2 m;
    if (!d_.undistort(k_.to_model_plane(uv), &m)) return false;
    *bearing = bearing_from_plane(m);
    return true;
  }

  // Four pixels at once (see RadtanDistortion::undistort4); used by Camera::unproject_batch.
  void unproject4(const Vec2* uv, Vec3* bearing, bool* ok) const {
    Vec2 m_d[4], m[4];
    for (int l = 0; l < 4; ++l) m_d[l] = k_.to_model_plane(uv[l]);
    d_.undistort4(m_d, m, ok);
    for (int l = 0; l < 4; ++l) {
      if (ok[l]) bearing[l] = bearing_from_plane(m[l]);
    }
  }

  double max_angle_rad() const { return std::atan(d_.max_radius()); }
  const FocalCenter& focal_center() const { return k_; }
  const RadtanDistortion& distortion_model() const { return d_; }
  std::vector<double> intrinsics() const { return {k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {d_.k1(), d_.k2(), d_.p1(), d_.p2()}; }

 private:
  FocalCenter k_;
  RadtanDistortion d_;
};

}  // namespace sb
