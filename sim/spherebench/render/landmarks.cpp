#include "spherebench/render/landmarks.h"

#include <cmath>
#include <numbers>

#include "spherebench/motion/sim_random.h"

namespace sb::sim {

std::vector<Landmark> sample_landmarks(const MjScene& scene, const Trajectory& trajectory, int count,
                                       double min_range_m, double max_range_m, std::uint64_t seed) {
  std::vector<Landmark> out;
  out.reserve(static_cast<std::size_t>(count));
  const double duration = static_cast<double>(trajectory.duration_ns());
  // Each landmark gets up to 64 tries; index = 64·i + try, lanes 0–2 of the stream.
  for (int i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const std::uint64_t index = 64u * static_cast<std::uint64_t>(i) + static_cast<std::uint64_t>(attempt);
      const double u0 = uniform_open01(counter_hash(seed, kStreamLandmarks, index, 0));
      const double u1 = uniform_open01(counter_hash(seed, kStreamLandmarks, index, 1));
      const double u2 = uniform_open01(counter_hash(seed, kStreamLandmarks, index, 2));
      const TimeNs t = static_cast<TimeNs>(u0 * duration);
      const Vec3 from = trajectory.at(t).T_world_body.translation();
      const double z = 2.0 * u1 - 1.0, phi = 2.0 * std::numbers::pi * u2;
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      const Vec3 dir(s * std::cos(phi), s * std::sin(phi), z);
      const double r = scene.cast_ray(scene.data(), from, dir);
      if (r < min_range_m || r > max_range_m) continue;
      out.push_back({i, from + r * dir});
      break;
    }
  }
  return out;
}

void observe_landmarks(const MjScene& scene, const Camera& camera, const Transform& T_world_cam,
                       const std::vector<Landmark>& landmarks, double min_range_m, double max_range_m,
                       std::vector<Observation>* out, const mjData* data) {
  if (data == nullptr) data = scene.data();
  out->clear();
  const Transform T_cam_world = T_world_cam.inverse(Eigen::Isometry);
  const Vec3 c = T_world_cam.translation();
  for (const Landmark& l : landmarks) {
    const Vec3 p_cam = T_cam_world * l.p_world;
    const double dist = p_cam.norm();
    if (dist < min_range_m || dist > max_range_m) continue;
    Vec2 uv;
    if (!camera.project_to_image(p_cam, &uv)) continue;
    const double hit = scene.cast_ray(data, c, (l.p_world - c) / dist);
    if (hit < 0.0 || hit < dist - (1e-3 + 1e-3 * dist)) continue;  // occluded
    out->push_back({l.id, uv});
  }
}

bool project_at_row_time(const Camera& camera, const std::function<Transform(TimeNs)>& T_world_cam_at,
                         const Vec3& p_world, TimeNs t_row0_ns, double line_delay_ns, Vec2* uv) {
  constexpr int kSteps = 6;
  constexpr double kSettledPx = 1e-6;
  double step = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const auto t = t_row0_ns + static_cast<TimeNs>(std::llround(uv->y() * line_delay_ns));
    Vec2 next;
    if (!camera.project_to_image(T_world_cam_at(t).inverse() * p_world, &next)) return false;
    step = (next - *uv).norm();
    *uv = next;
    if (step < kSettledPx) return true;
  }
  return step < 1e-3;
}

}  // namespace sb::sim
