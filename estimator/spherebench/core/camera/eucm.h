// Extended Unified Camera Model (Khomutenko et al. 2016; Kalibr "eucm", [alpha beta fu fv pu pv]).
//
//   ρ = √(β (x² + y²) + z²), den = α ρ + (1 − α) z, m = (x, y)/den.
// Valid for z > −w·ρ with w = α/(1 − α) (α ≤ 0.5) or (1 − α)/α (α > 0.5). Closed-form lift,
// liftable iff α ≤ 0.5 or r² < 1/(β (2α − 1)):
//   mz = (1 − β α² r²)/(α √(1 − (2α − 1) β r²) + 1 − α), bearing = normalize(mx, my, mz).
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "spherebench/core/camera/model_params.h"

namespace sb {

class Eucm {
 public:
  static constexpr const char* kName = "eucm-none";
  static constexpr const char* kKalibrCameraModel = "eucm";
  static constexpr const char* kKalibrDistortionModel = "none";

  Eucm(std::span<const double> intrinsics, std::span<const double> distortion) {
    params::expect_count("intrinsics", intrinsics, 6, kName, "alpha beta fu fv pu pv");
    params::expect_count("distortion_coeffs", distortion, 0, kName, "");
    params::expect_range(intrinsics[0], 0.0, 1.0, true, "intrinsics", 0, "alpha");
    params::expect_positive(intrinsics[1], "intrinsics", 1, "beta");
    alpha_ = intrinsics[0];
    beta_ = intrinsics[1];
    k_ = params::focal_center(intrinsics, 2);
    w_ = alpha_ <= 0.5 ? alpha_ / (1.0 - alpha_) : (1.0 - alpha_) / alpha_;
  }

  bool project(const Vec3& p, Vec2* uv, Mat23* d_uv_d_p = nullptr) const {
    const double x = p.x(), y = p.y(), z = p.z();
    const double rho = std::sqrt(beta_ * (x * x + y * y) + z * z);
    if (!(z > -w_ * rho)) return false;
    const double den = alpha_ * rho + (1.0 - alpha_) * z;
    if (!(den > 0.0)) return false;
    const double iden = 1.0 / den;
    *uv = k_.to_pixel(Vec2(x * iden, y * iden));
    if (d_uv_d_p != nullptr) {
      const Eigen::RowVector3d dden(alpha_ * beta_ * x / rho, alpha_ * beta_ * y / rho,
                                    alpha_ * z / rho + 1.0 - alpha_);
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
    const double q = 1.0 - (2.0 * alpha_ - 1.0) * beta_ * r2;
    if (!(q > 0.0)) return false;
    const double mz = (1.0 - beta_ * alpha_ * alpha_ * r2) / (alpha_ * std::sqrt(q) + 1.0 - alpha_);
    const Vec3 b = Vec3(m.x(), m.y(), mz).normalized();
    const double rho = std::sqrt(beta_ * (b.x() * b.x() + b.y() * b.y()) + b.z() * b.z());
    if (!(b.z() > -w_ * rho)) return false;
    *bearing = b;
    return true;
  }

  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  // z = −w ρ on the unit sphere: cos θ = −w √(β/(1 − w² + β w²)).
  double max_angle_rad() const {
    const double w2 = w_ * w_;
    return std::acos(std::max(-1.0, -w_ * std::sqrt(beta_ / (1.0 - w2 + beta_ * w2))));
  }
  const FocalCenter& focal_center() const { return k_; }
  std::vector<double> intrinsics() const { return {alpha_, beta_, k_.fx(), k_.fy(), k_.cx(), k_.cy()}; }
  std::vector<double> distortion() const { return {}; }

 private:
  double alpha_ = 0.5, beta_ = 1.0, w_ = 1.0;
  FocalCenter k_;
};

}  // namespace sb
