#include "spherebench/vio/eskf/static_init.h"

#include <cmath>
#include <algorithm>
#include <cstdio>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb::eskf {
namespace {

std::string fmt(double v) { return format_significant(v, 3); }

}  // namespace

StaticInitResult static_initialize(const std::vector<ImuSample>& imu, TimeNs t_start, const ImuNoise& noise,
                                   const StaticInitOptions& o, const std::string& source) {
  const TimeNs t_end = t_start + static_cast<TimeNs>(std::llround(o.window_s * 1e9));
  if (!(o.block_s > 0.0 && o.block_s * 4.0 <= o.window_s)) {
    throw InputError(source + ": static initialisation block_s " + fmt(o.block_s) +
                     " must be positive and at most a quarter of window_s " + fmt(o.window_s));
  }
  const auto block_ns = static_cast<TimeNs>(std::llround(o.block_s * 1e9));
  const int num_blocks = static_cast<int>((t_end - t_start) / block_ns);
  // Per block: sums of the samples; over all samples: sums and squares (the raw spread).
  std::vector<Vec3> block_a(static_cast<std::size_t>(num_blocks), Vec3::Zero());
  std::vector<Vec3> block_w(static_cast<std::size_t>(num_blocks), Vec3::Zero());
  std::vector<int> block_n(static_cast<std::size_t>(num_blocks), 0);
  Vec3 sum_a = Vec3::Zero(), sum_w = Vec3::Zero(), sum_a2 = Vec3::Zero(), sum_w2 = Vec3::Zero();
  int n = 0;
  TimeNs last = t_start;
  for (const ImuSample& s : imu) {
    if (s.t_ns < t_start || s.t_ns > t_end) continue;
    sum_a += s.accel_mps2;
    sum_w += s.gyro_radps;
    sum_a2 += s.accel_mps2.cwiseProduct(s.accel_mps2);
    sum_w2 += s.gyro_radps.cwiseProduct(s.gyro_radps);
    const auto b = static_cast<std::size_t>(std::min<TimeNs>((s.t_ns - t_start) / block_ns, num_blocks - 1));
    block_a[b] += s.accel_mps2;
    block_w[b] += s.gyro_radps;
    ++block_n[b];
    last = s.t_ns;
    ++n;
  }
  const bool every_block = std::all_of(block_n.begin(), block_n.end(), [](int c) { return c > 0; });
  if (n < 10 || last - t_start < (t_end - t_start) * 9 / 10 || !every_block) {
    throw InputError(source + ": static initialisation needs " + fmt(o.window_s) + " s of IMU data from t_ns " +
                     std::to_string(t_start) + "; found " + std::to_string(n) + " samples" +
                     (every_block ? "" : " with a gap of more than " + fmt(o.block_s) + " s"));
  }
  const Vec3 mean_a = sum_a / n, mean_w = sum_w / n;
  const double accel_raw_std = std::sqrt(std::max(0.0, (sum_a2 / n - mean_a.cwiseProduct(mean_a)).sum()));
  const double gyro_raw_std = std::sqrt(std::max(0.0, (sum_w2 / n - mean_w.cwiseProduct(mean_w)).sum()));
  // The spread of the block means about their own mean (total over the three axes).
  Vec3 mb_a = Vec3::Zero(), mb_w = Vec3::Zero();
  for (int b = 0; b < num_blocks; ++b) {
    mb_a += block_a[static_cast<std::size_t>(b)] / block_n[static_cast<std::size_t>(b)];
    mb_w += block_w[static_cast<std::size_t>(b)] / block_n[static_cast<std::size_t>(b)];
  }
  mb_a /= num_blocks;
  mb_w /= num_blocks;
  double var_a = 0.0, var_w = 0.0;
  for (int b = 0; b < num_blocks; ++b) {
    var_a += (block_a[static_cast<std::size_t>(b)] / block_n[static_cast<std::size_t>(b)] - mb_a).squaredNorm();
    var_w += (block_w[static_cast<std::size_t>(b)] / block_n[static_cast<std::size_t>(b)] - mb_w).squaredNorm();
  }
  const double accel_std = std::sqrt(var_a / num_blocks), gyro_std = std::sqrt(var_w / num_blocks);
  const std::string need =
      " — the start is not static. A start in motion needs the dynamic initialisation (init dynamic, or "
      "auto, which falls back on it), or start the sequence at rest.";
  const std::string what = " standard deviation of the " + fmt(o.block_s) + " s means over the " + fmt(o.window_s) +
                           " s from t_ns " + std::to_string(t_start) + " is ";
  if (accel_std > o.max_accel_std_mps2) {
    throw InputError(source + ": accelerometer" + what + fmt(accel_std) + " m/s^2 (limit " +
                     fmt(o.max_accel_std_mps2) + ")" + need);
  }
  if (gyro_std > o.max_gyro_std_radps) {
    throw InputError(source + ": gyroscope" + what + fmt(gyro_std) + " rad/s (limit " + fmt(o.max_gyro_std_radps) +
                     ")" + need);
  }
  if (std::abs(mean_a.norm() - o.gravity_mps2) > 0.3) {
    throw InputError(source + ": mean specific force " + fmt(mean_a.norm()) + " m/s^2 over the " + fmt(o.window_s) +
                     " s from t_ns " + std::to_string(t_start) + " is not gravity (" + fmt(o.gravity_mps2) + ")" + need);
  }
  StaticInitResult out;
  out.samples = n;
  out.accel_std_mps2 = accel_std;
  out.gyro_std_radps = gyro_std;
  out.accel_raw_std_mps2 = accel_raw_std;
  out.gyro_raw_std_radps = gyro_raw_std;
  ImuState& x = out.state;
  x.t_ns = t_start;
  x.R_world_body = Eigen::Quaterniond::FromTwoVectors(mean_a.normalized(), Vec3::UnitZ()).toRotationMatrix();
  x.gyro_bias = mean_w;
  // Covariance. The unknown accelerometer bias b tilts the estimate: with û the estimated up
  // direction in the body, δθ = [û]× δb_a / g + (the mean's own noise), so δθ and δb_a are
  // correlated through C = [û]×/g. Yaw and position are the gauge (the world frame is defined by
  // this pose): ~0.
  const double rate = noise.rate_hz > 0.0 ? noise.rate_hz : static_cast<double>(n) / o.window_s;
  // The mean's noise per axis: white noise over n samples, or — with vibration, whose samples are
  // correlated — the block means' per-axis spread over √blocks, whichever is larger.
  const double blocks_sd_a = accel_std / std::sqrt(3.0 * num_blocks), blocks_sd_w = gyro_std / std::sqrt(3.0 * num_blocks);
  const double accel_mean_sd =
      std::max(noise.accel_white_mps2_per_rthz * std::sqrt(rate) / std::sqrt(n), blocks_sd_a);
  const double gyro_mean_sd = std::max(noise.gyro_white_radps_per_rthz * std::sqrt(rate) / std::sqrt(n), blocks_sd_w);
  const Vec3 up_body = x.R_world_body.transpose() * Vec3::UnitZ();
  Mat3 C;
  C << 0.0, -up_body.z(), up_body.y(), up_body.z(), 0.0, -up_body.x(), -up_body.y(), up_body.x(), 0.0;
  C /= o.gravity_mps2;
  const Mat3 P_ba = o.accel_bias_prior_mps2 * o.accel_bias_prior_mps2 * Mat3::Identity();
  const double noise_tilt = accel_mean_sd / o.gravity_mps2;
  Mat15& P = out.P0;
  P.block<3, 3>(kTheta, kTheta) = C * P_ba * C.transpose() +
                                  noise_tilt * noise_tilt * (Mat3::Identity() - up_body * up_body.transpose()) +
                                  1e-8 * up_body * up_body.transpose();
  P.block<3, 3>(kTheta, kBa) = C * P_ba;
  P.block<3, 3>(kBa, kTheta) = P_ba * C.transpose();
  P.block<3, 3>(kPos, kPos) = 1e-8 * Mat3::Identity();
  P.block<3, 3>(kVel, kVel) = 1e-4 * Mat3::Identity();
  P.block<3, 3>(kBa, kBa) = P_ba;
  P.block<3, 3>(kBg, kBg) = std::max(gyro_mean_sd * gyro_mean_sd, 1e-10) * Mat3::Identity();
  return out;
}

}  // namespace sb::eskf
