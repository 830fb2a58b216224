// The depth filter against known truth: the measurement noise τ against an independent
// triangulation of a ray turned by the angular error, the update against the closed-form product
// of Gaussians when outliers are ruled out, and Monte-Carlo seeds with 30 % outliers against the
// true inverse range they were drawn from.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "spherebench/vio/frontend/depth_filter.h"

namespace sb::frontend {
namespace {

// The range along bearing_ref at which the ray from the current centre, turned by angle_rad away
// from the reference centre in the epipolar plane, meets the reference ray: least squares on
// ref + s·f = cur + u·d (exact: both rays lie in the plane).
double turned_ray_range(const Vec3& f, const Vec3& t_ref_cur, double range_m, double angle_rad) {
  const Vec3 a = f * range_m - t_ref_cur;
  const Vec3 n = (-t_ref_cur).cross(a).normalized();  // turning a about n moves it away from −t
  const Vec3 d = Eigen::AngleAxisd(angle_rad, n) * a.normalized();
  Eigen::Matrix<double, 3, 2> M;
  M.col(0) = f;
  M.col(1) = -d;
  const Vec2 su = M.colPivHouseholderQr().solve(t_ref_cur);
  return su(0);
}

TEST(DepthFilterTau, EqualsTheTriangulationOfARayTurnedByTheAngularError) {
  const double angle = 1.0 / 400.0;  // 1 px of a 400 px focal length
  int degenerate = 0;
  for (const Vec3& f : {Vec3(0, 0, 1), Vec3(0.3, -0.2, 1).normalized(), Vec3(1, 0.1, 0.05).normalized()}) {
    for (const Vec3& t : {Vec3(0.1, 0, 0), Vec3(0.05, 0.02, 0.03), Vec3(0, 0.2, -0.1)}) {
      for (double r : {0.5, 2.0, 8.0}) {
        const double r_plus = turned_ray_range(f, t, r, angle), tau_r = r_plus - r;
        const double tau = inverse_range_tau(f, t, r, angle);
        if (!(r_plus > 0.0) || !(r - tau_r > 0.0)) {
          // The 1-px error exceeds this parallax: no depth information.
          EXPECT_EQ(tau, std::numeric_limits<double>::infinity()) << f.transpose() << " | " << t.transpose();
          ++degenerate;
          continue;
        }
        const double expected = 0.5 * (1.0 / (r - tau_r) - 1.0 / (r + tau_r));
        // Two closed forms of the same triangle: agreement to rounding (1e-9 relative).
        EXPECT_NEAR(tau, expected, 1e-9 * expected) << f.transpose() << " | " << t.transpose();
      }
    }
  }
  // Two of the 27 geometries put the baseline almost along a far ray (8 m, 5° of parallax or less).
  EXPECT_EQ(degenerate, 2);
}

TEST(DepthFilterTau, NoBaselineGivesNoDepthInformation) {
  const double none = std::numeric_limits<double>::infinity();
  EXPECT_EQ(inverse_range_tau(Vec3(0, 0, 1), Vec3::Zero(), 2.0, 0.002), none);
  EXPECT_EQ(inverse_range_tau(Vec3(0, 0, 1), Vec3(0, 0, 0.1), 2.0, 0.002), none);  // along the ray
}

TEST(DepthFilterSeed, FromAnIntervalIsCentredWithTheIntervalAsSixSigma) {
  const Seed s = seed_from_interval({0.1, 0.7}, {});
  EXPECT_DOUBLE_EQ(s.mu, 0.4);
  EXPECT_DOUBLE_EQ(s.sigma(), 0.1);
  EXPECT_DOUBLE_EQ(s.inlier_ratio(), 0.5);
  EXPECT_THROW(seed_from_interval({0.5, 0.5}, {}), std::invalid_argument);
  EXPECT_THROW(seed_from_interval({-0.1, 0.5}, {}), std::invalid_argument);
}

TEST(DepthFilterUpdate, WithOutliersRuledOutItIsTheProductOfGaussians) {
  Seed s = seed_from_interval({0.1, 1.0}, {});
  s.a = 1e9;  // inlier ratio 1 − 1e-9: the uniform branch carries no weight
  s.b = 1.0;
  const double mu0 = s.mu, var0 = s.sigma2, z = 0.62, tau = 0.05;
  update_seed(z, tau, &s);
  const double var = 1.0 / (1.0 / var0 + 1.0 / (tau * tau)), mu = var * (mu0 / var0 + z / (tau * tau));
  // The mixture weight of the uniform branch is ~1e-9: the same to ~1e-8 relative.
  EXPECT_NEAR(s.mu, mu, 1e-8 * mu);
  EXPECT_NEAR(s.sigma2, var, 1e-7 * var);
}

TEST(DepthFilterUpdate, AFailureIsOneMoreOutlierVote) {
  Seed s = seed_from_interval({0.1, 1.0}, {});
  record_failure(&s);
  EXPECT_DOUBLE_EQ(s.b, 11.0);
  EXPECT_EQ(s.failures, 1);
  EXPECT_LT(s.inlier_ratio(), 0.5);
}

TEST(DepthFilterUpdate, ANegativeMeanIsDiverged) {
  Seed s = seed_from_interval({0.1, 1.0}, {});
  EXPECT_FALSE(is_diverged(s));
  s.mu = -0.01;
  EXPECT_TRUE(is_diverged(s));
}

// Monte-Carlo seeds: true inverse range ρ in [0.1, 2] 1/m (0.5–10 m), an initial interval
// [0.4ρ, 2.2ρ] around it (as HOFA's range gives), 40 measurements of which 70 % are N(ρ, τ) with
// τ = 3 % of ρ and 30 % uniform over the interval.
struct MonteCarlo {
  int seeds = 0, converged = 0, within_3_sigma = 0;
  std::vector<double> relative_errors;
  std::vector<double> inlier_ratios;
};

MonteCarlo run_monte_carlo(std::uint32_t seed_value) {
  std::mt19937_64 rng(seed_value);
  std::uniform_real_distribution<double> truth(0.1, 2.0), unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const DepthFilterOptions options;
  MonteCarlo mc;
  for (int i = 0; i < 2000; ++i) {
    const double rho = truth(rng);
    Seed s = seed_from_interval({0.4 * rho, 2.2 * rho}, options);
    const double tau = 0.03 * rho;
    for (int k = 0; k < 40; ++k) {
      const double z = unit(rng) < 0.7 ? rho + tau * normal(rng) : s.rho_min + s.rho_range() * unit(rng);
      update_seed(z, tau, &s);
    }
    ++mc.seeds;
    if (!is_converged(s, options) || is_diverged(s)) continue;
    ++mc.converged;
    mc.within_3_sigma += std::abs(s.mu - rho) < 3.0 * s.sigma() ? 1 : 0;
    mc.relative_errors.push_back(std::abs(s.mu - rho) / rho);
    mc.inlier_ratios.push_back(s.inlier_ratio());
  }
  return mc;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(DepthFilterMonteCarlo, ConvergedSeedsHoldTheTrueInverseRangeWithinThreeSigma) {
  for (std::uint32_t seed_value : {1u, 2u, 3u}) {
    const MonteCarlo mc = run_monte_carlo(seed_value);
    const double converged = static_cast<double>(mc.converged) / mc.seeds;
    const double within = static_cast<double>(mc.within_3_sigma) / mc.converged;
    std::printf("[ figures ] seed %u: %d seeds, %.3f converged, |error|/sigma < 3 for %.3f, median relative error "
                "%.4f, median inlier ratio %.3f\n",
                seed_value, mc.seeds, converged, within, median(mc.relative_errors), median(mc.inlier_ratios));
    // 28 inliers of 3 % each average to ~0.6 %: σ < width/200 = 0.9 % of ρ is reached by most.
    EXPECT_GT(converged, 0.8);
    // Gaussian posterior: 99.7 % inside 3σ if the Beta–Gaussian approximation is honest; 97 % is the
    // front-end's requirement.
    EXPECT_GE(within, 0.97);
    // 3 %/√28 ≈ 0.57 % σ, median |error| ≈ 0.67σ ≈ 0.4 %: 2 % would mean outliers pulling the mean.
    EXPECT_LT(median(mc.relative_errors), 0.02);
    // The Beta posterior counts the votes: with the a = b = 10 prior and 28 inliers of 40 its mean
    // is (10 + 28)/(20 + 40) = 0.633 (measured 0.625–0.629).
    EXPECT_NEAR(median(mc.inlier_ratios), 0.633, 0.02);
  }
}

TEST(DepthFilterMonteCarlo, OnlyOutliersDoNotConverge) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int converged = 0;
  for (int i = 0; i < 500; ++i) {
    Seed s = seed_from_interval({0.2, 2.0}, {});
    for (int k = 0; k < 40; ++k) update_seed(s.rho_min + s.rho_range() * unit(rng), 0.05, &s);
    converged += is_converged(s, {}) ? 1 : 0;
  }
  // Uniform measurements have no common value: at most a rare chance cluster converges.
  EXPECT_LE(converged, 10);
}

}  // namespace
}  // namespace sb::frontend
