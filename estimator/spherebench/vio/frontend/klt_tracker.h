// KLT: frame-to-frame pyramidal Lucas-Kanade per physical camera, the comparator of HOFA, after
// OpenVINS TrackKLT (rpng/open_vins ov_core/src/track/TrackKLT.cpp). Per camera and frame:
//   1. the image's LK pyramid (cv::buildOpticalFlowPyramid, levels 0 … pyramid_levels);
//   2. every track is followed from its pixel in the camera's last image (initial guess: that
//      pixel, no pose prediction, as OpenVINS) by cv::calcOpticalFlowPyrLK (window_px,
//      max_iterations or epsilon), then tracked back: it must return within forward_backward_px
//      of where it started (OpenVINS has no such check; Basalt does);
//   3. it must land inside the valid area: where Camera::unproject succeeds, eroded by half a
//      window plus 3 px, and as far from the image border (OpenVINS drops tracks within 10 px of
//      the border: the default window gives the same);
//   4. the survivors' bearings in the last and this image go through RANSAC on the essential
//      matrix (essential_ransac.h: 8-point on unit bearings, so beyond 180 degree lenses too;
//      threshold ransac_angle_deg; a fixed seed per frame and camera);
//   5. oldest first, a track closer than min_distance_px to an older one is dropped (crowded);
//   6. new tracks from FAST corners in cells short of their share (grid_top_up.h).
// Every rejection ends a track: frame-to-frame tracking has nothing to find it again with.
//
// The given pose is not used (no prediction). A missing image (an empty Mat, or not the camera's
// size and CV_8UC1) leaves the camera's tracks and last image as they were: when it comes back
// they are followed from that last image, and the checks above drop those that did not survive
// the gap. All-black or saturated images have no gradient: LK or the backward track fails and
// the tracks end, counted; new ones start when texture returns.
//
// Ids are unique across cameras, given in camera order then corner order, so the output (sorted by
// id) does not depend on `threads`: each camera is processed into its own slot, in parallel when
// threads != 1, and the slots are merged in camera order. Stage seconds are summed over cameras.
#pragma once

#include <memory>
#include <vector>

#include "spherebench/vio/frontend/frontend.h"

namespace sb::frontend {

class KltTracker final : public Frontend {
 public:
  KltTracker(const Rig& rig, const KltOptions& options);
  ~KltTracker() override;

  void process(TimeNs t_ns, const std::vector<cv::Mat>& images, const Transform& T_world_body,
               FrontendOutput* out) override;
  const FrontendCounters& counters() const override { return counters_; }
  void reset() override;
  // No seeds: KLT tracks pixels only.
  void point_states(std::vector<PointState>* out) const override;

  // The valid area of camera `cam` (CV_8UC1, 255 where a track may lie).
  const cv::Mat& valid_mask(int cam) const;

 private:
  struct CameraTracker;
  void process_camera(int cam, const cv::Mat& image);

  const Rig& rig_;
  KltOptions options_;
  std::vector<std::unique_ptr<CameraTracker>> cameras_;
  int next_id_ = 0;
  long frame_index_ = 0;
  FrontendCounters counters_;
};

}  // namespace sb::frontend
