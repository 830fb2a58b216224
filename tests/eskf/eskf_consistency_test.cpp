// The filter's statistics against simulation truth, over many seeded runs (measurements synthesised
// from the exact trajectory and landmarks, no rendering; tests/support/truth_vio.h): over 20 seeds
// its covariance tells the truth about its error (NEES), window mode is over-confident, and it
// rejects outlier bearings, and inliers only at the gate's false-alarm rate. CTest label
// `statistical`: minutes of filtering, run in the Release tree only (too slow under the sanitizers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "spherebench/core/common/chi2.h"
#include "spherebench/eval/chi2.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

// ---- Monte Carlo consistency --------------------------------------------------------------------

// One n-dof NEES over N runs of F frames.
struct NeesFigures {
  explicit NeesFigures(int n) : dof(n) {}
  int dof;
  std::vector<double> run_average;   // per frame: the mean over the runs
  std::vector<double> time_average;  // per run: the mean over the frames
  long frames_inside = 0, frames = 0;  // single-run frames inside the one-run 95 % interval

  void add_run(const std::vector<double>& nees, int runs) {
    if (run_average.empty()) run_average.assign(nees.size(), 0.0);
    const eval::Chi2Interval one = eval::averaged_nees_interval(dof, 1);
    double sum = 0.0;
    for (std::size_t k = 0; k < nees.size(); ++k) {
      run_average[k] += nees[k] / runs;
      sum += nees[k];
      frames_inside += nees[k] >= one.lower && nees[k] <= one.upper ? 1 : 0;
    }
    frames += static_cast<long>(nees.size());
    time_average.push_back(sum / static_cast<double>(nees.size()));
  }
  double mean() const {
    double m = 0.0;
    for (const double x : time_average) m += x / static_cast<double>(time_average.size());
    return m;
  }
  double pooled_fraction_inside() const { return static_cast<double>(frames_inside) / static_cast<double>(frames); }
  // The fraction of frames whose run average lies in the N-run 95 % interval.
  double run_average_fraction_inside() const {
    const eval::Chi2Interval b = eval::averaged_nees_interval(dof, static_cast<int>(time_average.size()));
    double inside = 0.0;
    for (const double x : run_average) inside += x >= b.lower && x <= b.upper ? 1.0 : 0.0;
    return inside / static_cast<double>(run_average.size());
  }
  // The effective dof ν of one run's time average (below), from the spread of the N time averages.
  double effective_dof() const {
    const double m = mean(), N = static_cast<double>(time_average.size());
    double s2 = 0.0;
    for (const double x : time_average) s2 += (x - m) * (x - m) / (N - 1.0);
    const double n = dof, F = static_cast<double>(run_average.size());
    return std::clamp(2.0 * m * m / s2, n, F * n);
  }
  // The 1 − alpha interval of the mean of the N time averages, mean().
  //
  // Frame k's whitened error w_k = P_k^(-1/2) e_k is N(0, I_n), but frames of one run share most of
  // their error. A run's time average (1/F) Σ_k |w_k|² is then Σ_i μ_i z_i² with z_i independent
  // N(0, 1) and μ_i the eigenvalues of the correlation matrix of the stacked w over F: Σ μ_i = n
  // and 0 ≤ μ_i ≤ 1 (its n×n blocks have norm ≤ 1). Its mean is n, and its variance 2 Σ μ_i² lies
  // between 2n/F (independent frames: χ²(F·n)/F) and 2n (all frames alike: χ²(n), the single-frame
  // law). With the variance matched (Satterthwaite) it is (n/ν)·χ²(ν), ν = n²/Σ μ_i² in [n, F·n],
  // and the mean of N independent runs is (n/(N·ν))·χ²(N·ν). ν is measured as 2·m̄²/s² from the
  // runs' spread — relative to their own mean, so a covariance wrong by a constant factor does not
  // widen its own bound. At ν = n this is averaged_nees_interval(n, N), the widest bound a time
  // average can need; here ν is 5–65 (the frames of 20 s hold a few independent samples).
  eval::Chi2Interval time_average_interval(double alpha) const {
    const double nu_total = static_cast<double>(time_average.size()) * effective_dof();
    const double scale = static_cast<double>(dof) / nu_total;
    return {scale * chi2_quantile(0.5 * alpha, nu_total), scale * chi2_quantile(1.0 - 0.5 * alpha, nu_total)};
  }
};

struct MonteCarlo {
  NeesFigures theta{3}, pos{3}, full{15};
  double rmse_pos_m = 0.0;
};

MonteCarlo monte_carlo(const std::string& preset, ObservationPolicy policy, int runs, double duration_s) {
  test::TruthVioConfig c;
  c.preset = preset;
  c.duration_s = duration_s;
  EskfOptions o;
  o.policy = policy;
  MonteCarlo m;
  double se = 0.0;
  long samples = 0;
  for (int s = 1; s <= runs; ++s) {
    c.seed = static_cast<std::uint64_t>(s);
    const test::TruthVio d = test::make_truth_vio(c);
    const test::FilterRun r = test::run_filter(d, o, test::default_P0(), 1000 + static_cast<std::uint64_t>(s));
    m.theta.add_run(r.nees_theta, runs);
    m.pos.add_run(r.nees_pos, runs);
    m.full.add_run(r.nees_full, runs);
    for (const double e : r.err_pos_m) {
      se += e * e;
      ++samples;
    }
  }
  m.rmse_pos_m = std::sqrt(se / static_cast<double>(samples));
  return m;
}

void check_consistency(const std::string& preset) {
  const int runs = 20;
  const MonteCarlo mc = monte_carlo(preset, ObservationPolicy::once, runs, 20.0);
  const double alpha = 0.01;
  struct Row {
    const char* name;
    const NeesFigures& q;
  };
  for (const Row& row : {Row{"orientation", mc.theta}, Row{"position", mc.pos}, Row{"15-dof", mc.full}}) {
    const eval::Chi2Interval b = row.q.time_average_interval(alpha);
    std::printf("[ figures ] once, %d seeds x 20 s, %s, 1 px, %s NEES: time average %.2f in [%.2f, %.2f] (99 %%, "
                "effective dof per run %.1f); frames inside the one-run 95 %% interval %.1f %% (pooled), frames "
                "whose %d-run average is inside its 95 %% interval %.1f %%\n",
                runs, preset.c_str(), row.name, row.q.mean(), b.lower, b.upper, row.q.effective_dof(),
                100 * row.q.pooled_fraction_inside(), runs, 100 * row.q.run_average_fraction_inside());
    SCOPED_TRACE(row.name);
    EXPECT_GE(row.q.mean(), b.lower);
    EXPECT_LE(row.q.mean(), b.upper);
    // Each frame's NEES lies in its 95 % interval with probability 0.95. Pooled over 20
    // independent runs, the fraction's standard error (from the spread of the runs' own
    // fractions) is 0.010–0.025 at these seeds, so 0.90 is 2–5 standard errors below 0.95.
    EXPECT_GE(row.q.pooled_fraction_inside(), 0.90);
    // The run average frame by frame is a far weaker statistic: it shares its error from frame
    // to frame for seconds (position and yaw are unobservable and drift slowly), so 20 s hold
    // only a few independent samples of it. Sets of 20 out of 40 seeker_omni4 seeds score below
    // 0.90 in 10 % (orientation) to 27 % (position) of the sets and below 0.80 in 1–11 %; seeds
    // 1–20 give 0.89 for position, seeds 21–40 give 1.00.
    EXPECT_GE(row.q.run_average_fraction_inside(), 0.80);
  }
  std::printf("[ figures ] once, %s: position RMSE %.4f m\n", preset.c_str(), mc.rmse_pos_m);
}

TEST(EskfConsistency, OnceModeNeesMatchesTheCovarianceOverTwentySeedsForSeekerOmni4) {
  EXPECT_NO_FATAL_FAILURE(check_consistency("seeker_omni4"));
}
TEST(EskfConsistency, OnceModeNeesMatchesTheCovarianceOverTwentySeedsForHeteroMix) {
  EXPECT_NO_FATAL_FAILURE(check_consistency("hetero_mix"));
}

TEST(EskfConsistency, WindowModeReusesObservationsAndIsOverConfident) {
  const MonteCarlo once = monte_carlo("seeker_omni4", ObservationPolicy::once, 5, 10.0),
                   window = monte_carlo("seeker_omni4", ObservationPolicy::window, 5, 10.0);
  std::printf("[ figures ] 5 seeds x 10 s: window mode mean NEES orientation %.2f, position %.2f, full %.2f, "
              "position RMSE %.4f m; once mode %.2f, %.2f, %.2f, %.4f m\n",
              window.theta.mean(), window.pos.mean(), window.full.mean(), window.rmse_pos_m, once.theta.mean(),
              once.pos.mean(), once.full.mean(), once.rmse_pos_m);
  // Re-stacking every window observation each frame counts information up to N times: the
  // covariance shrinks more than the error, so the NEES is higher than in `once` mode.
  EXPECT_GT(window.full.mean(), once.full.mean());
  EXPECT_LT(window.rmse_pos_m, 0.05);  // still a working estimator (once mode: ~1 cm)
}

// ---- Outliers -----------------------------------------------------------------------------------

struct OutlierRun {
  long outliers = 0, outliers_rejected = 0, inliers = 0, inliers_rejected = 0;
  long gate_decisions = 0;  // landmarks the χ² gate accepted or rejected
  double final_pos_err_m = 0.0;
};

const std::uint64_t kOutlierSeeds[] = {1, 2, 3};

// 10 s with 10 % of the bearings replaced by a random pixel of the image.
OutlierRun run_with_outliers(std::uint64_t seed) {
  test::TruthVioConfig c;
  c.duration_s = 10.0;
  c.outlier_fraction = 0.10;
  c.seed = seed;
  const test::TruthVio d = test::make_truth_vio(c);
  const test::FilterRun r = test::run_filter(d, EskfOptions{}, test::default_P0(), 76 + seed);
  std::set<std::tuple<TimeNs, int, int>> rejected;
  for (const FrameResult& fr : r.results)
    for (const ObservationRef& o : fr.rejected) rejected.insert({o.t_ns, o.cam, o.id});
  OutlierRun out;
  for (const test::TruthVioFrame& f : d.frames) {
    for (std::size_t i = 0; i < f.observations.size(); ++i) {
      const bool hit = rejected.count({f.t_ns, f.observations[i].cam, f.observations[i].id}) > 0;
      if (f.outlier[i]) {
        ++out.outliers;
        out.outliers_rejected += hit ? 1 : 0;
      } else {
        ++out.inliers;
        out.inliers_rejected += hit ? 1 : 0;
      }
    }
  }
  out.gate_decisions = r.stats.landmarks_used + r.stats.landmarks_rejected_chi2;
  out.final_pos_err_m = r.err_pos_m.back();
  return out;
}

TEST(EskfOutliers, RejectsAtLeast95PercentOfRandomBearingsOnThreeSeeds) {
  for (const std::uint64_t seed : kOutlierSeeds) {
    const OutlierRun r = run_with_outliers(seed);
    const double frac = static_cast<double>(r.outliers_rejected) / static_cast<double>(r.outliers);
    std::printf("[ figures ] seed %lu, 10 %% outliers, 10 s: %ld of %ld outlier bearings rejected (%.1f %%); final "
                "position error %.4f m\n",
                static_cast<unsigned long>(seed), r.outliers_rejected, r.outliers, 100 * frac, r.final_pos_err_m);
    SCOPED_TRACE(seed);
    EXPECT_GT(r.outliers, 10000);  // 10 % of ~150k bearings
    EXPECT_GE(frac, 0.95);         // measured 98.4–98.5 %
    EXPECT_LT(r.final_pos_err_m, 0.05);  // the outliers do not derail it (without outliers: 0.8–2.8 cm)
  }
}

TEST(EskfOutliers, RejectsInliersAtAboutTheGateFalseAlarmRateOnThreeSeeds) {
  const double alpha = 1.0 - EskfOptions{}.chi2_probability;  // the per-landmark gate's false alarms
  for (const std::uint64_t seed : kOutlierSeeds) {
    const OutlierRun r = run_with_outliers(seed);
    const double rate = static_cast<double>(r.inliers_rejected) / static_cast<double>(r.inliers);
    // An inlier goes when the gate refuses its whole landmark: a clean landmark is refused with
    // probability alpha, so about alpha of the inliers go, and the count of refused landmarks is
    // binomial over the gate decisions (~11.7k in 10 s: sd 0.09 % of the rate).
    const double sd = std::sqrt(alpha * (1.0 - alpha) / static_cast<double>(r.gate_decisions));
    std::printf("[ figures ] seed %lu, 10 %% outliers, 10 s: %ld of %ld inliers rejected (%.2f %%; gate false-alarm "
                "rate %.0f %%, binomial sd %.2f %% over %ld gate decisions)\n",
                static_cast<unsigned long>(seed), r.inliers_rejected, r.inliers, 100 * rate, 100 * alpha, 100 * sd,
                r.gate_decisions);
    SCOPED_TRACE(seed);
    // Lower: 4 sd below alpha — a gate that is skipped or too loose rejects almost no inliers.
    EXPECT_GE(rate, alpha - 4.0 * sd);
    // Upper: alpha + 4 sd from the clean landmarks, plus the inliers that leave with an outlier the
    // triangulation could not single out (0.24–0.33 % more than the same seeds without outliers,
    // which reject 0.96–1.19 %): 2·alpha. Measured 1.29–1.43 % on seeds 1–3.
    EXPECT_LE(rate, 2.0 * alpha);
  }
}

}  // namespace
}  // namespace sb::eskf
