// The χ² distribution: its CDF (the regularised lower incomplete gamma function P(k/2, x/2), by
// series below a+1 and Lentz's continued fraction above) and its quantile (Wilson–Hilferty start,
// then Newton steps on the CDF; relative accuracy ~1e-12). Used by the filter's gates and by the
// NEES bounds of the evaluation.
#pragma once

namespace sb {

double chi2_cdf(double x, double dof);
double chi2_quantile(double probability, double dof);

}  // namespace sb
