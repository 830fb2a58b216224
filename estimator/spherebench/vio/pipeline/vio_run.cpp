#include "spherebench/vio/pipeline/vio_run.h"

#include <algorithm>
#include <ostream>

#include "spherebench/core/common/error.h"
#include "spherebench/eval/eval_report.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

constexpr double kDefaultPixelSigmaPx = 1.0;
// The filter's σ when --pixel-sigma 0 asks for exact tracks: a zero measurement noise would make
// the update singular.
constexpr double kMinFilterPixelSigmaPx = 1e-3;

// The configuration file and overrides, then the pixel σ as the filter's unless an override set it.
EstimatorConfig resolve_config(const TruthVioOptions& options) {
  EstimatorConfig config = resolve_estimator_config(options.config_file, options.overrides);
  const bool sigma_overridden = std::any_of(options.overrides.begin(), options.overrides.end(),
                                            [](const std::string& o) { return o.rfind("eskf.pixel_sigma_px", 0) == 0; });
  if (options.pixel_sigma_px && !sigma_overridden) {
    config.eskf.pixel_sigma_px = std::max(*options.pixel_sigma_px, kMinFilterPixelSigmaPx);
  }
  return config;
}

// The estimate and its covariances, as spherebench eval reads them.
void write_estimate(const fs::path& out, const VioRunResult& run) {
  eval::write_tum_trajectory(out / "trajectory.tum", estimated_poses(run));
  eval::write_pose_covariance_csv(out / "pose_covariance.csv", pose_covariances(run));
}

// The evaluation against the truth already brought into the filter's world, written to out/eval.
eval::EvalResult evaluate_run(const TruthVioOptions& options, const VioRunResult& run) {
  const std::vector<eval::StampedPose> est = estimated_poses(run), gt = truth_poses(run);
  const std::vector<eval::PoseCovariance> covariances = pose_covariances(run);
  eval::EvalOptions eo;
  eo.align = eval::AlignMode::none;
  const eval::EvalResult result = eval::evaluate(est, gt, &covariances, eo);
  eval::EvalInputs inputs;
  inputs.gt_path = (options.sequence_dir / "mav0" / "state_groundtruth_estimate0" / "data.csv").string();
  inputs.est_path = (options.output_dir / "trajectory.tum").string();
  inputs.covariance_path = (options.output_dir / "pose_covariance.csv").string();
  inputs.options = eo;
  eval::write_eval_outputs(options.output_dir / "eval", inputs, gt, result);
  return result;
}

}  // namespace

TruthVioResult run_truth_vio(const TruthVioOptions& options, const VioProgress& progress, std::ostream& summary,
                             std::ostream& warnings) {
  TruthVioResult result;
  result.config = resolve_config(options);

  const TruthFeatureSequence seq = load_truth_feature_sequence(options.sequence_dir, options.rig_file, options.repeats);
  VioRunInputs inputs;
  inputs.sequence = options.sequence_dir.string();
  inputs.pixel_sigma_px = options.pixel_sigma_px.value_or(kDefaultPixelSigmaPx);
  inputs.seed = options.seed;
  inputs.init = options.init;
  inputs.observations_in_tracks = seq.observations;
  inputs.imu_read = seq.imu_report;
  inputs.ground_truth_read = seq.ground_truth_report;
  for (const ReadReport* r : {&seq.imu_report, &seq.ground_truth_report}) {
    for (const std::string& w : read_warnings(*r)) warnings << "spherebench vio: warning: " << w << "\n";
  }
  const std::vector<TruthFeatureFrame> frames =
      add_pixel_noise(seq, inputs.pixel_sigma_px, options.seed, &inputs.observations_dropped_outside_image);

  VioRunOptions run_options;
  run_options.init = options.init;
  result.run = run_truth_features(seq, frames, result.config.eskf, run_options, progress);
  if (result.run.frames.empty()) throw InputError(inputs.sequence + ": no frame could be processed");

  fs::create_directories(options.output_dir);
  write_estimate(options.output_dir, result.run);
  write_covariance_diag_csv(options.output_dir / "covariance_diag.csv", result.run);
  write_nees_csv(options.output_dir / "nees.csv", result.run);
  result.evaluation = evaluate_run(options, result.run);
  result.figures = vio_run_figures(result.run, result.evaluation);
  write_vio_yaml(options.output_dir / "vio.yaml", inputs, result.config, result.run.stats, result.figures);
  for (const eskf::ImuGap& g : result.run.stats.propagation.gaps) {
    warnings << "spherebench vio: warning: no IMU samples for " << g.length_s() << " s (t_ns " << g.t_begin_ns
             << " to " << g.t_end_ns << "); propagated across the gap with its covariance grown\n";
  }

  summary << format_vio_summary(result.run.stats, result.figures) << "vio: wrote " << options.output_dir.string()
          << "/{trajectory.tum, pose_covariance.csv, covariance_diag.csv, nees.csv, vio.yaml, eval/}\n";
  return result;
}

}  // namespace sb::vio
