// The panorama frame P composed from the rig file alone, for truth that does not come from the
// USPM implementation's own extrinsics.
//
// Definition (Sphere-VIO §III-A, eq. 1: P is the virtual frame every camera maps into; PanoramaSpec
// without T_body_pano): P sits at the body (= IMU) origin and is oriented like cam0. With the
// file's T_cam_imu = [R_k | t_k] (p_camk = R_k·p_imu + t_k) and its rigid inverse as rig.h defines
// it (camera centre −R_kᵀ·t_k with the rotation as printed):
//   T_pano_imu  = [Q_0 | 0],
//   T_imu_camk  = [Q_kᵀ | −R_kᵀ·t_k],
//   T_pano_camk = T_pano_imu·T_imu_camk = [Q_0·Q_kᵀ | −Q_0·R_kᵀ·t_k],
// where Q is the orthogonal polar factor of the printed R (its nearest rotation): printed rotations
// are orthonormal only to the digits a calibration prints (RᵀR − I up to ~1e-9, HILTI 2022). Q is
// found here by Newton's iteration X ← (X + X⁻ᵀ)/2, which converges quadratically.
#pragma once

#include <Eigen/LU>

#include "spherebench/core/common/types.h"
#include "spherebench/core/rig/rig.h"

namespace sb::test {

inline Mat3 polar_rotation(Mat3 X) {
  for (int i = 0; i < 6; ++i) X = 0.5 * (X + X.inverse().transpose());
  return X;
}

inline Transform composed_T_pano_cam(const Rig& rig, int k) {
  const Eigen::Matrix4d& T0 = rig.cameras.front().T_cam_imu.matrix();
  const Eigen::Matrix4d& Tk = rig.cameras[k].T_cam_imu.matrix();
  const Mat3 Q0 = polar_rotation(T0.topLeftCorner<3, 3>()), Qk = polar_rotation(Tk.topLeftCorner<3, 3>());
  const Vec3 centre_imu = -Tk.topLeftCorner<3, 3>().transpose() * Tk.topRightCorner<3, 1>();
  Transform T_pano_cam = Transform::Identity();
  T_pano_cam.linear() = Q0 * Qk.transpose();
  T_pano_cam.translation() = Q0 * centre_imu;
  return T_pano_cam;
}

// Its rigid inverse: p_camk = (Q_0·Q_kᵀ)ᵀ·(p_pano − centre_pano).
inline Transform composed_T_cam_pano(const Rig& rig, int k) {
  const Transform T_pano_cam = composed_T_pano_cam(rig, k);
  Transform T_cam_pano = Transform::Identity();
  T_cam_pano.linear() = T_pano_cam.linear().transpose();
  T_cam_pano.translation() = -(T_pano_cam.linear().transpose() * T_pano_cam.translation());
  return T_cam_pano;
}

}  // namespace sb::test
