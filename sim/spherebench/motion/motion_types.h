// Plain data shared by the simulator's modules: trajectory specification, motion truth, IMU
// samples and ground-truth states. Frames: world is z-up with gravity (0, 0, −9.81); the body is the
// IMU frame; T_world_body maps body into world. Timestamps are int64 ns.
#pragma once

#include <string>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/common/measurements.h"

namespace sb::sim {

// What the scenario YAML says about the motion (validated by the scenario loader).
struct TrajectorySpec {
  enum class Kind { kCircle, kFigure8, kLissajous, kWaypoints };
  Kind kind = Kind::kCircle;
  double duration_s = 20.0;        // moving part
  double static_start_s = 0.0;     // at rest at the start pose before moving (initialisation)
  Vec3 centre_m = Vec3(0.0, 0.0, 1.2);   // world point the parametric paths are built around
  Vec3 amplitude_m = Vec3(1.0, 1.0, 0.2); // per-axis extents (circle: x, y radii; z: bobbing)
  Vec3 frequency_hz = Vec3(0.1, 0.1, 0.2); // per-axis (circle uses x for the revolution rate)
  Vec3 phase_rad = Vec3::Zero();
  // Sinusoidal attitude on top of facing the direction of travel (parametric kinds):
  Vec3 attitude_amplitude_rad = Vec3(0.1, 0.1, 0.2);  // roll, pitch, yaw wobble
  Vec3 attitude_frequency_hz = Vec3(0.3, 0.25, 0.2);
  // kWaypoints: poses the spline passes through (or near, for approximating splines), in order.
  struct Waypoint {
    double t_s = 0.0;
    Vec3 p_world_m = Vec3::Zero();
    Vec3 rpy_rad = Vec3::Zero();  // roll, pitch, yaw (ZYX) of the body in the world
  };
  std::vector<Waypoint> waypoints;
};

// Exact motion of the body at one instant (all derivatives analytic).
struct MotionState {
  TimeNs t_ns = 0;
  Transform T_world_body = Transform::Identity();
  Vec3 v_world = Vec3::Zero();      // m/s
  Vec3 a_world = Vec3::Zero();      // m/s² (kinematic, gravity not included)
  Vec3 omega_body = Vec3::Zero();   // rad/s, body rate in body axes
  Vec3 alpha_body = Vec3::Zero();   // rad/s², angular acceleration in body axes
};

// The shared records (spherebench/core/common/measurements.h): the simulator writes what readers read.
using ImuSample = sb::ImuSample;
using GroundTruthState = sb::GroundTruthState;

}  // namespace sb::sim
