// Mei unified omnidirectional camera (Kalibr "omni", intrinsics [xi fu fv pu pv]), without
// distortion (omni/none) and with radial-tangential distortion (omni/radtan, cv::omnidir).
//
//   d = ‖p‖, D = z + ξ d,  m = (x, y)/D,  m_d = radtan(m),  uv = (fx·m_d.x + cx, fy·m_d.y + cy).
// Valid for z > −w·d with w = ξ when ξ ≤ 1 and w = 1/ξ when ξ > 1 (Kalibr OmniProjection).
// Lift: r² = ‖m‖², η = (ξ + √(1 + (1 − ξ²) r²))/(1 + r²), bearing = (η mx, η my, η − ξ); for ξ > 1
// a pixel is liftable only while r² < 1/(ξ² − 1), which is the same boundary as z = −d/ξ.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "spherebench/core/camera/model_params.h"
#include "spherebench/core/camera/radtan_distortion.h"

namespace sb {
namespace mei {

inline double validity_w(double xi) { return xi <= 1.0 ? xi : 1.0 / xi; }

// Unit-sphere projection onto the Mei model plane, with d(m)/d(p).
inline bool plane(const Vec3& p, double xi, Vec2* m, Mat23* d_m_d_p) {
  const double d = p.norm();
  if (!(p.z() > -validity_w(xi) * d) || !(d > 0.0)) return false;
  const double D = p.z() + xi * d;
  const double iD = 1.0 / D;
  *m = Vec2(p.x() * iD, p.y() * iD);
  if (d_m_d_p != nullptr) {
    const Eigen::RowVector3d dD(xi * p.x() / d, xi * p.y() / d, 1.0 + xi * p.z() / d);
    d_m_d_p->row(0) = -p.x() * iD * iD * dD;
    d_m_d_p->row(1) = -p.y() * iD * iD * dD;
    (*d_m_d_p)(0, 0) += iD;
    (*d_m_d_p)(1, 1) += iD;
  }
  return true;
}

// Model plane -> unit bearing; false outside the liftable disc.
inline bool lift(const Vec2& m, double xi, Vec3* bearing) {
  const double r2 = m.squaredNorm();
  const double disc = 1.0 + (1.0 - xi * xi) * r2;
  if (!(disc > 0.0)) return false;
  const double eta = (xi + std::sqrt(disc)) / (1.0 + r2);
  *bearing = Vec3(eta * m.x(), eta * m.y(), eta - xi);
  return true;
}

// Largest off-axis angle of the projection domain, optionally limited by a plane-radius bound.
inline double max_angle(double xi, double max_plane_radius) {
  const double theta_dom = std::acos(-validity_w(xi));
  if (!std::isfinite(max_plane_radius)) return theta_dom;
  // r(θ) = sin θ/(cos θ + ξ) increases on [0, θ_dom); find r(θ) = max_plane_radius.
  auto radius = [xi](double t) { return std::sin(t) / (std::cos(t) + xi); };
  double lo = 0.0, hi = theta_dom;
  if (radius(hi * (1.0 - 1e-12)) < max_plane_radius) return theta_dom;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (radius(mid) < max_plane_radius ? lo : hi) = mid;
  }
  return lo;
}

inline double checked_xi(std::span<const double> intrinsics) {
  params::expect_range(intrinsics[0], 0.0, 1e6, false, "intrinsics", 0, "xi");
  return intrinsics[0];
}

}  // namespace mei

class Mei {
 public:
  static constexpr const char* kName = "omni-none";
  static constexpr const char* kKalibrCameraModel = "omni";
  static constexpr const char* kKalibrDistortionModel = "none";

  Mei(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 5, kName, "xi fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 0, kName, "");
    xi_ = mei::checked_xi(intrinsics);
    k_ = params::focal_center(intrinsics, 1);
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    Vec2 m;
    if (!mei::plane(p, xi_, &m, d_uv_d_p)) return false;
    *uv = k_.to_pixel(m);
    if (d_uv_d_p != nullptr) {
      d_uv_d_p->row(0) *= k_.fx();
      d_uv_d_p->row(1) *= k_.fy();
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    return mei::lift(k_.to_model_plane(uv), xi_, bearing);
  }

  double xi() const { return xi_; }
  double max_angle_rad() const { return mei::max_angle(xi_, std::numeric_limits<double>::infinity()); }
  const FocalCenter& focal_center() const { return k_; }
  std::vector<double> intrinsics() const { return {xi_, k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {}; }

 private:
  double xi_ = 0.0;
  FocalCenter k_;
};

class MeiRadtan {
 public:
  static constexpr const char* kName = "omni-radtan";
  static constexpr const char* kKalibrCameraModel = "omni";
  static constexpr const char* kKalibrDistortionModel = "radtan";

  MeiRadtan(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 5, kName, "xi fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 4, kName, "k1 k2 p1 p2");
    xi_ = mei::checked_xi(intrinsics);
    k_ = params::focal_center(intrinsics, 1);
    d_ = RadtanDistortion(distortion[0], distortion[1], distortion[2], distortion[3]);
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    Vec2 m, m_d;
    Mat23 J_m;
    Mat2 J_d;
    const bool want_j = d_uv_d_p != nullptr;
    if (!mei::plane(p, xi_, &m, want_j ? &J_m : nullptr)) return false;
    if (!d_.distort(m, &m_d, want_j ? &J_d : nullptr)) return false;
    *uv = k_.to_pixel(m_d);
    if (want_j) {
      *d_uv_d_p = J_d * J_m;
      d_uv_d_p->row(0) *= k_.fx();
      d_uv_d_p->row(1) *= k_.fy();
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    Vec2 m;
    if (!d_.undistort(k_.to_model_plane(uv), &m)) return false;
    return mei::lift(m, xi_, bearing);
  }

  double xi() const { return xi_; }
  // Four pixels at once (see RadtanDistortion::undistort4); used by Camera::unproject_batch.
  void unproject4(const Vec2* uv, Vec3* bearing, bool* ok) const {
    Vec2 m_d[4], m[4];
    for (int l = 0; l < 4; ++l) m_d[l] = k_.to_model_plane(uv[l]);
    d_.undistort4(m_d, m, ok);
    for (int l = 0; l < 4; ++l) {
      if (ok[l]) ok[l] = mei::lift(m[l], xi_, &bearing[l]);
    }
  }

  double max_angle_rad() const { return mei::max_angle(xi_, d_.max_radius()); }
  const FocalCenter& focal_center() const { return k_; }
  const RadtanDistortion& distortion_model() const { return d_; }
  std::vector<double> intrinsics() const { return {xi_, k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {d_.k1(), d_.k2(), d_.p1(), d_.p2()}; }

 private:
  double xi_ = 0.0;
  FocalCenter k_;
  RadtanDistortion d_;
};

}  // namespace sb
