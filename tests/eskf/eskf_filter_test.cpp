// The whole filter against simulation truth (measurements synthesised from the exact trajectory and
// landmarks, no rendering; tests/support/truth_vio.h): with perfect data it holds a start that is
// off truth only where a VIO cannot see (yaw and translation) at the IMU floor, and from a start
// drawn from P0 it converges without its error ever outgrowing its covariance; over 20 seeds its
// covariance tells the truth about its error; it rejects outlier bearings, and inliers only at the
// gate's false-alarm rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "spherebench/core/common/chi2.h"
#include "spherebench/core/common/error.h"
#include "spherebench/eval/chi2.h"
#include "spherebench/core/geometry/so3.h"
#include "support/numeric_jacobian.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

// ---- Perfect data -------------------------------------------------------------------------------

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

// 10 s of noise-free IMU and exact bearings. The filter still assumes the preset's IMU densities
// and 1 px bearings (EskfOptions defaults).
test::TruthVio perfect_data(const std::string& preset) {
  test::TruthVioConfig c;
  c.preset = preset;
  c.duration_s = 10.0;
  c.pixel_sigma_px = 0.0;
  c.imu_noise = false;
  return test::make_truth_vio(c);
}

// What a VIO cannot observe: a rotation of the whole scene about gravity (world z) and a
// translation. On a state: R ← R_z·R, p ← R_z·p + t, v ← R_z·v (biases are body-frame quantities).
struct Gauge {
  Mat3 R_z = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  ImuState operator()(ImuState x) const {
    x.R_world_body = R_z * x.R_world_body;
    x.p_world = R_z * x.p_world + t;
    x.v_world = R_z * x.v_world;
    return x;
  }
};

// The unobservable part of a start drawn from P0: the yaw with the variance P0 gives the world-z
// component of the body-frame δθ at x0, the translation from P0's position block.
Gauge gauge_drawn_from(const Mat15& P0, const ImuState& x0, std::uint64_t seed) {
  const Vec3 z_body = x0.R_world_body.transpose() * Vec3::UnitZ();
  const double yaw_sd = std::sqrt(z_body.dot(P0.block<3, 3>(kTheta, kTheta) * z_body));
  const Eigen::LLT<Mat3> llt(P0.block<3, 3>(kPos, kPos));
  const auto n = [&](std::uint64_t i) { return standard_normal(seed, 500, 0, i); };
  Gauge g;
  g.R_z = Eigen::AngleAxisd(yaw_sd * n(0), Vec3::UnitZ()).toRotationMatrix();
  g.t = llt.matrixL() * Vec3(n(1), n(2), n(3));
  return g;
}

void check_unobservable_offset_is_held_at_the_floor(const std::string& preset) {
  const test::TruthVio d = perfect_data(preset);
  const Mat15 P0 = test::default_P0();
  const Gauge g = gauge_drawn_from(P0, d.truth_at(0), 11);
  const auto moved_truth = [&](TimeNs t_ns) { return g(d.truth_at(t_ns)); };
  const ImuState x0 = moved_truth(0);
  const EskfOptions o;
  const test::FilterRun off = test::run_filter_from(d, o, P0, x0, /*vision=*/false, moved_truth);
  const test::FilterRun on = test::run_filter_from(d, o, P0, x0, /*vision=*/true, moved_truth);
  const MaxError e_off = max_error(off), e_on = max_error(on);
  const double yaw = std::atan2(g.R_z(1, 0), g.R_z(0, 0));
  std::printf("[ figures ] %s, 10 s, perfect IMU and bearings, start off truth by yaw %.2e rad and %.2e m: max "
              "error from the moved truth vision off %.2e m / %.2e rad (the IMU floor), vision on %.2e m / %.2e "
              "rad; %ld landmark updates\n",
              preset.c_str(), yaw, g.t.norm(), e_off.pos_m, e_off.theta_rad, e_on.pos_m, e_on.theta_rad,
              on.stats.landmarks_used);
  // The offset is P0-sized, far above the floor, so a filter that pulled it anywhere would show.
  ASSERT_GT(std::abs(yaw), 1e-3);
  ASSERT_GT(g.t.norm(), 1e-3);
  EXPECT_GT(on.stats.landmarks_used, 1000);  // every rig: > 1000 updates in 10 s
  // The floor is the IMU discretisation alone (RK4 at 200 Hz over 10 s: 1.3e-8 m, 3.8e-11 rad on
  // this motion): the moved start is propagated as exactly as truth is.
  EXPECT_LT(e_off.pos_m, 1e-6);
  EXPECT_LT(e_off.theta_rad, 1e-9);
  // Bearings of the moved scene are the true bearings: vision has no residual to act on, so it
  // holds the offset and keeps the estimate at the floor. Position: vision removes most of the IMU
  // drift (on/off 0.007–0.017 measured). Orientation: the update's own rounding (~1e-10 rad,
  // 1.3–5× the floor measured) is above the tiny IMU floor, hence 100×.
  EXPECT_LE(e_on.pos_m, e_off.pos_m);
  EXPECT_LE(e_on.theta_rad, 100.0 * e_off.theta_rad);
}

TEST(EskfClosedLoop, PerfectDataHoldsAnUnobservableOffsetAtTheImuFloorForEurocStereo) {
  EXPECT_NO_FATAL_FAILURE(check_unobservable_offset_is_held_at_the_floor("euroc_stereo"));
}
TEST(EskfClosedLoop, PerfectDataHoldsAnUnobservableOffsetAtTheImuFloorForSeekerOmni4) {
  EXPECT_NO_FATAL_FAILURE(check_unobservable_offset_is_held_at_the_floor("seeker_omni4"));
}
TEST(EskfClosedLoop, PerfectDataHoldsAnUnobservableOffsetAtTheImuFloorForHeteroMix) {
  EXPECT_NO_FATAL_FAILURE(check_unobservable_offset_is_held_at_the_floor("hetero_mix"));
}

// Roll and pitch error: the horizontal part of the world-frame attitude error R_est·δθ.
double tilt_rad(const test::FilterRun& r, const test::TruthVio& d, std::size_t k) {
  const Vec15 e = boxminus(d.truth_at(r.t_ns[k]), r.estimates[k]);
  return (r.estimates[k].R_world_body * e.segment<3>(kTheta)).head<2>().norm();
}

double max_nees_ratio_after_start(const test::FilterRun& r) {
  double m = 0.0;
  for (std::size_t k = 1; k < r.t_ns.size(); ++k) m = std::max(m, r.nees_full[k] / r.nees_full[0]);
  return m;
}

void check_convergence_from_a_start_drawn_from_P0(const std::string& preset) {
  const test::TruthVio d = perfect_data(preset);
  const EskfOptions o;
  const std::uint64_t init_seed = 1;
  const test::FilterRun off = test::run_filter(d, o, test::default_P0(), init_seed, /*vision=*/false);
  const test::FilterRun on = test::run_filter(d, o, test::default_P0(), init_seed, /*vision=*/true);
  const std::size_t last = on.t_ns.size() - 1;
  const double tilt0 = tilt_rad(on, d, 0), tilt_on = tilt_rad(on, d, last), tilt_off = tilt_rad(off, d, last);
  const double ratio_on = max_nees_ratio_after_start(on), ratio_off = max_nees_ratio_after_start(off);
  std::printf("[ figures ] %s, 10 s, perfect IMU and bearings, start drawn from P0 (15-dof NEES %.2f): largest "
              "NEES / initial NEES after the start vision on %.4f, off %.4f; at 10 s %.3f on, %.3f off; roll/pitch "
              "error %.2e rad -> %.2e on, %.2e off; position error %.2e m -> %.2e on (P0's offset, "
              "unobservable)\n",
              preset.c_str(), on.nees_full[0], ratio_on, ratio_off, on.nees_full[last] / on.nees_full[0],
              off.nees_full[last] / off.nees_full[0], tilt0, tilt_on, tilt_off, on.err_pos_m[0], on.err_pos_m[last]);
  // With noise-free data the error is the initial one carried through the filter, e_k = A_k e_0,
  // and the filter's own covariance is P_k = A_k P0 A_kᵀ plus the (positive) noise it added, so
  // e_kᵀ P_k⁻¹ e_k ≤ e_0ᵀ P0⁻¹ e_0 for any gain: the error never outgrows its covariance. That
  // holds exactly for a linear filter; linearising about a state 1e-2 off truth adds terms of
  // relative size ~1e-2 (measured: at most 0.9999 on every rig, seeds 1–5).
  EXPECT_LE(ratio_on, 1.01);
  EXPECT_LE(ratio_off, 1.01);
  // Roll and pitch are observable through gravity once vision fixes the motion: 123–488× smaller
  // after 10 s at this seed (22–488× over seeds 1–5). Without vision they stay (1.0×). The rate is
  // the filter's own (its covariance shrinks roughly as 1/t at 1 px), so 10 s does not reach the
  // floor: 60 s reach ~2e-5 rad.
  EXPECT_LE(tilt_on, tilt0 / 10.0);
  EXPECT_GE(tilt_off, tilt0 / 2.0);
}

TEST(EskfClosedLoop, PerfectDataFromAStartDrawnFromP0ConvergesInsideItsCovarianceForEurocStereo) {
  EXPECT_NO_FATAL_FAILURE(check_convergence_from_a_start_drawn_from_P0("euroc_stereo"));
}
TEST(EskfClosedLoop, PerfectDataFromAStartDrawnFromP0ConvergesInsideItsCovarianceForSeekerOmni4) {
  EXPECT_NO_FATAL_FAILURE(check_convergence_from_a_start_drawn_from_P0("seeker_omni4"));
}
TEST(EskfClosedLoop, PerfectDataFromAStartDrawnFromP0ConvergesInsideItsCovarianceForHeteroMix) {
  EXPECT_NO_FATAL_FAILURE(check_convergence_from_a_start_drawn_from_P0("hetero_mix"));
}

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

// The front-end is given the prediction at the frame before the frame's update: predict() then
// process_frame() must be the filter that process_frame() alone is, bit for bit.
TEST(EskfPredict, PredictThenProcessEqualsProcessAlone) {
  test::TruthVioConfig c;
  c.duration_s = 2.0;
  const test::TruthVio d = test::make_truth_vio(c);
  EskfOptions options;
  Mat15 P0 = Mat15::Identity() * 1e-6;
  Eskf a(d.rig, d.imu_noise, options), b(d.rig, d.imu_noise, options);
  a.initialize(d.truth_at(d.frames.front().t_ns), P0);
  b.initialize(d.truth_at(d.frames.front().t_ns), P0);
  for (const ImuSample& s : d.imu) {
    a.add_imu(s);
    b.add_imu(s);
  }
  for (std::size_t k = 0; k + 1 < d.frames.size(); ++k) {
    const test::TruthVioFrame& f = d.frames[k];
    const ImuState predicted = b.predict(f.t_ns);
    EXPECT_EQ(predicted.t_ns, f.t_ns);
    a.process_frame(f.t_ns, f.observations);
    b.process_frame(f.t_ns, f.observations);
    ASSERT_EQ(a.state().p_world, b.state().p_world) << "frame " << k;
    ASSERT_EQ(a.state().R_world_body, b.state().R_world_body) << "frame " << k;
    ASSERT_EQ(a.covariance(), b.covariance()) << "frame " << k;
  }
  // And a frame before the filter time is refused, as by process_frame.
  EXPECT_THROW(b.predict(d.frames.front().t_ns), InputError);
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


// The clone of a state at a time offset: its Jacobian over [δx, δtd] against central differences of
// the clone's error [log(R_cᵀ R_c'), p_c' − p_c] under x' = x ⊞ δx, td' = td + δtd.
TEST(TimeOffsetClone, JacobianMatchesNumericalDifferentiation) {
  ImuState x;
  x.R_world_body = so3_exp(Vec3(0.3, -0.2, 1.1));
  x.p_world = Vec3(1.0, -2.0, 0.5);
  x.v_world = Vec3(0.8, 0.3, -0.1);
  x.gyro_bias = Vec3(0.01, -0.02, 0.005);
  const Vec3 omega(0.4, -0.9, 1.3);  // rad/s
  const double td = 0.02;            // large enough that exp(−[ω td]×) differs from I by 3e-2
  const PoseAtOffset c = pose_at_offset(x, omega, td);
  auto f = [&](const Eigen::Matrix<double, 16, 1>& d, Eigen::Matrix<double, 6, 1>* out) {
    const PoseAtOffset p = pose_at_offset(boxplus(x, d.head<15>()), omega, td + d[15]);
    out->head<3>() = so3_log(c.R_world_body.transpose() * p.R_world_body);
    out->tail<3>() = p.p_world - c.p_world;
    return true;
  };
  bool ok = false;
  const Eigen::Matrix<double, 6, 16> numeric =
      test::numeric_jacobian<6, 16>(f, Eigen::Matrix<double, 16, 1>::Zero(), 1e-6, &ok);
  ASSERT_TRUE(ok);
  // Central differences at h = 1e-6: truncation ~h², round-off ~1e-16/h = 1e-10.
  EXPECT_LT((numeric - c.J).cwiseAbs().maxCoeff(), 1e-8) << "numeric:\n" << numeric << "\nanalytic:\n" << c.J;
  // The clone itself: R exp(ω td), p + v td.
  EXPECT_LT((c.R_world_body - x.R_world_body * so3_exp(omega * td)).norm(), 1e-15);
  EXPECT_EQ(c.p_world, x.p_world + x.v_world * td);
}

// A rolling-shutter row's observation from its clone moved by dt (shift_pose): the filter's
// Jacobian over the clone's [δθ, δp] is the shifted pose's bearing Jacobian with its δθ columns times
// ∂δθ_row/∂δθ = exp(−[ω dt]×); against central differences of the predicted bearing when the clone
// is perturbed and then shifted. A 14 ms readout (480 rows × 30 µs) at 1.6 rad/s.
TEST(RollingShutterRow, ObservationJacobianMatchesNumericalDifferentiation) {
  const Mat3 R_c = so3_exp(Vec3(-0.4, 0.7, 0.2));
  const Vec3 p_c(0.5, 0.1, 1.2), v(0.9, -0.4, 0.2), omega(0.6, 1.2, -0.9);
  const double dt = 0.0144;
  Transform T_bc = Transform::Identity();
  T_bc.linear() = so3_exp(Vec3(0.1, -1.4, 0.3));
  T_bc.translation() = Vec3(0.03, -0.02, 0.01);
  const Vec3 p_world(3.0, -1.0, 2.0);
  for (const ResidualForm form : {ResidualForm::bearing_3d, ResidualForm::tangent_2d}) {
    const ShiftedPose s = shift_pose(R_c, p_c, omega, v, dt);
    Vec3 p_body, p_cam;
    ASSERT_TRUE(predict_point_cam(s.R_world_body, s.p_world, T_bc, p_world, &p_body, &p_cam));
    BearingObservation obs;
    obs.z_cam = p_cam.normalized();
    obs.cov_z = 1e-6 * (Mat3::Identity() - obs.z_cam * obs.z_cam.transpose());
    obs.sigma_rad = 1e-3;
    Eigen::VectorXd r;
    Eigen::MatrixXd H_pose, H_point;
    ASSERT_TRUE(bearing_residual(obs, form, s.R_world_body, s.p_world, T_bc, p_world, &r, &H_pose, &H_point));
    Eigen::MatrixXd H = H_pose;
    H.leftCols(3) = H_pose.leftCols(3) * s.dtheta_dtheta;
    const int rows = static_cast<int>(r.size());
    auto f = [&](const Eigen::Matrix<double, 6, 1>& d, Eigen::Matrix<double, 3, 1>* out) {
      const ShiftedPose q = shift_pose(R_c * so3_exp(d.head<3>()), p_c + d.tail<3>(), omega, v, dt);
      Eigen::VectorXd rq;
      Eigen::MatrixXd Hp, Hl;
      if (!bearing_residual(obs, form, q.R_world_body, q.p_world, T_bc, p_world, &rq, &Hp, &Hl)) return false;
      out->setZero();
      out->head(rows) = -rq;  // r = z − ẑ: the prediction's derivative is −∂r
      return true;
    };
    bool ok = false;
    const Eigen::Matrix<double, 3, 6> numeric =
        test::numeric_jacobian<3, 6>(f, Eigen::Matrix<double, 6, 1>::Zero(), 1e-6, &ok);
    ASSERT_TRUE(ok);
    // Central differences at h = 1e-6 of a bearing 3.7 m away: truncation ~h², round-off ~1e-10.
    EXPECT_LT((numeric.topRows(rows) - H).cwiseAbs().maxCoeff(), 1e-8) << "numeric:\n" << numeric << "\nanalytic:\n" << H;
    // And the row's dt matters at this rate: without the factor the Jacobian is off by ~|ω| dt.
    EXPECT_GT((numeric.topRows(rows) - H_pose).cwiseAbs().maxCoeff(), 1e-4);
  }
}

}  // namespace
}  // namespace sb::eskf
