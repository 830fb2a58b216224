#include "spherebench/render/clearance.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace sb::sim {
namespace {

constexpr int kDirections = 64;

// Fibonacci sphere: z evenly spaced in (-1, 1), azimuth advancing by the golden angle.
std::array<Vec3, kDirections> directions() {
  std::array<Vec3, kDirections> d;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kDirections;
    const double r = std::sqrt(1.0 - z * z);
    d[static_cast<std::size_t>(i)] = Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

struct Hit {
  double distance_m = -1.0;  // -1: nothing
  int geom = -1;
};

Hit cast(const MjScene& scene, const Vec3& from, const Vec3& dir) {
  Hit h;
  h.distance_m = scene.cast_ray(scene.data(), from, dir, &h.geom);
  return h;
}

// The middle of the scene geoms' bounding box (each geom its bounding sphere; planes, unbounded,
// and the rig's own geoms left out).
Vec3 scene_middle(const MjScene& scene) {
  const mjModel* m = scene.model();
  const mjData* d = scene.data();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_group[g] == MjScene::kRigGeomGroup || m->geom_type[g] == mjGEOM_PLANE) continue;
    const Vec3 c(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    lo = lo.cwiseMin(c - Vec3::Constant(m->geom_rbound[g]));
    hi = hi.cwiseMax(c + Vec3::Constant(m->geom_rbound[g]));
  }
  return (lo.array() <= hi.array()).all() ? Vec3(0.5 * (lo + hi)) : Vec3::Zero();
}

std::string geom_name(const mjModel* m, int id) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, id);
  return name && *name ? std::string(name) : "geom " + std::to_string(id);
}

}  // namespace

std::optional<ClearanceViolation> find_clearance_violation(const MjScene& scene, const Trajectory& trajectory,
                                                           const Rig& rig, double clearance_m, TimeNs step_ns) {
  const std::array<Vec3, kDirections> dirs = directions();
  std::vector<Transform> T_body_cam;
  for (const RigCamera& c : rig.cameras) T_body_cam.push_back(c.T_body_cam());
  bool closed = true;
  const Vec3 middle = scene_middle(scene);
  for (const Vec3& d : dirs) closed = closed && cast(scene, middle, d).distance_m >= 0.0;
  const TimeNs end = trajectory.duration_ns();
  for (TimeNs t = 0;; t = std::min(end, t + step_ns)) {
    const Transform T_world_body = trajectory.at(t).T_world_body;
    for (std::size_t k = 0; k < T_body_cam.size(); ++k) {
      const Vec3 centre = (T_world_body * T_body_cam[k]).translation();
      Hit nearest;
      for (const Vec3& d : dirs) {
        const Hit h = cast(scene, centre, d);
        if (h.distance_m < 0.0) {
          if (closed) return ClearanceViolation{t, k, true, 0.0, {}};
          continue;
        }
        if (nearest.distance_m < 0.0 || h.distance_m < nearest.distance_m) nearest = h;
      }
      if (nearest.distance_m >= 0.0 && nearest.distance_m < clearance_m) {
        return ClearanceViolation{t, k, false, nearest.distance_m, geom_name(scene.model(), nearest.geom)};
      }
    }
    if (t == end) break;
  }
  return std::nullopt;
}

}  // namespace sb::sim
