// Tracking-loss detection for the image mode of `spherebench vio` (the health section of the
// estimator configuration, HealthConfig): tracking is lost when, in lost_frames frames in a row,
// the front-end observes fewer than min_observations points, or when the filter's χ² gate — the
// innovation test — rejects more than max_rejected_fraction of the landmarks it tested over the
// last lost_frames frames, pooled (frames testing fewer than min_tested are skipped): the estimate
// and the images disagree. Pooling, not "every frame over the limit", because a fault's frames
// dip below it now and then (a gyroscope fault of 1 rad/s: 13–58 % per frame). A loss is one
// event until the front-end observes enough points again; the caller then resets the front-end.
#pragma once

#include <deque>
#include <string>
#include <utility>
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
  std::deque<std::pair<int, int>> window_;  // (tested, rejected) of the last frames that tested enough
  int window_tested_ = 0, window_rejected_ = 0;
  bool lost_ = false;  // since the last event, until enough points are observed again
  std::vector<TrackingLossEvent> events_;
};

}  // namespace sb::vio
