// The rig body's exact motion: pose, velocity and acceleration (world), body rate and angular
// acceleration (body axes), all in closed form — no numerical differentiation, no physics.
//
// Time. Trajectory time t starts at 0, the start of the optional static segment
// [0, static_start_s); the moving part follows for duration_s. `at(t)` is defined on
// [0, duration_ns()]. World: z up, gravity (0, 0, −9.81). Body: x forward, y left, z up (FLU).
//
// Parametric kinds (circle, figure-8, Lissajous). With s = t − static_start_s the path is
// evaluated at a warped parameter τ(s):
//   circle:     x = c_x + A_x cos θ,   y = c_y + A_y sin θ,       θ = 2π f_x τ + φ_x
//   figure-8:   x = c_x + A_x sin θ,   y = c_y + A_y sin 2θ,      θ = 2π f_x τ + φ_x
//               (f_y and φ_y unused)
//   Lissajous:  x = c_x + A_x sin(2π f_x τ + φ_x),  y = c_y + A_y sin(2π f_y τ + φ_y)
//   all:        z = c_z + A_z sin(2π f_z τ + φ_z)
// Attitude R = Rz(ψ) Ry(θ) Rx(φ) (ZYX) with, for a = attitude_amplitude_rad and
// g = attitude_frequency_hz, roll φ = a_x sin(2π g_x τ), pitch θ = a_y sin(2π g_y τ) and yaw
// ψ = ψ_v(τ) + a_z sin(2π g_z τ), where ψ_v = atan2(y'(τ), x'(τ)) is the direction of horizontal
// travel, so a forward camera looks where the rig goes and at zero wobble the body z axis is world
// up. Heading guard: ψ_v is used only when the
// horizontal path speed |(x', y')| stays ≥ kMinHeadingSpeedMps over the whole moving part (checked
// on 256 samples per period of the fastest axis); otherwise ψ_v is held at the start heading (or 0
// when the start is stationary) and heading_follows_velocity() is false. Paths that reverse (a
// straight back-and-forth, f_x = f_y with equal phases) cannot turn smoothly with their velocity.
//
// Static → moving (parametric). With a static segment (static_start_s > 0), τ ramps up over the
// first ramp_s() = min(2 s, duration_s / 2) of the moving part, with u = s / ramp_s:
//   τ̇(s) = S(u) = 35u⁴ − 84u⁵ + 70u⁶ − 20u⁷ (septic smoothstep), τ̈ = 140u³(1 − u)³ / ramp_s,
//   τ(s) = ramp_s·(7u⁵ − 14u⁶ + 10u⁷ − 2.5u⁸),  and τ = s − ramp_s/2 after the ramp.
// S', S'', S''' vanish at u = 0 and 1, so τ and hence pose, v, a, ω, α are C⁴ at both ends of the
// ramp: the rig leaves the static pose (the pose at τ = 0) with zero velocity and acceleration, and
// jerk is continuous too. Without a static segment τ = s (the rig moves from t = 0).
//
// Waypoints (kind kWaypoints): quintic position spline plus a cumulative SO(3) spline on the same
// basis, both interpolating (they pass through every waypoint exactly, to rounding).
//   β_j(s), j = 1..n−1, is the C⁴ quintic interpolating spline ("complete": first and second
//   derivatives 0 at both ends) through the data β_j(t_i) = [i ≥ j] at the waypoint times t_i.
//   Position:  p(s) = p_0 + Σ_j β_j(s)·(p_j − p_{j−1})  (= the complete quintic spline through p_i)
//   Attitude:  R(s) = R_0 · Π_j Exp(β_j(s)·Φ_j),  Φ_j = Log(R_{j−1}ᵀ R_j)  (Kim, Kim & Shin 1995)
//   Rates (exact, recursive over the product, each factor turns about a fixed axis):
//     ω ← A_jᵀω + β̇_jΦ_j,  α ← A_jᵀα − β̇_jΦ_j × (A_jᵀω) + β̈_jΦ_j,  A_j = Exp(β_jΦ_j).
// Continuity: C⁴ in position and attitude at interior waypoints; the spline starts and ends at
// rest (v = a = ω = α = 0), so the static → moving transition is C² (jerk jumps there). The
// basis has global support (ringing decays by ~0.43 per knot at uniform spacing), so each
// evaluation costs O(n): ~10 µs at n = 200.
// Waypoint times are measured from the start of the moving part: waypoints[0].t_s = 0, strictly
// increasing, waypoints.back().t_s ≥ duration_s; consecutive attitudes must differ by < 179°.
// at() reaches a waypoint exactly when its t_s is a whole number of ns (else within 0.5 ns of it).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/motion/motion_types.h"

namespace sb::sim {

inline constexpr double kGravityMps2 = 9.81;
// World gravity: z up, so g points down.
inline Vec3 gravity_world() { return Vec3(0.0, 0.0, -kGravityMps2); }

// Horizontal path speed (m per unit τ) below which the heading stops following the velocity.
inline constexpr double kMinHeadingSpeedMps = 0.05;
// Longest static → moving ramp of the parametric kinds.
inline constexpr double kMaxRampS = 2.0;

class Trajectory {
 public:
  // Validates the spec; throws sb::InputError naming the field ("trajectory.duration_s must be
  // > 0") when it is unusable.
  explicit Trajectory(const TrajectorySpec& spec);

  // The exact motion at t_ns ∈ [0, duration_ns()]; throws std::out_of_range outside.
  MotionState at(TimeNs t_ns) const;

  TimeNs duration_ns() const { return static_ns_ + moving_ns_; }  // static + moving
  TimeNs static_duration_ns() const { return static_ns_; }        // the moving part starts here
  double ramp_s() const { return ramp_s_; }                       // 0 for waypoints / no static
  bool heading_follows_velocity() const { return heading_from_velocity_; }
  // Parametric: the peak turn rate of the heading, max |dψ_v/dτ| over the heading-guard samples
  // (rad/s at full speed); 0 when the heading is fixed or for waypoints. Near-degenerate
  // Lissajous phases, where the horizontal speed almost vanishes, make it large (tens of rad/s):
  // a scenario loader may warn about it.
  double peak_heading_rate_radps() const { return peak_heading_rate_radps_; }
  const TrajectorySpec& spec() const { return spec_; }

 private:
  MotionState moving_at(double s) const;  // s = seconds since the start of the moving part
  MotionState parametric_at(double s) const;
  MotionState waypoints_at(double s) const;
  void init_parametric();
  void init_waypoints();

  TrajectorySpec spec_;
  TimeNs static_ns_ = 0;
  TimeNs moving_ns_ = 0;
  MotionState start_;  // the static pose (zero rates)

  // Parametric.
  double ramp_s_ = 0.0;
  bool heading_from_velocity_ = true;
  double peak_heading_rate_radps_ = 0.0;
  double fixed_heading_rad_ = 0.0;

  // Waypoints: knot times, increments, and the β_j knot derivatives (row j−1, column knot i).
  std::vector<double> knot_s_;
  Vec3 p0_ = Vec3::Zero();
  Mat3 R0_ = Mat3::Identity();
  std::vector<Vec3> dp_;           // p_j − p_{j−1}
  std::vector<Vec3> phi_axis_;     // unit axis of Φ_j (zero when Φ_j = 0)
  std::vector<double> phi_angle_;  // |Φ_j|
  Eigen::MatrixXd beta_v_, beta_a_;
};

}  // namespace sb::sim
