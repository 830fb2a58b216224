#include "common/chi2.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sb {
namespace {

// Regularised lower incomplete gamma P(a, x).
double gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < 1e-17 * std::abs(sum)) break;
    }
    return std::exp(log_prefix) * sum;
  }
  // Q(a, x) by the continued fraction (modified Lentz).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double chi2_cdf(double x, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("chi2_cdf: dof must be > 0");
  return gamma_p(0.5 * dof, 0.5 * x);
}

double chi2_quantile(double p, double dof) {
  if (!(dof > 0.0) || !(p > 0.0) || !(p < 1.0)) {
    throw std::invalid_argument("chi2_quantile: need dof > 0 and 0 < p < 1");
  }
  // Wilson–Hilferty: χ² ≈ k(1 − 2/(9k) + z√(2/(9k)))³, z the normal quantile (Acklam's rational fit
  // is overkill here: Newton below fixes the start).
  const double t = std::sqrt(-2.0 * std::log(p < 0.5 ? p : 1.0 - p));
  double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) / (1.0 + 1.432788 * t + 0.189269 * t * t +
                                                                   0.001308 * t * t * t);
  if (p < 0.5) z = -z;
  const double v = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::max(1e-6, 1.0 - v + z * std::sqrt(v)), 3.0);
  const double a = 0.5 * dof;
  for (int it = 0; it < 100; ++it) {
    const double f = chi2_cdf(x, dof) - p;
    const double log_pdf = (a - 1.0) * std::log(x) - 0.5 * x - a * std::log(2.0) - std::lgamma(a);
    const double pdf = std::exp(log_pdf);
    if (!(pdf > 0.0)) break;
    double step = f / pdf;
    // Stay positive: at most halve x per step.
    if (x - step <= 0.0) step = 0.5 * x;
    x -= step;
    if (std::abs(step) < 1e-13 * x) break;
  }
  return x;
}

}  // namespace sb
