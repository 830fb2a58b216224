// Radial-tangential (Brown-Conrady, Kalibr "radtan", OpenCV 4-coefficient) distortion on a model
// plane: m_d = m·(1 + k1 r² + k2 r⁴) + [2 p1 x y + p2 (r² + 2x²), p1 (r² + 2y²) + 2 p2 x y].
//
// The map is injective only while the radial profile r·(1 + k1 r² + k2 r⁴) is increasing; a strong
// negative k1 folds the image back. `max_radius` is that fold radius (infinity when the profile never
// turns), and both directions treat points beyond it as invalid. Undistortion is a damped Newton
// iteration on the 2-D map that converges to a residual below 1e-15 or reports failure.
#pragma once

#include <cmath>
#include <limits>

#include "common/types.h"

namespace sb {

class RadtanDistortion {
 public:
  RadtanDistortion() = default;
  RadtanDistortion(double k1, double k2, double p1, double p2)
      : k1_(k1), k2_(k2), p1_(p1), p2_(p2), max_radius_(fold_radius(k1, k2)) {}

  double k1() const { return k1_; }
  double k2() const { return k2_; }
  double p1() const { return p1_; }
  double p2() const { return p2_; }
  // Undistorted model-plane radius where the radial profile stops increasing.
  double max_radius() const { return max_radius_; }

  // m_u -> m_d, with the 2x2 Jacobian d(m_d)/d(m_u) when requested. False beyond the fold.
  bool distort(const Vec2& m_u, Vec2* m_d, Mat2* d_md_d_mu = nullptr) const {
    const double x = m_u.x(), y = m_u.y();
    const double x2 = x * x, y2 = y * y, xy = x * y, r2 = x2 + y2;
    if (!(r2 < max_radius_ * max_radius_)) return false;
    const double rho = 1.0 + r2 * (k1_ + k2_ * r2);
    *m_d = Vec2(x * rho + 2.0 * p1_ * xy + p2_ * (r2 + 2.0 * x2),
                y * rho + p1_ * (r2 + 2.0 * y2) + 2.0 * p2_ * xy);
    if (d_md_d_mu != nullptr) {
      const double drho = 2.0 * (k1_ + 2.0 * k2_ * r2);  // d(rho)/d(r²) times 2
      const double off = xy * drho + 2.0 * p1_ * x + 2.0 * p2_ * y;
      (*d_md_d_mu) << rho + x2 * drho + 2.0 * p1_ * y + 6.0 * p2_ * x, off,
          off, rho + y2 * drho + 6.0 * p1_ * y + 2.0 * p2_ * x;
    }
    return true;
  }

  // m_d -> m_u by damped Newton from m_u = m_d. False when it does not converge to a residual below
  // kResidualTol, or when the solution lies beyond the fold.
  bool undistort(const Vec2& m_d, Vec2* m_u) const {
    constexpr int kMaxIterations = 50;
    constexpr double kResidualTol = 1e-15;
    Vec2 m = m_d;
    if (!(m.squaredNorm() < max_radius_ * max_radius_)) m *= 0.5 * max_radius_ / m.norm();
    Vec2 f;
    Mat2 J;
    if (!distort(m, &f, &J)) return false;
    Vec2 e = f - m_d;
    for (int it = 0; it < kMaxIterations; ++it) {
      if (e.norm() <= kResidualTol * (1.0 + m_d.norm())) {
        *m_u = m;
        return true;
      }
      const double det = J.determinant();
      if (!(std::abs(det) > 1e-300)) return false;
      const Vec2 step = J.inverse() * e;
      // Backtrack until the residual decreases and the iterate stays inside the injective domain.
      double lambda = 1.0;
      bool accepted = false;
      for (int ls = 0; ls < 30 && !accepted; ++ls, lambda *= 0.5) {
        const Vec2 m_try = m - lambda * step;
        Vec2 f_try;
        Mat2 J_try;
        if (!distort(m_try, &f_try, &J_try)) continue;
        const Vec2 e_try = f_try - m_d;
        if (e_try.norm() < e.norm() || e_try.norm() <= kResidualTol * (1.0 + m_d.norm())) {
          m = m_try;
          e = e_try;
          J = J_try;
          accepted = true;
        }
      }
      if (!accepted) break;
    }
    if (e.norm() <= kResidualTol * (1.0 + m_d.norm())) {
      *m_u = m;
      return true;
    }
    return false;
  }

 private:
  // Smallest r > 0 with d/dr [r (1 + k1 r² + k2 r⁴)] = 1 + 3 k1 s + 5 k2 s² = 0 (s = r²).
  static double fold_radius(double k1, double k2) {
    const double inf = std::numeric_limits<double>::infinity();
    const double a = 5.0 * k2, b = 3.0 * k1, c = 1.0;
    double s = inf;
    if (std::abs(a) < 1e-300) {
      if (b < 0.0) s = -c / b;
    } else {
      const double disc = b * b - 4.0 * a * c;
      if (disc >= 0.0) {
        const double sq = std::sqrt(disc);
        for (const double root : {(-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a)}) {
          if (root > 0.0 && root < s) s = root;
        }
      }
    }
    return std::isfinite(s) ? std::sqrt(s) : inf;
  }

  double k1_ = 0.0, k2_ = 0.0, p1_ = 0.0, p2_ = 0.0;
  double max_radius_ = std::numeric_limits<double>::infinity();
};

}  // namespace sb
