#include "spherebench/vio/pipeline/vio_run.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/eval/eval_report.h"
#include "spherebench/vio/pipeline/input_screening.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"
#include "spherebench/vio/config/make_frontend.h"
#include "spherebench/vio/frontend/klt_tracker.h"
#include "spherebench/vio/pipeline/tracking_health.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

long reinitialized(const VioRunResult& run) {
  long n = 0;
  for (const ReinitializationEvent& e : run.reinitializations) n += e.succeeded ? 1 : 0;
  return n;
}

constexpr double kDefaultPixelSigmaPx = 1.0;
// Added to the ids of the dynamic initialisation's KLT tracks (front-end ids count up from 0).
constexpr int kInitTrackIdOffset = 1 << 29;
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
eval::EvalResult evaluate_run(const fs::path& gt_path, const fs::path& output_dir, const VioRunResult& run) {
  const std::vector<eval::StampedPose> est = estimated_poses(run), gt = truth_poses(run);
  const std::vector<eval::PoseCovariance> covariances = pose_covariances(run);
  eval::EvalOptions eo;
  eo.align = eval::AlignMode::none;
  const eval::EvalResult result = eval::evaluate(est, gt, &covariances, eo);
  eval::EvalInputs inputs;
  inputs.gt_path = gt_path.string();
  inputs.est_path = (output_dir / "trajectory.tum").string();
  inputs.covariance_path = (output_dir / "pose_covariance.csv").string();
  inputs.options = eo;
  eval::write_eval_outputs(output_dir / "eval", inputs, gt, result);
  return result;
}

// The dataset's ground truth: the EuRoC 17-column state (poses, velocities, biases), else TUM-VI's
// mav0/mocap0 poses (velocities and biases NaN: only the pose is compared), else none (empty file).
struct GroundTruthFile {
  fs::path file;
  ReadRows<GroundTruthState> rows;
  std::string description;
};

GroundTruthFile read_dataset_ground_truth(const fs::path& mav0, RepeatedStamps repeats) {
  GroundTruthFile out;
  const fs::path state = mav0 / "state_groundtruth_estimate0" / "data.csv", mocap = mav0 / "mocap0" / "data.csv";
  if (fs::is_regular_file(state)) {
    out.file = state;
    out.rows = read_ground_truth_csv(state, repeats);
    out.description = "state_groundtruth_estimate0 (poses, velocities and biases)";
  } else if (fs::is_regular_file(mocap)) {
    out.file = mocap;
    const eval::TrajectoryRead read = eval::read_trajectory(mocap, repeats);
    if (read.format != eval::TrajectoryFormat::tumvi_mocap) {
      throw InputError(mocap.string() + ": expected the TUM-VI mocap layout (8 comma-separated columns t_ns, p xyz, "
                       "q wxyz)");
    }
    out.rows.report = read.report;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const eval::StampedPose& p : read.poses) {
      GroundTruthState g;
      g.t_ns = p.t_ns;
      g.p_world = p.T_world_body.translation();
      g.q_world_body = Eigen::Quaterniond(p.T_world_body.linear());
      g.v_world = g.gyro_bias = g.accel_bias = Vec3::Constant(nan);
      out.rows.rows.push_back(g);
    }
    out.description = "mocap0 (poses only: no velocity or biases, so no full NEES)";
  }
  return out;
}

// Removes the saturated IMU samples (input_screening.h), with a warning.
ImuSaturation screen_saturated_imu(std::vector<ImuSample>* imu, const InputsConfig& config, const fs::path& file,
                                   std::ostream& warnings) {
  const ImuSaturation s = remove_saturated_imu(imu, config.gyro_range_radps, config.accel_range_mps2);
  if (s.samples > 0) {
    warnings << "spherebench vio: warning: " << file.string() << ": " << s.samples
             << " IMU sample(s) at the sensor's range (inputs.gyro_range_radps / accel_range_mps2; the first at t_ns "
             << s.first_t_ns << "): saturated, removed and bridged as IMU gaps\n";
  }
  return s;
}

void warn_gaps(const eskf::EskfStats& stats, std::ostream& warnings) {
  for (const eskf::ImuGap& g : stats.propagation.gaps) {
    warnings << "spherebench vio: warning: no IMU samples for " << g.length_s() << " s (t_ns " << g.t_begin_ns
             << " to " << g.t_end_ns << "); propagated across the gap with its covariance grown\n";
  }
}

// timing.csv of the image mode: the front-end's stages, its whole call, the filter, the total.
void write_timing_csv(const fs::path& file, const VioRunResult& run, const std::vector<frontend::StageSeconds>& st) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot write");
  out << "# t_ns, panorama_ms, pyramid_ms, seeds_ms, tracking_ms, detection_ms, frontend_ms, filter_ms, total_ms, "
         "observations\n";
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const VioFrameRecord& r = run.frames[i];
    const frontend::StageSeconds& s = st[i];
    out << r.t_ns;
    for (const double v : {s.panorama, s.pyramid, s.seeds, s.tracking, s.detection, r.source_seconds, r.seconds,
                           r.source_seconds + r.seconds}) {
      out << ',' << std::round(v * 1e6) / 1e3;
    }
    out << ',' << r.observations << '\n';
  }
}

}  // namespace

TruthVioResult run_truth_vio(const TruthVioOptions& options, const VioProgress& progress, std::ostream& summary,
                             std::ostream& warnings) {
  TruthVioResult result;
  result.config = resolve_config(options);

  TruthFeatureSequence seq = load_truth_feature_sequence(options.sequence_dir, options.rig_file, options.repeats, options.cameras);
  VioRunInputs inputs;
  inputs.imu_saturated_samples =
      screen_saturated_imu(&seq.imu, result.config.inputs, resolve_mav0(options.sequence_dir) / "imu0" / "data.csv",
                           warnings)
          .samples;
  inputs.sequence = options.sequence_dir.string();
  for (const RigCamera& c : seq.rig.cameras) inputs.cameras += (inputs.cameras.empty() ? "" : ", ") + c.label;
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
  run_options.static_init = result.config.init;
  run_options.dynamic_init = result.config.dynamic_init;
  run_options.zero_velocity = result.config.zupt;
  result.run = run_truth_features(seq, frames, result.config.eskf, run_options, progress);
  if (result.run.frames.empty()) throw InputError(inputs.sequence + ": no frame could be processed");

  fs::create_directories(options.output_dir);
  write_estimate(options.output_dir, result.run);
  write_covariance_diag_csv(options.output_dir / "covariance_diag.csv", result.run);
  write_nees_csv(options.output_dir / "nees.csv", result.run);
  write_updates_csv(options.output_dir / "updates.csv", result.run);
  result.evaluation = evaluate_run(resolve_mav0(options.sequence_dir) / "state_groundtruth_estimate0" / "data.csv",
                                   options.output_dir, result.run);
  result.figures = vio_run_figures(result.run, &result.evaluation);
  write_vio_yaml(options.output_dir / "vio.yaml", inputs, result.config, result.run.stats, result.figures);
  warn_gaps(result.run.stats, warnings);

  summary << format_input_summary(inputs, result.run.stats) << format_vio_summary(result.run.stats, result.figures)
          << "vio: wrote " << options.output_dir.string()
          << "/{trajectory.tum, pose_covariance.csv, covariance_diag.csv, nees.csv, updates.csv, vio.yaml, eval/}\n";
  return result;
}

namespace {

// The frames inside both the IMU stream and, when there is one, the ground truth, on the IMU clock
// by cam0's shift (at most max_frames); an InputError naming the dataset when none is.
void select_frames(const EurocFrames& frames, TimeNs shift_ns, const std::vector<ImuSample>& imu,
                   const std::vector<GroundTruthState>* gt, const std::optional<std::size_t>& max_frames,
                   const std::string& dataset, std::vector<std::size_t>* frame_index, std::vector<TimeNs>* t_imu) {
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const TimeNs t = frames.t_ns(f) + shift_ns;
    if (imu.empty() || t < imu.front().t_ns) continue;
    if (gt && (gt->empty() || t < gt->front().t_ns || t > gt->back().t_ns)) continue;
    if (max_frames && frame_index->size() >= *max_frames) break;
    frame_index->push_back(f);
    t_imu->push_back(t);
  }
  if (frame_index->empty()) {
    throw InputError(dataset + (gt ? ": no camera frame lies inside both the IMU stream and the ground truth"
                                           : ": no camera frame lies inside the IMU stream"));
  }
}

// The re-initialisations' outcomes, and what decoding found (colour or 16-bit images converted,
// once per camera: the frames' warnings from `first`).
void warn_after_run(const std::vector<ReinitializationEvent>& reinitializations,
                    const std::vector<std::string>& frame_warnings, std::size_t first, std::ostream& warnings) {
  for (const ReinitializationEvent& e : reinitializations) {
    warnings << "spherebench vio: warning: " << (e.succeeded ? "re-initialised" : "could not re-initialise")
             << " at t_ns " << e.t_ns << " after the loss at t_ns " << e.requested_t_ns << ": " << e.how
             << (e.succeeded ? "\n" : "; the filter carries on with the IMU\n");
  }
  for (std::size_t w = first; w < frame_warnings.size(); ++w) {
    warnings << "spherebench vio: warning: " << frame_warnings[w] << "\n";
  }
}

// The run's files (trajectory, covariances, NEES, timing, updates, eval/ and vio.yaml), its
// figures into `result`, and the summary lines; `echo` holds the inputs and gains the run's part.
void write_image_vio_outputs(const ImageVioOptions& options, const fs::path& gt_file, VioRunInputs& echo,
                             ImageVioResult* result, std::ostream& summary, std::ostream& warnings) {
  fs::create_directories(options.output_dir);
  write_estimate(options.output_dir, result->run);
  write_covariance_diag_csv(options.output_dir / "covariance_diag.csv", result->run);
  if (result->run.has_truth) write_nees_csv(options.output_dir / "nees.csv", result->run);
  write_timing_csv(options.output_dir / "timing.csv", result->run, result->stages);
  write_updates_csv(options.output_dir / "updates.csv", result->run);
  if (result->run.has_truth) result->evaluation = evaluate_run(gt_file, options.output_dir, result->run);
  result->figures = vio_run_figures(result->run, result->run.has_truth ? &result->evaluation : nullptr);
  echo.frontend = &result->frontend;
  echo.frontend_kind = std::string(to_string(result->config.frontend.kind));
  echo.init_choice = result->run.init_choice;
  echo.tracking_loss = &result->tracking_loss;
  echo.reinitializations = &result->run.reinitializations;
  write_vio_yaml(options.output_dir / "vio.yaml", echo, result->config, result->run.stats, result->figures,
                 result->run.has_truth);
  warn_gaps(result->run.stats, warnings);
  summary << "vio: init " << result->run.init_choice << "\n"
          << "vio: " << echo.frontend_kind << " front-end: " << result->frontend.keyframes << " keyframes, "
          << result->frontend.seeds_converged << " of " << result->frontend.seeds_created << " seeds converged, "
          << std::round(result->figures.mean_observations) << " observations per frame, "
          << std::round(result->figures.source_median_ms * 100) / 100 << " ms/frame median, "
          << result->tracking_loss.size() << " tracking-loss events, " << reinitialized(result->run)
          << " re-initialisations\n"
          << format_input_summary(echo, result->run.stats)
          << format_vio_summary(result->run.stats, result->figures, result->run.has_truth) << "vio: wrote "
          << options.output_dir.string()
          << (result->run.has_truth ? "/{trajectory.tum, pose_covariance.csv, covariance_diag.csv, nees.csv, timing.csv, "
                                     "updates.csv, vio.yaml, eval/}\n"
                                   : "/{trajectory.tum, pose_covariance.csv, covariance_diag.csv, timing.csv, updates.csv, vio.yaml}\n");
}

}  // namespace

ImageVioResult run_image_vio(const ImageVioOptions& options, const VioProgress& progress, std::ostream& summary,
                             std::ostream& warnings) {
  const std::string dataset = options.dataset_dir.string();
  if (!fs::is_directory(options.dataset_dir)) throw InputError(dataset + ": no such dataset folder");
  ImageVioResult result;
  result.config = resolve_estimator_config(options.config_file, options.overrides);
  const DatasetRig loaded = load_dataset_rig(options.dataset_dir, options.rig);
  const Rig rig = select_cameras(loaded.rig, options.cameras, "--cameras");
  const fs::path mav0 = resolve_mav0(options.dataset_dir);
  const ImuNoise imu_noise = load_dataset_imu(options.dataset_dir, options.imu_file);
  const fs::path imu_file = mav0 / "imu0" / "data.csv";
  if (!fs::is_regular_file(imu_file)) throw InputError(imu_file.string() + ": missing (vio needs the IMU)");
  ReadRows<ImuSample> imu = read_imu_csv(imu_file, options.repeats);
  const GroundTruthFile truth = read_dataset_ground_truth(mav0, options.repeats);
  const bool have_truth = !truth.file.empty();
  const fs::path gt_file = have_truth ? truth.file : mav0 / "state_groundtruth_estimate0" / "data.csv";
  const ReadRows<GroundTruthState>& gt = truth.rows;
  if (!have_truth) {
    warnings << "spherebench vio: warning: " << gt_file.string() << " missing (and no "
             << (mav0 / "mocap0" / "data.csv").string()
             << "): the estimate is written without errors, NEES or eval/\n";
  }
  // A frame goes on when at least half of the cameras have an image (the rest are absent there).
  EurocFrames frames(options.dataset_dir, rig, options.repeats,
                     min_cameras_per_frame(static_cast<int>(rig.cameras.size())));
  const ImuSaturation saturation = screen_saturated_imu(&imu.rows, result.config.inputs, imu_file, warnings);
  for (const ReadReport* r : {static_cast<const ReadReport*>(&imu.report), &gt.report}) {
    for (const std::string& w : read_warnings(*r)) warnings << "spherebench vio: warning: " << w << "\n";
  }
  for (const std::string& w : frames.warnings()) warnings << "spherebench vio: warning: " << w << "\n";
  const std::size_t warnings_before_decoding = frames.warnings().size();

  // The frames inside both the IMU stream and the ground truth, on the IMU clock by cam0's shift;
  // the filter times every other camera by its own shift beyond it (and each row by its line
  // delay), eskf.h.
  const auto shift_ns = static_cast<TimeNs>(std::llround(rig.cameras[0].timeshift_cam_imu_s * 1e9));
  std::vector<std::size_t> frame_index;
  std::vector<TimeNs> t_imu;
  select_frames(frames, shift_ns, imu.rows, have_truth ? &gt.rows : nullptr, options.max_frames, dataset, &frame_index,
                &t_imu);

  const std::unique_ptr<frontend::Frontend> tracker = make_frontend(rig, result.config);
  std::vector<cv::Mat> images;
  // Black and saturated images are absent from their frame; each frame is screened (and counted)
  // once, whichever tracker loads it first.
  FrameScreening screening(frames, result.config.inputs.min_mid_tone_fraction, "spherebench vio", camera_labels(rig));
  const auto load_screened = [&](std::size_t frame) { screening.load(frame, images, warnings); };
  frontend::FrontendOutput out;
  TrackingHealth health(result.config.health);
  bool lost_now = false;  // a loss at this frame: the filter re-initialises from the next one
  const auto warn_and_reset = [&] {
    warnings << "spherebench vio: warning: tracking lost at t_ns " << health.events().back().t_ns << " ("
             << health.events().back().reason << "); the front-end is reset"
             << (result.config.health.reinitialize ? " and the filter re-initialised\n" : "\n");
    tracker->reset();
    lost_now = true;
  };
  const ObservationSource front_end = [&](std::size_t i, TimeNs t, const eskf::ImuState& predicted,
                                          std::vector<PixelObservation>* observations) {
    load_screened(frame_index[i]);
    Transform T_world_body = Transform::Identity();
    T_world_body.linear() = predicted.R_world_body;
    T_world_body.translation() = predicted.p_world;
    tracker->process(t, images, T_world_body, &out);
    *observations = out.observations;
    result.stages.push_back(out.seconds);
    if (health.observe_frontend(t, static_cast<int>(out.observations.size()))) warn_and_reset();
  };
  const FrameObserver innovation = [&](std::size_t, const VioFrameRecord& r) {
    if (health.observe_update(r.t_ns, r.result)) warn_and_reset();
    const bool reinitialize = lost_now && result.config.health.reinitialize;
    lost_now = false;
    return reinitialize;
  };
  const FilterInputs inputs{rig, imu_noise, imu.rows, gt.rows, imu_file.string(), gt_file.string()};
  VioRunOptions run_options;
  run_options.init = options.init;
  run_options.static_init = result.config.init;
  run_options.dynamic_init = result.config.dynamic_init;
  run_options.zero_velocity = result.config.zupt;
  // The dynamic initialisation's window — at the start, and after a tracking loss — is tracked by
  // KLT, which needs no pose (HOFA predicts its points from one), afresh for each window; its ids
  // are offset so that the configured front-end's, which continues after the window, never meet
  // them in the filter.
  std::unique_ptr<frontend::Frontend> init_tracker;
  frontend::FrontendOutput init_out;
  std::size_t init_next_frame = 0;  // the frame after the init tracker's last one
  run_options.init_source = [&](std::size_t i, TimeNs t, const eskf::ImuState&,
                                std::vector<PixelObservation>* observations) {
    if (!init_tracker) init_tracker = std::make_unique<frontend::KltTracker>(rig, result.config.frontend.klt);
    if (i != init_next_frame) init_tracker->reset();
    init_next_frame = i + 1;
    load_screened(frame_index[i]);
    init_tracker->process(t, images, Transform::Identity(), &init_out);
    for (PixelObservation o : init_out.observations) {
      o.id += kInitTrackIdOffset;
      observations->push_back(o);
    }
  };
  result.run = run_filter(inputs, t_imu, front_end, result.config.eskf, run_options, progress, innovation);
  result.tracking_loss = health.events();
  warn_after_run(result.run.reinitializations, frames.warnings(), warnings_before_decoding, warnings);
  if (result.run.frames.empty()) throw InputError(dataset + ": no frame could be processed");
  result.frontend = tracker->counters();

  VioRunInputs echo;
  echo.sequence = dataset;
  echo.rig_source = loaded.source.string();
  for (const RigCamera& c : rig.cameras) echo.cameras += (echo.cameras.empty() ? "" : ", ") + c.label;
  for (int k = 0; k < frames.num_cameras(); ++k) echo.images_missing += static_cast<long>(frames.stream(k).missing_files());
  echo.camera_inputs = screening.counts();
  echo.imu_saturated_samples = saturation.samples;
  echo.init = options.init;
  echo.imu_read = imu.report;
  echo.ground_truth_read = gt.report;
  echo.ground_truth = truth.description;
  write_image_vio_outputs(options, gt_file, echo, &result, summary, warnings);
  return result;
}

}  // namespace sb::vio
