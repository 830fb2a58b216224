// IMU gaps: an interval between samples longer than max_gap_s is an event (start, end, length),
// recorded once even when a frame time splits it, and the covariance grows over it by the gap's
// noise densities; shorter intervals are only sub-stepped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "spherebench/vio/eskf/imu_propagator.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

struct GapRun {
  ImuState x;
  Mat15 P = Mat15::Zero();
  PropagationStats stats;
};

// Noise-free IMU of the test trajectory at 200 Hz with the samples in (gap_begin, gap_end)
// removed, propagated from truth at 0 to 2 s with P0 = 0, in one call or split at `split_ns`.
GapRun propagate_over_gap(TimeNs gap_begin_ns, TimeNs gap_end_ns, const PropagatorOptions& options,
                          TimeNs split_ns = 0) {
  const test::TruthVio d = test::make_noise_free_imu_run(2.1);
  ImuBuffer buffer;
  for (const ImuSample& s : d.imu) {
    if (s.t_ns > gap_begin_ns && s.t_ns < gap_end_ns) continue;
    buffer.add(s);
  }
  const ImuPropagator propagator(d.imu_noise, options);
  GapRun run;
  run.x = d.truth_at(0);
  std::vector<TimeNs> stops;
  if (split_ns > 0) stops.push_back(split_ns);
  stops.push_back(2'000'000'000);
  for (const TimeNs t : stops) {
    Mat15 Phi, Qd;
    run.x = propagator.propagate(run.x, buffer, t, &Phi, &Qd, &run.stats);
    run.P = Phi * run.P * Phi.transpose() + Qd;
  }
  return run;
}

constexpr TimeNs kGapBegin = 1'000'000'000, kGapEnd = 1'100'000'000;  // 100 ms without samples

TEST(ImuGaps, AGapLongerThanTheLimitIsAnEventWithItsLength) {
  const GapRun run = propagate_over_gap(kGapBegin, kGapEnd, PropagatorOptions{});
  ASSERT_EQ(run.stats.gaps.size(), 1u);
  EXPECT_EQ(run.stats.gaps[0].t_begin_ns, kGapBegin);
  EXPECT_EQ(run.stats.gaps[0].t_end_ns, kGapEnd);
  EXPECT_DOUBLE_EQ(run.stats.gaps[0].length_s(), 0.1);
}

TEST(ImuGaps, AFrameInsideTheGapDoesNotSplitTheEvent) {
  // A camera frame at 1.05 s falls inside the gap: two propagation calls, one event.
  const GapRun split = propagate_over_gap(kGapBegin, kGapEnd, PropagatorOptions{}, 1'050'000'000);
  const GapRun whole = propagate_over_gap(kGapBegin, kGapEnd, PropagatorOptions{});
  ASSERT_EQ(split.stats.gaps.size(), 1u);
  EXPECT_EQ(split.stats.gaps[0].t_end_ns, kGapEnd);
  // The same covariance either way (the gap's noise covers its whole length once): the split only
  // moves the 20 ms sub-step grid inside the gap, which changes the trapezoidal Q_d to second order
  // in the step (measured 5e-5 relative); counting the gap noise twice or not at all would change
  // the attitude block by ~50 %.
  EXPECT_LT((split.P - whole.P).norm(), 1e-3 * whole.P.norm());
}

TEST(ImuGaps, AGapShorterThanTheLimitIsOnlySubStepped) {
  PropagatorOptions o;
  o.max_gap_s = 0.2;
  const GapRun run = propagate_over_gap(kGapBegin, kGapEnd, o);
  EXPECT_TRUE(run.stats.gaps.empty());
  EXPECT_EQ(run.stats.gaps_substepped, 1);
}

TEST(ImuGaps, TheCovarianceGrowsOverAGapByTheGapNoise) {
  PropagatorOptions plain;
  plain.gap_gyro_noise_radps_per_rthz = 0.0;
  plain.gap_accel_noise_mps2_per_rthz = 0.0;
  const GapRun without = propagate_over_gap(kGapBegin, kGapEnd, plain);
  const GapRun with = propagate_over_gap(kGapBegin, kGapEnd, PropagatorOptions{});
  // Over Δ = 0.1 s a white density σ adds σ²Δ to the attitude variance per axis (at the gap's end;
  // later motion mixes the axes but keeps the trace) and σ²Δ to the velocity variance.
  const double sigma = 0.3, delta = 0.1;
  const double dtheta = (with.P.block<3, 3>(kTheta, kTheta) - without.P.block<3, 3>(kTheta, kTheta)).trace();
  const double dvel_at_least = sigma * sigma * delta;
  std::printf("[ figures ] 100 ms gap: attitude variance trace +%.4e rad^2 (expected %.4e), velocity +%.4e m^2/s^2\n",
              dtheta, 3 * sigma * sigma * delta,
              (with.P.block<3, 3>(kVel, kVel) - without.P.block<3, 3>(kVel, kVel)).trace());
  // Attitude: exactly 3σ²Δ propagated by a rotation (trace-preserving) to first order; the 2 %
  // covers the F-coupling over the remaining 0.9 s.
  EXPECT_NEAR(dtheta, 3 * sigma * sigma * delta, 0.02 * 3 * sigma * sigma * delta);
  // Velocity: at least the accelerometer part 3σ²Δ (the attitude part adds to it through gravity).
  EXPECT_GT((with.P.block<3, 3>(kVel, kVel) - without.P.block<3, 3>(kVel, kVel)).trace(), 3 * dvel_at_least);
  // The nominal state is the same: the gap noise only widens the covariance.
  EXPECT_EQ(with.x.p_world, without.x.p_world);
}

}  // namespace
}  // namespace sb::eskf
