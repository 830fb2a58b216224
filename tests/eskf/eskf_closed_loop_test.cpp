// The whole filter against simulation truth (measurements synthesised from the exact trajectory and
// landmarks, no rendering; tests/support/truth_vio.h), over 10 s on three rigs: with perfect data it
// holds a start that is off truth only where a VIO cannot see (yaw and translation) at the IMU floor,
// and from a start drawn from P0 it converges without its error ever outgrowing its covariance. Long
// filter runs, so in the statistical program (the Release tree); the filter's exactness and
// Jacobian checks are in eskf_filter_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "support/truth_vio.h"

namespace sb::eskf {
namespace {

struct MaxError {
  double pos_m = 0.0, theta_rad = 0.0;
};

MaxError max_error(const test::FilterRun& r) {
  MaxError m;
  for (std::size_t i = 0; i < r.t_ns.size(); ++i) {
    m.pos_m = std::max(m.pos_m, r.err_pos_m[i]);
    m.theta_rad = std::max(m.theta_rad, r.err_theta_rad[i]);
  }
  return m;
}

// 10 s of noise-free IMU and exact bearings. The filter still assumes the preset's IMU densities
// and 1 px bearings (EskfOptions defaults).
test::TruthVio perfect_data(const std::string& preset) {
  test::TruthVioConfig c;
  c.preset = preset;
  c.duration_s = 10.0;
  c.pixel_sigma_px = 0.0;
  c.imu_noise = false;
  return test::make_truth_vio(c);
}

// What a VIO cannot observe: a rotation of the whole scene about gravity (world z) and a
// translation. On a state: R ← R_z·R, p ← R_z·p + t, v ← R_z·v (biases are body-frame quantities).
struct Gauge {
  Mat3 R_z = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  ImuState operator()(ImuState x) const {
    x.R_world_body = R_z * x.R_world_body;
    x.p_world = R_z * x.p_world + t;
    x.v_world = R_z * x.v_world;
    return x;
  }
};

// The unobservable part of a start drawn from P0: the yaw with the variance P0 gives the world-z
// component of the body-frame δθ at x0, the translation from P0's position block.
Gauge gauge_drawn_from(const Mat15& P0, const ImuState& x0, std::uint64_t seed) {
  const Vec3 z_body = x0.R_world_body.transpose() * Vec3::UnitZ();
  const double yaw_sd = std::sqrt(z_body.dot(P0.block<3, 3>(kTheta, kTheta) * z_body));
  const Eigen::LLT<Mat3> llt(P0.block<3, 3>(kPos, kPos));
  const auto n = [&](std::uint64_t i) { return standard_normal(seed, 500, 0, i); };
  Gauge g;
  g.R_z = Eigen::AngleAxisd(yaw_sd * n(0), Vec3::UnitZ()).toRotationMatrix();
  g.t = llt.matrixL() * Vec3(n(1), n(2), n(3));
  return g;
}

void check_unobservable_offset_is_held_at_the_floor(const std::string& preset) {
  const test::TruthVio d = perfect_data(preset);
  const Mat15 P0 = test::default_P0();
  const Gauge g = gauge_drawn_from(P0, d.truth_at(0), 11);
  const auto moved_truth = [&](TimeNs t_ns) { return g(d.truth_at(t_ns)); };
  const ImuState x0 = moved_truth(0);
  const EskfOptions o;
  const test::FilterRun off = test::run_filter_from(d, o, P0, x0, /*vision=*/false, moved_truth);
  const test::FilterRun on = test::run_filter_from(d, o, P0, x0, /*vision=*/true, moved_truth);
  const MaxError e_off = max_error(off), e_on = max_error(on);
  const double yaw = std::atan2(g.R_z(1, 0), g.R_z(0, 0));
  std::printf("[ figures ] %s, 10 s, perfect IMU and bearings, start off truth by yaw %.2e rad and %.2e m: max "
              "error from the moved truth vision off %.2e m / %.2e rad (the IMU floor), vision on %.2e m / %.2e "
              "rad; %ld landmark updates\n",
              preset.c_str(), yaw, g.t.norm(), e_off.pos_m, e_off.theta_rad, e_on.pos_m, e_on.theta_rad,
              on.stats.landmarks_used);
  // The offset is P0-sized, far above the floor, so a filter that pulled it anywhere would show.
  ASSERT_GT(std::abs(yaw), 1e-3);
  ASSERT_GT(g.t.norm(), 1e-3);
  EXPECT_GT(on.stats.landmarks_used, 1000);  // every rig: > 1000 updates in 10 s
  // The floor is the IMU discretisation alone (RK4 at 200 Hz over 10 s: 1.3e-8 m, 3.8e-11 rad on
  // this motion): the moved start is propagated as exactly as truth is.
  EXPECT_LT(e_off.pos_m, 1e-6);
  EXPECT_LT(e_off.theta_rad, 1e-9);
  // Bearings of the moved scene are the true bearings: vision has no residual to act on, so it
  // holds the offset and keeps the estimate at the floor. Position: vision removes most of the IMU
  // drift (on/off 0.007–0.017 measured). Orientation: the update's own rounding (~1e-10 rad,
  // 1.3–5× the floor measured) is above the tiny IMU floor, hence 100×.
  EXPECT_LE(e_on.pos_m, e_off.pos_m);
  EXPECT_LE(e_on.theta_rad, 100.0 * e_off.theta_rad);
}

TEST(EskfClosedLoop, PerfectDataHoldsAnUnobservableOffsetAtTheImuFloorForEurocStereo) {
  EXPECT_NO_FATAL_FAILURE(check_unobservable_offset_is_held_at_the_floor("euroc_stereo"));
}
TEST(EskfClosedLoop, PerfectDataHoldsAnUnobservableOffsetAtTheImuFloorForSeekerOmni4) {
  EXPECT_NO_FATAL_FAILURE(check_unobservable_offset_is_held_at_the_floor("seeker_omni4"));
}
TEST(EskfClosedLoop, PerfectDataHoldsAnUnobservableOffsetAtTheImuFloorForHeteroMix) {
  EXPECT_NO_FATAL_FAILURE(check_unobservable_offset_is_held_at_the_floor("hetero_mix"));
}

// Roll and pitch error: the horizontal part of the world-frame attitude error R_est·δθ.
double tilt_rad(const test::FilterRun& r, const test::TruthVio& d, std::size_t k) {
  const Vec15 e = boxminus(d.truth_at(r.t_ns[k]), r.estimates[k]);
  return (r.estimates[k].R_world_body * e.segment<3>(kTheta)).head<2>().norm();
}

double max_nees_ratio_after_start(const test::FilterRun& r) {
  double m = 0.0;
  for (std::size_t k = 1; k < r.t_ns.size(); ++k) m = std::max(m, r.nees_full[k] / r.nees_full[0]);
  return m;
}

void check_convergence_from_a_start_drawn_from_P0(const std::string& preset) {
  const test::TruthVio d = perfect_data(preset);
  const EskfOptions o;
  const std::uint64_t init_seed = 1;
  const test::FilterRun off = test::run_filter(d, o, test::default_P0(), init_seed, /*vision=*/false);
  const test::FilterRun on = test::run_filter(d, o, test::default_P0(), init_seed, /*vision=*/true);
  const std::size_t last = on.t_ns.size() - 1;
  const double tilt0 = tilt_rad(on, d, 0), tilt_on = tilt_rad(on, d, last), tilt_off = tilt_rad(off, d, last);
  const double ratio_on = max_nees_ratio_after_start(on), ratio_off = max_nees_ratio_after_start(off);
  std::printf("[ figures ] %s, 10 s, perfect IMU and bearings, start drawn from P0 (15-dof NEES %.2f): largest "
              "NEES / initial NEES after the start vision on %.4f, off %.4f; at 10 s %.3f on, %.3f off; roll/pitch "
              "error %.2e rad -> %.2e on, %.2e off; position error %.2e m -> %.2e on (P0's offset, "
              "unobservable)\n",
              preset.c_str(), on.nees_full[0], ratio_on, ratio_off, on.nees_full[last] / on.nees_full[0],
              off.nees_full[last] / off.nees_full[0], tilt0, tilt_on, tilt_off, on.err_pos_m[0], on.err_pos_m[last]);
  // With noise-free data the error is the initial one carried through the filter, e_k = A_k e_0,
  // and the filter's own covariance is P_k = A_k P0 A_kᵀ plus the (positive) noise it added, so
  // e_kᵀ P_k⁻¹ e_k ≤ e_0ᵀ P0⁻¹ e_0 for any gain: the error never outgrows its covariance. That
  // holds exactly for a linear filter; linearising about a state 1e-2 off truth adds terms of
  // relative size ~1e-2 (measured: at most 0.9999 on every rig, seeds 1–5).
  EXPECT_LE(ratio_on, 1.01);
  EXPECT_LE(ratio_off, 1.01);
  // Roll and pitch are observable through gravity once vision fixes the motion: 123–488× smaller
  // after 10 s at this seed (22–488× over seeds 1–5). Without vision they stay (1.0×). The rate is
  // the filter's own (its covariance shrinks roughly as 1/t at 1 px), so 10 s does not reach the
  // floor: 60 s reach ~2e-5 rad.
  EXPECT_LE(tilt_on, tilt0 / 10.0);
  EXPECT_GE(tilt_off, tilt0 / 2.0);
}

TEST(EskfClosedLoop, PerfectDataFromAStartDrawnFromP0ConvergesInsideItsCovarianceForEurocStereo) {
  EXPECT_NO_FATAL_FAILURE(check_convergence_from_a_start_drawn_from_P0("euroc_stereo"));
}
TEST(EskfClosedLoop, PerfectDataFromAStartDrawnFromP0ConvergesInsideItsCovarianceForSeekerOmni4) {
  EXPECT_NO_FATAL_FAILURE(check_convergence_from_a_start_drawn_from_P0("seeker_omni4"));
}
TEST(EskfClosedLoop, PerfectDataFromAStartDrawnFromP0ConvergesInsideItsCovarianceForHeteroMix) {
  EXPECT_NO_FATAL_FAILURE(check_convergence_from_a_start_drawn_from_P0("hetero_mix"));
}

}  // namespace
}  // namespace sb::eskf
