// The χ² functions (estimator/eval/chi2.h) against the design's NEES bound table
// (../shared/design/estimator.md §4), printed statistical tables and closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "spherebench/eval/chi2.h"

namespace sb::eval {
namespace {

TEST(Chi2, AveragedNeesBoundsMatchTheDesignTable) {
  // The table prints two decimals (three significant digits for 15 DoF). Every entry is its exact
  // value rounded to the nearest (±0.005) except 3 DoF × 20 runs' upper bound: χ²₀.₉₇₅(60)/20 =
  // 83.29767/20 = 4.16488 (checked against the closed-form CDF of even DoF), printed 4.17. So the
  // tolerance is one unit of the last printed digit, and the exact value is checked in
  // QuantilesMatchStandardTableValues.
  struct Row {
    int dof, runs;
    double lower, upper, tol;
  };
  for (const Row& row : {Row{3, 1, 0.22, 9.35, 0.01}, Row{3, 10, 1.68, 4.70, 0.01}, Row{3, 20, 2.02, 4.17, 0.01},
                         Row{3, 50, 2.36, 3.72, 0.01}, Row{15, 20, 12.7, 17.5, 0.1}}) {
    const Chi2Interval b = averaged_nees_interval(row.dof, row.runs);
    EXPECT_NEAR(b.lower, row.lower, row.tol) << row.dof << " DoF, " << row.runs << " runs";
    EXPECT_NEAR(b.upper, row.upper, row.tol) << row.dof << " DoF, " << row.runs << " runs";
  }
  // It is chi2_interval of the total DoF divided by the runs.
  const Chi2Interval total = chi2_interval(60);
  EXPECT_DOUBLE_EQ(averaged_nees_interval(3, 20).lower, total.lower / 20.0);
  EXPECT_DOUBLE_EQ(averaged_nees_interval(3, 20).upper, total.upper / 20.0);
}

TEST(Chi2, QuantilesMatchStandardTableValues) {
  // Percentage points as printed in χ² tables, to 7 significant digits (the 60- and 300-DoF rows,
  // which the NEES bounds of 20 runs use, from the closed-form CDF of even DoF,
  // Q = e^(−x/2)·Σ_{j<k/2} (x/2)^j/j!): relative tolerance 1e-6 covers the printed rounding.
  struct Row {
    double p, dof, x;
  };
  for (const Row& r : {Row{0.95, 1, 3.841459}, Row{0.95, 2, 5.991465}, Row{0.95, 3, 7.814728},
                       Row{0.05, 1, 0.003932140}, Row{0.99, 10, 23.20925}, Row{0.025, 100, 74.22193},
                       Row{0.975, 100, 129.5612}, Row{0.5, 1, 0.4549364}, Row{0.975, 3, 9.348404},
                       Row{0.025, 3, 0.2157953}, Row{0.025, 60, 40.48175}, Row{0.975, 60, 83.29767},
                       Row{0.025, 300, 253.9123}, Row{0.975, 300, 349.8745}}) {
    EXPECT_NEAR(chi2_quantile(r.p, r.dof), r.x, 1e-6 * r.x) << "p " << r.p << " dof " << r.dof;
  }
}

TEST(Chi2, TwoDofQuantileHasItsClosedForm) {
  // χ²(2) is exponential with mean 2: the quantile is −2·ln(1 − p). The Newton iteration stops at
  // a relative 1e-13; in the upper tail the CDF is evaluated as 1 − Q, which rounds by up to
  // ~2 ulp(1) = 4.4e-16 and so moves x by that over the density (1 − p)/2 — the problem's own
  // conditioning, 1e-6 relative at p = 1 − 1e-9 (NEES bounds use p = 0.975).
  for (double p : {1e-9, 0.01, 0.3, 0.5, 0.9, 0.999, 0.999999, 1 - 1e-9}) {
    const double x = -2.0 * std::log1p(-p);
    EXPECT_NEAR(chi2_quantile(p, 2.0), x, 1e-12 * x + 4.5e-16 / (0.5 * (1.0 - p))) << p;
  }
}

TEST(Chi2, CdfInvertsTheQuantileAcrossDofAndTails) {
  for (double dof : {1.0, 2.0, 3.0, 6.0, 15.0, 60.0, 300.0, 3000.0}) {
    for (double p : {1e-6, 0.025, 0.5, 0.975, 1 - 1e-6}) {
      // P is accurate to ~1e-15 absolute; 1e-12 leaves the Newton tolerance times the density.
      EXPECT_NEAR(chi2_cdf(chi2_quantile(p, dof), dof), p, 1e-12) << "dof " << dof << " p " << p;
    }
  }
}

TEST(Chi2, RegularizedGammaMatchesClosedForms) {
  // P(1, x) = 1 − e^−x and P(1/2, x) = erf(√x), on both the series and continued-fraction branches.
  for (double x : {1e-8, 0.1, 0.9, 1.6, 5.0, 30.0}) {
    EXPECT_NEAR(regularized_gamma_p(1.0, x), -std::expm1(-x), 1e-15) << x;
    EXPECT_NEAR(regularized_gamma_p(0.5, x), std::erf(std::sqrt(x)), 1e-15) << x;
  }
  EXPECT_EQ(regularized_gamma_p(2.0, 0.0), 0.0);
}

}  // namespace
}  // namespace sb::eval
