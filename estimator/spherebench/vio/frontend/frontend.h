// The image front-end's one interface: a synchronised multi-camera frame and a body pose in, the
// pixel observations of tracked landmarks out, in the form the filter takes (cam, id, uv in that
// physical camera), with what was created and dropped and why. The pose is the filter's IMU
// prediction, or the ground truth in test mode (`spherebench track --poses truth`).
//
// Implementations: HOFA (hofa_tracker.h: semi-direct tracking on the USPM panorama with a depth
// filter, the paper's §III-B) and, as the comparator, KLT per physical camera (klt_tracker.h,
// after OpenVINS TrackKLT). Both are deterministic: the same frames give the same output, for any
// thread count. The factory that picks one from the configuration is config/make_frontend.h.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/core/common/measurements.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/frontend/depth_filter.h"
#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/frontend/patch_align.h"
#include "spherebench/vio/panorama/uspm.h"

namespace sb::frontend {

// Why a tracked point was not observed in a frame (or a seed measurement failed).
enum class Rejection : int {
  not_visible,    // its predicted pixel is outside every camera
  pole,           // beyond max_elevation_deg on the panorama, where it is stretched (single-camera mode)
  seam,           // its patch spans two source cameras (reference or current; single-camera mode)
  no_patch,       // the reference patch could not be warped
  left_image,     // alignment left the image
  not_converged,  // alignment did not converge
  moved_too_far,  // alignment converged too far from the prediction
  degenerate,     // no texture to align on
  epipolar_no_match,  // seed update: no patch along the epipolar curve was similar enough
  triangulation,      // seed update: the aligned match did not triangulate
  klt_lost,           // KLT: Lucas-Kanade found no flow (no texture, or it left the pyramid)
  forward_backward,   // KLT: tracking back did not return to the previous pixel
  ransac,             // KLT: off the epipolar geometry of the camera's other tracks
  crowded,            // KLT: closer than the minimum distance to an older track
  unverified,         // HOFA: aligned off the epipolar segment its range (μ ± 2σ) allows
  count
};
inline constexpr int kRejectionCount = static_cast<int>(Rejection::count);
std::string_view to_string(Rejection r);

struct FrontendCounters {
  long frames = 0, keyframes = 0;
  long observations = 0;       // observations made, summed over frames (every camera of a point)
  long cross_camera_observations = 0;  // of those, in a camera other than the point's anchor one
  long cross_camera_seed_updates = 0;  // depth-filter updates from another camera in the same frame
  long withheld = 0;           // verified but not handed on: the seed's range does not yet pin the pixel
  long seeds_created = 0, seeds_from_triangulation = 0, seeds_from_interval = 0;
  long seeds_converged = 0;    // became landmarks
  long seed_updates = 0, seed_update_failures = 0;
  long seed_updates_skipped = 0;  // no baseline to the reference view yet (pure rotation, at rest)
  long dropped_failures = 0, dropped_diverged = 0;  // KLT: every rejection ends a track (a failure)
  long frames_without_images = 0;  // every camera image missing or empty
  std::array<long, kRejectionCount> rejected{};
};

// Seconds spent per stage in the last frame.
struct StageSeconds {
  double panorama = 0.0, pyramid = 0.0, seeds = 0.0, tracking = 0.0, detection = 0.0;
};

struct FrontendOutput {
  std::vector<PixelObservation> observations;  // this frame, ascending (id, cam) (new points included)
  std::vector<int> created, dropped;           // ids, ascending
  int tracked = 0;                             // points observed this frame, new points not counted
  int landmarks = 0, seeds = 0;                // alive after this frame (KLT: none, it holds no ranges)
  bool keyframe = false;
  StageSeconds seconds;
};

struct HofaOptions {
  int pyramid_levels = 4;
  int cell_px = 48;                // one tracked point per cell of the panorama (pano px)
  int max_features = 1000;         // alive points kept at most, in all …
  int max_features_per_camera = 75; // … and per camera present (the seeker rig: 4 × 75 = 300)
  int max_failures = 3;            // a point is dropped after more failed frames in a row (SVO: 10; see README)
  double max_elevation_deg = 70.0; // beyond this latitude the panorama is not aligned on (pole stretch)
  // Every point is observed in each camera whose image holds it: aligned in that camera's own
  // image pyramid against a reference patch cut from its source camera's image at its keyframe,
  // starting from the panorama observation's ray (its anchor). Near the poles and on seams, where
  // the panorama is not aligned on, the anchor is the source camera's own image. false: one
  // observation per point, on the panorama only (the paper's single-view tracking).
  bool multi_camera = true;
  // Verification: an observation of a seed, and any observation in a camera other than the
  // anchor's, must lie within verify_gate_px (camera px) of the epipolar segment its range allows
  // (inverse range μ ± 2σ); it is handed on only once that segment is at most withhold_span_px
  // long (the range pins the pixel), else it only feeds the depth filter.
  double verify_gate_px = 2.0;
  double withhold_span_px = 6.0;
  int keyframe_min_tracked = 120;  // a new keyframe when fewer points are observed …
  double keyframe_min_angle_deg = 5.0;  // … or their median viewing-angle change since the last keyframe exceeds this
  double min_depth_m = 0.3, max_depth_m = 50.0;  // interval of a seed without a triangulation
  // Seed updates: epipolar samples every `epipolar_step_px` along the curve (at most
  // `epipolar_max_steps`, then spread evenly), best ZMSSD per pixel below `max_mean_sq_diff`.
  double epipolar_step_px = 0.7;
  int epipolar_max_steps = 150;
  double max_mean_sq_diff = 400.0;  // gray² per pixel (20 gray RMS)
  double pixel_error = 1.0;         // px of the panorama, τ of a seed measurement
  bool clahe = false;               // contrast-limited histogram equalisation of each camera image
  bool range_filter = true;         // HOFA's adaptive inverse-depth range in the cross-camera search (MatcherOptions)
  AlignOptions align;
  DepthFilterOptions depth_filter;
  FeatureOptions detector;          // FAST on the panorama (the `features` section)

  friend bool operator==(const HofaOptions&, const HofaOptions&) = default;
};

// Pyramidal Lucas-Kanade per physical camera (klt_tracker.h), OpenVINS TrackKLT's defaults.
struct KltOptions {
  int window_px = 15;               // LK window side (OpenVINS: 15 x 15)
  int pyramid_levels = 5;           // levels above the image (OpenCV maxLevel; OpenVINS: 5)
  int max_iterations = 30;          // LK iterations per level at most …
  double epsilon = 0.01;            // … or until a step is below this (px)
  int max_features_per_camera = 200;  // tracks per camera at most (OpenVINS num_pts on EuRoC)
  int grid_cells = 5;               // top-up grid: grid_cells x grid_cells cells per image
  int fast_threshold = 20;          // FAST intensity threshold (gray levels)
  double min_distance_px = 10.0;    // no two tracks of a camera closer than this (OpenVINS min_px_dist)
  double forward_backward_px = 0.5; // tracked back, a point must return within this of its pixel
  // Essential-matrix RANSAC on bearings: the inlier angle to the epipolar plane. A good track
  // moves p95 0.27 px off its truth per frame on the rendered 150 px/rad fisheyes (0.1 degrees):
  // 0.25 degrees keeps them with 2.5x margin, and rejects corners that stand still in the image
  // while the camera moves within a few frames (klt_tracker_test); 0.5 degrees lets most through.
  double ransac_angle_deg = 0.25;
  int threads = 1;                  // workers over the cameras; 0: one per camera

  friend bool operator==(const KltOptions&, const KltOptions&) = default;
};

// A point as the front-end holds it after the last frame, for reports (points.csv and the depth
// filter's truth figures in spherebench track).
struct PointState {
  int id = 0;
  int cam = 0;                     // the camera of its first observation
  bool has_seed = false;           // it carries a depth-filter seed (HOFA); KLT points carry no range
  bool landmark = false;           // its seed converged
  bool from_triangulation = false; // its seed started from a cross-camera triangulation
  Seed seed;
};

class Frontend {
 public:
  virtual ~Frontend() = default;
  // `images`: one 8-bit gray image per rig camera (an empty Mat: that camera is missing in this
  // frame). T_world_body: the body pose at the frame time.
  virtual void process(TimeNs t_ns, const std::vector<cv::Mat>& images, const Transform& T_world_body,
                       FrontendOutput* out) = 0;
  virtual const FrontendCounters& counters() const = 0;
  // Forgets every point (tracking was lost): the next frame starts afresh with new points and new
  // ids; the counters are kept.
  virtual void reset() = 0;
  // The points alive after the last frame, ascending id; reuses `out`'s storage.
  virtual void point_states(std::vector<PointState>* out) const = 0;
};

}  // namespace sb::frontend
