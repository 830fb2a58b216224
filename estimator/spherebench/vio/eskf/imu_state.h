// The filter's IMU state and its error-state convention (the paper's eq. 6 state
// [q, p, v, b_a, b_g] of SchurVINS).
//
// Nominal state: R_world_body (the IMU/body orientation), p_world, v_world, accel_bias, gyro_bias,
// at t_ns. Error state, 15-dim, in this order: [δθ, δp, δv, δb_a, δb_g] with
//   R_true = R_est · Exp(δθ)     (right, body-frame attitude error: δθ = Log(R_estᵀ R_true))
//   p_true = p_est + δp,  v_true = v_est + δv,  b_true = b_est + δb   (world frame, additive)
// The same convention is used by the clones ([δθ_i, δp_i], 6 each), by the NEES (estimator/eval)
// and by every Jacobian in estimator/eskf. Gravity is g_world = (0, 0, −9.81) unless configured.
#pragma once

#include "spherebench/core/common/types.h"
#include "spherebench/core/common/measurements.h"

namespace sb::eskf {

inline constexpr int kImuDim = 15;
inline constexpr int kTheta = 0, kPos = 3, kVel = 6, kBa = 9, kBg = 12;
inline constexpr int kCloneDim = 6;  // [δθ_i, δp_i]

using Mat15 = Eigen::Matrix<double, 15, 15>;
using Vec15 = Eigen::Matrix<double, 15, 1>;
using MatX = Eigen::MatrixXd;

struct ImuState {
  TimeNs t_ns = 0;
  Mat3 R_world_body = Mat3::Identity();
  Vec3 p_world = Vec3::Zero();
  Vec3 v_world = Vec3::Zero();
  Vec3 accel_bias = Vec3::Zero();
  Vec3 gyro_bias = Vec3::Zero();
};

// The state of a ground-truth row (EuRoC state_groundtruth_estimate0 / the simulator's truth).
ImuState imu_state_from(const GroundTruthState& truth);

// x ⊞ δx for the IMU part (δx in the order above).
ImuState boxplus(const ImuState& x, const Vec15& dx);
// The error δx = x_true ⊟ x_est (inverse of boxplus).
Vec15 boxminus(const ImuState& x_true, const ImuState& x_est);

// The pose at t + td of the state x at t, turning at ω (body frame, bias-corrected) and moving at
// v: R exp(ω td), p + v td (constant rates over td), and its Jacobian J (6 × 16) of the clone's
// error [δθ_c, δp_c] over [δx (15, order above), δtd]: δθ_c = exp(−[ω td]×) δθ + ω δtd (since
// J_r(ω td) ω = ω), δp_c = δp + td δv + v δtd. The filter's clones with an estimated time offset.
// The pose dt after (R, p) at constant body rate ω and world velocity v: R exp(ω dt), p + v dt,
// and ∂δθ_shifted/∂δθ = exp(−[ω dt]×) for a right attitude error (δp carries over unchanged).
// With ω and v held fixed it times a rolling-shutter row (dt = v_row · line_delay) from its clone.
struct ShiftedPose {
  Mat3 R_world_body = Mat3::Identity();
  Vec3 p_world = Vec3::Zero();
  Mat3 dtheta_dtheta = Mat3::Identity();
};
ShiftedPose shift_pose(const Mat3& R_world_body, const Vec3& p_world, const Vec3& omega_body, const Vec3& v_world,
                       double dt_s);

struct PoseAtOffset {
  Mat3 R_world_body = Mat3::Identity();
  Vec3 p_world = Vec3::Zero();
  Eigen::Matrix<double, 6, 16> J = Eigen::Matrix<double, 6, 16>::Zero();
};
PoseAtOffset pose_at_offset(const ImuState& x, const Vec3& omega_body, double td_s);

// The NEES of one block of that error, e_bᵀ P_bb⁻¹ e_b, with e_b = e.segment(at, n) and P_bb the
// matching diagonal block of the error covariance P (e.g. at = kTheta, n = 3 for the orientation;
// at = 0, n = kImuDim for the whole IMU state). e must be boxminus(truth, estimate): the
// covariance describes the error in this convention only.
double block_nees(const Vec15& e, const Mat15& P, int at, int n);

}  // namespace sb::eskf
