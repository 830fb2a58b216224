// The files `spherebench vio` writes about one filter run (truth_feature_run.h), beside
// trajectory.tum (eval/trajectory.h) and pose_covariance.csv (eval/pose_covariance.h), and its
// human summary. Every number is printed shortest-round-trip.
//
//   covariance_diag.csv  per frame: t_ns and the 15 diagonal entries of the IMU error-state
//                        covariance [dtheta_body(3) rad^2, dp(3) m^2, dv(3) m^2/s^2, dba(3) m^2/s^4,
//                        dbg(3) rad^2/s^2]
//   nees.csv             per frame: t_ns, nees_orientation (3 dof), nees_position (3 dof),
//                        nees_full (15 dof), position_error_m, orientation_error_deg
//   updates.csv          per frame: t_ns, observations, landmarks_used, landmarks_rejected_chi2,
//                        observations_rejected (the filter's update), then the zero-velocity test
//                        (eskf/zero_velocity.h): common_features, median_disparity_deg, still,
//                        zero_velocity (applied), zero_velocity_chi2
//   vio.yaml             the inputs (sequence, pixel σ, seed, init), frames and observations, the
//                        filter's statistics, time per frame (median, mean, p95, max), mean NEES,
//                        final error, ATE RMSE and the resolved configuration
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "spherebench/eval/evaluation.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/frontend.h"
#include "spherebench/core/io/read_report.h"
#include "spherebench/vio/pipeline/input_screening.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"

namespace sb::vio {

// The initialisation names used on the command line and in vio.yaml: "truth", "static", "dynamic"
// and "auto".
std::string_view to_string(InitMode mode);
// InputError "expected truth, static, dynamic or auto, got '<text>'" for anything else.
InitMode parse_init_mode(std::string_view text);

// The run's estimate and the truth (both in the filter's world) as the evaluation reads them.
std::vector<eval::StampedPose> estimated_poses(const VioRunResult& run);
std::vector<eval::StampedPose> truth_poses(const VioRunResult& run);
// The [δθ_body, δp_world] block of every frame's covariance, symmetrised.
std::vector<eval::PoseCovariance> pose_covariances(const VioRunResult& run);

// The figures vio.yaml and the summary report.
struct VioRunFigures {
  std::size_t frames = 0;
  double time_median_ms = 0.0, time_mean_ms = 0.0, time_p95_ms = 0.0, time_max_ms = 0.0;  // the filter
  // The observation source (the front-end on images; ~0 for truth tracks) and source + filter.
  double source_median_ms = 0.0, source_p95_ms = 0.0, total_median_ms = 0.0, total_p95_ms = 0.0;
  double mean_observations = 0.0;  // per frame, handed to the filter
  double mean_nees_orientation = 0.0, mean_nees_position = 0.0, mean_nees_full = 0.0;
  double final_position_error_m = 0.0, final_orientation_error_deg = 0.0;
  double ate_rmse_m = 0.0;
  // eskf.estimate_time_offset: the final estimate and its σ (σ 0: not estimated).
  double time_offset_s = 0.0, time_offset_sigma_s = 0.0;
};
// `run` has at least one frame; `evaluation` is the run's against its truth (null without truth:
// the error figures are NaN).
VioRunFigures vio_run_figures(const VioRunResult& run, const eval::EvalResult* evaluation);

// Tracking lost (the health section of the configuration): when, why, and when the front-end
// observed enough points again (0: not before the end).
struct TrackingLossEvent {
  TimeNs t_ns = 0;
  TimeNs recovered_t_ns = 0;
  std::string reason;
};


// What vio.yaml echoes about the run's inputs.
struct VioRunInputs {
  std::string sequence;
  // Image mode: the front-end that ran and its counters (null: --truth-features, whose pixel σ,
  // seed and track counts follow).
  const frontend::FrontendCounters* frontend = nullptr;
  std::string frontend_kind;
  std::string rig_source;
  std::string cameras;           // the labels of the cameras used, "cam0, cam1"
  long images_missing = 0;       // listed in a camK/data.csv without a file
  const std::vector<TrackingLossEvent>* tracking_loss = nullptr;  // image mode
  const std::vector<ReinitializationEvent>* reinitializations = nullptr;  // image mode
  double pixel_sigma_px = 1.0;  // the noise added to the tracks
  std::uint64_t seed = 1;
  InitMode init = InitMode::truth;
  std::string init_choice;  // VioRunResult::init_choice
  long observations_in_tracks = 0;
  long observations_dropped_outside_image = 0;
  std::vector<CameraInputCounts> camera_inputs;  // image mode
  long imu_saturated_samples = 0;  // readings at the configured sensor range (inputs section)
  ReadReport imu_read;           // rows mav0/imu0/data.csv's reader skipped
  ReadReport ground_truth_read;  // rows the ground truth's reader skipped
  std::string ground_truth;      // image mode: which ground truth was read (empty: not echoed)
};

// One line "vio: inputs: …" with every non-zero count of what the readers skipped and the
// screening found (IMU rows, gaps and saturated samples; per camera missing files, absent, black
// and saturated frames), or "" when the recording was clean.
std::string format_input_summary(const VioRunInputs& inputs, const eskf::EskfStats& stats);

void write_covariance_diag_csv(const std::filesystem::path& file, const VioRunResult& run);
void write_nees_csv(const std::filesystem::path& file, const VioRunResult& run);
// updates.csv: per frame, the filter's update (landmarks used and rejected) and the zero-velocity
// test and update.
void write_updates_csv(const std::filesystem::path& file, const VioRunResult& run);
// `has_truth` false: no mean_nees, final_error and ate_rmse_m (ground_truth: false instead).
void write_vio_yaml(const std::filesystem::path& file, const VioRunInputs& inputs, const EstimatorConfig& config,
                    const eskf::EskfStats& stats, const VioRunFigures& figures, bool has_truth = true);
// Three lines "vio: …": counts and time per frame, errors against truth, mean NEES (without truth,
// one line saying there is none in place of the last two).
std::string format_vio_summary(const eskf::EskfStats& stats, const VioRunFigures& figures, bool has_truth = true);

}  // namespace sb::vio
