// The χ² distribution, written out so that neither the filter's gates nor the evaluation's NEES
// bounds need a statistics library.
//
// regularized_gamma_p(a, x) = P(a, x) = γ(a, x)/Γ(a), by its series for x < a + 1 and by the
// Lentz continued fraction of Q = 1 − P otherwise (Numerical Recipes §6.2), to ~1e-15.
// chi2_quantile starts from the Wilson–Hilferty approximation and refines it by Newton steps on
// P(k/2, x/2) − p, safeguarded by bisection, to a relative 1e-13.
#pragma once

namespace sb {

double regularized_gamma_p(double a, double x);
double chi2_cdf(double x, double dof);
// The x with chi2_cdf(x, dof) = p, for 0 < p < 1 and dof > 0.
double chi2_quantile(double p, double dof);

}  // namespace sb
