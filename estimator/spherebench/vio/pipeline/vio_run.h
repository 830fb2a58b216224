// `spherebench vio` as one call, in its two modes: on images (the configured front-end, HOFA or
// KLT, fed the filter's IMU prediction, its observations then updating the filter) or with
// --truth-features (the filter on a simulated sequence's truth tracks with pixel noise,
// truth_feature_run.h). Either is evaluated against the dataset's ground truth in the filter's
// world — no alignment, so the NEES is the filter's own — with every output in one folder:
//   trajectory.tum        the estimate at every frame (eval/trajectory.h, TUM text)
//   pose_covariance.csv   the 6x6 [dtheta_body, dp_world] covariance per frame (eval/pose_covariance.h)
//   covariance_diag.csv, nees.csv, vio.yaml   (vio_outputs.h)
//   eval/                 the evaluation of the trajectory (eval/eval_report.h)
//   timing.csv            images only: per frame the front-end's stages, the filter and the total (ms)
// Bad input (configuration, sequence files) is an InputError naming the file, raised before the
// output folder is created.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "spherebench/eval/evaluation.h"
#include "spherebench/vio/frontend/frontend.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"
#include "spherebench/vio/pipeline/vio_outputs.h"

namespace sb::vio {

struct TruthVioOptions {
  std::filesystem::path sequence_dir;  // a `spherebench sim` output folder
  std::filesystem::path output_dir;    // created
  std::filesystem::path rig_file;      // empty: sequence_dir/camchain-imucam.yaml
  std::vector<int> cameras;            // a subset of the rig's cameras (their tracks only); empty: all
  std::filesystem::path config_file;   // empty: the built-in defaults
  std::vector<std::string> overrides;  // `section.key=value`, applied after config_file, in order
  // σ of the pixel noise added to the tracks, and then also the filter's eskf.pixel_sigma_px
  // unless an override sets that key. Unset: 1 px of noise and the configuration's filter σ.
  std::optional<double> pixel_sigma_px;
  std::uint64_t seed = 1;  // of the pixel noise
  InitMode init = InitMode::truth;
  // skip: a repeated IMU or ground-truth timestamp is skipped, counted and warned about (the first
  // row kept); refuse: it is an error naming the file and line.
  RepeatedStamps repeats = RepeatedStamps::skip;
};

struct TruthVioResult {
  EstimatorConfig config;  // as resolved and echoed in vio.yaml
  VioRunResult run;
  eval::EvalResult evaluation;
  VioRunFigures figures;
};

// `progress` is called after every frame; the summary (format_vio_summary and the list of files
// written) goes to `summary`; one line per kind of skipped input row and per IMU gap to `warnings`.
TruthVioResult run_truth_vio(const TruthVioOptions& options, const VioProgress& progress, std::ostream& summary,
                             std::ostream& warnings);

// The image mode. Rig: `rig` (a camchain or preset), else DATASET/camchain-imucam.yaml, else the
// EuRoC sensor files (core/rig/dataset_rig.h); IMU noise: `imu_file`, else DATASET/imu.yaml, else
// mav0/imu0/sensor.yaml. Frames are those of mav0/camK/data.csv at instants (camera time + cam0's
// timeshift_cam_imu) inside both the IMU stream and the ground truth; a camera image listed but
// missing is an empty image to the front-end, counted and warned about.
struct ImageVioOptions {
  std::filesystem::path dataset_dir;   // the folder holding mav0/
  std::filesystem::path output_dir;    // created
  std::string rig;                     // camchain path or preset name; empty: the dataset's own
  std::vector<int> cameras;            // a subset of the rig's cameras (e.g. {0, 1}: a stereo pair); empty: all
  std::filesystem::path imu_file;      // Kalibr imu.yaml; empty: see above
  std::filesystem::path config_file;   // empty: the built-in defaults
  std::vector<std::string> overrides;  // `section.key=value`
  InitMode init = InitMode::static_start;
  std::optional<std::size_t> max_frames;
  RepeatedStamps repeats = RepeatedStamps::skip;
};

struct ImageVioResult {
  EstimatorConfig config;
  VioRunResult run;
  eval::EvalResult evaluation;
  VioRunFigures figures;
  frontend::FrontendCounters frontend;
  std::vector<frontend::StageSeconds> stages;  // per filter frame
  std::vector<TrackingLossEvent> tracking_loss;
};

ImageVioResult run_image_vio(const ImageVioOptions& options, const VioProgress& progress, std::ostream& summary,
                             std::ostream& warnings);

}  // namespace sb::vio
