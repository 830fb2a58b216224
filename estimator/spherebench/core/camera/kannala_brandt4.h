// Kannala-Brandt equidistant fisheye with 4 coefficients (Kalibr pinhole/equidistant, "KB4").
//
//   θ = atan2(r, z), r = √(x² + y²),  δ(θ) = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸),
//   m = δ(θ)·(x, y)/r,  uv = (fx·mx + cx, fy·my + cy).
// Because θ comes from atan2 the model is valid beyond 90° off-axis (OpenCV's cv::fisheye uses
// atan(r/z) and is only valid for z > 0). Valid while θ < θ_max, the first angle where δ stops
// increasing (π if it never does). Unprojection solves δ(θ) = ‖m‖ by safeguarded Newton and
// reports failure unless the angle has converged to better than 1e-12 rad.
#pragma once

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "spherebench/core/camera/model_params.h"

namespace sb {

class KannalaBrandt4 {
 public:
  static constexpr const char* kName = "pinhole-equi";
  static constexpr const char* kKalibrCameraModel = "pinhole";
  static constexpr const char* kKalibrDistortionModel = "equidistant";

  KannalaBrandt4(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 4, kName, "fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 4, kName, "k1 k2 k3 k4");
    k_ = params::focal_center(intrinsics, 0);
    for (int i = 0; i < 4; ++i) c_[i] = distortion[i];
    theta_max_ = find_theta_max();
    delta_max_ = delta(theta_max_);
  }

  // δ(θ) and, optionally, δ'(θ).
  double delta(double theta, double* d_delta = nullptr) const {
    const double t2 = theta * theta;
    const double poly = 1.0 + t2 * (c_[0] + t2 * (c_[1] + t2 * (c_[2] + t2 * c_[3])));
    if (d_delta != nullptr) {
      *d_delta = 1.0 + t2 * (3.0 * c_[0] + t2 * (5.0 * c_[1] + t2 * (7.0 * c_[2] + t2 * 9.0 * c_[3])));
    }
    return theta * poly;
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    const double x = p.x(), y = p.y(), z = p.z();
    const double r2 = x * x + y * y;
    const double r = std::sqrt(r2);
    if (!(r > 1e-8 * std::abs(z))) {
      // On the optical axis: the limit of δ(θ)/r is 1/z (pinhole); the back pole is undefined.
      if (!(z > 0.0)) return false;
      *uv = k_.to_pixel(Vec2(x / z, y / z));
      if (d_uv_d_p != nullptr) {
        const double iz = 1.0 / z;
        *d_uv_d_p << k_.fx() * iz, 0.0, -k_.fx() * x * iz * iz, 0.0, k_.fy() * iz, -k_.fy() * y * iz * iz;
      }
      return true;
    }
    const double theta = std::atan2(r, z);
    if (!(theta < theta_max_)) return false;
    double dd = 0.0;
    const double d = delta(theta, &dd);
    const double s = d / r;
    *uv = k_.to_pixel(Vec2(s * x, s * y));
    if (d_uv_d_p != nullptr) {
      const double R2 = r2 + z * z;
      // ∂θ/∂(x, y) = z (x, y)/(r R²), ∂θ/∂z = −r/R²; ∂s/∂r = (δ' z r/R² − δ)/r².
      const double ds_dr = (dd * z * r / R2 - d) / r2;
      const double a = ds_dr / r;  // multiplies x·x, x·y, y·y
      const double dz = -dd / R2;
      *d_uv_d_p << k_.fx() * (s + x * x * a), k_.fx() * x * y * a, k_.fx() * x * dz,
          k_.fy() * x * y * a, k_.fy() * (s + y * y * a), k_.fy() * y * dz;
    }
    return true;
  }

  bool unproject(const Vec2& uv, Vec3* bearing) const {
    bool ok = false;
    unproject_lanes<1>(&uv, bearing, &ok);
    return ok;
  }

  // Four pixels at once; used by Camera::unproject_batch. Bitwise equal to four unproject calls.
  void unproject4(const Vec2* uv, Vec3* bearing, bool* ok) const { unproject_lanes<4>(uv, bearing, ok); }

  double max_angle_rad() const { return theta_max_; }

  // Solves δ(θ) = θd on N independent lanes: kFastIterations plain Newton steps from θ = θd, run
  // iteration by iteration so that the lanes' latency chains overlap; a lane that has not
  // converged (or is out of range) falls back to the safeguarded solver.
  template <int N>
  void unproject_lanes(const Vec2* uv, Vec3* bearing, bool* ok) const {
    constexpr int kFastIterations = 3;
    constexpr double kAngleTol = 1e-13;  // rad; the 1e-12 rad contract with margin
    Vec2 m[N];
    double theta_d[N], theta[N];
    for (int l = 0; l < N; ++l) {
      m[l] = k_.to_model_plane(uv[l]);
      theta_d[l] = m[l].norm();
      theta[l] = theta_d[l];
    }
    for (int it = 0; it < kFastIterations; ++it) {
      for (int l = 0; l < N; ++l) {
        double dd = 0.0;
        const double f = delta(theta[l], &dd) - theta_d[l];
        theta[l] -= f / dd;
      }
    }
    for (int l = 0; l < N; ++l) {
      if (theta_d[l] < 1e-14) {
        bearing[l] = Vec3(m[l].x(), m[l].y(), 1.0).normalized();
        ok[l] = true;
        continue;
      }
      if (!(theta_d[l] < delta_max_)) {
        ok[l] = false;
        continue;
      }
      double dd = 0.0;
      const double f = delta(theta[l], &dd) - theta_d[l];
      const bool converged = theta[l] >= 0.0 && theta[l] < theta_max_ && dd > 0.0 &&
                             std::abs(f) / dd < kAngleTol;
      if (converged) {
        theta[l] -= f / dd;  // the polishing step, as in solve_theta
      } else if (!solve_theta(theta_d[l], &theta[l])) {
        ok[l] = false;
        continue;
      }
      const double sr = std::sin(theta[l]) / theta_d[l];
      bearing[l] = Vec3(sr * m[l].x(), sr * m[l].y(), std::cos(theta[l]));
      ok[l] = true;
    }
  }
  const FocalCenter& focal_center() const { return k_; }
  std::vector<double> intrinsics() const { return {k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {c_[0], c_[1], c_[2], c_[3]}; }

 private:
  // Solves δ(θ) = θd on [0, θ_max) by Newton, falling back to bisection inside the bracket.
  bool solve_theta(double theta_d, double* theta_out) const {
    constexpr double kAngleTol = 1e-13;  // rad; well inside the 1e-12 rad contract
    double lo = 0.0, hi = theta_max_;
    double theta = theta_d < hi ? theta_d : 0.5 * hi;
    for (int it = 0; it < 100; ++it) {
      double dd = 0.0;
      const double f = delta(theta, &dd) - theta_d;
      if (f > 0.0) hi = theta; else lo = theta;
      if (dd > 0.0 && std::abs(f) / dd < kAngleTol) {
        // One more Newton step takes the angle from 1e-13 to machine precision.
        *theta_out = theta - f / dd;
        return true;
      }
      double next = (dd > 0.0) ? theta - f / dd : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (hi - lo < kAngleTol * 1e-3) break;
      theta = next;
    }
    return false;
  }

  double find_theta_max() const {
    constexpr double kStep = 1e-3;
    double prev = 0.0;
    for (double t = kStep; t < std::numbers::pi; t += kStep) {
      double dd = 0.0;
      delta(t, &dd);
      if (!(dd > 0.0)) {
        double lo = prev, hi = t;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          delta(mid, &dd);
          (dd > 0.0 ? lo : hi) = mid;
        }
        return lo;
      }
      prev = t;
    }
    return std::numbers::pi;
  }

  FocalCenter k_;
  double c_[4] = {0.0, 0.0, 0.0, 0.0};
  double theta_max_ = std::numbers::pi;
  double delta_max_ = 0.0;
};

}  // namespace sb
