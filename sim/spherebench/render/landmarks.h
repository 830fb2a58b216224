// Ground-truth landmarks: points on the scene's visible surfaces, sampled by casting rays (mj_ray)
// from poses along the trajectory in directions drawn from the landmark RNG stream, and their truth
// observations: a landmark is observed by a camera when it projects into the image, lies within
// [min, max] range, and a ray from the camera centre reaches it unoccluded (the first surface hit
// is within 1 mm + 0.1 % of its distance). Rays ignore the rig's own geoms (MjScene::kRigGeomGroup).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "spherebench/core/camera/camera.h"
#include "spherebench/core/common/measurements.h"
#include "spherebench/render/mj_scene.h"
#include "spherebench/motion/trajectory.h"

namespace sb::sim {

using Landmark = sb::Landmark;  // estimator/io/euroc_csv.h

// `count` landmarks: for landmark i, a trajectory time and a direction from the counter-based
// stream kStreamLandmarks; the ray's first hit on the scene (within [min, max] range) is kept.
std::vector<Landmark> sample_landmarks(const MjScene& scene, const Trajectory& trajectory, int count,
                                       double min_range_m, double max_range_m, std::uint64_t seed);

struct Observation {
  int id = 0;
  Vec2 uv_px;
};

// The landmarks camera `camera` at T_world_cam sees (in id order). Rays use `data` (the scene's
// own by default; pass MjScene::copy_data() to cast from another thread).
void observe_landmarks(const MjScene& scene, const Camera& camera, const Transform& T_world_cam,
                       const std::vector<Landmark>& landmarks, double min_range_m, double max_range_m,
                       std::vector<Observation>* out, const mjData* data = nullptr);

// Where a rolling-shutter camera images p_world: the pixel (u, v) with
// (u, v) = project(T_world_cam_at(t_row0 + v · line_delay)⁻¹ · p_world), solved by fixed-point
// iteration from `uv` (in: a first guess, e.g. the projection at mid readout; out: the solution).
// The map contracts by line_delay · |dv/dt| (≈ 1e-2 at 30 µs per row and 700 px/s), so 6 steps
// reach 1e-9 px. False when the point leaves the image or the iteration does not settle.
bool project_at_row_time(const Camera& camera, const std::function<Transform(TimeNs)>& T_world_cam_at,
                         const Vec3& p_world, TimeNs t_row0_ns, double line_delay_ns, Vec2* uv);

}  // namespace sb::sim
