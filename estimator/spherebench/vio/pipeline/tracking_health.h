// Tracking-loss detection for the image mode of `spherebench vio` (the health section of the
// estimator configuration, HealthConfig): tracking is lost when, in lost_frames frames in a row,
// the front-end observes fewer than min_observations points, or the filter's χ² gate rejects more
// than max_rejected_fraction of the landmarks it tests (frames testing at least min_tested). A
// loss is one event until the front-end observes enough points again; the caller then resets
// the front-end.
#pragma once

#include <string>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/eskf/eskf.h"
#include "spherebench/vio/pipeline/vio_outputs.h"

namespace sb::vio {

class TrackingHealth {
 public:
  explicit TrackingHealth(const HealthConfig& config) : config_(config) {}

  // The front-end's observation count of the frame at t_ns; true when tracking is lost now.
  bool observe_frontend(TimeNs t_ns, int observations);
  // The filter's update of that frame; true when tracking is lost now.
  bool observe_update(TimeNs t_ns, const eskf::FrameResult& result);

  const std::vector<TrackingLossEvent>& events() const { return events_; }

 private:
  bool lose(TimeNs t_ns, std::string reason);

  HealthConfig config_;
  int starved_ = 0;    // frames in a row with too few observations
  int rejecting_ = 0;  // frames in a row whose gate rejected most landmarks
  bool lost_ = false;  // since the last event, until enough points are observed again
  std::vector<TrackingLossEvent> events_;
};

}  // namespace sb::vio
