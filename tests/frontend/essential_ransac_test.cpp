// The essential-matrix RANSAC on unit bearings (essential_ransac.h) on exact two-view geometry:
// points all around the camera (the full sphere, so bearings beyond 180 degrees of field of view,
// z <= 0 included), a known motion, small angular noise, and a known set of outliers placed well
// off their epipolar plane.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "spherebench/vio/frontend/essential_ransac.h"

namespace sb::frontend {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Pairs {
  std::vector<Vec3> prev, cur;
  std::vector<bool> outlier;
};

Vec3 perturbed(const Vec3& b, double sigma_rad, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma_rad);
  return (b + Vec3(n(rng), n(rng), n(rng))).normalized();
}

// `n` points 1 to 5 m away in every direction around the first camera; the second camera at
// T_prev_cur. A fraction of the current bearings is replaced by a random direction at least 3
// degrees off its epipolar plane (far beyond the threshold; under pure rotation, where there is no
// plane, at least 3 degrees off the rotated bearing).
Pairs make_pairs(int n, const Transform& T_prev_cur, double outlier_fraction, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), range(1.0, 5.0), unit(0.0, 1.0);
  const Transform T_cur_prev = T_prev_cur.inverse();
  const Mat3 R = T_cur_prev.linear();
  const Vec3 t = T_cur_prev.translation();
  Mat3 t_hat;
  t_hat << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Mat3 E = t_hat * R;
  Pairs p;
  int far_side = 0;
  while (static_cast<int>(p.prev.size()) < n) {
    const Vec3 d = Vec3(u(rng), u(rng), u(rng));
    if (d.norm() < 0.1 || d.norm() > 1.0) continue;
    const Vec3 x_prev = range(rng) * d.normalized();
    const Vec3 b_prev = x_prev.normalized();
    Vec3 b_cur = (T_cur_prev * x_prev).normalized();
    const bool outlier = unit(rng) < outlier_fraction;
    if (outlier) {
      Vec3 g;
      const bool rotation_only = t.norm() == 0.0;
      do {
        g = Vec3(u(rng), u(rng), u(rng)).normalized();
      } while (rotation_only ? std::acos(std::clamp(g.dot(b_cur), -1.0, 1.0)) < 3.0 * kDeg
                             : epipolar_angle_rad(E, b_prev, g) < 3.0 * kDeg);
      b_cur = g;
    }
    far_side += b_prev.z() < 0.0 ? 1 : 0;
    p.prev.push_back(perturbed(b_prev, 0.01 * kDeg, rng));
    p.cur.push_back(perturbed(b_cur, 0.01 * kDeg, rng));
    p.outlier.push_back(outlier);
  }
  EXPECT_GT(far_side, n / 3);  // the test means beyond 180 degrees: many bearings behind the camera
  return p;
}

Transform motion(double translation_m) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(12.0 * kDeg, Vec3(0.2, 1.0, -0.3).normalized()).toRotationMatrix();
  T.translation() = translation_m * Vec3(0.6, -0.2, 0.77).normalized();
  return T;
}

struct Tally {
  int inliers_kept = 0, inliers = 0, outliers_rejected = 0, outliers = 0;
};

Tally tally(const Pairs& p, const std::vector<std::uint8_t>& inlier) {
  Tally t;
  for (std::size_t i = 0; i < p.prev.size(); ++i) {
    if (p.outlier[i]) {
      ++t.outliers;
      t.outliers_rejected += inlier[i] ? 0 : 1;
    } else {
      ++t.inliers;
      t.inliers_kept += inlier[i] ? 1 : 0;
    }
  }
  return t;
}

TEST(EssentialRansac, FindsEveryOutlierOnBearingsAllAroundTheCamera) {
  const Pairs p = make_pairs(300, motion(0.3), 0.3, 1);
  std::mt19937 rng(7);
  std::vector<std::uint8_t> inlier;
  const EssentialRansacResult r = essential_ransac(p.prev, p.cur, {}, rng, &inlier);
  const Tally t = tally(p, inlier);
  ASSERT_TRUE(r.ran);
  ASSERT_GT(t.outliers, 60);
  // Noise 0.01 degrees per bearing against the 0.25 degree default threshold, outliers 3 degrees
  // or more off their plane: the separation is exact.
  EXPECT_EQ(t.inliers_kept, t.inliers);
  EXPECT_EQ(t.outliers_rejected, t.outliers);
}

TEST(EssentialRansac, UnderPureRotationKeepsThePairsThatFollowTheRotation) {
  const Pairs p = make_pairs(300, motion(0.0), 0.3, 2);
  std::mt19937 rng(7);
  std::vector<std::uint8_t> inlier;
  essential_ransac(p.prev, p.cur, {}, rng, &inlier);
  const Tally t = tally(p, inlier);
  std::printf("[ figures ] pure rotation: %d of %d inliers kept, %d of %d outliers rejected\n", t.inliers_kept,
              t.inliers, t.outliers_rejected, t.outliers);
  EXPECT_EQ(t.inliers_kept, t.inliers);
  // E is any [t]x R here; whichever the fit takes, an outlier passes only if it happens to lie
  // within the threshold of the plane that t and its rotated bearing span: measured 4 of 97 passed;
  // the bound allows 10 %.
  EXPECT_GE(t.outliers_rejected, t.outliers * 9 / 10);
}

TEST(EssentialRansac, TheSameSeedGivesTheSameInliers) {
  const Pairs p = make_pairs(200, motion(0.1), 0.4, 3);
  std::vector<std::uint8_t> a, b;
  std::mt19937 rng_a(11), rng_b(11);
  const EssentialRansacResult ra = essential_ransac(p.prev, p.cur, {}, rng_a, &a);
  const EssentialRansacResult rb = essential_ransac(p.prev, p.cur, {}, rng_b, &b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.E, rb.E);
}

TEST(EssentialRansac, TooFewPairsAreAllKept) {
  const Pairs p = make_pairs(9, motion(0.3), 0.5, 4);
  std::mt19937 rng(7);
  std::vector<std::uint8_t> inlier;
  const EssentialRansacResult r = essential_ransac(p.prev, p.cur, {}, rng, &inlier);
  EXPECT_FALSE(r.ran);
  EXPECT_EQ(r.inliers, 9);
  EXPECT_EQ(inlier, std::vector<std::uint8_t>(9, 1));
}

TEST(EssentialRansac, TheResidualIsTheAngleToTheEpipolarPlane) {
  // Camera moved along x: the epipolar plane of a bearing b_prev contains x and b_prev.
  Mat3 E;
  E << 0, 0, 0, 0, 0, -1, 0, 1, 0;  // [t]x with t = (1, 0, 0), R = I
  const Vec3 a = Vec3(0.3, 0.0, 1.0).normalized();
  EXPECT_NEAR(epipolar_angle_rad(E, a, a), 0.0, 1e-12);
  // Tilted out of the x-z plane by 2 degrees about x: 2 degrees off the plane.
  const Vec3 b = Eigen::AngleAxisd(2.0 * kDeg, Vec3::UnitX()) * Vec3(0.0, 0.0, 1.0);
  EXPECT_NEAR(epipolar_angle_rad(E, a, b), 2.0 * kDeg, 1e-12);
}

}  // namespace
}  // namespace sb::frontend
