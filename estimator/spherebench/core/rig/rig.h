// A multi-camera rig with its IMU: the cameras, their extrinsics and time offsets, and the IMU's
// Kalibr noise model. The body frame is the IMU frame.
//
// Extrinsics are stored as Kalibr writes them, T_cam_imu (p_cam = T_cam_imu · p_imu), exactly as
// read, so that a Kalibr file round-trips losslessly; T_imu_cam() is its rigid inverse. Time shift
// follows Kalibr: t_imu = t_cam + timeshift_cam_imu_s.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spherebench/core/camera/camera.h"
#include "spherebench/core/common/types.h"
#include "spherebench/core/geometry/rigid.h"

namespace sb {

struct RigCamera {
  std::string label;  // "cam0", "cam1", … (the Kalibr key)
  Camera camera;
  Transform T_cam_imu = Transform::Identity();
  double timeshift_cam_imu_s = 0.0;
  std::vector<int> overlaps;  // Kalibr cam_overlaps
  std::string rostopic;       // "/camK/image_raw" when the file has none
  // Kalibr's rolling-shutter line delay (s), kept for lossless round trips; the simulator and
  // estimator model global shutters and ignore it.
  std::optional<double> line_delay_s;

  // The rigid inverse of T_cam_imu exactly as stored (rotation as printed in the file).
  Transform T_imu_cam() const { return T_cam_imu.inverse(Eigen::Isometry); }
  // The camera pose in the body (= IMU) frame as a proper rigid transform: the file's rotation
  // projected onto SO(3). Use this for geometry; it differs from T_imu_cam() by < 1e-6.
  Transform T_body_cam() const { return nearest_rigid(T_imu_cam()); }
};

// Kalibr IMU noise densities (continuous time) and rate. Discrete per-sample values follow Kalibr:
// white σ_d = σ·√rate, bias random-walk step σ_b/√rate.
struct ImuNoise {
  double accel_white_mps2_per_rthz = 0.0;
  double accel_walk_mps3_per_rthz = 0.0;
  double gyro_white_radps_per_rthz = 0.0;
  double gyro_walk_radps2_per_rthz = 0.0;
  double rate_hz = 0.0;
  std::string rostopic = "/imu0";
};

struct Rig {
  std::vector<RigCamera> cameras;
};

}  // namespace sb
