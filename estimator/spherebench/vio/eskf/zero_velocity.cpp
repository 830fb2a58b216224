#include "spherebench/vio/eskf/zero_velocity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sb::eskf {

ZeroVelocityDetector::ZeroVelocityDetector(const Rig& rig, const ZeroVelocityOptions& options)
    : rig_(rig), options_(options) {}

StillnessDecision ZeroVelocityDetector::observe(TimeNs t_ns, const std::vector<PixelObservation>& observations) {
  Frame frame;
  frame.t_ns = t_ns;
  frame.features.reserve(observations.size());
  for (const PixelObservation& o : observations) {
    if (o.cam < 0 || o.cam >= static_cast<int>(rig_.cameras.size())) continue;
    Feature f{o.cam, o.id, Vec3::Zero()};
    if (rig_.cameras[static_cast<std::size_t>(o.cam)].camera.unproject(o.uv_px, &f.bearing_cam)) {
      frame.features.push_back(f);
    }
  }
  const auto key_less = [](const Feature& a, const Feature& b) { return a.cam != b.cam ? a.cam < b.cam : a.id < b.id; };
  std::sort(frame.features.begin(), frame.features.end(), key_less);

  // The reference: the newest stored frame at least span_s old; older ones are no longer needed.
  const auto span_ns = static_cast<TimeNs>(std::llround(options_.span_s * 1e9));
  while (history_.size() >= 2 && history_[1].t_ns <= t_ns - span_ns) history_.pop_front();

  StillnessDecision d;
  d.median_disparity_deg = std::numeric_limits<double>::quiet_NaN();
  if (!history_.empty() && history_.front().t_ns <= t_ns - span_ns) {
    d.decided = true;
    const std::vector<Feature>& ref = history_.front().features;
    angles_.clear();
    auto r = ref.begin();
    for (const Feature& f : frame.features) {
      while (r != ref.end() && key_less(*r, f)) ++r;
      if (r == ref.end()) break;
      if (r->cam == f.cam && r->id == f.id) {
        // atan2(|a×b|, a·b): accurate for the tiny angles that matter here.
        angles_.push_back(std::atan2(f.bearing_cam.cross(r->bearing_cam).norm(), f.bearing_cam.dot(r->bearing_cam)));
      }
    }
    d.common_features = static_cast<int>(angles_.size());
    if (!angles_.empty()) {
      const auto mid = angles_.begin() + static_cast<std::ptrdiff_t>(angles_.size() / 2);
      std::nth_element(angles_.begin(), mid, angles_.end());
      d.median_disparity_deg = *mid * 180.0 / std::numbers::pi;
    }
    d.still = d.common_features >= options_.min_features && d.median_disparity_deg < options_.max_disparity_deg;
  }
  history_.push_back(std::move(frame));
  return d;
}

}  // namespace sb::eskf
