#include "spherebench/vio/eskf/imu_state.h"

#include <Eigen/Cholesky>

#include "spherebench/core/geometry/so3.h"

namespace sb::eskf {

ImuState imu_state_from(const GroundTruthState& g) {
  ImuState x;
  x.t_ns = g.t_ns;
  x.R_world_body = g.q_world_body.normalized().toRotationMatrix();
  x.p_world = g.p_world;
  x.v_world = g.v_world;
  x.accel_bias = g.accel_bias;
  x.gyro_bias = g.gyro_bias;
  return x;
}

ImuState boxplus(const ImuState& x, const Vec15& dx) {
  ImuState y = x;
  y.R_world_body = x.R_world_body * so3_exp(dx.segment<3>(kTheta));
  y.p_world += dx.segment<3>(kPos);
  y.v_world += dx.segment<3>(kVel);
  y.accel_bias += dx.segment<3>(kBa);
  y.gyro_bias += dx.segment<3>(kBg);
  return y;
}

Vec15 boxminus(const ImuState& x_true, const ImuState& x_est) {
  Vec15 d;
  d.segment<3>(kTheta) = so3_log(x_est.R_world_body.transpose() * x_true.R_world_body);
  d.segment<3>(kPos) = x_true.p_world - x_est.p_world;
  d.segment<3>(kVel) = x_true.v_world - x_est.v_world;
  d.segment<3>(kBa) = x_true.accel_bias - x_est.accel_bias;
  d.segment<3>(kBg) = x_true.gyro_bias - x_est.gyro_bias;
  return d;
}

double block_nees(const Vec15& e, const Mat15& P, int at, int n) {
  const MatX P_bb = P.block(at, at, n, n);
  const VecX e_b = e.segment(at, n);
  return e_b.dot(P_bb.ldlt().solve(e_b));
}

ShiftedPose shift_pose(const Mat3& R_world_body, const Vec3& p_world, const Vec3& omega_body, const Vec3& v_world,
                       double dt_s) {
  ShiftedPose out;
  const Mat3 turn = so3_exp(omega_body * dt_s);
  out.R_world_body = R_world_body * turn;
  out.p_world = p_world + v_world * dt_s;
  out.dtheta_dtheta = turn.transpose();
  return out;
}

PoseAtOffset pose_at_offset(const ImuState& x, const Vec3& omega_body, double td_s) {
  const ShiftedPose s = shift_pose(x.R_world_body, x.p_world, omega_body, x.v_world, td_s);
  PoseAtOffset out;
  out.R_world_body = s.R_world_body;
  out.p_world = s.p_world;
  out.J.block<3, 3>(0, kTheta) = s.dtheta_dtheta;
  out.J.block<3, 1>(0, kImuDim) = omega_body;
  out.J.block<3, 3>(3, kPos).setIdentity();
  out.J.block<3, 3>(3, kVel) = td_s * Mat3::Identity();
  out.J.block<3, 1>(3, kImuDim) = x.v_world;
  return out;
}

}  // namespace sb::eskf
