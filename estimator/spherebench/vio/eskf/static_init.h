// Static initialisation for datasets: the rig must be at rest for the first window_s
// of IMU data. Gravity alignment from the averaged accelerometer (at rest it reads f = R_wbᵀ·(−g),
// so R_wb maps the mean direction f̂ to world +z; yaw is unobservable and set to 0), the gyro bias
// from the averaged gyro, the accelerometer bias 0 (at rest it cannot be told from a tilt), the
// position 0 and the velocity 0. P0: roll/pitch from the mean accelerometer's noise (plus the
// unmodelled accelerometer bias prior), yaw and position ~0 (they are the gauge: the world frame is
// defined by this pose), the gyro bias from its mean's noise.
//
// The start is "static" when the accelerometer and gyro standard deviations over the window stay
// under their limits and ‖f̄‖ is within 0.3 m/s² of ‖g‖; otherwise InputError says which test
// failed, by how much, and what a moving start would need: a dynamic initialiser (visual-inertial
// structure from motion over the first frames — velocity, gravity and biases from pre-integrated
// IMU between triangulated poses), which is later work.
#pragma once

#include <string>
#include <vector>

#include "spherebench/vio/eskf/imu_state.h"
#include "spherebench/core/common/measurements.h"
#include "spherebench/core/rig/rig.h"

namespace sb::eskf {

struct StaticInitOptions {
  double window_s = 1.0;
  double max_accel_std_mps2 = 0.1;
  double max_gyro_std_radps = 0.02;
  double accel_bias_prior_mps2 = 0.05;  // σ of the (unknown) accelerometer bias
  double gravity_mps2 = 9.81;
};

struct StaticInitResult {
  ImuState state;
  Mat15 P0 = Mat15::Zero();
  int samples = 0;
  double accel_std_mps2 = 0.0, gyro_std_radps = 0.0;
};

// Uses the samples in [t_start_ns, t_start_ns + window_s]; `source` names the data in errors.
StaticInitResult static_initialize(const std::vector<ImuSample>& imu, TimeNs t_start_ns, const ImuNoise& noise,
                                   const StaticInitOptions& options, const std::string& source);

}  // namespace sb::eskf
