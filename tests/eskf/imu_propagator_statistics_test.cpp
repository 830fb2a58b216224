// IMU propagation against the simulator's exact truth, by Monte Carlo: the discrete noise Q_d,
// propagated through Φ, matches the sample covariance of thousands of noisy runs (the statistical
// program, run in the Release tree).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "spherebench/vio/eskf/imu_propagator.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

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

}  // namespace
}  // namespace sb::eskf
