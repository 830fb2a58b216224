// The whole filter against simulation truth (measurements synthesised from the exact trajectory and
// landmarks, no rendering; tests/support/truth_vio.h): it stays at truth with perfect data, its
// covariance tells the truth about its error over 20 seeds, and it rejects outlier bearings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <tuple>

#include "spherebench/eval/chi2.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

struct MaxError {
  double pos_m = 0.0, theta_rad = 0.0;
};

MaxError max_error(const test::FilterRun& r) {
  MaxError m;
  for (std::size_t i = 0; i < r.t_ns.size(); ++i) {
    m.pos_m = std::max(m.pos_m, r.err_pos_m[i]);
    m.theta_rad = std::max(m.theta_rad, r.err_theta_rad[i]);
  }
  return m;
}

void check_zero_noise(const std::string& preset) {
  test::TruthVioConfig c;
  c.preset = preset;
  c.duration_s = 10.0;
  c.pixel_sigma_px = 0.0;
  c.imu_noise = false;
  const test::TruthVio d = test::make_truth_vio(c);
  EskfOptions o;  // the filter still weights bearings with its default 1 px
  const test::FilterRun off = test::run_filter(d, o, test::default_P0(), 0, /*vision=*/false);
  const test::FilterRun on = test::run_filter(d, o, test::default_P0(), 0, /*vision=*/true);
  const MaxError e_off = max_error(off), e_on = max_error(on);
  std::printf("[ figures ] %s, 10 s, perfect IMU and bearings: max error vision off %.2e m / %.2e rad (the IMU "
              "discretisation floor), vision on %.2e m / %.2e rad; %ld landmark updates\n",
              preset.c_str(), e_off.pos_m, e_off.theta_rad, e_on.pos_m, e_on.theta_rad, on.stats.landmarks_used);
  EXPECT_GT(on.stats.landmarks_used, 100);
  // Vision must not pull the estimate off truth: it stays at the discretisation floor, which is
  // itself sub-millimetre (4th-order integration at 200 Hz, ~1e-8 m over 10 s).
  EXPECT_LT(e_on.pos_m, 1e-4);
  EXPECT_LT(e_on.theta_rad, 1e-5);
  EXPECT_LT(e_on.pos_m, 10.0 * e_off.pos_m + 1e-6);
}

TEST(EskfClosedLoop, ZeroNoiseStaysAtTruthForEurocStereo) {
  EXPECT_NO_FATAL_FAILURE(check_zero_noise("euroc_stereo"));
}
TEST(EskfClosedLoop, ZeroNoiseStaysAtTruthForSeekerOmni4) {
  EXPECT_NO_FATAL_FAILURE(check_zero_noise("seeker_omni4"));
}
TEST(EskfClosedLoop, ZeroNoiseStaysAtTruthForHeteroMix) {
  EXPECT_NO_FATAL_FAILURE(check_zero_noise("hetero_mix"));
}

struct MonteCarlo {
  double nees_theta = 0.0, nees_pos = 0.0, nees_full = 0.0;  // time averages of the run averages
  double inside_theta = 0.0, inside_pos = 0.0;               // fraction of frames inside the bounds
  double rmse_pos_m = 0.0;
};

MonteCarlo monte_carlo(ObservationPolicy policy, int runs, double duration_s) {
  test::TruthVioConfig c;
  c.duration_s = duration_s;
  EskfOptions o;
  o.policy = policy;
  std::vector<double> t, p, f;
  double se = 0.0;
  long samples = 0;
  for (int s = 1; s <= runs; ++s) {
    c.seed = static_cast<std::uint64_t>(s);
    const test::TruthVio d = test::make_truth_vio(c);
    const test::FilterRun r = test::run_filter(d, o, test::default_P0(), 1000 + static_cast<std::uint64_t>(s));
    if (t.empty()) t.assign(r.t_ns.size(), 0.0), p = t, f = t;
    for (std::size_t i = 0; i < r.t_ns.size(); ++i) {
      t[i] += r.nees_theta[i] / runs;
      p[i] += r.nees_pos[i] / runs;
      f[i] += r.nees_full[i] / runs;
      se += r.err_pos_m[i] * r.err_pos_m[i];
      ++samples;
    }
  }
  MonteCarlo m;
  const double n = static_cast<double>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    m.nees_theta += t[i] / n;
    m.nees_pos += p[i] / n;
    m.nees_full += f[i] / n;
    // The run average of a 3-dof NEES lies in its 95 % interval (20 runs: [2.02, 4.16]).
    const eval::Chi2Interval b = eval::averaged_nees_interval(3, runs);
    m.inside_theta += (t[i] >= b.lower && t[i] <= b.upper) ? 1.0 / n : 0.0;
    m.inside_pos += (p[i] >= b.lower && p[i] <= b.upper) ? 1.0 / n : 0.0;
  }
  m.rmse_pos_m = std::sqrt(se / static_cast<double>(samples));
  return m;
}

TEST(EskfConsistency, OnceModeNeesIsInsideTheChiSquareBoundsOverTwentySeeds) {
  const MonteCarlo once = monte_carlo(ObservationPolicy::once, 20, 20.0);
  std::printf("[ figures ] once, 20 seeds x 20 s, seeker_omni4, 1 px: mean NEES orientation %.2f, position %.2f, "
              "full 15-dof %.2f; frames inside the 95%% bounds: orientation %.0f%%, position %.0f%%; position "
              "RMSE %.4f m\n",
              once.nees_theta, once.nees_pos, once.nees_full, 100 * once.inside_theta, 100 * once.inside_pos,
              once.rmse_pos_m);
  // Issue 5 §9: the average NEES of 20 runs of a 3-dof error inside its 95 % χ² bounds, [2.02,
  // 4.16] (the issue rounds the upper one to 4.17); for the 15-dof state [12.7, 17.5].
  const eval::Chi2Interval b3 = eval::averaged_nees_interval(3, 20), b15 = eval::averaged_nees_interval(15, 20);
  EXPECT_GE(once.nees_theta, b3.lower);
  EXPECT_LE(once.nees_theta, b3.upper);
  EXPECT_GE(once.nees_pos, b3.lower);
  EXPECT_LE(once.nees_pos, b3.upper);
  EXPECT_GE(once.nees_full, b15.lower);
  EXPECT_LE(once.nees_full, b15.upper);
  // Frame by frame the run average falls inside the bounds 95 % of the time for a consistent
  // filter; successive frames are correlated, so allow down to 80 %.
  EXPECT_GE(once.inside_theta, 0.8);
  EXPECT_GE(once.inside_pos, 0.8);
}

TEST(EskfConsistency, WindowModeReusesObservationsAndIsOverConfident) {
  const MonteCarlo once = monte_carlo(ObservationPolicy::once, 5, 10.0),
                   window = monte_carlo(ObservationPolicy::window, 5, 10.0);
  std::printf("[ figures ] 5 seeds x 10 s: window mode mean NEES orientation %.2f, position %.2f, full %.2f, "
              "position RMSE %.4f m; once mode %.2f, %.2f, %.2f, %.4f m\n",
              window.nees_theta, window.nees_pos, window.nees_full, window.rmse_pos_m, once.nees_theta, once.nees_pos,
              once.nees_full, once.rmse_pos_m);
  // Re-stacking every window observation each frame counts information up to N times: the
  // covariance shrinks more than the error, so the NEES is higher than in `once` mode.
  EXPECT_GT(window.nees_full, once.nees_full);
  EXPECT_LT(window.rmse_pos_m, 0.05);  // still a working estimator (once mode: ~1 cm)
}

TEST(EskfOutliers, RejectsAtLeast95PercentOfRandomBearings) {
  test::TruthVioConfig c;
  c.duration_s = 10.0;
  c.outlier_fraction = 0.10;
  const test::TruthVio d = test::make_truth_vio(c);
  const test::FilterRun r = test::run_filter(d, EskfOptions{}, test::default_P0(), 77);
  std::set<std::tuple<TimeNs, int, int>> rejected;
  for (const FrameResult& fr : r.results)
    for (const ObservationRef& o : fr.rejected) rejected.insert({o.t_ns, o.cam, o.id});
  long outliers = 0, outliers_rejected = 0, inliers = 0, inliers_rejected = 0;
  for (const test::TruthVioFrame& f : d.frames) {
    for (std::size_t i = 0; i < f.observations.size(); ++i) {
      const bool hit = rejected.count({f.t_ns, f.observations[i].cam, f.observations[i].id}) > 0;
      if (f.outlier[i]) {
        ++outliers;
        outliers_rejected += hit ? 1 : 0;
      } else {
        ++inliers;
        inliers_rejected += hit ? 1 : 0;
      }
    }
  }
  const double frac = static_cast<double>(outliers_rejected) / static_cast<double>(outliers);
  std::printf("[ figures ] 10 %% outliers, 10 s: %ld of %ld outlier bearings rejected (%.1f %%), %.2f %% of inliers "
              "rejected; final position error %.4f m\n",
              outliers_rejected, outliers, 100 * frac, 100.0 * static_cast<double>(inliers_rejected) / static_cast<double>(inliers),
              r.err_pos_m.back());
  EXPECT_GT(outliers, 1000);
  EXPECT_GE(frac, 0.95);  // issue 5 §9
  EXPECT_LT(r.err_pos_m.back(), 0.05);
}

}  // namespace
}  // namespace sb::eskf
