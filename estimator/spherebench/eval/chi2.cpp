#include "spherebench/eval/chi2.h"

#include <stdexcept>

#include "spherebench/core/common/chi2.h"

namespace sb::eval {

Chi2Interval chi2_interval(int dof_total, double alpha) {
  if (dof_total < 1 || !(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("chi2_interval: needs dof_total >= 1 and 0 < alpha < 1");
  }
  const double k = static_cast<double>(dof_total);
  return {chi2_quantile(0.5 * alpha, k), chi2_quantile(1.0 - 0.5 * alpha, k)};
}

Chi2Interval averaged_nees_interval(int dof, int runs, double alpha) {
  if (dof < 1 || runs < 1) throw std::invalid_argument("averaged_nees_interval: needs dof >= 1 and runs >= 1");
  const Chi2Interval total = chi2_interval(dof * runs, alpha);
  const double n = static_cast<double>(runs);
  return {total.lower / n, total.upper / n};
}

}  // namespace sb::eval
