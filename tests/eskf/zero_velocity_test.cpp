// The zero-velocity update: the images' stillness test (ZeroVelocityDetector) decides from exact,
// constructed bearings; the filter's update equals the textbook Kalman update whose Jacobian is
// taken by numerical differentiation of v_world through the state's boxplus, and its χ² gate
// refuses a rig the filter is sure moves.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "spherebench/core/common/chi2.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/vio/eskf/eskf.h"
#include "spherebench/vio/eskf/zero_velocity.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Pixels in cam0 of `n` bearings spread over its central field, each rotated by angle_deg about the
// camera's x axis (every bearing then moves by exactly that angle only for bearings ⟂ x; those
// here lie in the camera's y–z plane, so the median change is exactly angle_deg).
std::vector<PixelObservation> observations_in_cam0(const Rig& rig, int n, double angle_deg) {
  const Mat3 R = so3_exp(Vec3(angle_deg / kDegPerRad, 0.0, 0.0));
  std::vector<PixelObservation> out;
  for (int i = 0; i < n; ++i) {
    const double a = -0.5 + static_cast<double>(i) / n;  // rad, in the y–z plane
    const Vec3 b = R * Vec3(0.0, std::sin(a), std::cos(a));
    PixelObservation o;
    o.cam = 0;
    o.id = 100 + i;
    EXPECT_TRUE(rig.cameras[0].camera.project(b, &o.uv_px));
    out.push_back(o);
  }
  return out;
}

Rig test_rig() {
  test::TruthVioConfig c;
  c.duration_s = 1.0;
  c.landmarks = 10;
  return test::make_truth_vio(c).rig;
}

TEST(ZeroVelocityDetector, UndecidedUntilAFrameSpanSBackExists) {
  const Rig rig = test_rig();
  ZeroVelocityOptions o;  // span 0.25 s
  ZeroVelocityDetector d(rig, o);
  const auto obs = observations_in_cam0(rig, 20, 0.0);
  EXPECT_FALSE(d.observe(0, obs).decided);
  EXPECT_FALSE(d.observe(200'000'000, obs).decided);  // 0.2 s: no frame 0.25 s back yet
  const StillnessDecision s = d.observe(250'000'000, obs);
  EXPECT_TRUE(s.decided);
  EXPECT_TRUE(s.still);
  EXPECT_EQ(s.common_features, 20);
  // The same pixels unprojected twice: the angle is zero up to the model's round trip (1e-9 rad).
  EXPECT_LT(s.median_disparity_deg, 1e-6);
}

TEST(ZeroVelocityDetector, MedianBearingChangeIsMeasuredAgainstTheFrameSpanBack) {
  const Rig rig = test_rig();
  ZeroVelocityDetector d(rig, ZeroVelocityOptions{});
  d.observe(0, observations_in_cam0(rig, 20, 0.0));
  d.observe(100'000'000, observations_in_cam0(rig, 20, 5.0));  // not the reference: too recent
  const StillnessDecision s = d.observe(300'000'000, observations_in_cam0(rig, 20, 0.2));
  ASSERT_TRUE(s.decided);
  // Against frame 0 (0.3 s back, the newest at least 0.25 s old): 0.2° exactly, up to the
  // camera model's project/unproject round trip (well under 1e-6 degrees).
  EXPECT_NEAR(s.median_disparity_deg, 0.2, 1e-6);
  EXPECT_FALSE(s.still);  // 0.2° > max_disparity_deg 0.05°
  // A slow drift under the limit is still: 0.03° against frame 0.1 s (now 0.25 s back).
  const StillnessDecision t = d.observe(350'000'000, observations_in_cam0(rig, 20, 5.03));
  EXPECT_NEAR(t.median_disparity_deg, 0.03, 1e-6);
  EXPECT_TRUE(t.still);
}

TEST(ZeroVelocityDetector, TooFewCommonFeaturesDecideNothingIsStill) {
  const Rig rig = test_rig();
  ZeroVelocityDetector d(rig, ZeroVelocityOptions{});  // min_features 10
  d.observe(0, observations_in_cam0(rig, 9, 0.0));
  std::vector<PixelObservation> later = observations_in_cam0(rig, 30, 0.0);
  for (PixelObservation& o : later) o.id += 5;  // ids 105–134: only 104 … 108 are common
  const StillnessDecision s = d.observe(300'000'000, later);
  EXPECT_TRUE(s.decided);
  EXPECT_EQ(s.common_features, 4);
  EXPECT_FALSE(s.still);
}

TEST(ZeroVelocityDetector, FeaturesAreMatchedByCameraAndId) {
  const Rig rig = test_rig();
  ZeroVelocityDetector d(rig, ZeroVelocityOptions{});
  d.observe(0, observations_in_cam0(rig, 20, 0.0));
  std::vector<PixelObservation> later = observations_in_cam0(rig, 20, 0.0);
  for (PixelObservation& o : later) o.cam = 1;  // the same ids in another camera are other features
  EXPECT_EQ(d.observe(300'000'000, later).common_features, 0);
}

// A filter at a known state with a dense, correlated covariance (IMU block and two clones' worth
// would need frames; the IMU block alone is the whole state before the first frame).
struct FilterAt {
  test::TruthVio data;
  std::unique_ptr<Eskf> filter;
};

FilterAt filter_with_velocity(const Vec3& v_world, double scale) {
  test::TruthVioConfig c;
  c.duration_s = 1.0;
  c.landmarks = 10;
  FilterAt f{test::make_truth_vio(c), nullptr};
  f.filter = std::make_unique<Eskf>(f.data.rig, f.data.imu_noise, EskfOptions{});
  ImuState x = f.data.truth_at(0);
  x.v_world = v_world;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Mat15 A;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) A(i, j) = n(rng);
  }
  const Mat15 P0 = scale * (A * A.transpose() / 15.0 + 0.1 * Mat15::Identity());
  f.filter->initialize(x, P0);
  return f;
}

TEST(ZeroVelocityUpdate, EqualsTheKalmanUpdateWithTheNumericalJacobian) {
  const Vec3 v(0.004, -0.006, 0.002);
  FilterAt f = filter_with_velocity(v, 1e-4);
  const ImuState x0 = f.filter->state();
  const Mat15 P0 = f.filter->imu_covariance();
  const double sigma = 0.01;
  // H = ∂ v_world(x ⊞ δx) / ∂δx by central differences.
  Eigen::Matrix<double, 3, 15> H;
  const double h = 1e-6;
  for (int k = 0; k < 15; ++k) {
    Vec15 d = Vec15::Zero();
    d(k) = h;
    H.col(k) = (boxplus(x0, d).v_world - boxplus(x0, -d).v_world) / (2 * h);
  }
  const Mat3 S = H * P0 * H.transpose() + sigma * sigma * Mat3::Identity();
  const Eigen::Matrix<double, 15, 3> K = P0 * H.transpose() * S.inverse();
  const Vec15 dx = K * (Vec3::Zero() - x0.v_world);
  const Mat15 P1 = (Mat15::Identity() - K * H) * P0;
  double chi2 = 0.0;
  ASSERT_TRUE(f.filter->update_zero_velocity(sigma, &chi2));
  const ImuState x1 = boxplus(x0, dx);
  // Double-precision agreement: the update and the reference differ in the order of operations
  // only (Joseph form and LDLT against the simple form and an inverse), ~1e-12 relative.
  EXPECT_LT((f.filter->state().v_world - x1.v_world).norm(), 1e-12);
  EXPECT_LT((f.filter->state().p_world - x1.p_world).norm(), 1e-12);
  EXPECT_LT((f.filter->state().accel_bias - x1.accel_bias).norm(), 1e-12);
  EXPECT_LT((so3_log(f.filter->state().R_world_body.transpose() * x1.R_world_body)).norm(), 1e-12);
  EXPECT_LT((f.filter->imu_covariance() - P1).cwiseAbs().maxCoeff(), 1e-12 * P0.cwiseAbs().maxCoeff());
  EXPECT_NEAR(chi2, v.dot(S.inverse() * v), 1e-9 * chi2);
  EXPECT_EQ(f.filter->stats().zero_velocity_updates, 1);
}

TEST(ZeroVelocityUpdate, TheGateRefusesARigTheFilterIsSureMoves) {
  // 0.5 m/s with σ_v ~1 mm/s: χ² ~ 2e5, far above the 3-dof 99 % quantile 11.3.
  FilterAt f = filter_with_velocity(Vec3(0.5, 0.0, 0.0), 1e-6);
  const ImuState before = f.filter->state();
  double chi2 = 0.0;
  EXPECT_FALSE(f.filter->update_zero_velocity(0.01, &chi2));
  EXPECT_GT(chi2, chi2_quantile(0.99, 3.0));
  EXPECT_EQ(f.filter->state().v_world, before.v_world);
  EXPECT_EQ(f.filter->stats().zero_velocity_rejected, 1);
  EXPECT_EQ(f.filter->stats().zero_velocity_updates, 0);
}

}  // namespace
}  // namespace sb::eskf
