#include "spherebench/vio/pipeline/tracking_health.h"

#include <utility>

#include "spherebench/core/io/number_text.h"

namespace sb::vio {

bool TrackingHealth::lose(TimeNs t_ns, std::string reason) {
  events_.push_back({t_ns, 0, std::move(reason)});
  lost_ = true;
  starved_ = 0;
  window_.clear();
  window_tested_ = window_rejected_ = 0;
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
  if (tested < config_.min_tested) return false;  // too few to judge: neither counts nor breaks the window
  window_.push_back({tested, result.landmarks_rejected_chi2});
  window_tested_ += tested;
  window_rejected_ += result.landmarks_rejected_chi2;
  if (static_cast<int>(window_.size()) > config_.lost_frames) {
    window_tested_ -= window_.front().first;
    window_rejected_ -= window_.front().second;
    window_.pop_front();
  }
  if (lost_ || static_cast<int>(window_.size()) < config_.lost_frames) return false;
  if (!(window_rejected_ > config_.max_rejected_fraction * window_tested_)) return false;
  return lose(t_ns, "the chi-square gate rejected " + std::to_string(window_rejected_) + " of the " +
                        std::to_string(window_tested_) + " landmarks tested in the last " +
                        std::to_string(config_.lost_frames) + " frames (more than " +
                        format_shortest(100 * config_.max_rejected_fraction) + " %)");
}

}  // namespace sb::vio
