// Zero-velocity detection from the images, for the filter's zero-velocity update (Eskf::
// update_zero_velocity). A rig at rest sees no parallax, so its landmarks never triangulate and the
// filter would coast on the IMU alone; knowing that it stands still bounds the drift instead.
//
// The test (after OpenVINS' disparity-based zero-velocity detector): the features observed both in
// this frame and in the newest earlier frame at least span_s before it — matched by (camera, id) —
// and the median angle between their two bearings in the camera. The rig is still when at least
// min_features are common and that median is below max_disparity_deg. Rotation is not compensated,
// so turning on the spot is motion here too: the update only fires when nothing moves in the images.
// The IMU is not consulted: vibration (a multicopter's motors) shakes it far more than the images.
#pragma once

#include <deque>
#include <vector>

#include "spherebench/core/common/measurements.h"
#include "spherebench/core/rig/rig.h"

namespace sb::eskf {

struct ZeroVelocityOptions {
  bool enabled = true;
  double span_s = 0.25;             // the frames compared are at least this far apart
  double max_disparity_deg = 0.05;  // median bearing change between them, for "still"
  int min_features = 10;            // common features needed for a decision
  double sigma_mps = 0.01;          // the pseudo-measurement's σ per axis (covers vibration's velocity)

  friend bool operator==(const ZeroVelocityOptions&, const ZeroVelocityOptions&) = default;
};

struct StillnessDecision {
  bool decided = false;         // an earlier frame span_s back existed
  bool still = false;
  int common_features = 0;
  double median_disparity_deg = 0.0;  // NaN when not decided or fewer than one common feature
};

class ZeroVelocityDetector {
 public:
  ZeroVelocityDetector(const Rig& rig, const ZeroVelocityOptions& options);

  // The frame's observations (any order); returns the decision against the frame span_s back.
  StillnessDecision observe(TimeNs t_ns, const std::vector<PixelObservation>& observations);

 private:
  struct Feature {
    int cam = 0, id = 0;
    Vec3 bearing_cam = Vec3::Zero();
  };
  struct Frame {
    TimeNs t_ns = 0;
    std::vector<Feature> features;  // ascending (cam, id)
  };

  const Rig& rig_;
  ZeroVelocityOptions options_;
  std::deque<Frame> history_;  // oldest first
  std::vector<double> angles_;
};

}  // namespace sb::eskf
