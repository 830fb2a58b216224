#include "spherebench/vio/frontend/depth_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sb::frontend {

double Seed::sigma() const { return std::sqrt(sigma2); }

Seed seed_from_interval(const InverseDepthInterval& range, const DepthFilterOptions& options) {
  if (!(range.max > range.min) || range.min < 0.0) {
    throw std::invalid_argument("seed_from_interval: expected an interval with max > min >= 0");
  }
  Seed s;
  s.rho_min = range.min;
  s.rho_max = range.max;
  s.mu = 0.5 * (range.min + range.max);
  s.sigma2 = range.length() * range.length() / 36.0;
  s.a = options.init_a;
  s.b = options.init_b;
  return s;
}

Seed seed_from_triangulation(double rho, double sigma_rho, const InverseDepthInterval& range,
                             const DepthFilterOptions& options) {
  if (!(rho > 0.0) || !(sigma_rho > 0.0)) {
    throw std::invalid_argument("seed_from_triangulation: expected rho > 0 and sigma_rho > 0");
  }
  Seed s;
  s.rho_min = std::min(range.min, rho);
  s.rho_max = std::max(range.max, rho);
  if (!(s.rho_max > s.rho_min)) s.rho_max = s.rho_min + 6.0 * sigma_rho;
  s.mu = rho;
  s.sigma2 = sigma_rho * sigma_rho;
  s.a = options.init_a;
  s.b = options.init_b;
  return s;
}

void update_seed(double z, double tau, Seed* seed) {
  Seed& s = *seed;
  const double tau2 = tau * tau;
  const double norm_scale = std::sqrt(s.sigma2 + tau2);
  const double s2 = 1.0 / (1.0 / s.sigma2 + 1.0 / tau2);
  const double m = s2 * (s.mu / s.sigma2 + z / tau2);
  const double d = (z - s.mu) / norm_scale;
  const double gauss = std::exp(-0.5 * d * d) / (norm_scale * std::sqrt(2.0 * std::numbers::pi));
  double c1 = s.a / (s.a + s.b) * gauss;
  double c2 = s.b / (s.a + s.b) / s.rho_range();
  const double total = c1 + c2;
  c1 /= total;
  c2 /= total;
  const double f = c1 * (s.a + 1.0) / (s.a + s.b + 1.0) + c2 * s.a / (s.a + s.b + 1.0);
  const double e = c1 * (s.a + 1.0) * (s.a + 2.0) / ((s.a + s.b + 1.0) * (s.a + s.b + 2.0)) +
                   c2 * s.a * (s.a + 1.0) / ((s.a + s.b + 1.0) * (s.a + s.b + 2.0));
  const double mu_new = c1 * m + c2 * s.mu;
  s.sigma2 = c1 * (s2 + m * m) + c2 * (s.sigma2 + s.mu * s.mu) - mu_new * mu_new;
  s.mu = mu_new;
  s.a = (e - f) / (f - e / f);
  s.b = s.a * (1.0 - f) / f;
  ++s.updates;
}

void record_failure(Seed* seed) {
  seed->b += 1.0;
  ++seed->failures;
}

bool is_converged(const Seed& seed, const DepthFilterOptions& options) {
  return seed.sigma() < options.convergence_fraction * seed.rho_range();
}

bool is_diverged(const Seed& seed) {
  return !(seed.mu > 0.0) || !std::isfinite(seed.sigma2) || seed.mu > 2.0 * seed.rho_max + seed.rho_range();
}

double inverse_range_tau(const Vec3& bearing_ref, const Vec3& t_ref_cur, double range_m, double angle_error_rad) {
  constexpr double kNoInformation = std::numeric_limits<double>::infinity();
  const double t_norm = t_ref_cur.norm();
  if (t_norm <= 0.0) return kNoInformation;
  const Vec3 f = bearing_ref.normalized();
  const Vec3 a = f * range_m - t_ref_cur;  // the point seen from the current camera centre
  const double a_norm = a.norm();
  const double alpha = std::acos(std::clamp(f.dot(t_ref_cur) / t_norm, -1.0, 1.0));
  const double beta = std::acos(std::clamp(a.dot(-t_ref_cur) / (t_norm * a_norm), -1.0, 1.0));
  const double beta_plus = beta + angle_error_rad;
  const double gamma_plus = std::numbers::pi - alpha - beta_plus;
  // The turned ray must still meet the reference ray in front of both centres.
  if (!(gamma_plus > 0.0) || std::sin(alpha) < 1e-12) return kNoInformation;
  const double range_plus = t_norm * std::sin(beta_plus) / std::sin(gamma_plus);
  const double tau_r = range_plus - range_m;
  if (!(range_m - tau_r > 0.0)) return kNoInformation;  // the error reaches the parallax
  return 0.5 * (1.0 / (range_m - tau_r) - 1.0 / (range_m + tau_r));
}

}  // namespace sb::frontend
