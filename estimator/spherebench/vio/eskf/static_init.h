// Static initialisation for datasets: the rig must be at rest for the first window_s
// of IMU data. Gravity alignment from the averaged accelerometer (at rest it reads f = R_wbᵀ·(−g),
// so R_wb maps the mean direction f̂ to world +z; yaw is unobservable and set to 0), the gyro bias
// from the averaged gyro, the accelerometer bias 0 (at rest it cannot be told from a tilt), the
// position 0 and the velocity 0. P0: roll/pitch from the mean accelerometer's noise (plus the
// unmodelled accelerometer bias prior), yaw and position ~0 (they are the gauge: the world frame is
// defined by this pose), the gyro bias from its mean's noise.
//
// The stillness test looks at motion, not vibration: the window is cut into blocks of block_s and
// the start is "static" when the standard deviation of the block means (accelerometer and gyro)
// stays under its limit and ‖f̄‖ is within 0.3 m/s² of ‖g‖. Vibration well above 1/block_s (a
// multicopter's motors, 50–200 Hz) averages out inside a block, motion does not: on EuRoC V1_01
// standing on the ground with its motors running, the raw accelerometer sd is 1.12 m/s² but the
// 0.1 s means spread by 0.10 m/s² (0.006 rad/s gyro), while the same MAV taking off spreads them by
// 1.1 m/s² (0.08 rad/s). The means' own noise — the block means' spread over √blocks, or the white
// noise model when larger — gives the tilt and gyro-bias covariance, so vibration widens P0
// rather than biasing it. Otherwise InputError says which test failed, by how much, and that a
// moving start needs the dynamic initialisation (dynamic_init.h).
#pragma once

#include <string>
#include <vector>

#include "spherebench/vio/eskf/imu_state.h"
#include "spherebench/core/common/measurements.h"
#include "spherebench/core/rig/rig.h"

namespace sb::eskf {

struct StaticInitOptions {
  double window_s = 1.0;
  double block_s = 0.1;               // the blocks whose means are compared (≤ window_s / 4)
  double max_accel_std_mps2 = 0.2;    // of the block means: EuRoC at rest, motors on 0.10, taking off 1.1
  double max_gyro_std_radps = 0.02;   // of the block means: EuRoC at rest 0.006, taking off 0.08
  double accel_bias_prior_mps2 = 0.05;  // σ of the (unknown) accelerometer bias
  double gravity_mps2 = 9.81;

  friend bool operator==(const StaticInitOptions&, const StaticInitOptions&) = default;
};

struct StaticInitResult {
  ImuState state;
  Mat15 P0 = Mat15::Zero();
  int samples = 0;
  double accel_std_mps2 = 0.0, gyro_std_radps = 0.0;              // of the block means (the test)
  double accel_raw_std_mps2 = 0.0, gyro_raw_std_radps = 0.0;      // of the samples (noise + vibration)
};

// Uses the samples in [t_start_ns, t_start_ns + window_s]; `source` names the data in errors.
StaticInitResult static_initialize(const std::vector<ImuSample>& imu, TimeNs t_start_ns, const ImuNoise& noise,
                                   const StaticInitOptions& options, const std::string& source);

}  // namespace sb::eskf
