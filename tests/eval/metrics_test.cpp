// ATE, RPE and NEES (estimator/eval/metrics.h) on trajectories whose errors are known exactly, and
// the NEES of Gaussian errors drawn with a known covariance.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <numbers>

#include "spherebench/eval/evaluation.h"
#include "spherebench/eval/metrics.h"
#include "eval_test_util.h"

namespace sb::eval {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(PoseError, IsBodyAttitudeAndWorldPosition) {
  // T_true = T_est with R_true = R_est·Exp(φ) and p_true = p_est + δp: pose_error is [φ, δp].
  Transform T_est = Transform::Identity();
  T_est.linear() = test::rot_z(1.0) * test::rot_x(0.3);
  T_est.translation() = Vec3(1, 2, 3);
  const Vec3 phi(0.01, -0.02, 0.03), dp(0.1, -0.2, 0.05);
  Transform T_true = T_est;
  T_true.linear() = T_est.linear() * so3_exp(phi);
  T_true.translation() += dp;
  const Vec6 e = pose_error(T_est, T_true);
  // Exp then Log round to a few ulp of the 0.04 rad angle.
  EXPECT_LT((e.head<3>() - phi).norm(), 1e-15);
  EXPECT_LT((e.tail<3>() - dp).norm(), 1e-15);
}

TEST(Ate, ConstantOffsetWithoutAlignment) {
  const auto gt = test::lissajous_trajectory();
  auto est = gt;
  // Position 5 cm off (a 3-4-5 triangle) in the world; attitude 2° off about the body x axis.
  for (StampedPose& p : est) {
    p.T_world_body.translation() += Vec3(0.03, -0.04, 0.0);
    p.T_world_body.linear() = p.T_world_body.linear() * test::rot_x(2.0 * kDeg);
  }
  EvalOptions options;
  options.align = AlignMode::none;
  const EvalResult r = evaluate(est, gt, nullptr, options);
  ASSERT_EQ(r.pairs.size(), gt.size());
  // Positions of a few metres subtract to ~1e-15 m; the angle goes through Exp/Log: 1e-12°.
  for (const ErrorStats* s : {&r.ate.translation_m}) {
    EXPECT_NEAR(s->rmse, 0.05, 1e-14);
    EXPECT_NEAR(s->mean, 0.05, 1e-14);
    EXPECT_NEAR(s->median, 0.05, 1e-14);
    EXPECT_NEAR(s->max, 0.05, 1e-14);
  }
  EXPECT_NEAR(r.ate.rotation_deg.rmse, 2.0, 1e-12);
  EXPECT_NEAR(r.ate.rotation_deg.max, 2.0, 1e-12);
  EXPECT_EQ(r.ate.translation_m.count, gt.size());
}

TEST(Ate, StatisticsOfKnownValues) {
  const ErrorStats s = error_stats({3.0, 1.0, 4.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(error_stats({5.0, 1.0, 2.0}).median, 2.0);
  EXPECT_TRUE(std::isnan(error_stats({}).rmse));
}

TEST(Rpe, KnownScaleDrift) {
  // A straight run along world x (poses 1/16 m apart, so every travelled distance is exact) with a
  // fixed attitude. The estimate's scale drifts: at truth distance s it is at s + a·s²/2 (local
  // scale 1 + a·s), so the segment [s0, s0 + L] has translation error a·(s0·L + L²/2) exactly and
  // no rotation error.
  constexpr double kStep = 0.0625, kDrift = 0.01;  // 1 % per metre
  constexpr int kPoses = 321;                     // 20 m
  const Mat3 R0 = test::rot_z(0.3) * test::rot_y(0.2);
  std::vector<StampedPose> gt(kPoses), est(kPoses);
  for (int k = 0; k < kPoses; ++k) {
    const double s = k * kStep;
    gt[k].t_ns = est[k].t_ns = 1000000000LL + k * 10000000LL;
    gt[k].T_world_body.linear() = est[k].T_world_body.linear() = R0;
    gt[k].T_world_body.translation() = Vec3(s, 0, 0);
    est[k].T_world_body.translation() = Vec3(s + 0.5 * kDrift * s * s, 0, 0);
  }
  const std::vector<double> lengths = {1.0, 2.0, 5.0};
  const auto rpe = compute_rpe(est, gt, lengths);
  ASSERT_EQ(rpe.size(), 3u);
  for (std::size_t l = 0; l < lengths.size(); ++l) {
    const double L = lengths[l];
    const RpeSegment& seg = rpe[l];
    EXPECT_EQ(seg.length_m, L);
    // Starts whose segment ends inside the 20 m run: s0 ≤ 20 − L.
    const auto expected_count = static_cast<std::size_t>(kPoses - static_cast<int>(L / kStep));
    ASSERT_EQ(seg.translation_m.count, expected_count) << L;
    double sum = 0.0;
    for (std::size_t n = 0; n < seg.start.size(); ++n) {
      const double s0 = static_cast<double>(seg.start[n]) * kStep;
      const double expected = kDrift * (s0 * L + 0.5 * L * L);
      sum += expected;
      // Differences of ~20 m positions rotated by R0: a few 1e-15 m.
      EXPECT_NEAR(seg.translation_error_m[n], expected, 1e-12) << "L " << L << " s0 " << s0;
      EXPECT_LT(seg.rotation_error_deg[n], 1e-12);
    }
    EXPECT_NEAR(seg.translation_m.mean, sum / static_cast<double>(expected_count), 1e-12);
  }
}

TEST(Rpe, DefaultLengthsAreTwoSignificantDigitFractionsOfTheLength) {
  EXPECT_EQ(default_rpe_lengths(58.35), (std::vector<double>{5.8, 12, 18, 23, 29}));
  EXPECT_EQ(default_rpe_lengths(0.1234), (std::vector<double>{0.012, 0.025, 0.037, 0.049, 0.062}));
  EXPECT_EQ(default_rpe_lengths(1000.0), (std::vector<double>{100, 200, 300, 400, 500}));
  EXPECT_TRUE(default_rpe_lengths(0.0).empty());
}

// A covariance of [δθ, δp] with correlations everywhere: attitude σ ≈ 0.5–1°, position σ ≈ 3–8 cm.
Mat6 test_covariance() {
  Mat6 A;
  A << 0.010, 0.002, -0.001, 0.000, 0.003, 0.000,  //
      0.000, 0.008, 0.002, 0.001, 0.000, -0.002,   //
      0.001, 0.000, 0.012, 0.000, 0.000, 0.004,    //
      0.004, 0.000, 0.000, 0.050, 0.010, 0.000,    //
      0.000, -0.003, 0.000, 0.000, 0.030, 0.008,   //
      0.002, 0.000, 0.005, -0.010, 0.000, 0.070;
  return A * A.transpose();
}

TEST(Nees, GaussianErrorsWithKnownCovarianceAverageTheirDof) {
  const auto truth = test::lissajous_trajectory();
  const Mat6 P = test_covariance();
  const Mat6 L = P.llt().matrixL();
  constexpr int kSamples = 20000;
  test::SplitMix64 rng(2024);
  std::vector<StampedPose> est, gt;
  std::vector<Mat6> cov(kSamples, P);
  for (int k = 0; k < kSamples; ++k) {
    Vec6 z;
    for (int i = 0; i < 6; ++i) z[i] = rng.gaussian();
    const Vec6 e = L * z;  // [δθ, δp] ~ N(0, P)
    StampedPose t = truth[static_cast<std::size_t>(k) % truth.size()];
    t.t_ns = k;
    StampedPose s = t;
    // δθ = Log(R_estᵀR_true) ⇒ R_est = R_true·Exp(−δθ); δp = p_true − p_est.
    s.T_world_body.linear() = t.T_world_body.linear() * so3_exp(-e.head<3>());
    s.T_world_body.translation() = t.T_world_body.translation() - e.tail<3>();
    gt.push_back(t);
    est.push_back(s);
  }
  std::vector<const Mat6*> ptr;
  for (const Mat6& c : cov) ptr.push_back(&c);
  const NeesResult r = compute_nees(est, gt, ptr, Alignment{});
  // The mean of N χ²(k) samples has σ = √(2k/N): 0.017 (k = 3) and 0.024 (k = 6) for N = 20000;
  // the tolerances are 4σ (the seed is fixed, so the test is deterministic either way).
  EXPECT_EQ(r.orientation.count, static_cast<std::size_t>(kSamples));
  EXPECT_NEAR(r.orientation.mean, 3.0, 0.07);
  EXPECT_NEAR(r.position.mean, 3.0, 0.07);
  EXPECT_NEAR(r.pose.mean, 6.0, 0.10);
  // Per-pose 95 % bounds hold 95 % of the samples: binomial σ = √(0.95·0.05/N) = 0.15 %; ±0.7 %.
  EXPECT_NEAR(r.orientation.fraction_inside, 0.95, 0.007);
  EXPECT_NEAR(r.pose.fraction_inside, 0.95, 0.007);
  std::printf("[ figures  ] NEES of N(0, P) errors, %d samples: orientation %.4f, position %.4f, pose %.4f\n",
              kSamples, r.orientation.mean, r.position.mean, r.pose.mean);
}

TEST(Nees, AlignmentMapsTheCovarianceWithTheEstimate) {
  // An estimate and its covariance in a rotated, scaled frame have the same NEES, once aligned,
  // as in the truth frame (δθ is body-frame; δp_world turns with s·R).
  const auto truth = test::lissajous_trajectory(50);
  const Mat6 P = test_covariance();
  test::SplitMix64 rng(3);
  const Mat3 R0 = test::rot_z(0.8) * test::rot_x(0.4);
  const Vec3 t0(1, -2, 3);
  constexpr double s0 = 1.7;
  Alignment to_truth;  // the estimate frame → the truth frame
  to_truth.R = R0.transpose();
  to_truth.scale = 1.0 / s0;
  to_truth.t = -(R0.transpose() * t0) / s0;
  for (const StampedPose& t : truth) {
    Vec6 e;
    for (int i = 0; i < 6; ++i) e[i] = 0.05 * rng.gaussian();
    StampedPose s = t;
    s.T_world_body.linear() = t.T_world_body.linear() * so3_exp(-e.head<3>());
    s.T_world_body.translation() = t.T_world_body.translation() - e.tail<3>();
    const NeesSample direct = pose_nees(s.T_world_body, t.T_world_body, P);
    // The same estimate expressed in the other frame, with its covariance.
    Mat6 J = Mat6::Identity();
    J.bottomRightCorner<3, 3>() = s0 * R0;
    const StampedPose s_other = test::transformed({s}, R0, t0, s0).front();
    const Mat6 P_other = J * P * J.transpose();
    const NeesSample aligned =
        pose_nees(to_truth.apply(s_other).T_world_body, t.T_world_body, align_covariance(to_truth, P_other));
    // Rounding of the round trip through a frame with metre-scale offsets: ~1e-13 relative.
    EXPECT_NEAR(aligned.orientation, direct.orientation, 1e-9 * direct.orientation);
    EXPECT_NEAR(aligned.position, direct.position, 1e-9 * direct.position);
    EXPECT_NEAR(aligned.pose, direct.pose, 1e-9 * direct.pose);
  }
}

}  // namespace
}  // namespace sb::eval
