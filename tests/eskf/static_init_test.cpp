// Static initialisation from the simulator's IMU: at rest it recovers gravity (roll/pitch) and the
// gyro bias within their noise, and its covariance covers the error; a moving start is refused
// with a message that says why and what a moving start would need.
#include <gtest/gtest.h>

#include <cstdio>

#include "spherebench/core/common/error.h"
#include "spherebench/vio/eskf/static_init.h"
#include "spherebench/core/geometry/so3.h"
#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

std::vector<ImuSample> imu_of(double static_s, double duration_s, std::uint64_t seed, ImuNoise* noise,
                              sim::ImuSynthesizer** keep = nullptr) {
  sim::TrajectorySpec spec = test::test_trajectory(duration_s);
  spec.static_start_s = static_s;
  static std::unique_ptr<sim::ImuSynthesizer> synth;
  *noise = load_kalibr_imu(rig_preset_imu(test::rigs_dir(), "seeker_omni4"));
  sim::ImuSynthOptions o;
  o.seed = seed;
  o.initial_gyro_bias_radps = Vec3(3e-3, -2e-3, 1e-3);
  o.initial_accel_bias_mps2 = Vec3(0.02, -0.01, 0.03);
  synth = std::make_unique<sim::ImuSynthesizer>(sim::Trajectory(spec), *noise, o);
  if (keep) *keep = synth.get();
  std::vector<ImuSample> out;
  for (const sim::ImuRecord& r : synth->generate_all()) out.push_back(r.measured);
  return out;
}

TEST(StaticInit, AtRestRecoversGravityAndTheGyroBias) {
  ImuNoise noise;
  sim::ImuSynthesizer* synth = nullptr;
  const std::vector<ImuSample> imu = imu_of(2.0, 4.0, 3, &noise, &synth);
  const StaticInitResult r = static_initialize(imu, 0, noise, StaticInitOptions{}, "test IMU");
  const GroundTruthState g = synth->ground_truth_at(0);
  const Mat3 R_true = g.q_world_body.normalized().toRotationMatrix();
  // Tilt: the angle between the estimated and the true world-up direction in the body.
  const Vec3 up_est = r.state.R_world_body.transpose() * Vec3::UnitZ(), up_true = R_true.transpose() * Vec3::UnitZ();
  const double tilt_err = std::acos(std::min(1.0, up_est.dot(up_true)));
  const Vec3 bg_err = r.state.gyro_bias - g.gyro_bias;
  std::printf("[ figures ] static init over 1 s (%d samples): tilt error %.2e rad (predicted sigma %.2e), gyro bias "
              "error %.2e rad/s (sigma %.2e)\n",
              r.samples, tilt_err, std::sqrt(r.P0(0, 0) + r.P0(1, 1) + r.P0(2, 2)), bg_err.norm(),
              std::sqrt(r.P0(12, 12)));
  // The true accelerometer bias (0.02–0.03 m/s²) tilts the estimate by ~b/g ≈ 4e-3 rad; P0 allows
  // 0.05 m/s² of bias, so the error must sit inside 3σ of its own covariance.
  EXPECT_LT(tilt_err, 3.0 * std::sqrt(r.P0(0, 0) + r.P0(1, 1) + r.P0(2, 2)));
  // The gyro bias is the mean of 201 samples: σ = σ_d/√201 ≈ 1.7e-4 rad/s per axis (its 1 s random
  // walk adds 2e-5). ‖e‖²/σ² is χ² with 3 dof, whose 99.9 % quantile is 16.3: ‖e‖ < 4.04σ.
  EXPECT_LT(bg_err.norm(), 4.04 * std::sqrt(r.P0(12, 12)));
  EXPECT_EQ(r.state.p_world, Vec3::Zero());
  EXPECT_EQ(r.state.v_world, Vec3::Zero());
}

// A multicopter on the ground with its motors running: at rest, but its IMU shakes. Vibration of
// 1.6 m/s² and 0.12 rad/s amplitude at 87 Hz (raw sd 1.7 m/s² and 0.13 rad/s, more than EuRoC V1_01's
// before take-off) is added to the resting samples: the raw spread is ten times the old raw
// limits, but the 0.1 s means barely move, so the start is static, and the estimate is as good as
// without vibration (a whole number of periods does not fit a block, so a little leaks through).
TEST(StaticInit, MotorVibrationAtRestIsStillAndItsEstimateHolds) {
  ImuNoise noise;
  sim::ImuSynthesizer* synth = nullptr;
  std::vector<ImuSample> imu = imu_of(2.0, 4.0, 3, &noise, &synth);
  for (ImuSample& s : imu) {
    const double phase = 2.0 * 3.14159265358979 * 87.0 * static_cast<double>(s.t_ns) * 1e-9;
    s.accel_mps2 += 1.6 * Vec3(std::sin(phase), std::cos(1.3 * phase), 0.5 * std::sin(0.7 * phase));
    s.gyro_radps += 0.12 * Vec3(std::cos(phase), 0.5 * std::sin(1.1 * phase), std::sin(0.9 * phase));
  }
  const StaticInitResult r = static_initialize(imu, 0, noise, StaticInitOptions{}, "vibrating IMU");
  std::printf("[ figures ] vibrating start: raw sd %.3f m/s^2 %.4f rad/s, 0.1 s means spread %.4f m/s^2 %.5f rad/s\n",
              r.accel_raw_std_mps2, r.gyro_raw_std_radps, r.accel_std_mps2, r.gyro_std_radps);
  EXPECT_GT(r.accel_raw_std_mps2, 1.0);  // the vibration is there …
  EXPECT_GT(r.gyro_raw_std_radps, 0.08);
  EXPECT_LT(r.accel_std_mps2, 0.2);      // … and averaged out of the test (its limits)
  EXPECT_LT(r.gyro_std_radps, 0.02);
  const GroundTruthState g = synth->ground_truth_at(0);
  const Mat3 R_true = g.q_world_body.normalized().toRotationMatrix();
  const Vec3 up_est = r.state.R_world_body.transpose() * Vec3::UnitZ(), up_true = R_true.transpose() * Vec3::UnitZ();
  const double tilt_err = std::acos(std::min(1.0, up_est.dot(up_true)));
  const Vec3 bg_err = r.state.gyro_bias - g.gyro_bias;
  // Inside 3σ of their own covariance, as at rest without vibration (the χ² argument there).
  EXPECT_LT(tilt_err, 3.0 * std::sqrt(r.P0(0, 0) + r.P0(1, 1) + r.P0(2, 2)));
  EXPECT_LT(bg_err.norm(), 4.04 * std::sqrt(r.P0(12, 12)));
}

TEST(StaticInit, MovingStartIsRefusedWithAnExplanation) {
  ImuNoise noise;
  const std::vector<ImuSample> imu = imu_of(0.0, 4.0, 3, &noise);
  try {
    static_initialize(imu, 0, noise, StaticInitOptions{}, "seq/mav0/imu0/data.csv");
    FAIL() << "a moving start must be refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("seq/mav0/imu0/data.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("not static"), std::string::npos) << m;
    EXPECT_NE(m.find("standard deviation of the 0.1 s means over the 1 s from t_ns "), std::string::npos) << m;
    std::printf("[ figures ] moving start: %s\n", m.c_str());
    EXPECT_NE(m.find("needs the dynamic initialisation (init dynamic"), std::string::npos) << m;
  }
}

TEST(StaticInit, TooLittleDataIsRefused) {
  ImuNoise noise;
  const std::vector<ImuSample> imu = imu_of(2.0, 4.0, 3, &noise);
  const std::vector<ImuSample> few(imu.begin(), imu.begin() + 50);  // 0.25 s
  EXPECT_THROW(static_initialize(few, 0, noise, StaticInitOptions{}, "imu"), InputError);
}

}  // namespace
}  // namespace sb::eskf
