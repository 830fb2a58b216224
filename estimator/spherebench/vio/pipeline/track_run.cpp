#include "spherebench/vio/pipeline/track_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <numeric>
#include <ostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/pfm.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/vio/pipeline/input_screening.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/vio/config/make_frontend.h"
#include "spherebench/vio/eskf/imu_propagator.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

std::ofstream open_out(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot open file for writing");
  return out;
}

std::string num(double v) { return format_shortest(v); }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}


// Per camera, the depth maps of one frame, read on first use.
class DepthFrame {
 public:
  DepthFrame(const fs::path& mav0, int cameras, TimeNs t_ns) : mav0_(mav0), t_ns_(t_ns), maps_(cameras) {}
  const cv::Mat* get(int cam) {
    if (maps_[cam].empty()) {
      const fs::path f = mav0_ / ("cam" + std::to_string(cam)) / "depth" / (std::to_string(t_ns_) + ".pfm");
      if (!fs::is_regular_file(f)) return nullptr;
      maps_[cam] = read_pfm(f);
    }
    return &maps_[cam];
  }

 private:
  fs::path mav0_;
  TimeNs t_ns_;
  std::vector<cv::Mat> maps_;
};

// Colour of a track of `age` frames: blue (new) to red (≥ 60 frames).
cv::Scalar age_colour(int age) {
  const double t = std::min(1.0, age / 60.0);
  return cv::Scalar(255 * (1 - t), 80, 255 * t);
}

void write_overlay(const fs::path& file, const std::vector<cv::Mat>& images,
                   const std::vector<PixelObservation>& obs, const std::map<int, int>& first_frame, std::size_t frame) {
  int width = 0, height = 0;
  for (const cv::Mat& m : images) {
    width += m.cols;
    height = std::max(height, m.rows);
  }
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  std::vector<int> x0(images.size(), 0);
  int x = 0;
  for (std::size_t k = 0; k < images.size(); ++k) {
    x0[k] = x;
    if (!images[k].empty()) {
      cv::Mat roi = canvas(cv::Rect(x, 0, images[k].cols, images[k].rows));
      cv::cvtColor(images[k], roi, cv::COLOR_GRAY2BGR);
    }
    x += images[k].cols;
  }
  for (const PixelObservation& o : obs) {
    const auto it = first_frame.find(o.id);
    const int age = it == first_frame.end() ? 0 : static_cast<int>(frame) - it->second;
    cv::circle(canvas, cv::Point2d(o.uv_px.x() + x0[o.cam], o.uv_px.y()), 3, age_colour(age), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(file.string(), canvas)) throw InputError(file.string() + ": cannot write the overlay image");
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct TruthPoint {
  Vec3 p_world;
  std::size_t frame = 0;
};

// What points.csv says of one point. Without a seed (KLT) its range columns are NaN.
struct PointRecord {
  TimeNs created_t_ns = 0, converged_t_ns = 0;
  int cam = 0;
  Vec2 uv = Vec2::Zero();
  bool has_seed = false;
  bool from_triangulation = false;
  double rho_init = 0.0, sigma_init = 0.0, rho_min = 0.0, rho_max = 0.0;
  double rho = 0.0, sigma = 0.0;
  double true_rho = std::numeric_limits<double>::quiet_NaN();
};

// The truth errors as the observations come (track_run.h): a point is placed at the rendered range
// of its first observation; each later observation is compared with that point's projection.
struct TruthBook {
  std::map<int, TruthPoint> points;
  std::vector<double> errors, errors_age5, errors_age50;
  TrackTruthFigures figures;  // the counts; the quantiles come at the end (error_figures)

  void observe(const PixelObservation& o, int age, std::size_t f, TimeNs t_cam, const Camera& camera,
               const Transform& T_world_cam, const cv::Mat* range, std::map<int, PointRecord>* records,
               std::ofstream& truth_csv) {
    if (age == 0) {
      PointRecord* record = &(*records)[o.id];
      // The first observation: the point at the rendered range of its pixel.
      Vec3 b;
      const double range_m =
          range && camera.unproject(o.uv_px, &b) ? rendered_range_at(*range, o.uv_px).value_or(0.0) : 0.0;
      record->uv = o.uv_px;
      if (range_m > 0.0) {
        points[o.id] = {T_world_cam * (range_m * b), f};
        record->true_rho = 1.0 / range_m;
        ++figures.points;
      } else {
        ++figures.points_without_depth;
      }
      return;
    }
    const auto it = points.find(o.id);
    if (it == points.end()) return;
    Vec2 uv_true;
    if (!camera.project(T_world_cam.inverse() * it->second.p_world, &uv_true)) return;
    const double e = (o.uv_px - uv_true).norm();
    errors.push_back(e);
    if (age <= 5) {
      ++figures.observations_young;
      figures.young_over_2px += e > 2.0 ? 1 : 0;
    }
    if (age == 5) errors_age5.push_back(e);
    if (age == 50) errors_age50.push_back(e);
    truth_csv << t_cam << "," << o.id << "," << o.cam << "," << age << "," << num(e) << "\n";
  }
};

// tracks.yaml: the run's counts, lifetimes, seeds, rejections, inputs, timing and truth figures,
// and the configuration it ran with.
void write_tracks_yaml(const TrackRunOptions& options, const fs::path& rig_source, const EstimatorConfig& config,
                       const Rig& rig, const TrackRunResult& result, std::size_t points, long frames_without_truth) {
  const frontend::FrontendCounters& c = result.counters;
  const std::string dataset = options.dataset_dir.string();
  std::ofstream y = open_out(options.output_dir / "tracks.yaml");
  y << "# spherebench track --poses truth\n"
    << "dataset: " << dataset << "\nrig: " << rig_source.string() << "\nfrontend: " << to_string(config.frontend.kind)
    << "\nposes: " << (options.poses == PoseSource::imu ? "imu" : "truth") << "\n"
    << "frames: " << result.frames << "\nkeyframes: " << c.keyframes << "\nobservations: " << c.observations
    << "\npoints: " << points << "\nlifetime_frames:\n  mean: " << num(result.mean_lifetime)
    << "\n  median: " << num(result.median_lifetime) << "\n  max: " << result.max_lifetime << "\n"
    << "seeds:\n  created: " << c.seeds_created << "\n  from_triangulation: " << c.seeds_from_triangulation
    << "\n  from_interval: " << c.seeds_from_interval << "\n  converged: " << c.seeds_converged
    << "\n  updates: " << c.seed_updates << "\n  update_failures: " << c.seed_update_failures
    << "\n  updates_skipped_no_baseline: " << c.seed_updates_skipped << "\n"
    << "dropped:\n  failures: " << c.dropped_failures << "\n  diverged: " << c.dropped_diverged
    << "\n"
    << "rejected:\n";
  for (int r = 0; r < frontend::kRejectionCount; ++r) {
    y << "  " << frontend::to_string(static_cast<frontend::Rejection>(r)) << ": " << c.rejected[r] << "\n";
  }
  y << "frames_without_images: " << c.frames_without_images << "\nframes_without_ground_truth: "
    << frames_without_truth << "\n"
    << "inputs:   # per camera: what the recording held and what was screened out\n";
  for (const CameraInputCounts& cam : result.camera_inputs) {
    y << "  - {label: " << cam.label << ", rows_listed: " << cam.rows_listed << ", missing_files: " << cam.missing_files
      << ", absent_frames: " << cam.absent_frames << ", black_frames: " << cam.black_frames
      << ", saturated_frames: " << cam.saturated_frames << "}\n";
  }
  y << "observations_by_quarter:   # per camera: its observations in each quarter of the frames\n";
  for (std::size_t k = 0; k < result.camera_observations_by_quarter.size(); ++k) {
    const std::array<long, 4>& q = result.camera_observations_by_quarter[k];
    y << "  - {label: " << rig.cameras[k].label << ", counts: [" << q[0] << ", " << q[1] << ", " << q[2] << ", " << q[3]
      << "]}\n";
  }
  if (options.poses == PoseSource::imu) {
    y << "imu_prediction:   # drift of the IMU-only poses from the ground truth at the last frame\n"
      << "  final_position_error_m: " << num(result.imu_final_position_error_m)
      << "\n  final_orientation_error_deg: " << num(result.imu_final_orientation_error_deg) << "\n";
  }
  y << "stage_ms_median:\n";
  const char* stage_names[6] = {"panorama", "pyramid", "seeds", "tracking", "detection", "total"};
  for (int s = 0; s < 6; ++s) y << "  " << stage_names[s] << ": " << num(result.stage_ms_median[s]) << "\n";
  if (result.truth) {
    const TrackTruthFigures& t = *result.truth;
    y << "truth:   # against the rendered range at each point's first observation (camera px)\n"
      << "  points: " << t.points << "\n  points_without_depth: " << t.points_without_depth
      << "\n  observations: " << t.observations << "\n  median_px: " << num(t.median_px)
      << "\n  p95_px: " << num(t.p95_px) << "\n  max_px: " << num(t.max_px)
      << "\n  median_age5_px: " << num(t.median_age5_px) << "\n  observations_age5: " << t.observations_age5
      << "\n  median_age50_px: " << num(t.median_age50_px) << "\n  observations_age50: " << t.observations_age50
      << "\n  observations_young: " << t.observations_young << "\n  young_over_2px: " << t.young_over_2px
      << "\n  seeds_initialised: " << t.seeds_initialised
      << "\n  initial_range_holds_truth: " << num(t.initial_range_holds_truth)
      << "\n  seeds_converged: " << t.seeds_converged
      << "\n  converged_within_3_sigma: " << num(t.converged_within_3_sigma)
      << "\n  converged_median_relative_error: " << num(t.converged_median_relative_error) << "\n";
  }
  y << "config:\n";
  std::istringstream cfg(format_estimator_config(config));
  for (std::string line; std::getline(cfg, line);) y << "  " << line << "\n";

}

// The seeds' records from this frame's point states: each new point's initial range, and a seed's
// range when it first converges.
void record_point_states(const std::vector<frontend::PointState>& states, const std::vector<int>& created,
                         TimeNs t_cam, std::map<int, PointRecord>* records) {
  for (const frontend::PointState& v : states) {
    const bool is_new = std::binary_search(created.begin(), created.end(), v.id);
    PointRecord& rec = (*records)[v.id];
    if (is_new) {
      rec.created_t_ns = t_cam;
      rec.cam = v.cam;
      rec.has_seed = v.has_seed;
      if (!v.has_seed) {
        rec.rho_init = rec.sigma_init = rec.rho_min = rec.rho_max = rec.rho = rec.sigma = kNaN;
        continue;
      }
      rec.from_triangulation = v.from_triangulation;
      rec.rho_init = v.seed.mu;
      rec.sigma_init = v.seed.sigma();
      rec.rho_min = v.seed.rho_min;
      rec.rho_max = v.seed.rho_max;
    }
    if (v.landmark && rec.converged_t_ns == 0) {
      rec.converged_t_ns = t_cam;
      rec.rho = v.seed.mu;
      rec.sigma = v.seed.sigma();
    }
  }
}

// The depth filter against the true inverse ranges: the initial seeds that held the truth, and the
// converged ones within 3σ of it with their median relative error.
void seed_figures(const std::map<int, PointRecord>& point_records, TrackTruthFigures* truth) {
  std::vector<double> relative;
  long within = 0, holds = 0;
  for (const auto& [id, rec] : point_records) {
    if (!rec.has_seed || !std::isfinite(rec.true_rho)) continue;
    ++truth->seeds_initialised;
    const bool held = rec.from_triangulation ? std::abs(rec.rho_init - rec.true_rho) <= 3.0 * rec.sigma_init
                                             : rec.rho_min <= rec.true_rho && rec.true_rho <= rec.rho_max;
    holds += held ? 1 : 0;
    if (rec.converged_t_ns == 0) continue;
    ++truth->seeds_converged;
    within += std::abs(rec.rho - rec.true_rho) < 3.0 * rec.sigma ? 1 : 0;
    relative.push_back(std::abs(rec.rho - rec.true_rho) / rec.true_rho);
  }
  if (truth->seeds_initialised > 0) {
    truth->initial_range_holds_truth = static_cast<double>(holds) / static_cast<double>(truth->seeds_initialised);
  }
  if (truth->seeds_converged > 0) {
    truth->converged_within_3_sigma = static_cast<double>(within) / static_cast<double>(truth->seeds_converged);
    truth->converged_median_relative_error = quantile(relative, 0.5);
  }
}

// points.csv: one row per point (track_run.h).
void write_points_csv(const fs::path& file, const std::map<int, PointRecord>& point_records) {
  std::ofstream points_csv = open_out(file);
  points_csv << "# id, created_t_ns, cam, u [px], v [px], init, rho_init [1/m], sigma_init [1/m], rho_min [1/m], "
                "rho_max [1/m], converged_t_ns, rho [1/m], sigma [1/m], true_rho [1/m]\n";
  for (const auto& [id, rec] : point_records) {
    points_csv << id << "," << rec.created_t_ns << "," << rec.cam << "," << num(rec.uv.x()) << "," << num(rec.uv.y())
               << "," << (!rec.has_seed ? "none" : rec.from_triangulation ? "triangulation" : "interval") << "," << num(rec.rho_init) << ","
               << num(rec.sigma_init) << "," << num(rec.rho_min) << "," << num(rec.rho_max) << ","
               << rec.converged_t_ns << "," << num(rec.rho) << "," << num(rec.sigma) << "," << num(rec.true_rho)
               << "\n";
  }
}

// --poses imu: every IMU sample of the dataset into `imu`, and the propagator with its noise model.
eskf::ImuPropagator imu_prediction(const TrackRunOptions& options, const fs::path& mav0, const EstimatorConfig& config,
                                   std::ostream& warnings, eskf::ImuBuffer* imu) {
  const fs::path imu_file = mav0 / "imu0" / "data.csv";
  const ReadRows<ImuSample> rows = read_imu_csv(imu_file, options.repeats);
  for (const std::string& w : read_warnings(rows.report)) warnings << "spherebench track: warning: " << w << "\n";
  for (const ImuSample& s : rows.rows) imu->add(s, imu_file.string());
  if (imu->size() < 4) throw InputError(imu_file.string() + ": too few IMU samples for --poses imu");
  const ImuNoise noise = load_dataset_imu(options.dataset_dir);
  return eskf::ImuPropagator(noise, config.eskf.propagation);
}

// timing.csv's row of this frame (each stage's and the total milliseconds, the observations), and
// the milliseconds kept for the medians.
void write_frame_timing(TimeNs t_cam, const frontend::FrontendOutput& out, std::ofstream& timing_csv,
                        std::vector<std::vector<double>>* stage_ms) {
  const double total_s = out.seconds.panorama + out.seconds.pyramid + out.seconds.seeds + out.seconds.tracking +
                         out.seconds.detection;
  const double ms[6] = {1e3 * out.seconds.panorama, 1e3 * out.seconds.pyramid, 1e3 * out.seconds.seeds,
                        1e3 * out.seconds.tracking, 1e3 * out.seconds.detection, 1e3 * total_s};
  timing_csv << t_cam;
  for (int s = 0; s < 6; ++s) {
    timing_csv << "," << num(ms[s]);
    (*stage_ms)[s].push_back(ms[s]);
  }
  timing_csv << "," << out.observations.size() << "\n";
}

// The truth errors' quantiles, over all observations and at track ages 5 and 50.
void error_figures(const std::vector<double>& errors, const std::vector<double>& errors_age5,
                   const std::vector<double>& errors_age50, TrackTruthFigures* truth) {
  truth->observations = static_cast<long>(errors.size());
  truth->median_px = quantile(errors, 0.5);
  truth->p95_px = quantile(errors, 0.95);
  truth->max_px = errors.empty() ? std::numeric_limits<double>::quiet_NaN()
                                 : *std::max_element(errors.begin(), errors.end());
  truth->median_age5_px = quantile(errors_age5, 0.5);
  truth->median_age50_px = quantile(errors_age50, 0.5);
  truth->observations_age5 = static_cast<long>(errors_age5.size());
  truth->observations_age50 = static_cast<long>(errors_age50.size());
}

// Observations per point: mean, median and longest track.
void lifetime_figures(const std::map<int, int>& observations_per_point, TrackRunResult* result) {
  std::vector<double> lifetimes;
  for (const auto& [id, n] : observations_per_point) lifetimes.push_back(n);
  if (!lifetimes.empty()) {
    result->mean_lifetime = std::accumulate(lifetimes.begin(), lifetimes.end(), 0.0) / static_cast<double>(lifetimes.size());
    result->median_lifetime = quantile(lifetimes, 0.5);
    result->max_lifetime = static_cast<int>(*std::max_element(lifetimes.begin(), lifetimes.end()));
  }
}

// The run's summary lines: counts, inputs screened out, the truth errors and the files written.
void write_summary(const TrackRunOptions& options, const EstimatorConfig& config, const TrackRunResult& result,
                   std::size_t points, bool have_depth, std::ostream& summary) {
  const frontend::FrontendCounters& c = result.counters;
  summary << "track: " << to_string(config.frontend.kind) << ": " << result.frames << " frames, " << c.keyframes << " keyframes, " << c.observations
          << " observations of " << points << " points (median lifetime "
          << num(result.median_lifetime) << " frames), " << c.seeds_converged << " of " << c.seeds_created
          << " seeds converged; " << num(result.stage_ms_median[5]) << " ms/frame median\n";
  if (const std::vector<std::string> parts = format_camera_counts(result.camera_inputs); !parts.empty()) {
    summary << "track: inputs skipped or screened out:";
    for (std::size_t i = 0; i < parts.size(); ++i) summary << (i ? "; " : " ") << parts[i];
    summary << " (see the warnings and tracks.yaml)\n";
  }
  if (result.truth) {
    summary << "track: against truth: median " << num(result.truth->median_px) << " px, p95 "
            << num(result.truth->p95_px) << " px over " << result.truth->observations << " observations\n";
  }
  summary << "track: wrote " << options.output_dir.string()
          << "/{observations.csv, points.csv, tracks.yaml, timing.csv" << (have_depth ? ", truth_errors.csv" : "")
          << (options.overlay_every > 0 ? ", overlays/" : "") << "}\n";
}

// observations.csv, timing.csv and, with depth truth, truth_errors.csv, with their header lines.
void open_track_files(const fs::path& dir, bool have_depth, std::ofstream* obs_csv, std::ofstream* timing_csv,
                      std::ofstream* truth_csv) {
  *obs_csv = open_out(dir / "observations.csv");
  *obs_csv << "# t_ns, cam, id, u [px], v [px]\n";
  *timing_csv = open_out(dir / "timing.csv");
  *timing_csv << "# t_ns, panorama_ms, pyramid_ms, seeds_ms, tracking_ms, detection_ms, total_ms, observations\n";
  if (have_depth) {
    *truth_csv = open_out(dir / "truth_errors.csv");
    *truth_csv << "# t_ns, id, cam, age, error_px\n";
  }
}

// The truth pose of camera `c` when it exposed row `row_px` of the frame stamped t_cam: its own clock
// (Kalibr: t_imu = t_cam + timeshift_cam_imu) and its rolling shutter's row time (row 0 at the
// stamp); outside the ground truth's span, the body pose of the frame.
Transform true_T_world_cam(const RigCamera& c, const std::vector<GroundTruthState>& gt, const fs::path& gt_file,
                           TimeNs t_cam, const Transform& T_world_body, double row_px) {
  const double dt_s = c.timeshift_cam_imu_s + (c.line_delay_s ? row_px * *c.line_delay_s : 0.0);
  const TimeNs t = t_cam + static_cast<TimeNs>(std::llround(dt_s * 1e9));
  if (t < gt.front().t_ns || t > gt.back().t_ns) return Transform(T_world_body * c.T_body_cam());
  const eskf::ImuState xc = truth_state_at(gt, t, gt_file.string());
  Transform T = Transform::Identity();
  T.linear() = xc.R_world_body;
  T.translation() = xc.p_world;
  return Transform(T * c.T_body_cam());
}

// What decoding found (colour or 16-bit images converted, once per camera: the frames' warnings
// from `first`) and the frames skipped for want of truth.
void end_of_run_warnings(const std::vector<std::string>& frame_warnings, std::size_t first, long frames_without_truth,
                         std::ostream& warnings) {
  for (std::size_t w = first; w < frame_warnings.size(); ++w) {
    warnings << "spherebench track: warning: " << frame_warnings[w] << "\n";
  }
  if (frames_without_truth > 0) {
    warnings << "spherebench track: warning: " << frames_without_truth
             << " frames outside the ground truth's (or, with --poses imu, the IMU's) time span skipped\n";
  }
}

}  // namespace

std::optional<double> rendered_range_at(const cv::Mat& range_m, const Vec2& uv) {
  const int u0 = static_cast<int>(std::floor(uv.x())), v0 = static_cast<int>(std::floor(uv.y()));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= range_m.cols || v0 + 1 >= range_m.rows) return std::nullopt;
  const double r00 = range_m.at<float>(v0, u0), r01 = range_m.at<float>(v0, u0 + 1);
  const double r10 = range_m.at<float>(v0 + 1, u0), r11 = range_m.at<float>(v0 + 1, u0 + 1);
  const double lo = std::min({r00, r01, r10, r11}), hi = std::max({r00, r01, r10, r11});
  if (!(lo > 0.0) || !std::isfinite(hi) || hi > 1.01 * lo) return std::nullopt;
  const double a = uv.x() - u0, b = uv.y() - v0;
  return (1 - b) * ((1 - a) * r00 + a * r01) + b * ((1 - a) * r10 + a * r11);
}

TrackRunResult run_track(const TrackRunOptions& options, const TrackProgress& progress, std::ostream& summary,
                         std::ostream& warnings) {
  const std::string dataset = options.dataset_dir.string();
  if (!fs::is_directory(options.dataset_dir)) throw InputError(dataset + ": no such dataset folder");
  const EstimatorConfig config = resolve_estimator_config(options.config_file, options.overrides);
  const DatasetRig loaded = load_dataset_rig(options.dataset_dir, options.rig);
  const Rig& rig = loaded.rig;
  const fs::path mav0 = resolve_mav0(options.dataset_dir);
  // The image modes' camera policy (input_screening.h): a frame goes on with half of the cameras,
  // black and saturated images screened out and counted.
  EurocFrames frames(options.dataset_dir, rig, options.repeats,
                     min_cameras_per_frame(static_cast<int>(rig.cameras.size())));
  FrameScreening screening(frames, config.inputs.min_mid_tone_fraction, "spherebench track", camera_labels(rig));
  for (const std::string& w : frames.warnings()) warnings << "spherebench track: warning: " << w << "\n";
  const std::size_t warnings_before_decoding = frames.warnings().size();
  const fs::path gt_file = mav0 / "state_groundtruth_estimate0" / "data.csv";
  if (!fs::is_regular_file(gt_file)) {
    throw InputError(gt_file.string() + ": missing (--poses truth reads the dataset's ground truth)");
  }
  const ReadRows<GroundTruthState> gt = read_ground_truth_csv(gt_file, options.repeats);
  for (const std::string& w : read_warnings(gt.report)) warnings << "spherebench track: warning: " << w << "\n";
  const bool have_depth = fs::is_directory(mav0 / "cam0" / "depth");
  // IMU-only prediction: every sample buffered, integrated frame to frame from the truth start.
  eskf::ImuBuffer imu;
  std::optional<eskf::ImuPropagator> propagator;
  std::optional<eskf::ImuState> imu_state;
  if (options.poses == PoseSource::imu) propagator.emplace(imu_prediction(options, mav0, config, warnings, &imu));

  const std::unique_ptr<frontend::Frontend> tracker = make_frontend(rig, config);
  std::vector<frontend::PointState> states;
  fs::create_directories(options.output_dir);
  if (options.overlay_every > 0) fs::create_directories(options.output_dir / "overlays");
  std::ofstream obs_csv, timing_csv, truth_csv;
  open_track_files(options.output_dir, have_depth, &obs_csv, &timing_csv, &truth_csv);

  const std::size_t total = options.max_frames ? std::min(*options.max_frames, frames.size()) : frames.size();
  const auto shift_ns = static_cast<TimeNs>(std::llround(rig.cameras[0].timeshift_cam_imu_s * 1e9));
  std::vector<cv::Mat> images;
  frontend::FrontendOutput out;
  std::map<int, int> first_frame, observations_per_point;
  std::map<int, PointRecord> point_records;
  TrackRunResult result;
  TruthBook truth_book;
  std::vector<std::vector<double>> stage_ms(6);
  long frames_without_truth = 0;
  result.camera_observations_by_quarter.assign(rig.cameras.size(), {0, 0, 0, 0});
  for (std::size_t f = 0; f < total; ++f) {
    const TimeNs t_cam = frames.t_ns(f), t_imu = t_cam + shift_ns;
    if (gt.rows.empty() || t_imu < gt.rows.front().t_ns || t_imu > gt.rows.back().t_ns) {
      ++frames_without_truth;
      continue;
    }
    const eskf::ImuState x = truth_state_at(gt.rows, t_imu, gt_file.string());
    Transform T_world_body = Transform::Identity();  // the truth (for the truth errors)
    T_world_body.linear() = x.R_world_body;
    T_world_body.translation() = x.p_world;
    Transform T_world_body_used = T_world_body;
    if (propagator) {
      if (t_imu > imu.last_ns() || t_imu < imu.first_ns()) {
        ++frames_without_truth;  // outside the IMU stream: no prediction
        continue;
      }
      imu_state = imu_state ? propagator->propagate(*imu_state, imu, t_imu) : x;
      T_world_body_used.linear() = imu_state->R_world_body;
      T_world_body_used.translation() = imu_state->p_world;
      result.imu_final_position_error_m = (imu_state->p_world - x.p_world).norm();
      result.imu_final_orientation_error_deg =
          Eigen::AngleAxisd(imu_state->R_world_body.transpose() * x.R_world_body).angle() * 180.0 / std::numbers::pi;
    }
    screening.load(f, images, warnings);
    tracker->process(t_cam, images, T_world_body_used, &out);
    ++result.frames;

    write_frame_timing(t_cam, out, timing_csv, &stage_ms);
    for (const int id : out.created) first_frame[id] = static_cast<int>(f);
    tracker->point_states(&states);
    record_point_states(states, out.created, t_cam, &point_records);

    DepthFrame depth(mav0, static_cast<int>(rig.cameras.size()), t_cam);
    for (const PixelObservation& o : out.observations) {
      obs_csv << t_cam << "," << o.cam << "," << o.id << "," << num(o.uv_px.x()) << "," << num(o.uv_px.y()) << "\n";
      ++observations_per_point[o.id];
      ++result.camera_observations_by_quarter[static_cast<std::size_t>(o.cam)][std::min<std::size_t>(3, 4 * f / total)];
      if (!have_depth) continue;
      const int age = static_cast<int>(f) - first_frame[o.id];
      const bool placed_elsewhere =
          age == 0 && std::binary_search(out.created.begin(), out.created.end(), o.id) && point_records[o.id].cam != o.cam;
      if (placed_elsewhere) continue;  // a new point is placed from its own camera's observation only
      truth_book.observe(o, age, f, t_cam, rig.cameras[o.cam].camera, true_T_world_cam(rig.cameras[o.cam], gt.rows, gt_file, t_cam, T_world_body, o.uv_px.y()),
                         depth.get(o.cam), &point_records, truth_csv);
    }
    if (options.overlay_every > 0 && f % static_cast<std::size_t>(options.overlay_every) == 0) {
      write_overlay(options.output_dir / "overlays" / (std::to_string(t_cam) + ".png"), images, out.observations,
                    first_frame, f);
    }
    if (progress) progress(f + 1, total);
  }
  end_of_run_warnings(frames.warnings(), warnings_before_decoding, frames_without_truth, warnings);
  result.camera_inputs = screening.counts();
  if (result.frames == 0) throw InputError(dataset + ": no frame with ground truth to track");

  result.counters = tracker->counters();
  lifetime_figures(observations_per_point, &result);
  for (const std::vector<double>& s : stage_ms) result.stage_ms_median.push_back(quantile(s, 0.5));
  if (have_depth) {
    TrackTruthFigures truth = truth_book.figures;
    error_figures(truth_book.errors, truth_book.errors_age5, truth_book.errors_age50, &truth);
    seed_figures(point_records, &truth);
    result.truth = truth;
  }

  write_points_csv(options.output_dir / "points.csv", point_records);

  write_tracks_yaml(options, loaded.source, config, rig, result, observations_per_point.size(), frames_without_truth);
  write_summary(options, config, result, observations_per_point.size(), have_depth, summary);
  return result;
}

}  // namespace sb::vio
