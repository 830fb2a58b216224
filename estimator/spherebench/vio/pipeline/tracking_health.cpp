#include "spherebench/vio/pipeline/tracking_health.h"

#include <utility>

#include "spherebench/core/io/number_text.h"

namespace sb::vio {

bool TrackingHealth::lose(TimeNs t_ns, std::string reason) {
  events_.push_back({t_ns, 0, std::move(reason)});
  lost_ = true;
  starved_ = rejecting_ = 0;
  return true;
}

bool TrackingHealth::observe_frontend(TimeNs t_ns, int observations) {
  const bool enough = observations >= config_.min_observations;
  starved_ = enough ? 0 : starved_ + 1;
  if (lost_ && enough) {
    events_.back().recovered_t_ns = t_ns;
    lost_ = false;
  }
  if (lost_ || starved_ < config_.lost_frames) return false;
  return lose(t_ns, "fewer than " + std::to_string(config_.min_observations) + " observations in " +
                        std::to_string(config_.lost_frames) + " frames in a row");
}

bool TrackingHealth::observe_update(TimeNs t_ns, const eskf::FrameResult& result) {
  const int tested = result.landmarks_used + result.landmarks_rejected_chi2;
  const bool rejecting =
      tested >= config_.min_tested && result.landmarks_rejected_chi2 > config_.max_rejected_fraction * tested;
  rejecting_ = rejecting ? rejecting_ + 1 : 0;
  if (lost_ || rejecting_ < config_.lost_frames) return false;
  return lose(t_ns, "the chi-square gate rejected more than " + format_shortest(100 * config_.max_rejected_fraction) +
                        " % of the landmarks tested in " + std::to_string(config_.lost_frames) + " frames in a row");
}

}  // namespace sb::vio
