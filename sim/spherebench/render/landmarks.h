// Ground-truth landmarks: points on the scene's visible surfaces, sampled by casting rays (mj_ray)
// from poses along the trajectory in directions drawn from the landmark RNG stream, and their truth
// observations: a landmark is observed by a camera when it projects into the image, lies within
// [min, max] range, and a ray from the camera centre reaches it unoccluded (the first surface hit
// is within 1 mm + 0.1 % of its distance). Rays ignore the rig's own geoms (MjScene::kRigGeomGroup).
#pragma once

#include <cstdint>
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

}  // namespace sb::sim
