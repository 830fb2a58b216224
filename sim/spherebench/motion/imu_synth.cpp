// IMU truth, Kalibr noise and the camera clock; the model is documented in imu_synth.h.
#include "spherebench/motion/imu_synth.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "spherebench/core/common/error.h"
#include "spherebench/motion/sim_random.h"

namespace sb::sim {
namespace {

std::string num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

void require_density(double value, const std::string& key) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError("imu." + key + " must be finite and >= 0 (got " + num(value) + ")");
  }
}

// floor(a / b) for b > 0.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if (a % b != 0 && a < 0) --q;
  return q;
}

}  // namespace

TimeNs period_ns_from_rate(double rate_hz, const std::string& field) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw InputError(field + " must be > 0 (got " + num(rate_hz) + ")");
  }
  const double period = 1e9 / rate_hz;
  const double rounded = std::round(period);
  if (rounded < 1.0 || rounded > 9.0e18 || std::abs(period - rounded) > 1e-6) {
    throw InputError(field + " must divide 1e9 exactly (timestamps are integer ns; got " +
                     num(rate_hz) + " Hz, period " + num(period) + " ns)");
  }
  return static_cast<TimeNs>(rounded);
}

MotionState attached_motion(const MotionState& traj, const Transform& T_traj_x) {
  const Mat3 R = traj.T_world_body.linear();
  const Mat3 R_tx = T_traj_x.linear();
  const Vec3 p = T_traj_x.translation();
  const Vec3& w = traj.omega_body;
  const Vec3& al = traj.alpha_body;
  MotionState m;
  m.t_ns = traj.t_ns;
  m.T_world_body = traj.T_world_body * T_traj_x;
  m.v_world = traj.v_world + R * w.cross(p);
  m.a_world = traj.a_world + R * (al.cross(p) + w.cross(w.cross(p)));
  m.omega_body = R_tx.transpose() * w;
  m.alpha_body = R_tx.transpose() * al;
  return m;
}

ImuSample imu_truth(const MotionState& traj, const Transform& T_traj_imu) {
  const MotionState imu = attached_motion(traj, T_traj_imu);
  ImuSample s;
  s.t_ns = traj.t_ns;
  s.gyro_radps = imu.omega_body;
  s.accel_mps2 = imu.T_world_body.linear().transpose() * (imu.a_world - gravity_world());
  return s;
}

ImuSynthesizer::ImuSynthesizer(const Trajectory& trajectory, const ImuNoise& noise,
                               ImuSynthOptions options)
    : trajectory_(trajectory), options_(std::move(options)) {
  period_ns_ = period_ns_from_rate(noise.rate_hz, "imu.update_rate");
  require_density(noise.gyro_white_radps_per_rthz, "gyroscope_noise_density");
  require_density(noise.gyro_walk_radps2_per_rthz, "gyroscope_random_walk");
  require_density(noise.accel_white_mps2_per_rthz, "accelerometer_noise_density");
  require_density(noise.accel_walk_mps3_per_rthz, "accelerometer_random_walk");
  const Mat3 R = options_.T_traj_imu.linear();
  if (!options_.T_traj_imu.matrix().allFinite() ||
      (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      R.determinant() < 0.0) {
    throw InputError("imu T_traj_imu must be a rigid transform (orthonormal rotation, det +1)");
  }
  if (!options_.initial_gyro_bias_radps.allFinite() ||
      !options_.initial_accel_bias_mps2.allFinite()) {
    throw InputError("imu initial biases must be finite");
  }
  const double rate = 1e9 / static_cast<double>(period_ns_);
  const double sqrt_rate = std::sqrt(rate);
  gyro_white_d_ = noise.gyro_white_radps_per_rthz * sqrt_rate;
  accel_white_d_ = noise.accel_white_mps2_per_rthz * sqrt_rate;
  gyro_walk_d_ = noise.gyro_walk_radps2_per_rthz / sqrt_rate;
  accel_walk_d_ = noise.accel_walk_mps3_per_rthz / sqrt_rate;
  num_samples_ = trajectory_.duration_ns() / period_ns_ + 1;

  Vec3 bg = options_.initial_gyro_bias_radps, ba = options_.initial_accel_bias_mps2;
  for (std::int64_t k = 0; k < num_samples_; ++k) {
    if (k % kCheckpointStride == 0) {
      gyro_checkpoints_.push_back(bg);
      accel_checkpoints_.push_back(ba);
    }
    step_bias(k, &bg, &ba);
  }
}

void ImuSynthesizer::step_bias(std::int64_t k, Vec3* bg, Vec3* ba) const {
  const auto index = static_cast<std::uint64_t>(k);
  for (int a = 0; a < 3; ++a) {
    const auto axis = static_cast<std::uint64_t>(3 + a);
    (*bg)[a] += gyro_walk_d_ * standard_normal(options_.seed, kStreamGyro, index, axis);
    (*ba)[a] += accel_walk_d_ * standard_normal(options_.seed, kStreamAccel, index, axis);
  }
}

void ImuSynthesizer::biases(std::int64_t k, Vec3* gyro_bias, Vec3* accel_bias) const {
  if (k < 0 || k >= num_samples_) {
    throw std::out_of_range("ImuSynthesizer: sample " + std::to_string(k) + " outside [0, " +
                            std::to_string(num_samples_) + ")");
  }
  const std::int64_t c = k / kCheckpointStride;
  Vec3 bg = gyro_checkpoints_[static_cast<std::size_t>(c)];
  Vec3 ba = accel_checkpoints_[static_cast<std::size_t>(c)];
  for (std::int64_t j = c * kCheckpointStride; j < k; ++j) step_bias(j, &bg, &ba);
  *gyro_bias = bg;
  *accel_bias = ba;
}

ImuSample ImuSynthesizer::truth_at(TimeNs t_ns) const {
  return imu_truth(trajectory_.at(t_ns), options_.T_traj_imu);
}

ImuRecord ImuSynthesizer::sample(std::int64_t k) const {
  if (k < 0 || k >= num_samples_) {
    throw std::out_of_range("ImuSynthesizer: sample " + std::to_string(k) + " outside [0, " +
                            std::to_string(num_samples_) + ")");
  }
  return generate(k * period_ns_, k * period_ns_).front();
}

std::vector<ImuRecord> ImuSynthesizer::generate(TimeNs t_begin_ns, TimeNs t_end_ns) const {
  std::vector<ImuRecord> out;
  const std::int64_t k0 = std::max<std::int64_t>(0, -floor_div(-t_begin_ns, period_ns_));
  const std::int64_t k1 = std::min(num_samples_ - 1, floor_div(t_end_ns, period_ns_));
  if (k1 < k0) return out;
  out.reserve(static_cast<std::size_t>(k1 - k0 + 1));
  Vec3 bg, ba;
  biases(k0, &bg, &ba);
  for (std::int64_t k = k0; k <= k1; ++k) {
    ImuRecord r;
    r.index = k;
    r.gyro_bias_radps = bg;
    r.accel_bias_mps2 = ba;
    r.truth = truth_at(k * period_ns_);
    r.measured = r.truth;
    const auto index = static_cast<std::uint64_t>(k);
    for (int a = 0; a < 3; ++a) {
      const auto axis = static_cast<std::uint64_t>(a);
      r.measured.gyro_radps[a] +=
          bg[a] + gyro_white_d_ * standard_normal(options_.seed, kStreamGyro, index, axis);
      r.measured.accel_mps2[a] +=
          ba[a] + accel_white_d_ * standard_normal(options_.seed, kStreamAccel, index, axis);
    }
    out.push_back(r);
    step_bias(k, &bg, &ba);
  }
  return out;
}

GroundTruthState ImuSynthesizer::ground_truth(const ImuRecord& record) const {
  const MotionState imu = attached_motion(trajectory_.at(record.truth.t_ns), options_.T_traj_imu);
  GroundTruthState g;
  g.t_ns = record.truth.t_ns;
  g.p_world = imu.T_world_body.translation();
  g.q_world_body = Eigen::Quaterniond(imu.T_world_body.linear()).normalized();
  g.v_world = imu.v_world;
  g.gyro_bias = record.gyro_bias_radps;
  g.accel_bias = record.accel_bias_mps2;
  return g;
}

GroundTruthState ImuSynthesizer::ground_truth_at(TimeNs t_ns) const {
  ImuRecord r;
  biases(std::min(num_samples_ - 1, floor_div(std::max<TimeNs>(t_ns, 0), period_ns_)),
         &r.gyro_bias_radps, &r.accel_bias_mps2);
  r.truth.t_ns = t_ns;  // trajectory_.at range-checks t
  return ground_truth(r);
}

std::vector<CameraFrameTime> camera_frame_times(TimeNs duration_ns, double rate_hz,
                                                double timeshift_cam_imu_s,
                                                const std::string& rate_field) {
  const TimeNs period = period_ns_from_rate(rate_hz, rate_field);
  if (!std::isfinite(timeshift_cam_imu_s) || std::abs(timeshift_cam_imu_s) > 1e6) {
    throw InputError("timeshift_cam_imu must be finite and below 1e6 s (got " +
                     num(timeshift_cam_imu_s) + ")");
  }
  const TimeNs shift_ns = static_cast<TimeNs>(std::llround(timeshift_cam_imu_s * 1e9));
  std::vector<CameraFrameTime> out;
  // t_scene = k·period + shift ∈ [0, duration], k ≥ 0.
  const std::int64_t k0 = std::max<std::int64_t>(0, -floor_div(shift_ns, period));
  const std::int64_t k1 = floor_div(duration_ns - shift_ns, period);
  for (std::int64_t k = k0; k <= k1; ++k) {
    out.push_back({k, k * period, k * period + shift_ns});
  }
  return out;
}

}  // namespace sb::sim
