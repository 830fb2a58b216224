// IMU synthesis from an exact trajectory: noise-free truth, Kalibr-model measurements and the true
// biases at every sample, plus the camera frame clock.
//
// Frames. The trajectory frame (the `body` of MotionState) may differ from the IMU: T_traj_imu
// places the IMU in it (the rotation R_ti and the lever arm p_ti; default identity: the trajectory
// frame is the IMU). Everything this file returns is about the IMU frame, which is the body of the
// exported data set (EuRoC: the body is the IMU).
//
// Truth (instantaneous, at the sample time), with R, a, ω, α of the trajectory frame:
//   a_imu (world) = a + R·(α × p_ti + ω × (ω × p_ti))
//   f_imu = (R·R_ti)ᵀ·(a_imu − g),  g = (0, 0, −9.81)       (at rest, level: f = (0, 0, +9.81))
//   ω_imu = R_tiᵀ·ω
//
// Measurements: Kalibr's discrete model exactly, per axis, with Δ = 1/rate:
//   white: σ_d = σ·√rate = σ/√Δ;  bias step: σ_bd = σ_b/√rate = σ_b·√Δ
//   measured_k = truth_k + b_k + σ_d·n_k,    b_{k+1} = b_k + σ_bd·w_k,    b_0 = the initial bias
// so sample k carries b_k, the bias before that sample's random-walk step. n_k, w_k are
// standard_normal(seed, stream, k, axis) (sim_random.h) with stream kStreamGyro / kStreamAccel,
// axis 0–2 for n_k and 3–5 for w_k. Sample k is at t_k = k·Δ from trajectory time 0, for
// 0 ≤ t_k ≤ duration: its noise depends only on (seed, k), never on the range requested.
//
// Rates are integer-ns periods: rate_hz must give 1e9/rate_hz an exact integer (200 Hz → 5 000 000
// ns); anything else throws sb::InputError naming the field (imu.update_rate for the IMU).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/motion/motion_types.h"
#include "spherebench/motion/trajectory.h"

namespace sb::sim {

// The period of a rate in integer ns; throws InputError "<field> must ..." unless rate_hz > 0 and
// 1e9 / rate_hz is an integer (to 1e-6 ns).
TimeNs period_ns_from_rate(double rate_hz, const std::string& field);

// The motion of a frame rigidly attached to the trajectory frame at T_traj_x: its pose, world
// velocity and acceleration, and body rate and angular acceleration in its own axes.
MotionState attached_motion(const MotionState& traj, const Transform& T_traj_x);

// The noise-free IMU reading of an IMU at T_traj_imu (formulas above).
ImuSample imu_truth(const MotionState& traj, const Transform& T_traj_imu = Transform::Identity());

struct ImuSynthOptions {
  Transform T_traj_imu = Transform::Identity();  // the IMU in the trajectory frame (rigid)
  std::uint64_t seed = 0;
  Vec3 initial_gyro_bias_radps = Vec3::Zero();  // b_g,0
  Vec3 initial_accel_bias_mps2 = Vec3::Zero();  // b_a,0
};

// One IMU sample: truth, measurement and the biases inside the measurement.
struct ImuRecord {
  std::int64_t index = 0;  // k: t_ns = k·period
  ImuSample truth;         // noise-free
  ImuSample measured;      // truth + bias + white noise
  Vec3 gyro_bias_radps = Vec3::Zero();
  Vec3 accel_bias_mps2 = Vec3::Zero();
};

class ImuSynthesizer {
 public:
  // Copies the trajectory. Throws InputError for a bad rate (imu.update_rate), a negative or
  // non-finite density (named by its Kalibr key) or a non-rigid T_traj_imu.
  ImuSynthesizer(const Trajectory& trajectory, const ImuNoise& noise, ImuSynthOptions options = {});

  TimeNs period_ns() const { return period_ns_; }
  std::int64_t num_samples() const { return num_samples_; }  // k = 0 … num_samples − 1
  const Trajectory& trajectory() const { return trajectory_; }
  const ImuSynthOptions& options() const { return options_; }
  double gyro_white_sigma() const { return gyro_white_d_; }  // per sample, σ_g·√rate
  double accel_white_sigma() const { return accel_white_d_; }
  double gyro_walk_sigma() const { return gyro_walk_d_; }  // per step, σ_bg/√rate
  double accel_walk_sigma() const { return accel_walk_d_; }

  // The noise-free reading at any t in [0, duration] (also between samples: RK4 stages).
  ImuSample truth_at(TimeNs t_ns) const;
  // Sample k (0 ≤ k < num_samples); throws std::out_of_range otherwise.
  ImuRecord sample(std::int64_t k) const;
  // All samples with t_begin_ns ≤ t_k ≤ t_end_ns, in order (bit-identical to the same samples of
  // any other range).
  std::vector<ImuRecord> generate(TimeNs t_begin_ns, TimeNs t_end_ns) const;
  std::vector<ImuRecord> generate_all() const { return generate(0, trajectory_.duration_ns()); }

  // The true biases b_k of sample k.
  void biases(std::int64_t k, Vec3* gyro_bias, Vec3* accel_bias) const;

  // The EuRoC ground-truth row of the IMU frame at a sample (pose, velocity, the record's biases).
  GroundTruthState ground_truth(const ImuRecord& record) const;
  // The same at any t in [0, duration]: the biases of the latest sample at or before t (held
  // constant between samples).
  GroundTruthState ground_truth_at(TimeNs t_ns) const;

 private:
  void step_bias(std::int64_t k, Vec3* bg, Vec3* ba) const;  // b_k → b_{k+1}

  Trajectory trajectory_;
  ImuSynthOptions options_;
  TimeNs period_ns_ = 0;
  std::int64_t num_samples_ = 0;
  double gyro_white_d_ = 0.0, accel_white_d_ = 0.0, gyro_walk_d_ = 0.0, accel_walk_d_ = 0.0;
  // b_k at k = i·kCheckpointStride, so any bias is reached in < kCheckpointStride steps.
  static constexpr std::int64_t kCheckpointStride = 1024;
  std::vector<Vec3> gyro_checkpoints_, accel_checkpoints_;
};

// One camera frame: its stamp on the camera clock and the trajectory (IMU) time it shows.
struct CameraFrameTime {
  std::int64_t index = 0;  // frame k: t_cam_ns = k·period
  TimeNs t_cam_ns = 0;
  TimeNs t_scene_ns = 0;  // t_cam + shift: render the scene at this trajectory time
};

// The frames of a camera at rate_hz (must divide 1e9: InputError naming rate_field otherwise) with
// Kalibr's timeshift_cam_imu_s (t_imu = t_cam + shift). The shift is rounded to the nearest ns
// (llround(shift·1e9)). Stamps are k·period, k ≥ 0, and only frames with
// 0 ≤ t_scene_ns ≤ duration_ns are returned.
std::vector<CameraFrameTime> camera_frame_times(TimeNs duration_ns, double rate_hz,
                                                double timeshift_cam_imu_s,
                                                const std::string& rate_field = "camera.rate_hz");

}  // namespace sb::sim
