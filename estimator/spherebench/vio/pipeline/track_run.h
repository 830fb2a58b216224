// `spherebench track`: the image front-end alone over an EuRoC/ASL dataset (simulated or real),
// driven by poses from the dataset's ground truth (isolating the front-end from the filter) or by
// the IMU alone from the ground-truth start (PoseSource); the truth errors always use the ground
// truth. The front-end is the configuration's (frontend.kind: hofa or klt, config/make_frontend.h).
//
// Outputs in the output folder:
//   observations.csv   "# t_ns, cam, id, u [px], v [px]": every observation the front-end made
//   tracks.yaml        the front-end's kind, frames, keyframes, observations (and per camera in
//                      each quarter of the frames), track lifetimes (mean, median, max), seeds
//                      created (from triangulation / from the depth interval), converged, dropped
//                      and rejections by cause, time per stage (median, mean, p95 in ms) and, with
//                      depth truth, the truth errors below (with the young observations, aged
//                      1–5 frames, and how many of them are off by more than 2 px)
//   timing.csv         per frame: t_ns, the stages' milliseconds, observations
//   truth_errors.csv   (with mav0/camK/depth/*.pfm) per observation after the first: t_ns, id,
//                      cam, age (frames since the point was created), error_px
//   points.csv         per point: id, created_t_ns, cam, u, v (first observation), init
//                      (triangulation | interval; none: no seed, as with KLT, whose range columns
//                      are nan), its initial inverse range rho and sigma, the interval rho_min,
//                      rho_max, converged_t_ns (0: never), rho and sigma then, true_rho (with
//                      depth truth; nan at a depth edge)
//   overlays/<t_ns>.png  every N frames: the camera images side by side with the observations,
//                      coloured by track age
// Cameras: as in vio (input_screening.h), a frame goes on with half of the rig's cameras, black
// and saturated images screened out; tracks.yaml's inputs and the summary count them per camera.
// Truth errors: a point's 3-D position is its first observation's pixel lifted by the camera
// model and placed at the rendered range there (bilinear in the four neighbours, only where they
// agree within 1 %: no depth edge), in the world by the ground-truth pose; each later observation
// is compared with that point's projection into its camera at the ground-truth pose (camera px).
// Each camera's ground-truth pose is taken at its own capture time: the stamp plus its
// timeshift_cam_imu, plus row × line_delay for a rolling shutter (row 0 at the stamp). The
// front-end itself is given the body pose at the stamp plus cam0's timeshift.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/core/io/read_report.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/frontend.h"
#include "spherebench/vio/pipeline/input_screening.h"

namespace sb::vio {

// Where the front-end's body poses come from: the ground truth, or the measured IMU integrated
// from the ground-truth state at the first frame (IMU-only prediction, drifting with the IMU's
// noise and biases, as a filter's prediction would between updates).
enum class PoseSource { truth, imu };

struct TrackRunOptions {
  std::filesystem::path dataset_dir;   // the folder holding mav0/
  std::filesystem::path output_dir;    // created
  std::string rig;                     // camchain file or preset name; empty: the dataset's own
  std::filesystem::path config_file;   // empty: the built-in defaults
  std::vector<std::string> overrides;  // `section.key=value`
  int overlay_every = 50;              // frames between overlay images; 0: none
  std::optional<std::size_t> max_frames;
  RepeatedStamps repeats = RepeatedStamps::skip;
  PoseSource poses = PoseSource::truth;
};

struct TrackTruthFigures {
  long points = 0;                // points with a rendered range at their first observation
  long points_without_depth = 0;  // at a depth edge or outside the depth map
  long observations = 0;          // later observations of those points
  double median_px = 0.0, p95_px = 0.0, max_px = 0.0;
  // Median error of the observations made at track age 5 and 50 (frames since creation): the
  // drift check; NaN when no track reached that age.
  double median_age5_px = 0.0, median_age50_px = 0.0;
  long observations_age5 = 0, observations_age50 = 0;
  // Young observations, aged 1 to 5 frames: how many, and how many are off by more than 2 px.
  long observations_young = 0, young_over_2px = 0;
  // The depth filter: converged seeds with a true inverse range, the fraction within 3σ of it,
  // their median relative error |ρ − ρ_true|/ρ_true; the initial seeds (μ ± 3σ for triangulated
  // ones, the interval otherwise) that held the true inverse range. Zero for a front-end without
  // seeds (KLT).
  long seeds_converged = 0;
  double converged_within_3_sigma = 0.0, converged_median_relative_error = 0.0;
  long seeds_initialised = 0;
  double initial_range_holds_truth = 0.0;
};

struct TrackRunResult {
  std::size_t frames = 0;
  frontend::FrontendCounters counters;
  double mean_lifetime = 0.0, median_lifetime = 0.0;  // observations per point
  int max_lifetime = 0;
  std::vector<double> stage_ms_median;  // panorama, pyramid, seeds, tracking, detection, total
  std::optional<TrackTruthFigures> truth;
  // --poses imu: how far the IMU-only prediction had drifted from the ground truth at the last frame.
  double imu_final_position_error_m = 0.0, imu_final_orientation_error_deg = 0.0;
  std::vector<CameraInputCounts> camera_inputs;  // per camera (input_screening.h)
  // Per camera: its observations in each quarter of the frames (whether a camera keeps
  // contributing throughout or fades out).
  std::vector<std::array<long, 4>> camera_observations_by_quarter;
};

// The rendered range (a depth map of range along each pixel's ray) at a sub-pixel position:
// bilinear in the four neighbours where they agree within 1 % (one smooth surface, no depth
// edge), else nothing. The truth errors place each point at this range.
std::optional<double> rendered_range_at(const cv::Mat& range_m, const Vec2& uv);

using TrackProgress = std::function<void(std::size_t done, std::size_t total)>;

// Warnings (dataset rows skipped, missing images, frames without ground truth) go to `warnings`,
// one line each; the summary to `summary`.
TrackRunResult run_track(const TrackRunOptions& options, const TrackProgress& progress, std::ostream& summary,
                         std::ostream& warnings);

}  // namespace sb::vio
