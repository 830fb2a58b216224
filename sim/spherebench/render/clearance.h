// The rig's clearance from the scene along a trajectory: at every sample time (the IMU period),
// from every camera centre, rays in a fixed set of directions (a 64-point Fibonacci sphere, at most
// 14° from any direction, so a plane's distance is over-estimated by at most 3 %) find the nearest
// scene geometry (mj_ray; the rig's own geoms are not scene). The first sample where a centre is
// closer than the clearance to a geom is reported with the time, camera and geom; so is one where
// it is outside a closed scene — a scene is closed when every ray from the middle of its geoms'
// bounding box hits geometry (the room, corridor and hall are), and a point is outside it when a
// ray from it escapes (also a trajectory that starts outside).
#pragma once

#include <optional>
#include <string>

#include "spherebench/core/rig/rig.h"
#include "spherebench/motion/trajectory.h"
#include "spherebench/render/mj_scene.h"

namespace sb::sim {

struct ClearanceViolation {
  TimeNs t_ns = 0;           // from the start of the trajectory
  std::size_t camera = 0;    // index into the rig
  bool outside = false;      // left a closed scene (else: too close)
  double distance_m = 0.0;   // too close: the nearest hit
  std::string geom;          // its name (or "geom <id>" when unnamed); outside: empty
};

std::optional<ClearanceViolation> find_clearance_violation(const MjScene& scene, const Trajectory& trajectory,
                                                           const Rig& rig, double clearance_m, TimeNs step_ns);

}  // namespace sb::sim
