// Radial-tangential (Brown-Conrady, Kalibr "radtan", OpenCV 4-coefficient) distortion on a model
// plane: m_d = m·(1 + k1 r² + k2 r⁴) + [2 p1 x y + p2 (r² + 2x²), p1 (r² + 2y²) + 2 p2 x y].
//
// The map is injective only while the radial profile r·(1 + k1 r² + k2 r⁴) is increasing; a strong
// negative k1 folds the image back. `max_radius` is that fold radius (infinity when the profile never
// turns), and both directions treat points beyond it as invalid. Undistortion is a damped Newton
// iteration on the 2-D map that converges to a residual below 1e-14 or reports failure.
#pragma once

#include <cmath>
#include <limits>

#include "spherebench/core/common/types.h"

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
    if (!(m_u.squaredNorm() < max_radius_ * max_radius_)) return false;
    evaluate(m_u, m_d, d_md_d_mu);
    return true;
  }

  // The distortion polynomial itself, without the domain check.
  void evaluate(const Vec2& m_u, Vec2* m_d, Mat2* d_md_d_mu = nullptr) const {
    const double x = m_u.x(), y = m_u.y();
    const double x2 = x * x, y2 = y * y, xy = x * y, r2 = x2 + y2;
    const double rho = 1.0 + r2 * (k1_ + k2_ * r2);
    *m_d = Vec2(x * rho + 2.0 * p1_ * xy + p2_ * (r2 + 2.0 * x2),
                y * rho + p1_ * (r2 + 2.0 * y2) + 2.0 * p2_ * xy);
    if (d_md_d_mu != nullptr) {
      const double drho = 2.0 * (k1_ + 2.0 * k2_ * r2);  // d(rho)/d(r²) times 2
      const double off = xy * drho + 2.0 * p1_ * x + 2.0 * p2_ * y;
      (*d_md_d_mu) << rho + x2 * drho + 2.0 * p1_ * y + 6.0 * p2_ * x, off,
          off, rho + y2 * drho + 6.0 * p1_ * y + 2.0 * p2_ * x;
    }
  }

  // m_d -> m_u by damped Newton from m_u = m_d. Each accepted step reuses its own evaluation; a
  // step is halved only when it would increase the residual or leave the injective domain. Stops
  // when the step is at rounding level, then accepts only a residual below kResidualTol (≈1e-14 rad
  // on the model plane, inside the 1e-12 rad contract). False when that is not reached.
  bool undistort(const Vec2& m_d, Vec2* m_u) const {
    constexpr int kMaxIterations = 30, kMaxHalvings = 12;
    constexpr double kStepTol = 1e-15;
    const double scale2 = (1.0 + m_d.norm()) * (1.0 + m_d.norm());
    Vec2 m = fixed_point_start(m_d);
    // Fast path: a fixed number of plain Newton steps has no data-dependent branches, so the CPU
    // overlaps consecutive points; it is accepted only if the final residual is converged.
    {
      bool converged = false;
      fast_newton<1>(&m_d, m_u, &converged);
      if (converged) return true;
    }
    // Robust path: damped Newton inside the injective domain.
    if (!(m.squaredNorm() < max_radius_ * max_radius_)) m *= 0.5 * max_radius_ / m.norm();
    Vec2 f;
    Mat2 J;
    if (!distort(m, &f, &J)) return false;
    double err2 = (f - m_d).squaredNorm();
    for (int it = 0; it < kMaxIterations && err2 > 0.0; ++it) {
      const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
      if (!(std::abs(det) > 1e-300)) return false;
      const Vec2 e = f - m_d;
      const double inv = 1.0 / det;
      const Vec2 step(inv * (J(1, 1) * e.x() - J(0, 1) * e.y()), inv * (J(0, 0) * e.y() - J(1, 0) * e.x()));
      const double step2 = step.squaredNorm();
      if (step2 <= kStepTol * kStepTol * scale2) break;  // converged to rounding level
      double lambda = 1.0;
      bool accepted = false;
      for (int h = 0; h < kMaxHalvings && !accepted; ++h) {
        if (h > 0) lambda *= 0.5;
        const Vec2 m_try = m - lambda * step;
        Vec2 f_try;
        Mat2 J_try;
        if (!distort(m_try, &f_try, &J_try)) continue;
        const double err2_try = (f_try - m_d).squaredNorm();
        if (err2_try <= err2) {
          m = m_try;
          f = f_try;
          J = J_try;
          err2 = err2_try;
          accepted = true;
        }
      }
      if (!accepted || lambda * lambda * step2 <= kStepTol * kStepTol * scale2) break;
    }
    if (!(err2 <= kResidualTol * kResidualTol * scale2)) return false;
    *m_u = m;
    return true;
  }

  // Four points at once, for batch unprojection: the fast path runs on four independent lanes so
  // that the CPU overlaps their latency chains; a lane that has not converged is redone by
  // undistort(). Results are bitwise equal to four undistort() calls.
  void undistort4(const Vec2* m_d, Vec2* m_u, bool* ok) const {
    bool fast[4];
    fast_newton<4>(m_d, m_u, fast);
    for (int l = 0; l < 4; ++l) ok[l] = fast[l] || undistort(m_d[l], &m_u[l]);
  }

 private:
  static constexpr double kResidualTol = 1e-14;

  // One fixed-point step from m_d, m = (m_d − tangential(m_d))/ρ(m_d): it removes most of the
  // radial distortion, so Newton needs one iteration less than from m_d.
  Vec2 fixed_point_start(const Vec2& m_d) const {
    const double x = m_d.x(), y = m_d.y(), r2 = x * x + y * y;
    const double rho = 1.0 + r2 * (k1_ + k2_ * r2);
    const double tx = 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x);
    const double ty = p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y;
    if (!(rho > 0.0)) return m_d;
    return Vec2((x - tx) / rho, (y - ty) / rho);
  }

  // kFastIterations plain Newton steps from the fixed-point start on N independent lanes,
  // iteration by iteration so that the lanes' latency chains overlap, then one residual check per
  // lane. The arithmetic of a lane does not depend on N.
  template <int N>
  void fast_newton(const Vec2* m_d, Vec2* m_u, bool* ok) const {
    constexpr int kFastIterations = 4;
    double x[N], y[N];
    for (int l = 0; l < N; ++l) {
      const Vec2 start = fixed_point_start(m_d[l]);
      x[l] = start.x();
      y[l] = start.y();
    }
    for (int it = 0; it < kFastIterations; ++it) {
      for (int l = 0; l < N; ++l) {
        const double xx = x[l], yy = y[l];
        const double x2 = xx * xx, y2 = yy * yy, xy = xx * yy, r2 = x2 + y2;
        const double rho = 1.0 + r2 * (k1_ + k2_ * r2);
        const double ex = xx * rho + 2.0 * p1_ * xy + p2_ * (r2 + 2.0 * x2) - m_d[l].x();
        const double ey = yy * rho + p1_ * (r2 + 2.0 * y2) + 2.0 * p2_ * xy - m_d[l].y();
        const double drho = 2.0 * (k1_ + 2.0 * k2_ * r2);
        const double off = xy * drho + 2.0 * p1_ * xx + 2.0 * p2_ * yy;
        const double j00 = rho + x2 * drho + 2.0 * p1_ * yy + 6.0 * p2_ * xx;
        const double j11 = rho + y2 * drho + 6.0 * p1_ * yy + 2.0 * p2_ * xx;
        const double inv = 1.0 / (j00 * j11 - off * off);
        x[l] = xx - inv * (j11 * ex - off * ey);
        y[l] = yy - inv * (j00 * ey - off * ex);
      }
    }
    for (int l = 0; l < N; ++l) {
      const Vec2 m(x[l], y[l]);
      Vec2 f;
      const double scale = 1.0 + m_d[l].norm();
      ok[l] = distort(m, &f) && (f - m_d[l]).squaredNorm() <= kResidualTol * kResidualTol * scale * scale;
      if (ok[l]) m_u[l] = m;
    }
  }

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
