// The filter's exact pieces against simulation truth (measurements synthesised from the exact
// trajectory and landmarks, no rendering; tests/support/truth_vio.h): predicting ahead changes
// nothing; the time-offset and rolling-shutter Jacobians match numerical differentiation. The
// closed-loop runs over 10 s are in eskf_closed_loop_test.cpp, the Monte Carlo statistics (NEES
// over seeds, outlier rejection rates) in eskf_consistency_test.cpp.
#include <gtest/gtest.h>

#include "spherebench/core/common/error.h"
#include "spherebench/core/geometry/so3.h"
#include "support/numeric_jacobian.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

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
