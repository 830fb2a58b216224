// χ² bounds for consistency checks (the distribution itself is common/chi2.h).
//
// NEES bounds: the NEES of an n-DoF error averaged over N independent runs is χ²(N·n)/N when the
// filter is consistent, so its two-sided 1 − α bounds are chi2_interval(N·n, α) divided by N —
// averaged_nees_interval(n, N, α); e.g. 3 DoF, 20 runs: [2.02, 4.16].
#pragma once

#include "spherebench/core/common/chi2.h"

namespace sb::eval {

struct Chi2Interval {
  double lower = 0.0;
  double upper = 0.0;
};

// The two-sided 1 − alpha interval of a χ²(dof_total) variable: its alpha/2 and 1 − alpha/2
// quantiles.
Chi2Interval chi2_interval(int dof_total, double alpha = 0.05);
// The interval of a dof-dimensional NEES averaged over `runs` runs: chi2_interval(dof·runs)/runs.
Chi2Interval averaged_nees_interval(int dof, int runs, double alpha = 0.05);

}  // namespace sb::eval
