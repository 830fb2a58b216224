// IMU propagation against the simulator's exact truth: the noise-free IMU reproduces the analytic
// trajectory, the integration is 4th order, Φ is the Jacobian of the nominal integration, Q_d
// matches the sample covariance of noisy runs, and irregular streams (duplicates, gaps, bad
// samples) are handled as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "spherebench/core/common/error.h"
#include "spherebench/vio/eskf/imu_propagator.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

struct PropagationError {
  double pos_m = 0.0, angle_rad = 0.0;
};

// Propagates the noise-free IMU of the test trajectory from truth at 0 to `seconds` at `rate_hz`.
PropagationError noise_free_error(double rate_hz, double seconds, const std::vector<TimeNs>& drop_ns = {}) {
  test::TruthVioConfig c;
  c.duration_s = seconds + 0.1;
  c.imu_rate_hz = rate_hz;
  c.imu_noise = false;
  c.landmarks = 0;
  const test::TruthVio d = test::make_truth_vio(c);
  ImuBuffer buffer;
  for (const ImuSample& s : d.imu) {
    if (std::find(drop_ns.begin(), drop_ns.end(), s.t_ns) != drop_ns.end()) continue;
    buffer.add(s);
  }
  const ImuPropagator propagator(d.imu_noise, PropagatorOptions{});
  const TimeNs t_end = static_cast<TimeNs>(std::llround(seconds * 1e9));
  const ImuState x = propagator.propagate(d.truth_at(0), buffer, t_end);
  const Vec15 e = boxminus(d.truth_at(t_end), x);
  return {e.segment<3>(kPos).norm(), e.segment<3>(kTheta).norm()};
}

TEST(ImuPropagator, NoiseFreeImuReproducesTheTruthOverTenSeconds) {
  const PropagationError e = noise_free_error(200.0, 10.0);
  std::printf("[ figures ] 10 s at 200 Hz, noise-free: position error %.3e m, attitude error %.3e rad\n", e.pos_m,
              e.angle_rad);
  EXPECT_LT(e.pos_m, 1e-3);       // the contract: sub-millimetre over 10 s
  EXPECT_LT(e.angle_rad, 1e-4);
}

TEST(ImuPropagator, HalvingTheImuPeriodCutsTheErrorAboutSixteenFold) {
  const PropagationError e100 = noise_free_error(100.0, 10.0), e200 = noise_free_error(200.0, 10.0);
  const double ratio = e100.pos_m / e200.pos_m;
  std::printf("[ figures ] position error 100 Hz %.3e m, 200 Hz %.3e m: ratio %.2f (4th order: 16)\n", e100.pos_m,
              e200.pos_m, ratio);
  // A 4th-order method gives 2⁴ = 16 in the asymptotic range; the next-order terms move it by a
  // few per cent at these steps. 2nd order (linear IMU interpolation) would give 4.
  EXPECT_GT(ratio, 13.0);
  EXPECT_LT(ratio, 19.0);
}

TEST(ImuPropagator, TransitionMatrixIsTheJacobianOfTheNominalIntegration) {
  test::TruthVioConfig c;
  c.duration_s = 1.0;
  c.landmarks = 0;
  const test::TruthVio d = test::make_truth_vio(c);
  ImuBuffer buffer;
  for (const ImuSample& s : d.imu) buffer.add(s);
  const ImuPropagator propagator(d.imu_noise, PropagatorOptions{});
  const TimeNs t_end = 100'000'000;  // 0.1 s: 20 steps
  ImuState x0 = d.truth_at(0);
  Mat15 Phi;
  const ImuState x1 = propagator.propagate(x0, buffer, t_end, &Phi);
  Mat15 numeric;
  const double h = 1e-6;
  for (int i = 0; i < 15; ++i) {
    Vec15 dp = Vec15::Zero(), dm = Vec15::Zero();
    dp(i) = h;
    dm(i) = -h;
    const Vec15 ep = boxminus(propagator.propagate(boxplus(x0, dp), buffer, t_end), x1);
    const Vec15 em = boxminus(propagator.propagate(boxplus(x0, dm), buffer, t_end), x1);
    numeric.col(i) = (ep - em) / (2.0 * h);
  }
  const double rel = (Phi - numeric).norm() / numeric.norm();
  std::printf("[ figures ] Phi over 0.1 s vs central differences of the RK4 integration: %.2e relative\n", rel);
  // Φ integrates Φ̇ = FΦ by RK4 along the nominal states (midpoint attitude by slerp), not the
  // exact derivative of the discrete RK4 map: the two differ by the slerp midpoint's O(h²ω̇) attitude
  // error times ‖a‖ per 5 ms step (~1e-7 measured). 1e-6 keeps margin and still catches any wrong
  // block, which would be an O(1) error.
  EXPECT_LT(rel, 1e-6);
}

TEST(ImuPropagator, SampleCovarianceOfNoisyRunsMatchesThePropagatedCovariance) {
  // 5000 runs of 2 s of Kalibr-model IMU noise (white + bias walk, the simulator's synthesiser), each
  // from the exact start; the sample covariance of their errors against P = Σ Φ Q_d Φᵀ from P0 = 0.
  constexpr int kRuns = 5000;
  const sim::Trajectory trajectory(test::test_trajectory(2.05));
  const ImuNoise noise = load_kalibr_imu(rig_preset_imu(test::rigs_dir(), "seeker_omni4"));
  const ImuPropagator propagator(noise, PropagatorOptions{});
  const TimeNs t_end = 2'000'000'000;
  Mat15 P = Mat15::Zero();
  std::vector<Vec15> errors;
  for (int run = 0; run < kRuns; ++run) {
    sim::ImuSynthOptions options;
    options.seed = static_cast<std::uint64_t>(run + 1);
    const sim::ImuSynthesizer synth(trajectory, noise, options);
    ImuBuffer buffer;
    for (const sim::ImuRecord& r : synth.generate(0, t_end + 20'000'000)) buffer.add(r.measured);
    const GroundTruthState g0 = synth.ground_truth_at(0), g1 = synth.ground_truth_at(t_end);
    const auto state = [](const GroundTruthState& g) { return imu_state_from(g); };
    Mat15 Phi;
    const ImuState x = propagator.propagate(state(g0), buffer, t_end, run == 0 ? &Phi : nullptr, run == 0 ? &P : nullptr);
    errors.push_back(boxminus(state(g1), x));
  }
  Mat15 S = Mat15::Zero();
  double nees = 0.0;
  const Eigen::LDLT<Mat15> P_ldlt(P);
  for (const Vec15& e : errors) {
    S += e * e.transpose() / kRuns;
    nees += e.dot(P_ldlt.solve(e)) / kRuns;
  }
  double worst = 0.0;
  for (int i = 0; i < 15; ++i) worst = std::max(worst, std::abs(S(i, i) / P(i, i) - 1.0));
  std::printf("[ figures ] IMU-only Monte Carlo, %d runs of 2 s: worst diagonal |S/P - 1| = %.3f, mean NEES %.2f "
              "(15 expected)\n",
              kRuns, worst, nees);
  // A variance estimated from 5000 samples has a relative σ of √(2/5000) = 2 %, so the 10 % of
  // tolerance below is 5σ for each of the 15 diagonal entries. The mean 15-dof NEES over 5000 runs has
  // σ = √(30/5000) = 0.077: ±0.4 is 5σ.
  EXPECT_LT(worst, 0.10);
  EXPECT_NEAR(nees, 15.0, 0.4);
}

TEST(ImuBuffer, DuplicateTimestampsAreSkippedAndCounted) {
  ImuBuffer b;
  EXPECT_TRUE(b.add({0, Vec3::Zero(), Vec3(0, 0, 9.81)}));
  EXPECT_FALSE(b.add({0, Vec3::Ones(), Vec3(0, 0, 9.81)}));
  EXPECT_TRUE(b.add({5'000'000, Vec3::Zero(), Vec3(0, 0, 9.81)}));
  EXPECT_EQ(b.size(), 2u);
  EXPECT_EQ(b.duplicates_skipped(), 1);
  Vec3 w, a;
  b.reading_at(0, &w, &a);
  EXPECT_EQ(w, Vec3::Zero());  // the first sample is kept, the duplicate dropped
}

TEST(ImuBuffer, EarlierTimestampIsAnErrorNamingTheStream) {
  ImuBuffer b;
  b.add({10, Vec3::Zero(), Vec3::Zero()}, "imu0/data.csv");
  try {
    b.add({5, Vec3::Zero(), Vec3::Zero()}, "imu0/data.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("imu0/data.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("before the previous"), std::string::npos);
  }
}

TEST(ImuBuffer, NonFiniteReadingsAreSkippedAndCounted) {
  ImuBuffer b;
  EXPECT_TRUE(b.add({0, Vec3::Zero(), Vec3::Zero()}));
  EXPECT_FALSE(b.add({5, Vec3(std::nan(""), 0, 0), Vec3::Zero()}));
  EXPECT_FALSE(b.add({10, Vec3::Zero(), Vec3(0, INFINITY, 0)}));
  EXPECT_TRUE(b.add({15, Vec3::Zero(), Vec3::Zero()}));
  EXPECT_EQ(b.non_finite_skipped(), 2);
  EXPECT_EQ(b.size(), 2u);
}

TEST(ImuPropagator, GapsAreSubSteppedAndCounted) {
  // 60 ms without samples (11 dropped at 200 Hz) in a 2 s run: the propagator sub-steps the gap.
  std::vector<TimeNs> drop;
  for (int k = 200; k <= 210; ++k) drop.push_back(static_cast<TimeNs>(k) * 5'000'000);
  const test::TruthVio d = test::make_noise_free_imu_run(2.1);
  ImuBuffer buffer;
  for (const ImuSample& s : d.imu) {
    if (std::find(drop.begin(), drop.end(), s.t_ns) == drop.end()) buffer.add(s);
  }
  PropagatorOptions options;
  options.max_step_s = 0.01;
  const ImuPropagator propagator(d.imu_noise, options);
  PropagationStats stats;
  const ImuState x = propagator.propagate(d.truth_at(0), buffer, 2'000'000'000, nullptr, nullptr, &stats);
  const Vec15 e = boxminus(d.truth_at(2'000'000'000), x);
  std::printf("[ figures ] 60 ms gap, 2 s: %ld gap(s) sub-stepped, %ld steps, position error %.2e m\n",
              stats.gaps_substepped, stats.steps, e.segment<3>(kPos).norm());
  EXPECT_EQ(stats.gaps_substepped, 1);
  // Over the gap the reading is a cubic through the samples around it: the motion (0.9 m/s,
  // sub-Hz wobble) is smooth, so the error stays well below 1 mm.
  EXPECT_LT(e.segment<3>(kPos).norm(), 1e-3);
}

}  // namespace
}  // namespace sb::eskf
