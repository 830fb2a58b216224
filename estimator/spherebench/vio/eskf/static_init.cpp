#include "spherebench/vio/eskf/static_init.h"

#include <cmath>
#include <cstdio>

#include "spherebench/core/common/error.h"

namespace sb::eskf {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

}  // namespace

StaticInitResult static_initialize(const std::vector<ImuSample>& imu, TimeNs t_start, const ImuNoise& noise,
                                   const StaticInitOptions& o, const std::string& source) {
  const TimeNs t_end = t_start + static_cast<TimeNs>(std::llround(o.window_s * 1e9));
  Vec3 sum_a = Vec3::Zero(), sum_w = Vec3::Zero(), sum_a2 = Vec3::Zero(), sum_w2 = Vec3::Zero();
  int n = 0;
  TimeNs last = t_start;
  for (const ImuSample& s : imu) {
    if (s.t_ns < t_start || s.t_ns > t_end) continue;
    sum_a += s.accel_mps2;
    sum_w += s.gyro_radps;
    sum_a2 += s.accel_mps2.cwiseProduct(s.accel_mps2);
    sum_w2 += s.gyro_radps.cwiseProduct(s.gyro_radps);
    last = s.t_ns;
    ++n;
  }
  if (n < 10 || last - t_start < (t_end - t_start) * 9 / 10) {
    throw InputError(source + ": static initialisation needs " + fmt(o.window_s) + " s of IMU data from t_ns " +
                     std::to_string(t_start) + "; found " + std::to_string(n) + " samples");
  }
  const Vec3 mean_a = sum_a / n, mean_w = sum_w / n;
  const double accel_std = std::sqrt(std::max(0.0, (sum_a2 / n - mean_a.cwiseProduct(mean_a)).sum()));
  const double gyro_std = std::sqrt(std::max(0.0, (sum_w2 / n - mean_w.cwiseProduct(mean_w)).sum()));
  const std::string need =
      " — the start is not static. SphereBench initialises only from rest; a moving start needs a dynamic "
      "initialiser (velocity, gravity and biases from pre-integrated IMU between the first triangulated "
      "frames), which is not implemented. Start the sequence at rest, or skip to a static part.";
  if (accel_std > o.max_accel_std_mps2) {
    throw InputError(source + ": accelerometer standard deviation over the first " + fmt(o.window_s) + " s is " +
                     fmt(accel_std) + " m/s^2 (limit " + fmt(o.max_accel_std_mps2) + ")" + need);
  }
  if (gyro_std > o.max_gyro_std_radps) {
    throw InputError(source + ": gyroscope standard deviation over the first " + fmt(o.window_s) + " s is " +
                     fmt(gyro_std) + " rad/s (limit " + fmt(o.max_gyro_std_radps) + ")" + need);
  }
  if (std::abs(mean_a.norm() - o.gravity_mps2) > 0.3) {
    throw InputError(source + ": mean specific force " + fmt(mean_a.norm()) + " m/s^2 over the first " +
                     fmt(o.window_s) + " s is not gravity (" + fmt(o.gravity_mps2) + ")" + need);
  }
  StaticInitResult out;
  out.samples = n;
  out.accel_std_mps2 = accel_std;
  out.gyro_std_radps = gyro_std;
  ImuState& x = out.state;
  x.t_ns = t_start;
  x.R_world_body = Eigen::Quaterniond::FromTwoVectors(mean_a.normalized(), Vec3::UnitZ()).toRotationMatrix();
  x.gyro_bias = mean_w;
  // Covariance. The unknown accelerometer bias b tilts the estimate: with û the estimated up
  // direction in the body, δθ = [û]× δb_a / g + (the mean's own noise), so δθ and δb_a are
  // correlated through C = [û]×/g. Yaw and position are the gauge (the world frame is defined by
  // this pose): ~0.
  const double rate = noise.rate_hz > 0.0 ? noise.rate_hz : static_cast<double>(n) / o.window_s;
  const double accel_mean_sd = noise.accel_white_mps2_per_rthz * std::sqrt(rate) / std::sqrt(n);
  const double gyro_mean_sd = noise.gyro_white_radps_per_rthz * std::sqrt(rate) / std::sqrt(n);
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
