// Association and alignment (estimator/eval/alignment.h): known applied SE3, Sim3 and yaw +
// translation transforms are recovered, posyaw leaves roll and pitch errors in place, and the
// association gate keeps exactly the poses within max_dt.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "spherebench/eval/alignment.h"
#include "spherebench/eval/metrics.h"
#include "eval_test_util.h"
#include "rig/rig_test_util.h"

namespace sb::eval {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Noise-free data: the 3×3 SVD of a well-spread trajectory (singular values 0.1–4 m²) recovers R,
// t and s to ~1e-15 relative; 1e-9 leaves six orders of magnitude for the conditioning.
constexpr double kExact = 1e-9;

std::vector<PosePair> identity_pairs(std::size_t n) {
  std::vector<PosePair> pairs;
  for (std::size_t i = 0; i < n; ++i) pairs.push_back({i, i});
  return pairs;
}

// The estimate lives in its own frame; the truth is the estimate mapped by (R0, t0, s0).
struct Case {
  std::vector<StampedPose> est, gt;
};
Case make_case(const Mat3& R0, const Vec3& t0, double s0) {
  Case c;
  c.est = test::lissajous_trajectory();
  c.gt = test::transformed(c.est, R0, t0, s0);
  return c;
}

void expect_recovers(const Case& c, AlignMode mode, const Mat3& R0, const Vec3& t0, double s0) {
  const Alignment a = align_trajectory(c.est, c.gt, identity_pairs(c.est.size()), mode);
  EXPECT_EQ(a.mode, mode);
  EXPECT_LT(test::max_abs_diff(a.R, R0), kExact);
  EXPECT_LT((a.t - t0).norm(), kExact);
  EXPECT_NEAR(a.scale, s0, kExact);
  const AteResult ate = compute_ate(a.apply(c.est), c.gt);
  EXPECT_LT(ate.translation_m.max, kExact);
  EXPECT_LT(ate.rotation_deg.max, kExact);
}

TEST(Alignment, Se3RecoversAppliedRotationAndTranslation) {
  const Mat3 R0 = test::rot_z(0.7) * test::rot_y(-0.3) * test::rot_x(0.2);
  const Vec3 t0(4.0, -2.0, 1.5);
  EXPECT_NO_FATAL_FAILURE(expect_recovers(make_case(R0, t0, 1.0), AlignMode::se3, R0, t0, 1.0));
}

TEST(Alignment, Sim3RecoversAppliedRotationTranslationAndScale) {
  const Mat3 R0 = test::rot_x(-1.2) * test::rot_z(2.5);
  const Vec3 t0(-3.0, 0.5, 7.0);
  EXPECT_NO_FATAL_FAILURE(expect_recovers(make_case(R0, t0, 2.5), AlignMode::sim3, R0, t0, 2.5));
}

TEST(Alignment, PosYawRecoversAppliedYawAndTranslation) {
  const Mat3 R0 = test::rot_z(-2.1);
  const Vec3 t0(1.0, 2.0, -0.5);
  EXPECT_NO_FATAL_FAILURE(expect_recovers(make_case(R0, t0, 1.0), AlignMode::posyaw, R0, t0, 1.0));
}

TEST(Alignment, NoisyEstimateAlignsCloseToTheAppliedTransform) {
  const Mat3 R0 = test::rot_z(0.4) * test::rot_y(0.1);
  const Vec3 t0(2.0, 1.0, 0.3);
  constexpr double kSigma = 0.01;  // 1 cm per axis
  for (AlignMode mode : {AlignMode::se3, AlignMode::sim3, AlignMode::posyaw}) {
    const Mat3 R = mode == AlignMode::posyaw ? test::rot_z(0.4) : R0;
    const double s = mode == AlignMode::sim3 ? 1.3 : 1.0;
    Case c = make_case(R, t0, s);
    test::SplitMix64 rng(42);
    for (StampedPose& p : c.est) p.T_world_body.translation() += kSigma * rng.gaussian3();
    const Alignment a = align_trajectory(c.est, c.gt, identity_pairs(c.est.size()), mode);
    // 401 points spread ~2 m: rotation and relative scale errors ≈ σ/(2 m·√401) ≈ 2.5e-4; 2e-3 is
    // 8× that. Translation: σ/√401 ≈ 0.5 mm plus the rotation error times the ~3 m lever: 1 cm.
    EXPECT_LT(so3_log(a.R.transpose() * R).norm(), 2e-3) << to_string(mode);
    EXPECT_LT((a.t - t0).norm(), 1e-2) << to_string(mode);
    EXPECT_NEAR(a.scale, s, 2e-3 * s) << to_string(mode);
    // What is left is the noise: RMSE ≈ √3·σ (the fit removes ≤ 7 of 1203 dimensions). The RMSE's
    // relative spread is ≈ 1/√(2·1203) ≈ 2 %; ±10 % is 5σ.
    const AteResult ate = compute_ate(a.apply(c.est), c.gt);
    EXPECT_NEAR(ate.translation_m.rmse, std::sqrt(3.0) * kSigma * s, 0.1 * std::sqrt(3.0) * kSigma * s)
        << to_string(mode);
  }
}

TEST(Alignment, PosYawDoesNotAbsorbRollOrPitch) {
  // The truth frame differs by a yaw and a 5° roll: se3 removes both, posyaw only the yaw.
  const Mat3 R0 = test::rot_z(0.6) * test::rot_x(5.0 * kDeg);
  const Vec3 t0(0.5, -1.0, 0.2);
  const Case c = make_case(R0, t0, 1.0);
  const auto pairs = identity_pairs(c.est.size());
  const AteResult se3 = compute_ate(align_trajectory(c.est, c.gt, pairs, AlignMode::se3).apply(c.est), c.gt);
  EXPECT_LT(se3.rotation_deg.max, kExact);
  const Alignment a = align_trajectory(c.est, c.gt, pairs, AlignMode::posyaw);
  // A posyaw result is a pure rotation about z.
  EXPECT_NEAR(a.R(2, 2), 1.0, 1e-15);
  EXPECT_EQ(a.R(0, 2), 0.0);
  EXPECT_EQ(a.R(1, 2), 0.0);
  const AteResult posyaw = compute_ate(a.apply(c.est), c.gt);
  // The angle of Rz(ψ)·Rx(φ) is ≥ |φ| for every ψ (cos(θ/2) = cos(ψ/2)·cos(φ/2)), so each pose
  // keeps at least the 5° tilt whatever yaw the fit picks; 1e-9° is rounding.
  EXPECT_GE(*std::min_element(posyaw.rotation_error_deg.begin(), posyaw.rotation_error_deg.end()), 5.0 - 1e-9);
  // The tilted 6 × 4 m path leaves centimetres to decimetres of position error.
  EXPECT_GT(posyaw.translation_m.rmse, 0.05);
}

TEST(Alignment, NoneIsTheIdentityAndModesParse) {
  const Case c = make_case(test::rot_z(1.0), Vec3(1, 2, 3), 1.0);
  const Alignment a = align_trajectory(c.est, c.gt, identity_pairs(c.est.size()), AlignMode::none);
  EXPECT_EQ(a.R, Mat3::Identity());
  EXPECT_EQ(a.t, Vec3::Zero());
  EXPECT_EQ(a.scale, 1.0);
  for (AlignMode m : {AlignMode::se3, AlignMode::sim3, AlignMode::posyaw, AlignMode::none}) {
    EXPECT_EQ(parse_align_mode(to_string(m)), m);
  }
  EXPECT_TRUE(test::throws_input_error_containing([] { parse_align_mode("SE3"); },
                                                  {"unknown alignment 'SE3'", "se3, sim3, posyaw or none"}));
}

TEST(Alignment, TooFewPosesIsAnInputError) {
  const std::vector<Vec3> two = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_TRUE(test::throws_input_error_containing([&] { align_positions(two, two, AlignMode::se3); },
                                                  {"se3 alignment needs at least 3 associated poses, got 2"}));
  EXPECT_NO_THROW(align_positions(two, two, AlignMode::posyaw));
  const std::vector<Vec3> same(4, Vec3(1, 1, 1));
  EXPECT_TRUE(test::throws_input_error_containing([&] { align_positions(same, same, AlignMode::sim3); },
                                                  {"sim3 alignment needs estimate positions that are not all equal"}));
}

// ---- association ----

std::vector<StampedPose> at_times(const std::vector<TimeNs>& t_ns) {
  std::vector<StampedPose> out(t_ns.size());
  for (std::size_t i = 0; i < t_ns.size(); ++i) out[i].t_ns = t_ns[i];
  return out;
}

TEST(Association, JitteredTimestampsFindTheirTruthPose) {
  // Truth at 100 Hz; every third truth instant is estimated, with up to ±4 ms of jitter — less
  // than half the 10 ms spacing, so the nearest truth pose is always the original one.
  std::vector<TimeNs> gt_t, est_t;
  for (int k = 0; k < 300; ++k) gt_t.push_back(5000000000LL + k * 10000000LL);
  test::SplitMix64 rng(7);
  std::vector<std::size_t> expected;
  for (std::size_t k = 0; k < gt_t.size(); k += 3) {
    const auto jitter = static_cast<TimeNs>(std::llround((2.0 * rng.uniform() - 1.0) * 4e6));
    est_t.push_back(gt_t[k] + jitter);
    expected.push_back(k);
  }
  const auto pairs = associate(at_times(est_t), at_times(gt_t));
  ASSERT_EQ(pairs.size(), expected.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].est, i);
    EXPECT_EQ(pairs[i].gt, expected[i]);
  }
}

TEST(Association, GateKeepsOnlyPosesWithinMaxDt) {
  // Truth at 20 Hz (50 ms apart) from 1 s to 2 s.
  std::vector<TimeNs> gt_t;
  for (int k = 0; k <= 20; ++k) gt_t.push_back(1000000000LL + k * 50000000LL);
  const std::vector<TimeNs> est_t = {
      970000000,   // 30 ms before the first truth pose: out
      1019000000,  // 19 ms after truth 0: in (0)
      1075000000,  // 25 ms from truth 1 and 2: out
      1120000000,  // 20 ms after truth 2, exactly at the gate: in (2)
      1181000000,  // 19 ms before truth 4: in (4)
      2010000000,  // 10 ms after the last truth pose: in (20)
      2030000000,  // 30 ms after it: out
  };
  const auto pairs = associate(at_times(est_t), at_times(gt_t), 0.02);
  ASSERT_EQ(pairs.size(), 4u);
  const std::vector<std::pair<std::size_t, std::size_t>> expected = {{1, 0}, {3, 2}, {4, 4}, {5, 20}};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].est, expected[i].first);
    EXPECT_EQ(pairs[i].gt, expected[i].second);
  }
  // A tighter gate drops the 19 and 20 ms pairs.
  EXPECT_EQ(associate(at_times(est_t), at_times(gt_t), 0.015).size(), 1u);
}

}  // namespace
}  // namespace sb::eval
