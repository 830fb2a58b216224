// The direct front-end's primitives on images whose exact answer is known: the pyramid's pixel
// convention, the finite-difference warp and the search level, and the patch alignment on
// analytic textures moved by a known sub-pixel shift, with gain and offset, across a 360° wrap, and
// its rejections.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "spherebench/vio/frontend/image_pyramid.h"
#include "spherebench/vio/frontend/patch_align.h"
#include "spherebench/vio/frontend/patch_warp.h"

namespace sb::frontend {
namespace {

// Smooth blobs about 8 px across (periods 14–16 px), so that they survive the two coarse pyramid
// levels the alignment starts on; bilinear interpolation of it errs by well under a gray level,
// so an exact shift is recoverable to a few thousandths of a pixel.
double blobs(double x, double y) {
  return 128.0 + 60.0 * std::sin(0.42 * x + 0.4 * std::sin(0.13 * y)) * std::cos(0.39 * y + 0.3 * std::sin(0.11 * x)) +
         25.0 * std::sin(0.05 * x + 0.03 * y);
}

// The texture shifted by d, scaled by gain, plus offset: I(x) = gain·f(x − d) + offset.
cv::Mat render(int w, int h, const Vec2& d, double gain = 1.0, double offset = 0.0) {
  cv::Mat img(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      img.at<uchar>(v, u) = cv::saturate_cast<uchar>(gain * blobs(u - d.x(), v - d.y()) + offset);
    }
  }
  return img;
}

TEST(ImagePyramid, EachLevelIsTheMeanOf2x2BlocksWithCentresAtHalfPixels) {
  cv::Mat ramp(64, 96, CV_8UC1);
  for (int v = 0; v < ramp.rows; ++v) {
    for (int u = 0; u < ramp.cols; ++u) ramp.at<uchar>(v, u) = static_cast<uchar>(u + 2 * v);
  }
  std::vector<cv::Mat> pyr;
  build_pyramid(ramp, 4, &pyr);
  ASSERT_EQ(pyr.size(), 4u);
  EXPECT_EQ(pyr[3].cols, 12);
  // On a linear ramp the mean equals the ramp at the block centre: from_level is that centre.
  for (int l = 1; l < 4; ++l) {
    for (const Vec2& uv : {Vec2(0, 0), Vec2(3, 2), Vec2(5, 7)}) {
      const Vec2 c = from_level(uv, l);
      EXPECT_DOUBLE_EQ(pyr[l].at<float>(static_cast<int>(uv.y()), static_cast<int>(uv.x())), c.x() + 2 * c.y()) << l;
      EXPECT_NEAR((to_level(c, l) - uv).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ImagePyramid, StopsBeforeALevelSmallerThan8Pixels) {
  std::vector<cv::Mat> pyr;
  build_pyramid(cv::Mat(40, 200, CV_8UC1, cv::Scalar(7)), 6, &pyr);
  EXPECT_EQ(pyr.size(), 3u);  // 40 → 20 → 10 → (5: not made)
}

TEST(PatchWarp, FiniteDifferencesOfALinearMapGiveItsMatrixExactly) {
  const Mat2 M = (Mat2() << 1.2, 0.3, -0.1, 0.9).finished();
  const auto map = [&](const Vec2& uv, Vec2* out) {
    *out = M * uv + Vec2(4, -2);
    return true;
  };
  const std::optional<Mat2> A = affine_from_map(map, Vec2(100, 50), 5.0);
  ASSERT_TRUE(A.has_value());
  EXPECT_LT((*A - M).norm(), 1e-12);
}

TEST(PatchWarp, AMapThatFailsGivesNoWarp) {
  const auto map = [](const Vec2& uv, Vec2* out) {
    *out = uv;
    return uv.x() < 104.0;
  };
  EXPECT_FALSE(affine_from_map(map, Vec2(100, 50), 5.0).has_value());
}

TEST(PatchWarp, SearchLevelRisesWhileTheAreaRatioExceedsThree) {
  EXPECT_EQ(search_level(Mat2::Identity(), 4), 0);
  EXPECT_EQ(search_level(Mat2::Identity() * std::sqrt(3.0), 4), 0);  // det 3: stays
  EXPECT_EQ(search_level(Mat2::Identity() * std::sqrt(3.1), 4), 1);
  EXPECT_EQ(search_level(Mat2::Identity() * 4.0, 4), 2);   // det 16 → 4 → 1
  EXPECT_EQ(search_level(Mat2::Identity() * 40.0, 3), 3);  // capped
}

TEST(PatchWarp, IdentityWarpSamplesThePatchAroundTheCentre) {
  const cv::Mat img = render(64, 48, Vec2::Zero());
  std::vector<cv::Mat> pyr;
  build_pyramid(img, 1, &pyr);
  BorderPatch p;
  ASSERT_TRUE(warp_patch(pyr[0], 0, Vec2(20.5, 20.5), Mat2::Identity(), 0, false, &p));
  // Centre 20.5 and offset −4.5 land on pixel 16 exactly.
  EXPECT_FLOAT_EQ(p[0], pyr[0].at<float>(16, 16));
  EXPECT_FLOAT_EQ(p[kBorderPatchArea - 1], pyr[0].at<float>(25, 25));
  EXPECT_FALSE(warp_patch(pyr[0], 0, Vec2(3.0, 20.5), Mat2::Identity(), 0, false, &p));  // leaves the image
}

// Aligns the patch at uv_ref of the unshifted image in the image shifted by d, from the true
// position offset by `start_offset`; returns the result.
AlignResult align_shifted(const Vec2& uv_ref, const Vec2& d, const Vec2& start_offset, double gain, double offset,
                          const AlignOptions& options = {}) {
  std::vector<cv::Mat> ref, cur;
  build_pyramid(render(160, 120, Vec2::Zero()), 3, &ref);
  build_pyramid(render(160, 120, d, gain, offset), 3, &cur);
  return align_pyramid(cur, false, {ref}, uv_ref, Mat2::Identity(), uv_ref + d + start_offset, options);
}

TEST(PatchAlign, RecoversASubPixelShiftFromUpTo3PixelsAway) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), sub(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 40; ++i) {
    const Vec2 uv_ref(50 + 60 * std::abs(sub(rng)), 40 + 40 * std::abs(sub(rng)));
    const Vec2 d(sub(rng) * 4, sub(rng) * 4);
    const double r = 0.5 + 2.5 * i / 39.0, a = angle(rng);
    const AlignResult res = align_shifted(uv_ref, d, r * Vec2(std::cos(a), std::sin(a)), 1.0, 0.0);
    ASSERT_TRUE(res.ok()) << i << ": " << to_string(res.status);
    worst = std::max(worst, (res.uv_px - (uv_ref + d)).norm());
  }
  std::printf("[ figures ] exact shifts, 40 starts 0.5-3 px away: worst error %.4f px\n", worst);
  // Measured 0.0185 px worst (typically 0.005): iteration stops once a step is below
  // converged_step_px = 0.03 px, and the steps shrink, so what remains is below that step. A wrong
  // Gauss-Newton step or a half-pixel convention error would leave 0.1–0.5 px.
  EXPECT_LT(worst, 0.03);
}

TEST(PatchAlign, GainAndOffsetDoNotBiasThePosition) {
  const Vec2 uv_ref(80.5, 60.0), d(1.3, -0.7);
  const AlignResult res = align_shifted(uv_ref, d, Vec2(1.5, 1.0), 1.25, -20.0);
  ASSERT_TRUE(res.ok()) << to_string(res.status);
  EXPECT_LT((res.uv_px - (uv_ref + d)).norm(), 0.03);  // the same bound as without a gain
  // α and β trade against each other along α·T̄ + β = const on a 64-pixel patch (measured:
  // α 1.233, β −17.9, a 1.4 % / 2.1-level pair that predicts mid-gray to 0.1 level): the
  // predicted mid-gray within half a level, α within 2.5 %.
  EXPECT_NEAR(res.gain * 128.0 + res.offset, 1.25 * 128.0 - 20.0, 0.5);
  EXPECT_NEAR(res.gain, 1.25, 0.03);
}

TEST(PatchAlign, WithoutTheGainTermAGainChangeBiasesOrFails) {
  // The control for the test above: the same images with α fixed at 1.
  AlignOptions no_gain;
  no_gain.estimate_gain = false;
  const Vec2 uv_ref(80.5, 60.0), d(1.3, -0.7);
  const AlignResult res = align_shifted(uv_ref, d, Vec2(1.5, 1.0), 1.25, -20.0, no_gain);
  EXPECT_TRUE(!res.ok() || (res.uv_px - (uv_ref + d)).norm() > 0.03);
}

TEST(PatchAlign, ColumnsWrapOnAPanorama) {
  // A texture periodic in u over the width W = 128: the patch at u = 125.5 moved by +4 px is at
  // u = 1.5 after the wrap.
  const int w = 128;
  auto periodic = [&](const Vec2& d) {
    cv::Mat img(64, w, CV_8UC1);
    for (int v = 0; v < img.rows; ++v) {
      for (int u = 0; u < w; ++u) {
        const double x = 2.0 * std::numbers::pi * (u - d.x()) / w, y = v - d.y();
        img.at<uchar>(v, u) = cv::saturate_cast<uchar>(128 + 60 * std::sin(9 * x + 0.5 * std::sin(0.3 * y)) *
                                                                    std::cos(0.5 * y + std::sin(5 * x)));
      }
    }
    return img;
  };
  std::vector<cv::Mat> ref, cur;
  build_pyramid(periodic(Vec2::Zero()), 2, &ref);
  build_pyramid(periodic(Vec2(4.0, 0.3)), 2, &cur);
  const Vec2 uv_ref(125.5, 30.0);
  const AlignResult res = align_pyramid(cur, true, {ref, {}, true}, uv_ref, Mat2::Identity(), Vec2(0.5, 31.0), {});
  ASSERT_TRUE(res.ok()) << to_string(res.status);
  EXPECT_LT((res.uv_px - Vec2(1.5, 30.3)).norm(), 0.03);
  // Without the wrap the same patch leaves the image.
  EXPECT_FALSE(align_pyramid(cur, false, {ref}, uv_ref, Mat2::Identity(), Vec2(0.5, 31.0), {}).ok());
}

TEST(PatchAlign, AFlatPatchIsDegenerate) {
  std::vector<cv::Mat> flat;
  build_pyramid(cv::Mat(64, 64, CV_8UC1, cv::Scalar(90)), 2, &flat);
  const AlignResult res = align_pyramid(flat, false, {flat}, Vec2(32, 32), Mat2::Identity(), Vec2(33, 32), {});
  EXPECT_EQ(res.status, AlignStatus::degenerate);
}

TEST(PatchAlign, AShiftBeyondTheLimitIsRejected) {
  AlignOptions tight;
  tight.max_shift_px = 1.0;
  const AlignResult res = align_shifted(Vec2(80.5, 60.0), Vec2(2.0, 0.0), Vec2(0.0, 0.0) - Vec2(2.0, 0.0), 1.0, 0.0,
                                        tight);
  EXPECT_EQ(res.status, AlignStatus::moved_too_far);
}

TEST(PatchAlign, APatchPushedOffTheImageEdgeIsRejected) {
  // The true position is 2 px from the top: the 8×8 patch cannot lie inside.
  const AlignResult res = align_shifted(Vec2(80.5, 5.5), Vec2(0.0, -3.5), Vec2(0.0, 0.5), 1.0, 0.0);
  EXPECT_EQ(res.status, AlignStatus::left_image);
}

}  // namespace
}  // namespace sb::frontend
