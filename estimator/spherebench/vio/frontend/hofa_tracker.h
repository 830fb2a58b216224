// HOFA: semi-direct feature tracking on the USPM panorama with a depth filter (Sphere-VIO §III-B,
// after SVO 2.0). Per frame:
//   1. the rig's images are stitched into the panorama (pano_stitcher.h) and a pyramid built;
//   2. every seed (a point whose range is not yet known) is measured along its epipolar curve:
//      inverse ranges μ ± 2σ of its reference ray are projected into the new panorama (so the
//      samples follow the curve the USPM makes of the ray, never a straight pixel line), the best
//      ZMSSD of the reference patch is refined by patch alignment and triangulated with the
//      reference ray; the Vogiatzis update takes it with τ from a 1 px angular error;
//   3. every point is predicted into the panorama from the given pose and its current range, one
//      point per grid cell (landmarks first, then seeds by decreasing certainty, ties by id),
//      and aligned against its reference keyframe's patch (never the previous frame, so tracks
//      do not drift), warped by the affine map of the prediction;
//   4. a keyframe is taken when few points were observed or their median viewing angle changed by
//      more than keyframe_min_angle_deg since the last keyframe; on a keyframe, FAST corners in
//      free cells become seeds, each keeping crops of the keyframe's pyramid around it as its
//      reference patch source (so a point outlives its keyframe), each
//      from the cross-camera triangulation when it succeeds (cross_camera_matcher.h), else over
//      [1/max_depth, 1/min_depth];
//   5. converged seeds become landmarks; diverged ones and points failing more than max_failures
//      frames are dropped.
// A seed whose baseline to its reference view is below 1 % of its range is not measured (pure
// rotation carries no depth), nor counted as failed.
// Multi-camera observations (HofaOptions::multi_camera, on by default): after its panorama
// alignment (the anchor), a point is aligned in every other camera whose image holds it, in that
// camera's own pyramid, against a reference patch cut from its source camera's image at its
// keyframe and warped by the affine map through its range; the guess is the anchor ray at the
// predicted range. Each such observation must lie within verify_gate_px of the epipolar segment
// its range allows (the anchor ray at inverse ranges μ ± 2σ, seen from that camera); for a seed it
// is also a depth measurement in the same frame (the reference ray triangulated with that camera's
// ray: the rig's baseline, the paper's joint multi-camera depth observation). Near the poles and
// on seams, where the panorama is not aligned on, the source camera's own image is the anchor (and,
// since the panorama's epipolar search is not run there, that observation is the seed's temporal
// measurement): a camera looking straight up or down tracks as a horizontal one does. Young
// observations are verified before they are handed on: a seed's anchor must lie within
// verify_gate_px of its reference ray's epipolar segment, and an observation whose segment is
// longer than withhold_span_px (the range does not yet pin the pixel) only feeds the depth filter.
// Hazards: columns wrap (sampling modulo the width), latitudes beyond max_elevation_deg are not
// tracked, a patch spanning two source cameras is rejected (they differ in exposure and centre),
// a missing camera image hides its points without counting a failure. Seed measurements and
// alignments run in parallel on OpenCV's thread pool (cv::setNumThreads), each point into its own
// slot, and are applied serially in a total order (by id, by cell priority): the output is the
// same for any thread count.
#pragma once

#include <optional>
#include <memory>
#include <vector>

#include "spherebench/vio/frontend/frontend.h"
#include "spherebench/vio/frontend/pano_geometry.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/vio/triangulation/cross_camera_matcher.h"

namespace sb::frontend {

class HofaTracker final : public Frontend {
 public:
  HofaTracker(const Rig& rig, const PanoramaSpec& panorama, const HofaOptions& options);

  void process(TimeNs t_ns, const std::vector<cv::Mat>& images, const Transform& T_world_body,
               FrontendOutput* out) override;
  const FrontendCounters& counters() const override { return counters_; }
  void reset() override;
  void point_states(std::vector<PointState>* out) const override;

  // The last panorama (8-bit) and the tracker's geometry, for overlays and truth checks.
  const cv::Mat& panorama() const { return pano_; }
  const PanoGeometry& geometry() const { return *geometry_; }
  const Uspm& uspm() const { return uspm_; }

  // A point's reference: its keyframe pose, pixel and ray; its current range estimate.
  struct PointView {
    int id = 0;
    bool landmark = false;
    bool from_triangulation = false;  // the seed started from a cross-camera triangulation
    Transform T_world_pano_ref;
    Vec2 uv_ref = Vec2::Zero();
    PanoRay ray_ref;
    Seed seed;
    Vec2 uv_pano = Vec2::Zero();  // where it was observed in the last frame (if it was)
    bool observed = false;
  };
  std::vector<PointView> points() const;

 private:
  struct Point {
    int id = 0;
    Transform T_world_pano_ref;      // the reference keyframe's panorama pose
    std::vector<cv::Mat> ref_crops;  // its pyramid around uv_ref (patch_warp.h ReferenceView)
    std::vector<Vec2> ref_origins;
    Vec2 uv_ref = Vec2::Zero();
    PanoRay ray_ref;
    Seed seed;
    bool landmark = false;
    bool from_triangulation = false;
    int failures = 0;
    bool observed = false;
    Vec2 uv_pano = Vec2::Zero();
    int observed_cam = 0;
    Vec2 uv_cam = Vec2::Zero();
    // The reference in its source camera's image (multi_camera): crops of that camera's pyramid
    // at the keyframe around uv_ref_cam, the pixel of ray_ref.
    std::vector<cv::Mat> cam_crops;
    std::vector<Vec2> cam_origins;
    Vec2 uv_ref_cam = Vec2::Zero();
  };
  // One camera's observation attempt of a point in this frame (multi_camera).
  struct CameraAttempt {
    bool ok = false;        // aligned and verified
    bool emit = false;      // … and handed on (its range pins the pixel)
    bool measured = false;  // a depth measurement of its seed (z, tau)
    Rejection why = Rejection::not_visible;
    bool tried = false;
    Vec2 uv_cam = Vec2::Zero();
    double z = 0.0, tau = 0.0;
  };

  Vec3 point_world(const Point& p) const;
  // Reference pixel → current pixel, the point held at range_m along the pixel's ray in the
  // reference view at T_world_pano_ref, for the affine warp.
  bool map_ref_to_cur(const Transform& T_world_pano_ref, double range_m, const Transform& T_pano_world,
                      const Vec2& uv_ref, Vec2* uv_cur) const;
  bool spans_one_camera(const Vec2& uv, int cam) const;
  bool near_pole(const Vec2& uv) const;
  void update_seeds(const Transform& T_world_pano);
  // One seed measurement; false with `why` when it failed, true with tau = +inf when it carried
  // no depth information.
  bool measure_seed(const Point& p, const Transform& T_world_pano, double* z, double* tau, Rejection* why) const;
  // One point's prediction and alignment in this frame (const: run in parallel, one slot each).
  struct TrackAttempt {
    bool ok = false;
    Rejection why = Rejection::not_visible;
    bool counts_as_failure = true;
    int cell = -1;  // grid cell of the prediction; −1 when rejected before the prediction had one
    Vec2 uv_pano = Vec2::Zero();
    int cam = 0;
    Vec2 uv_cam = Vec2::Zero();
    bool emit = true;        // handed on (false: a seed whose range does not yet pin the pixel)
    bool measured = false;   // the anchor measured the seed (off the panorama's epipolar search)
    double z = 0.0, tau = 0.0;
  };
  TrackAttempt attempt_track(const Point& p, const Transform& T_world_pano, bool pano_measured,
                             CameraAttempt* cameras) const;
  // The point aligned on the panorama from uv_guess against its panorama reference: the anchor's
  // camera and pixels into `a`, or why not.
  bool align_on_panorama(const Point& p, const Transform& T_pano_world, const Vec2& uv_guess, TrackAttempt* a) const;
  // The point observed in every camera but the anchor's whose image holds it (multi_camera).
  void observe_in_other_cameras(const Point& p, const Transform& T_world_pano, const TrackAttempt& a,
                                const Vec3& bearing_anchor, CameraAttempt* cameras) const;
  Transform T_world_cam(const Transform& T_world_pano, int cam) const {
    return T_world_pano * uspm_.T_pano_cam(cam);
  }
  // The point aligned in camera `cam`'s own image from `guess` (camera px), its source-camera
  // reference warped through its current range.
  bool align_in_camera(const Point& p, const Transform& T_world_pano, int cam, const Vec2& guess, Vec2* uv,
                       Rejection* why) const;
  // Distance (camera px) of `uv` in camera `cam` from the epipolar segment of the ray `bearing`
  // of the camera at T_world_src between ranges r_near and r_far, and the segment's length.
  double segment_distance(const Transform& T_world_src, const Vec3& bearing, double r_near, double r_far, int cam,
                          const Transform& T_world_camcur, const Vec2& uv, double* span) const;
  // The seed's ranges along its reference ray at inverse ranges μ + 2σ and μ − 2σ.
  void seed_range_bounds(const Seed& s, double* r_near, double* r_far) const;
  // A depth measurement of the seed from a ray seen now (camera at T_world_cam, bearing in it),
  // triangulated with its reference ray: false when it did not triangulate; tau = +inf when it
  // carried no depth information.
  bool seed_measurement(const Point& p, const Transform& T_world_camcur, const Vec3& bearing_cam, double* z,
                        double* tau) const;
  void track(const Transform& T_world_pano, FrontendOutput* out);
  bool need_keyframe(const Transform& T_world_pano, int tracked) const;
  void add_keyframe(const std::vector<cv::Mat>& images, const Transform& T_world_pano, FrontendOutput* out);
  void reject(Point* p, Rejection why, bool counts_as_failure);
  // A cross-camera match refused by the matcher's parallax gate, triangulated without it.
  TriangulationResult triangulate_far(const TriangulatedFeature& t) const;

  const Rig& rig_;
  HofaOptions options_;
  Uspm uspm_;
  PanoramaStitcher stitcher_;
  std::unique_ptr<PanoGeometry> geometry_;
  CrossCameraMatcher matcher_;
  cv::Mat pano_;
  std::vector<cv::Mat> pyramid_;
  std::vector<std::vector<cv::Mat>> camera_pyramids_;  // per camera (multi_camera), empty when absent
  std::vector<CameraAttempt> camera_attempts_;        // points × cameras, this frame
  std::vector<char> pano_measured_;                   // per point: its seed was measured on the panorama
  std::vector<bool> camera_present_;
  std::optional<Transform> last_keyframe_;  // T_world_pano of the last keyframe
  std::vector<Point> points_;  // ascending id
  std::vector<char> cell_taken_;
  int grid_cols_ = 0, grid_rows_ = 0;
  int next_point_id_ = 0;
  FrontendCounters counters_;
  PanoFeatureSet detected_;
  std::vector<TriangulatedFeature> triangulated_;
  std::vector<FeatureMatch> matches_;
};

}  // namespace sb::frontend
