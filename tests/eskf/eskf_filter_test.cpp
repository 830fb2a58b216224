// The whole filter against simulation truth (measurements synthesised from the exact trajectory and
// landmarks, no rendering; tests/support/truth_vio.h): with perfect data it holds a start that is
// off truth only where a VIO cannot see (yaw and translation) at the IMU floor, and from a start
// drawn from P0 it converges without its error ever outgrowing its covariance; predicting ahead
// changes nothing; the time-offset and rolling-shutter Jacobians match numerical differentiation.
// The Monte Carlo statistics (NEES over seeds, outlier rejection rates) are in
// eskf_consistency_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "spherebench/core/common/error.h"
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
