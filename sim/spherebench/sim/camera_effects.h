// The simulated cameras' sensor effects: clock offset and frame-time jitter, exposure (motion
// blur), rolling shutter, vignetting and auto-exposure. All are off by default: an ideal global
// shutter camera exposing for an instant at its stamp, the rig's own timeshift_cam_imu.
//
// Timing conventions (the Kalibr ones; scenarios/seeker_omni4_room.yaml documents the keys):
//   t_imu = t_cam + timeshift_cam_imu                       the stamp on the IMU clock
//   t_capture = t_imu + jitter                              the frame's true capture instant
//   row v is exposed around t_capture + v · line_delay      (row 0 at the stamp: Kalibr's
//                                                            RollingShutter::temporalOffset)
//   the exposure window of a row is [t_row − exposure/2, t_row + exposure/2]: the stamp is the
//   middle of the exposure (as ESIM stamps its blurred frames).
// The truth of each frame (capture instant, exposure, line delay, gain) is written to
// mav0/camK/frames_truth.csv; a non-zero line delay also goes into camchain-imucam.yaml as
// Kalibr's line_delay [s], and timeshift_cam_imu_s overrides the rig's timeshift there.
//
// Rendering: a blurred image is the mean of blur_samples sub-frames evenly spread over the
// exposure (the middle one at mid exposure, which also gives the depth and mask); a rolling
// shutter image is rendered in shutter_bands row bands, each band at the time of its middle row.
// Vignetting multiplies each pixel by V(ρ) = max(0, 1 − k·ρ²), ρ the distance from the principal
// point over the largest such distance to an image corner. Auto-exposure keeps a gain per camera
// that moves toward target_mean / (mean gray of the last frame) by the fraction 1 − e^(−T/τ) per
// frame (T the camera period) in log space, clamped to [min_gain, max_gain].
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "spherebench/core/io/yaml_reader.h"

namespace sb::sim {

// A gain schedule's key: at t_s seconds from the start of the sequence, the gain.
struct GainKey {
  double t_s = 0.0;
  double gain = 1.0;
};
// The schedule's gain at t_s: linear between keys, held before the first and after the last; 1 for
// an empty schedule.
double interpolate_gain(const std::vector<GainKey>& keys, double t_s);
// Reads a list of {t_s ≥ 0 strictly increasing, gain > 0}.
std::vector<GainKey> parse_gain_schedule(const YamlNode& list);
std::string format_gain_schedule(const std::vector<GainKey>& keys);

struct CameraEffect {
  double timeshift_cam_imu_s = 0.0;  // the value written to the camchain
  double frame_jitter_s = 0.0;       // σ of the Gaussian capture-time jitter (truncated at 3σ)
  double exposure_s = 0.0;           // 0: an instant
  int blur_samples = 5;              // odd, ≥ 3; used when exposure_s > 0
  double line_delay_s = 0.0;         // 0: global shutter
  int shutter_bands = 16;            // used when line_delay_s > 0
  double vignetting = 0.0;           // k in V(ρ) = max(0, 1 − k·ρ²), 0 ≤ k ≤ 1
  std::vector<GainKey> gain_schedule;  // this camera's exposure gain over time (empty: 1)

  bool blurred() const { return exposure_s > 0.0; }
  bool rolling() const { return line_delay_s > 0.0; }
  int time_samples() const { return blurred() ? blur_samples : 1; }
  int bands() const { return rolling() ? shutter_bands : 1; }
};

struct AutoExposure {
  bool enabled = false;
  double target_mean = 110.0;   // gray level the gain drives the image mean to
  double time_constant_s = 0.3;
  double min_gain = 0.25, max_gain = 4.0;
};

struct CameraEffects {
  std::vector<CameraEffect> cameras;  // one per rig camera
  AutoExposure auto_exposure;
};

// Defaults for a rig: each camera's timeshift and line delay as the rig's camchain gives them.
struct RigTiming {
  double timeshift_cam_imu_s = 0.0;
  double line_delay_s = 0.0;
};
CameraEffects default_camera_effects(const std::vector<RigTiming>& rig_cameras);

// The `cameras:` section: every key is one value (all cameras) or a list of one per camera:
//   timeshift_cam_imu_s (within ±1 s), frame_jitter_s (≥ 0), exposure_s (≥ 0), blur_samples (odd
//   3–63), line_delay_s (≥ 0), shutter_bands (1–256), vignetting (0–1),
//   gain_schedules: [[{t_s, gain}, …], …] (exactly one schedule per camera, [] for none),
//   auto_exposure: {target_mean (1–254), time_constant_s (> 0), min_gain (> 0), max_gain (≥ min)}
// `supersample` bounds the samples per pixel: supersample² · blur_samples ≤ 256 (the 16-bit
// accumulator of the renderer).
void parse_camera_effects(const YamlNode& node, int supersample, CameraEffects* effects);
// The section as parse_camera_effects reads it back exactly (lists, shortest round-trip numbers).
std::string format_camera_effects(const CameraEffects& effects);

}  // namespace sb::sim
