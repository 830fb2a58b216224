// The dynamic initialisation against simulation truth: a start in motion (the default test motion,
// no static start), the simulator's exact bearings and IMU; the alignment must recover the initial
// velocity and the gravity direction (tilt), and its covariance must cover its error with noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "spherebench/core/common/error.h"
#include "spherebench/vio/eskf/dynamic_init.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

struct Errors {
  double v_mps = 0.0, tilt_rad = 0.0;
  DynamicInitResult r;
};

Errors run(double pixel_sigma_px, bool imu_noise, double window_s = 1.0) {
  test::TruthVioConfig c;
  c.duration_s = 2.0;
  c.pixel_sigma_px = pixel_sigma_px;
  c.imu_noise = imu_noise;
  const test::TruthVio d = test::make_truth_vio(c);
  std::vector<DynamicInitFrame> frames;
  for (const test::TruthVioFrame& f : d.frames) frames.push_back({f.t_ns, f.observations});
  DynamicInitOptions o;
  o.window_s = window_s;
  Errors e;
  e.r = dynamic_initialize(d.imu, frames, d.rig, d.imu_noise, o, "test");
  const ImuState g = d.truth_at(frames.front().t_ns);
  // Tilt: the angle between the estimated and the true world-up direction in the body.
  const Vec3 up_est = e.r.state.R_world_body.transpose() * Vec3::UnitZ();
  const Vec3 up_true = g.R_world_body.transpose() * Vec3::UnitZ();
  e.tilt_rad = std::acos(std::min(1.0, up_est.dot(up_true)));
  // Velocity in the body frame (the world's yaw is the gauge).
  e.v_mps = (e.r.state.R_world_body.transpose() * e.r.state.v_world - g.R_world_body.transpose() * g.v_world).norm();
  std::printf("[ figures ] dynamic init (pixel sigma %.1f, IMU noise %d): %d frames, %d landmarks, velocity error "
              "%.2e m/s (true speed %.2f), tilt error %.2e rad, gravity %.4f m/s^2 before scaling, residual %.2e deg\n",
              pixel_sigma_px, imu_noise, e.r.frames, e.r.landmarks, e.v_mps, g.v_world.norm(), e.tilt_rad,
              e.r.gravity_norm_unconstrained_mps2, e.r.residual_rms_deg);
  return e;
}

TEST(DynamicInit, ExactDataRecoverTheVelocityAndTheTilt) {
  const Errors e = run(0.0, false);
  // Exact bearings and IMU: what is left is the RK4 integration (1e-9) and the simulator's
  // biases the alignment does not estimate (2e-3 rad/s gyro, 0.03 m/s² accel over 1 s: ~1e-3).
  EXPECT_LT(e.v_mps, 0.01);
  EXPECT_LT(e.tilt_rad, 0.005);
  EXPECT_NEAR(e.r.gravity_norm_unconstrained_mps2, 9.81, 0.05);
}

TEST(DynamicInit, WithNoiseTheErrorIsInsideItsCovariance) {
  const Errors e = run(1.0, true);
  const double sd_v = std::sqrt(e.r.P0(kVel, kVel) + e.r.P0(kVel + 1, kVel + 1) + e.r.P0(kVel + 2, kVel + 2));
  const double sd_tilt = std::sqrt(e.r.P0(kTheta, kTheta) + e.r.P0(kTheta + 1, kTheta + 1) + e.r.P0(kTheta + 2, kTheta + 2));
  // 3σ of the total over the axes: a χ² with ≤ 3 dof is below 9σ² 97 % of the time or more.
  EXPECT_LT(e.v_mps, 3.0 * sd_v);
  EXPECT_LT(e.tilt_rad, 3.0 * sd_tilt);
  // Measured 0.0097 m/s and 0.0036 rad (the accelerometer bias, 0.03 m/s² / g, which the alignment
  // does not estimate). The linear solution alone, before Gauss–Newton, was 0.32 m/s off: the noise
  // in the ray directions biases it towards zero; 0.03 m/s catches that with a 3× margin.
  EXPECT_LT(e.v_mps, 0.03);
  EXPECT_NEAR(e.r.gravity_norm_unconstrained_mps2, 9.81, 0.05);
}

TEST(DynamicInit, TooShortAWindowIsRefusedWithTheCount) {
  test::TruthVioConfig c;
  c.duration_s = 1.0;
  const test::TruthVio d = test::make_truth_vio(c);
  std::vector<DynamicInitFrame> frames;
  for (const test::TruthVioFrame& f : d.frames) frames.push_back({f.t_ns, f.observations});
  frames.resize(5);
  try {
    dynamic_initialize(d.imu, frames, d.rig, d.imu_noise, DynamicInitOptions{}, "seq/imu0");
    FAIL() << "5 frames must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seq/imu0: dynamic initialisation: 5 frames in the first 1 s, at least 8"),
              std::string::npos)
        << e.what();
  }
}

// A gyroscope fault inside the window (1 rad/s on z for its first 0.2 s, the images untouched):
// the IMU's rotations no longer fit the bearings, and the alignment is refused on its residual
// rather than handed to the filter (measured 4.6° on rendered images with 0.15 s of such a fault;
// healthy windows 0.08°, the limit 1°).
TEST(DynamicInit, AWindowWhoseGyroscopeDisagreesWithTheImagesIsRefusedOnItsResidual) {
  test::TruthVioConfig c;
  c.duration_s = 2.0;
  c.pixel_sigma_px = 1.0;
  c.imu_noise = true;
  test::TruthVio d = test::make_truth_vio(c);
  std::vector<DynamicInitFrame> frames;
  for (const test::TruthVioFrame& f : d.frames) frames.push_back({f.t_ns, f.observations});
  const TimeNs t0 = frames.front().t_ns;
  // The unfaulted window passes the same test.
  EXPECT_LT(dynamic_initialize(d.imu, frames, d.rig, d.imu_noise, DynamicInitOptions{}, "seq/imu0").residual_rms_deg,
            DynamicInitOptions{}.max_residual_deg);
  for (ImuSample& s : d.imu) {
    if (s.t_ns >= t0 && s.t_ns < t0 + 200'000'000) s.gyro_radps.z() += 1.0;
  }
  try {
    dynamic_initialize(d.imu, frames, d.rig, d.imu_noise, DynamicInitOptions{}, "seq/imu0");
    FAIL() << "a window with a gyroscope fault must be refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("seq/imu0: dynamic initialisation: the alignment's RMS residual is "), std::string::npos) << m;
    EXPECT_NE(m.find("deg, above 1 deg: the IMU and the images disagree"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace sb::eskf
