// Central-difference Jacobians for checking analytic derivatives.
//
// Central differences have truncation error O(h²·f''') and round-off O(ε·|f|/h); the step sizes
// used by the tests are chosen so that both stay several orders below the 1e-6 relative tolerance.
#pragma once

#include <Eigen/Core>

#include <algorithm>

namespace sb::test {

// d f / d x at x by central differences with step h per coordinate; f returns false where it is
// not defined (the Jacobian is then reported as not computable through `ok`).
template <int Out, int In, typename F>
Eigen::Matrix<double, Out, In> numeric_jacobian(F f, const Eigen::Matrix<double, In, 1>& x, double h,
                                                bool* ok) {
  Eigen::Matrix<double, Out, In> J;
  *ok = true;
  for (int i = 0; i < In; ++i) {
    Eigen::Matrix<double, In, 1> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    Eigen::Matrix<double, Out, 1> fp, fm;
    if (!f(xp, &fp) || !f(xm, &fm)) {
      *ok = false;
      return J;
    }
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

// d f / d x by Ridders' method: central differences at steps h, h/1.4, h/1.4², … extrapolated to
// zero step in a Neville tableau, keeping the estimate with the smallest error. It adapts to the
// local curvature, so it stays accurate close to singular boundaries where a fixed step fails.
template <int Out, int In, typename F>
Eigen::Matrix<double, Out, In> ridders_jacobian(F f, const Eigen::Matrix<double, In, 1>& x, double h,
                                                bool* ok) {
  using VecOut = Eigen::Matrix<double, Out, 1>;
  constexpr int kTable = 10;
  constexpr double kShrink = 1.4, kShrink2 = kShrink * kShrink, kSafe = 2.0;
  Eigen::Matrix<double, Out, In> J;
  *ok = true;
  for (int c = 0; c < In; ++c) {
    auto central = [&](double step, VecOut* d) {
      Eigen::Matrix<double, In, 1> xp = x, xm = x;
      xp[c] += step;
      xm[c] -= step;
      VecOut fp, fm;
      if (!f(xp, &fp) || !f(xm, &fm)) return false;
      *d = (fp - fm) / (2.0 * step);
      return true;
    };
    VecOut a[kTable][kTable];
    double step = h, err = 1e300;
    // Near the edge of f's domain the first step may leave it: shrink it until both sides exist.
    int shrinks = 0;
    while (!central(step, &a[0][0])) {
      if (++shrinks > 6) {
        *ok = false;
        return J;
      }
      step *= 0.1;
    }
    VecOut best = a[0][0];
    for (int i = 1; i < kTable; ++i) {
      step /= kShrink;
      if (!central(step, &a[0][i])) break;
      double fac = kShrink2;
      for (int j = 1; j <= i; ++j) {
        a[j][i] = (a[j - 1][i] * fac - a[j - 1][i - 1]) / (fac - 1.0);
        fac *= kShrink2;
        const double e = std::max((a[j][i] - a[j - 1][i]).norm(), (a[j][i] - a[j - 1][i - 1]).norm());
        if (e <= err) {
          err = e;
          best = a[j][i];
        }
      }
      if ((a[i][i] - a[i - 1][i - 1]).norm() >= kSafe * err) break;
    }
    J.col(c) = best;
  }
  return J;
}

// max |A − B| relative to max |A| (the analytic one), guarded against an all-zero A.
template <typename A, typename B>
double relative_error(const A& analytic, const B& numeric) {
  const double scale = std::max(analytic.cwiseAbs().maxCoeff(), 1e-300);
  return (analytic - numeric).cwiseAbs().maxCoeff() / scale;
}

}  // namespace sb::test
