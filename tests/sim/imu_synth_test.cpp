// IMU synthesis: noise-free truth integrates back to the trajectory, the accelerometer sees +g at
// rest, the Kalibr noise has the specified statistics, the counter-based streams are
// deterministic and independent, the lever arm adds its terms, and the camera clock.
#include "spherebench/motion/imu_synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "spherebench/core/common/error.h"
#include "spherebench/motion/sim_random.h"
#include "spherebench/motion/trajectory.h"

namespace sb::sim {
namespace {

constexpr double kPi = std::numbers::pi;

ImuNoise euroc_noise(double rate_hz = 200.0) {
  ImuNoise n;  // EuRoC ADIS16448 (simulator.md §1)
  n.gyro_white_radps_per_rthz = 1.6968e-4;
  n.gyro_walk_radps2_per_rthz = 1.9393e-5;
  n.accel_white_mps2_per_rthz = 2.0e-3;
  n.accel_walk_mps3_per_rthz = 3.0e-3;
  n.rate_hz = rate_hz;
  return n;
}

TrajectorySpec figure8_spec() {
  TrajectorySpec s;
  s.kind = TrajectorySpec::Kind::kFigure8;
  s.duration_s = 12.0;
  s.static_start_s = 1.0;
  s.amplitude_m = Vec3(2.5, 1.5, 0.3);
  s.frequency_hz = Vec3(0.1, 0.0, 0.2);
  return s;  // default wobble
}

TrajectorySpec lissajous_spec() {
  TrajectorySpec s;
  s.kind = TrajectorySpec::Kind::kLissajous;
  s.duration_s = 12.0;
  s.amplitude_m = Vec3(2.0, 1.5, 0.3);
  s.frequency_hz = Vec3(0.1, 0.15, 0.2);
  s.phase_rad = Vec3(0.0, 0.0, 0.0);  // min horizontal speed 0.55 m/s, peak yaw rate 2.7 rad/s
  return s;
}

TrajectorySpec waypoint_spec() {
  TrajectorySpec s;
  s.kind = TrajectorySpec::Kind::kWaypoints;
  s.duration_s = 12.0;
  s.static_start_s = 1.0;
  s.waypoints = {
      {0.0, Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.0, 0.0)},
      {1.5, Vec3(1.0, 0.3, 1.1), Vec3(0.1, -0.05, 0.8)},
      {3.5, Vec3(2.0, 1.5, 1.3), Vec3(-0.1, 0.1, 2.0)},
      {5.0, Vec3(1.2, 2.5, 1.2), Vec3(0.05, 0.2, 3.0)},
      {7.5, Vec3(-0.5, 2.0, 0.9), Vec3(0.2, 0.0, -2.9)},
      {9.0, Vec3(-1.0, 0.8, 1.0), Vec3(0.0, -0.1, -2.0)},
      {12.0, Vec3(0.0, 0.0, 1.2), Vec3(-0.1, 0.05, -1.0)},
  };
  return s;
}

// A trajectory that stays at rest for its whole length (a static segment longer than any test).
TrajectorySpec resting_spec(double seconds, const Vec3& rpy) {
  TrajectorySpec s;
  s.kind = TrajectorySpec::Kind::kWaypoints;
  s.static_start_s = seconds;
  s.duration_s = 1.0;
  s.waypoints = {{0.0, Vec3(0.0, 0.0, 1.0), rpy}, {1.0, Vec3(0.0, 0.0, 1.0), rpy}};
  return s;
}

Transform offset_imu() {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(0.4, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.12, -0.07, 0.05);
  return T;
}

// ---- RK4 integration of the noise-free IMU ------------------------------------------------

struct NavState {
  Eigen::Vector4d q;  // (w, x, y, z), IMU to world
  Vec3 v, p;
};

NavState derivative(const NavState& x, const ImuSample& s) {
  const Eigen::Quaterniond qn(x.q[0], x.q[1], x.q[2], x.q[3]);
  const Vec3 qv(x.q[1], x.q[2], x.q[3]);
  const Vec3& w = s.gyro_radps;
  NavState d;
  d.q << -0.5 * qv.dot(w), 0.5 * (x.q[0] * w + qv.cross(w));  // q̇ = ½ q ⊗ (0, ω)
  d.v = qn.normalized().toRotationMatrix() * s.accel_mps2 + gravity_world();
  d.p = x.v;
  return d;
}

NavState axpy(const NavState& x, double h, const NavState& d) {
  return {x.q + h * d.q, x.v + h * d.v, x.p + h * d.p};
}

struct Rk4Case {
  std::string name;
  std::function<TrajectorySpec()> spec;
  Transform T_traj_imu;
};

std::string rk4_case_name(const testing::TestParamInfo<Rk4Case>& info) { return info.param.name; }

class ImuIntegration : public testing::TestWithParam<Rk4Case> {};

TEST_P(ImuIntegration, Rk4OfTheNoiseFreeImuReproducesTheTruthOver10s) {
  const ImuSynthesizer imu(Trajectory(GetParam().spec()), euroc_noise(200.0),
                           {.T_traj_imu = GetParam().T_traj_imu});
  const TimeNs dt = imu.period_ns(), T = 10'000'000'000;
  const double h = static_cast<double>(dt) * 1e-9;
  GroundTruthState g = imu.ground_truth_at(0);
  NavState x{Eigen::Vector4d(g.q_world_body.w(), g.q_world_body.x(), g.q_world_body.y(),
                             g.q_world_body.z()),
             g.v_world, g.p_world};
  double worst_p = 0.0, worst_r = 0.0;
  for (TimeNs t = 0; t < T; t += dt) {
    // RK4 stages at t, t + Δ/2 (the truth function evaluated there directly, not interpolated)
    // and t + Δ.
    const ImuSample s0 = imu.truth_at(t), s1 = imu.truth_at(t + dt / 2), s2 = imu.truth_at(t + dt);
    const NavState k1 = derivative(x, s0);
    const NavState k2 = derivative(axpy(x, 0.5 * h, k1), s1);
    const NavState k3 = derivative(axpy(x, 0.5 * h, k2), s1);
    const NavState k4 = derivative(axpy(x, h, k3), s2);
    x.q += h / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
    x.q.normalize();
    x.v += h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    x.p += h / 6.0 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
    g = imu.ground_truth_at(t + dt);
    const Eigen::Quaterniond q(x.q[0], x.q[1], x.q[2], x.q[3]);
    worst_p = std::max(worst_p, (x.p - g.p_world).norm());
    worst_r = std::max(worst_r, q.angularDistance(g.q_world_body));
  }
  std::printf("  RK4 200 Hz over 10 s: max position error %.3e m, max attitude error %.3e rad\n",
              worst_p, worst_r);
  // RK4's global error O(Δ⁴) at Δ = 5 ms: measured 8.4e-10 m and 7.7e-11 rad; 5e-8 m and 5e-9 rad
  // leave ~60x.
  EXPECT_LT(worst_p, 5e-8);
  EXPECT_LT(worst_r, 5e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Trajectories, ImuIntegration,
    testing::Values(Rk4Case{"Figure8WithStaticStart", figure8_spec, Transform::Identity()},
                    Rk4Case{"WaypointSpline", waypoint_spec, Transform::Identity()},
                    Rk4Case{"LissajousWithOffsetImu", lissajous_spec, offset_imu()}),
    rk4_case_name);

// ---- At rest ------------------------------------------------------------------------------

TEST(ImuAtRest, LevelBodyReadsPlusGUpAndNoRotation) {
  TrajectorySpec spec = figure8_spec();  // its static segment: level (zero wobble at τ = 0)
  const ImuSynthesizer imu(Trajectory(spec), euroc_noise());
  for (TimeNs t = 0; t < imu.trajectory().static_duration_ns(); t += imu.period_ns()) {
    const ImuSample s = imu.truth_at(t);
    // Exact up to the rounding of a yaw-only rotation applied to (0, 0, 9.81).
    EXPECT_LT((s.accel_mps2 - Vec3(0.0, 0.0, 9.81)).norm(), 1e-14) << t;
    EXPECT_EQ(s.gyro_radps, Vec3::Zero());
  }
}

TEST(ImuAtRest, TiltedBodyReadsRTransposeOfPlusG) {
  const ImuSynthesizer imu(Trajectory(resting_spec(2.0, Vec3(0.3, -0.5, 2.0))), euroc_noise());
  for (TimeNs t = 0; t <= imu.trajectory().duration_ns(); t += 100'000'000) {
    const Mat3 R = imu.trajectory().at(t).T_world_body.linear();
    const ImuSample s = imu.truth_at(t);
    EXPECT_LT((s.accel_mps2 - R.transpose() * Vec3(0.0, 0.0, 9.81)).norm(), 1e-14) << t;
    EXPECT_NEAR(s.accel_mps2.norm(), 9.81, 1e-14);
    // Zero in the static segment; after it, Log(R_0ᵀR_1) of two equal waypoints is ~1e-16 rad.
    EXPECT_LT(s.gyro_radps.norm(), 1e-14);
  }
}

// ---- Noise statistics ---------------------------------------------------------------------

constexpr int kNoiseSamples = 100'000;

// 1e5 samples at 200 Hz on a motionless trajectory (500 s).
ImuSynthesizer noise_synth(std::uint64_t seed = 7) {
  return ImuSynthesizer(Trajectory(resting_spec(499.0, Vec3(0.1, 0.2, 0.3))), euroc_noise(200.0),
                        {.seed = seed});
}

struct Stats {
  double mean, std;
};
Stats stats(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s2 = 0.0;
  for (double v : x) s2 += (v - m) * (v - m);
  return {m, std::sqrt(s2 / static_cast<double>(x.size() - 1))};
}

TEST(ImuNoise, WhiteNoiseStdIsSigmaTimesSqrtRateAndZeroMean) {
  const ImuSynthesizer imu = noise_synth();
  const std::vector<ImuRecord> r = imu.generate_all();
  ASSERT_GE(r.size(), static_cast<std::size_t>(kNoiseSamples));
  const double sg = 1.6968e-4 * std::sqrt(200.0), sa = 2.0e-3 * std::sqrt(200.0);
  EXPECT_DOUBLE_EQ(imu.gyro_white_sigma(), sg);
  EXPECT_DOUBLE_EQ(imu.accel_white_sigma(), sa);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> g, a;
    for (int k = 0; k < kNoiseSamples; ++k) {
      g.push_back(r[k].measured.gyro_radps[axis] - r[k].truth.gyro_radps[axis] -
                  r[k].gyro_bias_radps[axis]);
      a.push_back(r[k].measured.accel_mps2[axis] - r[k].truth.accel_mps2[axis] -
                  r[k].accel_bias_mps2[axis]);
    }
    const Stats gs = stats(g), as = stats(a);
    std::printf("  axis %d: gyro white std / (σ√rate) = %.4f, accel = %.4f\n", axis, gs.std / sg,
                as.std / sa);
    // The sample std of 1e5 normals has relative spread 1/√(2n) = 0.22 %: 3 % (~14 spreads) is far
    // outside chance yet catches a mis-scaled density; the mean's std is σ/√n, bounded at 4σ/√n.
    EXPECT_NEAR(gs.std / sg, 1.0, 0.03);
    EXPECT_NEAR(as.std / sa, 1.0, 0.03);
    EXPECT_LT(std::abs(gs.mean), 4.0 * sg / std::sqrt(kNoiseSamples));
    EXPECT_LT(std::abs(as.mean), 4.0 * sa / std::sqrt(kNoiseSamples));
  }
}

TEST(ImuNoise, BiasIncrementStdIsSigmaBOverSqrtRateAndZeroMean) {
  const ImuSynthesizer imu = noise_synth();
  const std::vector<ImuRecord> r = imu.generate_all();
  ASSERT_GT(r.size(), static_cast<std::size_t>(kNoiseSamples));
  const double sg = 1.9393e-5 / std::sqrt(200.0), sa = 3.0e-3 / std::sqrt(200.0);
  EXPECT_DOUBLE_EQ(imu.gyro_walk_sigma(), sg);
  EXPECT_DOUBLE_EQ(imu.accel_walk_sigma(), sa);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> g, a;
    for (int k = 0; k < kNoiseSamples; ++k) {
      g.push_back(r[k + 1].gyro_bias_radps[axis] - r[k].gyro_bias_radps[axis]);
      a.push_back(r[k + 1].accel_bias_mps2[axis] - r[k].accel_bias_mps2[axis]);
    }
    const Stats gs = stats(g), as = stats(a);
    std::printf("  axis %d: gyro bias step std / (σ_b/√rate) = %.4f, accel = %.4f\n", axis,
                gs.std / sg, as.std / sa);
    // As for the white noise: relative spread 0.22 %, bound 3 %; mean within 4σ/√n.
    EXPECT_NEAR(gs.std / sg, 1.0, 0.03);
    EXPECT_NEAR(as.std / sa, 1.0, 0.03);
    EXPECT_LT(std::abs(gs.mean), 4.0 * sg / std::sqrt(kNoiseSamples));
    EXPECT_LT(std::abs(as.mean), 4.0 * sa / std::sqrt(kNoiseSamples));
  }
}

TEST(ImuNoise, FirstSampleCarriesTheInitialBias) {
  const Vec3 bg(1e-3, -2e-3, 3e-3), ba(0.05, -0.02, 0.1);
  const ImuSynthesizer imu(
      Trajectory(resting_spec(5.0, Vec3::Zero())), euroc_noise(),
      {.seed = 3, .initial_gyro_bias_radps = bg, .initial_accel_bias_mps2 = ba});
  const ImuRecord r0 = imu.sample(0);
  EXPECT_EQ(r0.gyro_bias_radps, bg);  // b_0 is the option, unchanged
  EXPECT_EQ(r0.accel_bias_mps2, ba);
  const ImuRecord r1 = imu.sample(1);  // b_1 = b_0 + σ_bd·w_0 with w_0 from axis 3–5 of sample 0
  for (int a = 0; a < 3; ++a) {
    const auto axis = static_cast<std::uint64_t>(3 + a);
    EXPECT_EQ(r1.gyro_bias_radps[a],
              bg[a] + imu.gyro_walk_sigma() * standard_normal(3, kStreamGyro, 0, axis));
    EXPECT_EQ(r1.accel_bias_mps2[a],
              ba[a] + imu.accel_walk_sigma() * standard_normal(3, kStreamAccel, 0, axis));
  }
}

TEST(StandardNormal, HasZeroMeanUnitVarianceAndNoLagOneCorrelation) {
  const int n = kNoiseSamples;
  std::vector<double> x;
  for (int k = 0; k < n; ++k)
    x.push_back(standard_normal(11, kStreamGyro, static_cast<std::uint64_t>(k), 0));
  const Stats s = stats(x);
  double c = 0.0;
  for (int k = 0; k + 1 < n; ++k) c += (x[k] - s.mean) * (x[k + 1] - s.mean);
  c /= (n - 1) * s.std * s.std;
  std::printf("  N(0,1): mean %.4f, std %.4f, lag-1 correlation %.4f\n", s.mean, s.std, c);
  // Spreads over 1e5 draws: mean 1/√n, std 1/√(2n), correlation 1/√n; bounds at ≥ 4 of them.
  EXPECT_LT(std::abs(s.mean), 4.0 / std::sqrt(n));
  EXPECT_NEAR(s.std, 1.0, 0.01);
  EXPECT_LT(std::abs(c), 4.0 / std::sqrt(n));
}

// ---- Determinism and independence ---------------------------------------------------------

bool same_records(const ImuRecord& a, const ImuRecord& b) {
  return a.index == b.index && a.truth.t_ns == b.truth.t_ns &&
         a.measured.gyro_radps == b.measured.gyro_radps &&
         a.measured.accel_mps2 == b.measured.accel_mps2 && a.gyro_bias_radps == b.gyro_bias_radps &&
         a.accel_bias_mps2 == b.accel_bias_mps2 && a.truth.gyro_radps == b.truth.gyro_radps &&
         a.truth.accel_mps2 == b.truth.accel_mps2;
}

TEST(ImuDeterminism, SameSeedGivesBitIdenticalSamples) {
  const Trajectory tr(figure8_spec());
  const std::vector<ImuRecord> a = ImuSynthesizer(tr, euroc_noise(), {.seed = 42}).generate_all();
  const std::vector<ImuRecord> b = ImuSynthesizer(tr, euroc_noise(), {.seed = 42}).generate_all();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_TRUE(same_records(a[k], b[k])) << k;
}

TEST(ImuDeterminism, DifferentSeedChangesTheNoiseButNotTheTruth) {
  const Trajectory tr(figure8_spec());
  const std::vector<ImuRecord> a = ImuSynthesizer(tr, euroc_noise(), {.seed = 42}).generate_all();
  const std::vector<ImuRecord> b = ImuSynthesizer(tr, euroc_noise(), {.seed = 43}).generate_all();
  ASSERT_EQ(a.size(), b.size());
  int equal = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].truth.accel_mps2, b[k].truth.accel_mps2);
    equal += a[k].measured.gyro_radps == b[k].measured.gyro_radps;
  }
  EXPECT_EQ(equal, 0);
}

TEST(ImuDeterminism, AnySampleRangeEqualsTheSameSamplesOfTheWholeRun) {
  const ImuSynthesizer imu(Trajectory(figure8_spec()), euroc_noise(), {.seed = 5});
  const std::vector<ImuRecord> all = imu.generate_all();
  // A range starting mid-run (past a bias checkpoint, off the sample grid) and a single sample.
  const TimeNs begin = 1500 * imu.period_ns() - 1, end = 2100 * imu.period_ns() + 3;
  const std::vector<ImuRecord> part = imu.generate(begin, end);
  ASSERT_EQ(part.size(), 601u);
  for (const ImuRecord& r : part)
    ASSERT_TRUE(same_records(r, all[static_cast<std::size_t>(r.index)])) << r.index;
  EXPECT_TRUE(same_records(imu.sample(1777), all[1777]));
}

TEST(CounterRng, SampleKOfStreamSIsAPureFunctionOfItsKey) {
  // SplitMix64's first two outputs from state 0 (Vigna's reference splitmix64.c) pin the mixer.
  EXPECT_EQ(splitmix64_mix(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64_mix(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
  const double direct = standard_normal(9, kStreamAccel, 123456, 2);
  // Draw many other values, from other streams and indices, then the same key again.
  double sink = 0.0;
  for (std::uint64_t k = 0; k < 1000; ++k) sink += standard_normal(9, camera_stream(k % 7), k, 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(standard_normal(9, kStreamAccel, 123456, 2), direct);
  EXPECT_EQ(NormalStream(9, kStreamAccel)(123456, 2), direct);
  // Neighbouring keys differ.
  EXPECT_NE(standard_normal(9, kStreamGyro, 123456, 2), direct);
  EXPECT_NE(standard_normal(9, camera_stream(0), 123456, 2), direct);
  EXPECT_NE(standard_normal(10, kStreamAccel, 123456, 2), direct);
  EXPECT_NE(standard_normal(9, kStreamAccel, 123457, 2), direct);
  EXPECT_NE(standard_normal(9, kStreamAccel, 123456, 1), direct);
}

TEST(CounterRng, UniformsLieStrictlyInsideZeroOne) {
  EXPECT_EQ(uniform_open01(0), 0x1p-53);  // the extremes, exactly
  EXPECT_EQ(uniform_open01(~0ULL), 1.0 - 0x1p-53);
  EXPECT_TRUE(std::isfinite(standard_normal(0, 0, 0, 0)));
}

// ---- Rates --------------------------------------------------------------------------------

void expect_input_error(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "expected InputError naming " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ImuRate, ARateThatDoesNotDivide1e9IsRejectedNamingTheField) {
  const Trajectory tr(figure8_spec());
  expect_input_error([&] { static_cast<void>(ImuSynthesizer(tr, euroc_noise(300.0))); },
                     "imu.update_rate must divide 1e9");
  expect_input_error([&] { static_cast<void>(ImuSynthesizer(tr, euroc_noise(0.0))); },
                     "imu.update_rate must be > 0");
  EXPECT_EQ(ImuSynthesizer(tr, euroc_noise(400.0)).period_ns(), 2'500'000);
  EXPECT_EQ(ImuSynthesizer(tr, euroc_noise(200.0)).period_ns(), 5'000'000);
}

TEST(ImuRate, NegativeNoiseDensityIsRejectedNamingTheKalibrKey) {
  ImuNoise n = euroc_noise();
  n.gyro_walk_radps2_per_rthz = -1.0;
  EXPECT_NO_FATAL_FAILURE(expect_input_error([&] { static_cast<void>(ImuSynthesizer(Trajectory(figure8_spec()), n)); },
                     "imu.gyroscope_random_walk"));
}

TEST(ImuRate, SamplesLieOnTheIntegerNsGridUpToTheEnd) {
  const ImuSynthesizer imu(Trajectory(figure8_spec()), euroc_noise(200.0));
  const std::vector<ImuRecord> r = imu.generate_all();
  ASSERT_EQ(static_cast<std::int64_t>(r.size()), imu.num_samples());
  EXPECT_EQ(r.size(), 13u * 200u + 1u);  // 13 s at 200 Hz, both ends included
  for (std::size_t k = 0; k < r.size(); ++k)
    EXPECT_EQ(r[k].truth.t_ns, static_cast<TimeNs>(k) * 5'000'000);
}

// ---- Lever arm ----------------------------------------------------------------------------

TEST(ImuLeverArm, OffsetImuOnASpinningTrajectoryReadsTheCentripetalTerm) {
  TrajectorySpec spec;
  spec.kind = TrajectorySpec::Kind::kCircle;
  spec.duration_s = 10.0;
  spec.amplitude_m = Vec3(1.0, 1.0, 0.0);
  spec.frequency_hz = Vec3(0.5, 0.0, 0.0);  // yaw rate ω = π rad/s, constant
  spec.attitude_amplitude_rad.setZero();
  const Trajectory tr(spec);
  Transform T = Transform::Identity();
  const Vec3 p(0.2, -0.1, 0.05);
  T.translation() = p;
  const double w = kPi;
  for (TimeNs t = 0; t <= tr.duration_ns(); t += 500'000'000) {
    const MotionState m = tr.at(t);
    const ImuSample centre = imu_truth(m), offset = imu_truth(m, T);
    // ω × (ω × p) with ω = (0, 0, π): −π²·(p_x, p_y, 0); α = 0. Rounding of O(10) m/s²: 1e-12.
    EXPECT_LT((offset.accel_mps2 - centre.accel_mps2 - (-w * w) * Vec3(p.x(), p.y(), 0.0)).norm(),
              1e-12);
    EXPECT_LT((offset.gyro_radps - centre.gyro_radps).norm(), 1e-15);
    // The centre reads the centripetal acceleration toward the circle's centre (+y, left) plus g.
    EXPECT_LT((centre.accel_mps2 - Vec3(0.0, w * w, 9.81)).norm(), 1e-12);
  }
}

TEST(ImuLeverArm, MatchesTheDifferentiatedPoseOfTheOffsetImu) {
  TrajectorySpec spec = lissajous_spec();
  const Trajectory tr(spec);
  const Transform T = offset_imu();
  const TimeNs h = 100'000;  // 1e-4 s central differences
  const double hs = 1e-4;
  double worst_f = 0.0, worst_w = 0.0;
  for (TimeNs t = h; t + h <= tr.duration_ns(); t += 97'000'000) {
    const Transform Tm = tr.at(t - h).T_world_body * T, T0 = tr.at(t).T_world_body * T,
                    Tp = tr.at(t + h).T_world_body * T;
    const Vec3 a_num = (Tp.translation() - 2.0 * T0.translation() + Tm.translation()) / (hs * hs);
    const Vec3 f_num = T0.linear().transpose() * (a_num - gravity_world());
    const Mat3 W = T0.linear().transpose() * (Tp.linear() - Tm.linear()) / (2 * hs);
    const Vec3 w_num = 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
    const ImuSample s = imu_truth(tr.at(t), T);
    worst_f = std::max(worst_f, (s.accel_mps2 - f_num).norm() / s.accel_mps2.norm());
    worst_w =
        std::max(worst_w, (s.gyro_radps - w_num).norm() / std::max(s.gyro_radps.norm(), 1e-2));
  }
  std::printf("  lever arm vs differentiated IMU pose: f %.2e, omega %.2e (relative)\n", worst_f,
              worst_w);
  // Second differences at h = 1e-4 s: truncation h²/12·|p''''| ~ 1e-9 and rounding
  // 4ε·|p|/h² ~ 2e-7 m/s² against |f| ≈ 10 m/s²: measured ≤ 4.5e-8; 1e-6 relative leaves ~20x.
  EXPECT_LT(worst_f, 1e-6);
  EXPECT_LT(worst_w, 1e-6);
}

// ---- Ground truth and the camera clock ----------------------------------------------------

TEST(ImuGroundTruth, IsTheImuPoseWithTheSampleBiases) {
  const Transform T = offset_imu();
  const ImuSynthesizer imu(Trajectory(lissajous_spec()), euroc_noise(),
                           {.T_traj_imu = T, .seed = 1});
  const ImuRecord r = imu.sample(1234);
  const GroundTruthState g = imu.ground_truth(r);
  const MotionState m = imu.trajectory().at(r.truth.t_ns);
  const Transform T_world_imu = m.T_world_body * T;
  EXPECT_EQ(g.t_ns, r.truth.t_ns);
  EXPECT_LT((g.p_world - T_world_imu.translation()).norm(), 1e-15);
  EXPECT_LT(g.q_world_body.angularDistance(Eigen::Quaterniond(T_world_imu.linear())), 1e-15);
  EXPECT_LT(
      (g.v_world - (m.v_world + m.T_world_body.linear() * m.omega_body.cross(T.translation())))
          .norm(),
      1e-15);
  EXPECT_EQ(g.gyro_bias, r.gyro_bias_radps);
  EXPECT_EQ(g.accel_bias, r.accel_bias_mps2);
  // Between samples the bias of the latest sample is held.
  const GroundTruthState mid = imu.ground_truth_at(r.truth.t_ns + imu.period_ns() / 2);
  EXPECT_EQ(mid.gyro_bias, r.gyro_bias_radps);
  EXPECT_EQ(mid.accel_bias, r.accel_bias_mps2);
}

TEST(CameraClock, FramesShowTheSceneAtTcamPlusTheRoundedShift) {
  const TimeNs duration = 2'000'000'000;
  // Positive shift 3.2 ms + 0.4 ns: rounds to 3 200 000 ns.
  const std::vector<CameraFrameTime> f = camera_frame_times(duration, 20.0, 3.2000004e-3);
  ASSERT_FALSE(f.empty());
  EXPECT_EQ(f.front().t_cam_ns, 0);
  EXPECT_EQ(f.front().t_scene_ns, 3'200'000);
  EXPECT_EQ(f.size(), 40u);  // 1.95 s + 3.2 ms ≤ 2 s, 2.0 s + 3.2 ms is not
  for (const CameraFrameTime& c : f) {
    EXPECT_EQ(c.t_cam_ns, c.index * 50'000'000);
    EXPECT_EQ(c.t_scene_ns - c.t_cam_ns, 3'200'000);
    EXPECT_GE(c.t_scene_ns, 0);
    EXPECT_LE(c.t_scene_ns, duration);
  }
  // Negative shift: the first frames would show t < 0 and are skipped.
  const std::vector<CameraFrameTime> g = camera_frame_times(duration, 20.0, -0.12);
  ASSERT_FALSE(g.empty());
  EXPECT_EQ(g.front().index, 3);
  EXPECT_EQ(g.front().t_scene_ns, 150'000'000 - 120'000'000);
  EXPECT_EQ(g.back().t_cam_ns, 2'100'000'000);  // shows 1.98 s
}

TEST(CameraClock, ARateThatDoesNotDivide1e9IsRejectedNamingTheField) {
  expect_input_error([] { camera_frame_times(1'000'000'000, 30.0, 0.0, "cameras[1].rate_hz"); },
                     "cameras[1].rate_hz must divide 1e9");
  EXPECT_EQ(camera_frame_times(1'000'000'000, 25.0, 0.0).size(), 26u);
}

}  // namespace
}  // namespace sb::sim
