// IMU propagation of the filter's nominal state and covariance.
//
// ImuBuffer holds the samples in time order. Duplicate timestamps and non-finite readings are
// skipped (and counted: a corrupt row of a long log becomes a short gap); a timestamp before the
// last one is an InputError. The reading at any
// time is the cubic Lagrange interpolation through the four nearest samples (two on each side;
// lower order at the ends of the buffer), so RK4 stages between samples see a 4th-order accurate
// input and the whole integration is 4th order: halving the IMU period cuts the error ~16×.
//
// ImuPropagator integrates [R, p, v] with classical RK4 between consecutive sample times (and the
// target time, e.g. an image time, inside an interval): Ṙ = R[ω − b_g]×, ṗ = v,
// v̇ = R(a − b_a) + g; biases are constant. Intervals longer than max_step_s (gaps) are split into
// equal sub-steps. The error-state transition (imu_state.h convention, right δθ) uses
//   δθ̇ = −[ω̂]×δθ − δb_g − n_g,  δṗ = δv,  δv̇ = −R[â]×δθ − R δb_a − R n_a,  δḃ_a = n_ba, δḃ_g = n_bg
// with Φ from Φ̇ = F(t)Φ integrated by RK4 over each step (F at its start, midpoint and end), and the
// Kalibr continuous densities Qc = diag(σ_g², σ_a², σ_ba², σ_bg²) by the trapezoidal rule:
// Q_d = ½(Φ G₀ Qc G₀ᵀ Φᵀ + G₁ Qc G₁ᵀ)Δ.
// Gaps: where two consecutive samples are more than max_gap_s apart, the readings in between are
// only the interpolation, not measurements. Such a gap is an event (its start, end and length are
// recorded once, when propagation reaches its end), and over it the white-noise densities are
// raised by gap_gyro_noise / gap_accel_noise (added in quadrature), so the covariance grows with
// the unobserved motion: δv by about σ_gap·√Δ and δp by σ_gap·√(Δ³/3) over a gap of Δ seconds.
#pragma once

#include <vector>

#include "spherebench/vio/eskf/imu_state.h"
#include "spherebench/core/common/measurements.h"
#include "spherebench/core/rig/rig.h"

namespace sb::eskf {

// One interval between consecutive IMU samples longer than PropagatorOptions::max_gap_s.
struct ImuGap {
  TimeNs t_begin_ns = 0;  // the last sample before it
  TimeNs t_end_ns = 0;    // the first sample after it
  double length_s() const { return static_cast<double>(t_end_ns - t_begin_ns) * 1e-9; }
};

struct PropagationStats {
  long steps = 0;               // RK4 steps taken
  long duplicates_skipped = 0;  // IMU samples dropped for a repeated timestamp
  long non_finite_skipped = 0;  // IMU samples dropped for a NaN or infinite reading
  long gaps_substepped = 0;     // sample intervals longer than max_step_s, split into sub-steps
  std::vector<ImuGap> gaps;     // intervals longer than max_gap_s (covariance inflated over them)
};

class ImuBuffer {
 public:
  // Appends a sample; false (and a count) when its timestamp repeats the last one or a reading is
  // not finite. Throws InputError for an earlier timestamp (`source` names the stream).
  bool add(const ImuSample& sample, const std::string& source = "IMU");
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  TimeNs first_ns() const { return samples_.front().t_ns; }
  TimeNs last_ns() const { return samples_.back().t_ns; }
  const std::vector<ImuSample>& samples() const { return samples_; }
  long duplicates_skipped() const { return duplicates_; }
  long non_finite_skipped() const { return non_finite_; }

  // The interpolated reading at t (first_ns ≤ t ≤ last_ns).
  void reading_at(TimeNs t_ns, Vec3* gyro_radps, Vec3* accel_mps2) const;
  // Sample times strictly inside (t_begin, t_end), in order.
  void times_between(TimeNs t_begin_ns, TimeNs t_end_ns, std::vector<TimeNs>* out) const;
  // The times of the last sample at or before t_begin and the first at or after t_end
  // (first_ns ≤ t_begin ≤ t_end ≤ last_ns): the sample interval around [t_begin, t_end].
  void bracket(TimeNs t_begin_ns, TimeNs t_end_ns, TimeNs* before_ns, TimeNs* after_ns) const;
  // Drops samples no longer needed to interpolate at or after t (keeps two before it).
  void discard_before(TimeNs t_ns);

 private:
  std::vector<ImuSample> samples_;
  long duplicates_ = 0;
  long non_finite_ = 0;
};

struct PropagatorOptions {
  Vec3 gravity_world = Vec3(0.0, 0.0, -9.81);
  double max_step_s = 0.02;  // longer sample intervals are sub-stepped
  double max_gap_s = 0.05;   // longer sample intervals are gap events (10 samples at 200 Hz)
  // Extra white-noise densities over a gap: the motion the interpolated readings miss (about
  // 1 rad/s and 1 m/s² of unmodelled change over 0.1 s, i.e. σ·√0.1 s).
  double gap_gyro_noise_radps_per_rthz = 0.3;
  double gap_accel_noise_mps2_per_rthz = 0.3;
};

class ImuPropagator {
 public:
  ImuPropagator(const ImuNoise& noise, const PropagatorOptions& options);

  // x at x.t_ns → t_end_ns (x.t_ns ≤ t_end_ns ≤ imu.last_ns()); Φ and Q_d of the whole interval
  // (optional), and counts added to *stats (optional).
  ImuState propagate(const ImuState& x, const ImuBuffer& imu, TimeNs t_end_ns, Mat15* Phi = nullptr,
                     Mat15* Qd = nullptr, PropagationStats* stats = nullptr) const;

  const PropagatorOptions& options() const { return options_; }

 private:
  ImuState rk4_step(const ImuState& x, const ImuBuffer& imu, TimeNs t_end_ns) const;
  Eigen::Matrix<double, 12, 12> Qc_;      // the IMU's own densities
  Eigen::Matrix<double, 12, 12> Qc_gap_;  // with the gap densities added
  PropagatorOptions options_;
};

}  // namespace sb::eskf
