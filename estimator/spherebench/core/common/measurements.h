// The sensor and truth records every layer shares: an IMU reading, a ground-truth state, a
// camera observation of a landmark and a landmark position. File readers (core/io) fill them, the
// simulator writes them and the filter consumes them, so none of those has to include the others.
// Frames: the body is the IMU frame, q_world_body is Hamilton body → world; timestamps int64 ns.
#pragma once

#include "spherebench/core/common/types.h"

namespace sb {

// One IMU row: instantaneous body rate and specific force in the IMU frame.
struct ImuSample {
  TimeNs t_ns = 0;
  Vec3 gyro_radps = Vec3::Zero();
  Vec3 accel_mps2 = Vec3::Zero();
};

// One state_groundtruth_estimate0 row; the body frame is the IMU.
struct GroundTruthState {
  TimeNs t_ns = 0;
  Vec3 p_world = Vec3::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Vec3 v_world = Vec3::Zero();
  Vec3 gyro_bias = Vec3::Zero();
  Vec3 accel_bias = Vec3::Zero();
};

// One truth observation of a landmark in a camera image.
struct TrackObservation {
  TimeNs t_ns = 0;
  int id = 0;
  Vec2 uv_px = Vec2::Zero();
};

// One pixel observation of landmark `id` in camera `cam` at one frame: what a front-end (or the
// simulator's truth tracks) hands the filter.
struct PixelObservation {
  int cam = 0;
  int id = 0;
  Vec2 uv_px = Vec2::Zero();
};

struct Landmark {
  int id = 0;
  Vec3 p_world = Vec3::Zero();
};

}  // namespace sb
