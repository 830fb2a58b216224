// Dynamic initialisation for a start in motion: a linear visual-inertial alignment over the first
// window_s of frames (after Martinelli's closed form and VINS-Mono's alignment, with the rig's
// known extrinsics). The IMU is integrated from the first frame with zero biases and zero gravity,
// giving each frame k its rotation R_k (body k → body 0) and the gravity-free increments α_k
// (position) and Δt_k; the body position in the first body frame is then
//   p_k = v₀ Δt_k + ½ g Δt_k² + α_k
// with the unknown initial velocity v₀ and gravity g (both in body 0). A feature seen from frame
// k by camera c along the bearing b lies on the ray c_k + λ d, d = R_k R_bc b, c_k = p_k + R_k t_bc,
// so d × (X − c_k) = 0: linear in the landmark X and in (v₀, g); each ray is weighted by 1 / its
// range (from a first unweighted solve, twice), so the residual is angular like the noise. The
// landmarks are eliminated by
// their 3×3 normal blocks (a Schur complement), the 6×6 system is solved, g is scaled to the
// configured magnitude and v₀ solved again with it. The attitude is then the rotation taking g to
// world −z (yaw 0: the gauge), the position 0, the biases 0.
//
// Landmarks need observations from at least min_observations frames and a parallax (the smallest
// to largest eigenvalue of Σ(I − d dᵀ), ~ sin² of the ray spread) of at least 1e-3;
// InputError when fewer than min_landmarks remain, when the window has fewer than min_frames
// frames, when |g| comes out more than 10 % off (too little motion to see it: the figures are
// in the message), or when the RMS angular residual exceeds max_residual_deg (the IMU and the
// images disagree: a sensor fault, moving objects, a wrong calibration). Not estimated: the gyro bias (its drift over the window is left in R_k;
// about b·window_s, e.g. 0.06° at 1e-3 rad/s) and the accelerometer bias (in P0 as a prior).
// P0: velocity and tilt from the solution's covariance (residual variance × the reduced normal
// matrix's inverse) with floors, yaw and position the gauge, biases the priors.
#pragma once

#include <string>
#include <vector>

#include "spherebench/core/common/measurements.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/eskf/imu_state.h"

namespace sb::eskf {

struct DynamicInitOptions {
  double window_s = 1.0;
  int min_frames = 8;
  int min_landmarks = 15;
  int min_observations = 3;             // frames seeing a landmark
  double accel_bias_prior_mps2 = 0.05;  // σ of the unknown biases
  double gyro_bias_prior_radps = 0.01;
  double max_residual_deg = 1.0;        // RMS angular residual: healthy windows 0.08°, a gyro fault's 4.6°
  double gravity_mps2 = 9.81;

  friend bool operator==(const DynamicInitOptions&, const DynamicInitOptions&) = default;
};

struct DynamicInitFrame {
  TimeNs t_ns = 0;
  std::vector<PixelObservation> observations;
};

struct DynamicInitResult {
  ImuState state;  // at frames.front().t_ns
  Mat15 P0 = Mat15::Zero();
  int frames = 0, landmarks = 0, observations = 0;
  double gravity_norm_unconstrained_mps2 = 0.0;  // |g| before scaling: a check of the solution
  double residual_rms_deg = 0.0;                 // angular, per observation (after the range weighting)
};

// `frames`: the window's frames in time order (only those within window_s of the first are used);
// `imu` covers them. `source` names the data in errors.
DynamicInitResult dynamic_initialize(const std::vector<ImuSample>& imu, const std::vector<DynamicInitFrame>& frames,
                                     const Rig& rig, const ImuNoise& noise, const DynamicInitOptions& options,
                                     const std::string& source);

}  // namespace sb::eskf
