// IMU propagation against the simulator's exact truth: the noise-free IMU reproduces the analytic
// trajectory, the integration is 4th order, Φ is the Jacobian of the nominal integration, and
// irregular streams (duplicates, gaps, bad samples) are handled as documented. That Q_d matches the
// sample covariance of noisy runs is in imu_propagator_statistics_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "spherebench/core/common/error.h"
#include "spherebench/vio/eskf/imu_propagator.h"
#include "spherebench/core/geometry/so3.h"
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
