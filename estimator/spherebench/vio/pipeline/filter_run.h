// The filter over a sequence, whatever produces its observations: the one loop that feeds the IMU,
// predicts each frame, asks an observation source for the frame's pixel observations (the
// simulator's truth tracks, or an image front-end given the prediction), updates, and records
// the state against the ground truth.
//
// Initialisation: `truth` (the ground truth at the first frame, P0 = diag(σ_θ 1e-3 rad, σ_p 1e-3 m,
// σ_v 1e-2 m/s, σ_ba 1e-2 m/s², σ_bg 1e-3 rad/s)²), `static` (eskf/static_init.h over the
// first second) or `dynamic` (eskf/dynamic_init.h over the first window of frames); for the
// last two the truth is expressed in the filter's world by the yaw and translation of the first
// pose — the gauge — for the NEES.
// Re-initialisation: when the frame observer says tracking is lost, the filter starts afresh at
// the next frame — static when the IMU is at rest over init.window_s from there, else dynamic over
// the next window of frames (init_source's observations) — keeping the gauge: position and yaw
// continue from the IMU's dead reckoning, with their covariance; roll, pitch, velocity and the
// landmark map are the initialisation's; the biases keep the filter's estimates (the gyro's is
// measured anew at rest) under the initialisation's prior covariance. When neither can start, the
// filter carries on and tries again after the window. Each try is a ReinitializationEvent.
// NEES per frame against the ground truth at the frame time (linearly interpolated, attitude by
// slerp), in the imu_state.h convention: orientation (3), position (3) and the full 15-dof state.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/eskf/eskf.h"
#include "spherebench/vio/eskf/dynamic_init.h"
#include "spherebench/vio/eskf/static_init.h"
#include "spherebench/vio/eskf/zero_velocity.h"

namespace sb::vio {

// dynamic: eskf/dynamic_init.h over the first window of frames (their observations from
// VioRunOptions::init_source when set, else from the run's source), which the filter then takes
// as they are. auto_select: static when the IMU's stillness test passes over the first second,
// else dynamic; an InputError giving both tests' figures when neither can start.
enum class InitMode { truth, static_start, dynamic, auto_select };

// Fills `observations` (cleared by the caller) for frame `frame` at t_ns, given the filter's IMU
// prediction of the body state there.
using ObservationSource = std::function<void(std::size_t frame, TimeNs t_ns, const eskf::ImuState& predicted,
                                             std::vector<PixelObservation>* observations)>;

struct VioRunOptions {
  InitMode init = InitMode::truth;
  eskf::StaticInitOptions static_init;
  eskf::DynamicInitOptions dynamic_init;
  // The dynamic initialisation's observations (called with a default state: no prediction yet);
  // empty: the run's source. Its ids must not clash with the run's source's.
  ObservationSource init_source;
  eskf::ZeroVelocityOptions zero_velocity;  // the images' stillness test and the update after it
};

struct VioFrameRecord {
  TimeNs t_ns = 0;
  eskf::ImuState state;
  eskf::Mat15 P = eskf::Mat15::Zero();
  eskf::ImuState truth;                 // in the filter's world
  double nees_theta = 0.0, nees_pos = 0.0, nees_full = 0.0;
  double err_pos_m = 0.0, err_theta_rad = 0.0;
  double seconds = 0.0;                 // the filter's wall time (predict + process_frame)
  double source_seconds = 0.0;          // the observation source's (the front-end's) wall time
  int observations = 0;                 // handed to the filter
  double time_offset_s = 0.0, time_offset_sigma_s = 0.0;  // eskf.estimate_time_offset (else 0)
  eskf::FrameResult result;
  eskf::StillnessDecision stillness;    // the zero-velocity test on this frame's observations
  bool zero_velocity = false;           // the zero-velocity update was applied
  double zero_velocity_chi2 = 0.0;      // its χ² (when the test said still)
};

struct ReinitializationEvent {
  TimeNs requested_t_ns = 0;  // the frame tracking was lost at
  TimeNs t_ns = 0;            // the frame the new start is at
  bool succeeded = false;
  std::string how;            // the initialisation's choice, or why neither could start
};

struct VioRunResult {
  std::vector<VioFrameRecord> frames;
  eskf::EskfStats stats;
  Transform T_filter_truth = Transform::Identity();  // truth world → filter world (identity for truth init)
  bool has_truth = true;  // false without ground truth: the records' truth, NEES and errors are NaN
  std::string init_choice;  // how the filter started and why (the stillness figures for static)
  std::vector<ReinitializationEvent> reinitializations;
};

// The ground-truth state at any t inside the ground truth (linear, slerp); InputError outside.
eskf::ImuState truth_state_at(const std::vector<GroundTruthState>& gt, TimeNs t_ns, const std::string& source);

using VioProgress = std::function<void(std::size_t done, std::size_t total)>;

// What the filter reads besides observations. `imu_source` and `gt_source` name the files in errors.
struct FilterInputs {
  const Rig& rig;
  const ImuNoise& imu_noise;
  const std::vector<ImuSample>& imu;
  const std::vector<GroundTruthState>& ground_truth;
  std::string imu_source, gt_source;
};

// Called after each frame's update with its record (the health checks of the image mode); true:
// tracking is lost, re-initialise the filter from the next frame.
using FrameObserver = std::function<bool(std::size_t frame, const VioFrameRecord& record)>;

// Runs the filter over the frames at `frame_t_ns` (IMU clock, increasing); stops early when the
// IMU ends before a frame. An empty ground truth is allowed with static initialisation (a real
// recording without it): nothing is compared then.
VioRunResult run_filter(const FilterInputs& inputs, const std::vector<TimeNs>& frame_t_ns,
                        const ObservationSource& source, const eskf::EskfOptions& filter_options,
                        const VioRunOptions& run_options, const VioProgress& progress = {},
                        const FrameObserver& on_frame = {});

}  // namespace sb::vio
