// The estimator configuration: one YAML file, loaded in one place, validated once, then passed by
// const reference. Sections (more will come):
//
//   panorama:  radius_m, fov_h_deg, fov_v_deg, width_px, height_px, optional T_body_pano
//   features:  fast_threshold, cell_px, max_per_cell, border_px
//   eskf:      window, policy, residual, pixel_sigma_px, chi2_probability, post_update_outlier_sigma,
//              min_parallax_deg, min_depth_m, max_depth_m, triangulation_outlier_sigma,
//              max_landmarks_per_update, max_imu_step_s, max_imu_gap_s, imu_gap_gyro_noise,
//              imu_gap_accel_noise, gravity_mps2, estimate_time_offset, time_offset_sigma_s,
//              rolling_shutter
//   frontend:  kind (hofa | klt: which front-end runs, make_frontend.h);
//              HOFA's: pyramid_levels, cell_px, max_features, max_features_per_camera, max_failures,
//              max_elevation_deg,
//              multi_camera, verify_gate_px, withhold_span_px,
//              keyframe_min_tracked, keyframe_min_angle_deg, min_depth_m,
//              max_depth_m, epipolar_step_px, epipolar_max_steps, max_mean_sq_diff, pixel_error,
//              clahe, range_filter, align_max_iterations, align_converged_step_px, align_max_shift_px,
//              align_estimate_gain, align_coarse_levels, seed_convergence_fraction;
//              KLT's (frontend/klt_tracker.h): klt_window_px, klt_pyramid_levels,
//              klt_max_iterations, klt_epsilon, klt_max_features_per_camera, klt_grid_cells,
//              klt_fast_threshold, klt_min_distance_px, klt_forward_backward_px,
//              klt_ransac_angle_deg, klt_threads
//   health:    min_observations, lost_frames, max_rejected_fraction, min_tested, reinitialize (tracking-loss
//              detection on images, HealthConfig)
//   init:      window_s, block_s, max_accel_std_mps2, max_gyro_std_radps, accel_bias_prior_mps2
//              (the static initialisation's stillness test and prior, eskf/static_init.h);
//              dynamic_window_s, dynamic_min_frames, dynamic_min_landmarks,
//              dynamic_min_observations, dynamic_max_residual_deg (eskf/dynamic_init.h)
//   zupt:      enabled, span_s, max_disparity_deg, min_features, sigma_mps (the zero-velocity
//              update, eskf/zero_velocity.h)
//   inputs:    min_mid_tone_fraction, gyro_range_radps, accel_range_mps2 (what the image mode
//              screens out of the recording and reports, InputsConfig)
//
// Defaults are allowed for whole keys only: a missing section or key keeps its in-class default
// (an empty document or an empty section `panorama:` means "all defaults"), but a present key must
// be valid — wrong type, out of range, unknown or duplicate keys are InputErrors
// "<source>: <section>.<key>: <what was expected>". The shipped scenarios/estimator_default.yaml
// lists every key at its default.
//
// format_estimator_config prints every double shortest round-trip, so format → parse is exact and the
// resolved configuration can be echoed into an output folder and re-read identically.
// Angles are degrees in the file and in PanoramaConfig; to_spec() converts to radians, the only
// place that does.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/vio/eskf/eskf.h"
#include "spherebench/vio/eskf/dynamic_init.h"
#include "spherebench/vio/eskf/static_init.h"
#include "spherebench/vio/eskf/zero_velocity.h"
#include "spherebench/vio/frontend/frontend.h"
#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/panorama/uspm.h"

namespace sb {

struct PanoramaConfig {
  double radius_m = 5.0;     // > 0, the sphere radius (assumed scene depth)
  double fov_h_deg = 360.0;  // (0, 360], azimuth span
  double fov_v_deg = 180.0;  // (0, 180], elevation span
  int width_px = 1536;       // [1, 16384]
  int height_px = 768;       // [1, 16384]
  // Pose of the panorama frame in the body frame (rigid). Unset: the Uspm default (body origin,
  // oriented like cam0).
  std::optional<Transform> T_body_pano;

  // deg → rad here; the values are already validated.
  PanoramaSpec to_spec() const;
};

// The features section is the detector's own options struct (frontend/pano_features.h).
using FeatureConfig = FeatureOptions;

// The eskf section is the filter's own options struct (eskf/eskf.h).
using EskfConfig = eskf::EskfOptions;

enum class FrontendKind { hofa, klt };
std::string_view to_string(FrontendKind kind);

// The frontend section: which front-end runs, and the options of each (frontend/frontend.h). HOFA's
// keys carry no prefix, KLT's the prefix klt_. HOFA's detector options are the features section,
// filled in by hofa_options(); KLT has its own FAST threshold (klt_fast_threshold).
struct FrontendConfig {
  FrontendKind kind = FrontendKind::hofa;
  frontend::HofaOptions hofa;
  frontend::KltOptions klt;

  friend bool operator==(const FrontendConfig&, const FrontendConfig&) = default;
};

// The health section: tracking is lost when, in lost_frames frames in a row, the front-end
// observes fewer than min_observations points, or the filter's χ² gate rejects more than
// max_rejected_fraction of the landmarks tested over the last lost_frames frames that tested at
// least min_tested (the estimate and the images disagree; tracking_health.h); the front-end is
// then reset (new points from the next frame), the event is recorded and, with reinitialize, the
// filter starts afresh from the next frames with the gauge kept (pipeline/filter_run.h); without,
// it carries on with the IMU.
struct HealthConfig {
  int min_observations = 10;          // ≥ 0 (0: never lost this way)
  int lost_frames = 5;                // ≥ 1
  double max_rejected_fraction = 0.25; // (0, 1]; 1: never lost this way (healthy runs: at most 0.074 per frame)
  int min_tested = 5;                 // ≥ 1
  bool reinitialize = true;

  friend bool operator==(const HealthConfig&, const HealthConfig&) = default;
};

// The screening of the recording (pipeline/input_screening.h): a camera image with fewer than
// min_mid_tone_fraction of its pixels at mid tones (gray 4–251) is black or saturated and is
// treated as absent from its frame; IMU readings at or beyond the sensor's range (0: unknown, not
// checked) are counted as saturated (and used as logged: the true value is unknown).
struct InputsConfig {
  double min_mid_tone_fraction = 0.01;  // [0, 1); 0: never screen an image out
  double gyro_range_radps = 0.0;        // ≥ 0, e.g. 34.9 for ±2000 °/s
  double accel_range_mps2 = 0.0;        // ≥ 0, e.g. 156.9 for ±16 g

  friend bool operator==(const InputsConfig&, const InputsConfig&) = default;
};

struct EstimatorConfig {
  PanoramaConfig panorama;
  FeatureConfig features;
  EskfConfig eskf;
  FrontendConfig frontend;
  HealthConfig health;
  eskf::StaticInitOptions init;  // gravity_mps2 is not read: the filter's eskf.gravity_mps2 is used
  eskf::DynamicInitOptions dynamic_init;  // the init section's dynamic_* keys (gravity as above)
  eskf::ZeroVelocityOptions zupt;
  InputsConfig inputs;

  // The tracker's options: the frontend section with the features section as its detector.
  frontend::HofaOptions hofa_options() const;
};

// Value equality (== on doubles; T_body_pano: both unset, or both set with equal matrices).
bool operator==(const PanoramaConfig& a, const PanoramaConfig& b);
bool operator==(const EstimatorConfig& a, const EstimatorConfig& b);

EstimatorConfig load_estimator_config(const std::filesystem::path& file);
// Parses configuration text; `source` names it in error messages.
EstimatorConfig parse_estimator_config(const std::string& text, const std::string& source);
// YAML with every key (T_body_pano only when set), doubles shortest round-trip.
std::string format_estimator_config(const EstimatorConfig& config);
// Applies one command-line override `section.key=value` (`--set panorama.width_px=1024`); the value
// is YAML (a number, or a flow list such as [[1,0,0,0],…] for T_body_pano). Same validation and
// messages as the file, with the source "command line". On error `config` is unchanged.
void apply_override(EstimatorConfig& config, std::string_view assignment);
// The configuration a run uses: `file` (empty: the built-in defaults), then each override in order.
EstimatorConfig resolve_estimator_config(const std::filesystem::path& file,
                                         const std::vector<std::string>& overrides);

}  // namespace sb
