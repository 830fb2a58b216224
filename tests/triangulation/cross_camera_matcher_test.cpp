// Cross-camera matching and triangulation on the analytic sphere scene: every matched feature's
// true 3-D point is where its reference ray meets the sphere, so depth errors are known exactly.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <filesystem>
#include <numbers>

#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/euroc_io.h"

#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/panorama_truth.h"
#include "support/sphere_scene.h"
#include "support/test_paths.h"
#include "spherebench/vio/triangulation/cross_camera_matcher.h"

namespace sb {
namespace {

constexpr double kRadius = 1.5;

struct Run {
  Rig rig;
  std::unique_ptr<Uspm> uspm;
  std::vector<cv::Mat> images;
  PanoFeatureSet features;
  std::unique_ptr<CrossCameraMatcher> matcher;
  std::vector<TriangulatedFeature> tri;
  std::vector<FeatureMatch> matches;
};

std::unique_ptr<Run> run(const std::string& preset, bool range_filter = true) {
  auto r = std::make_unique<Run>();
  r->rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), preset));
  PanoramaSpec spec;
  spec.radius_m = kRadius;
  spec.width_px = 1024;
  spec.height_px = 512;
  r->uspm = std::make_unique<Uspm>(r->rig, spec);
  for (int k = 0; k < r->uspm->num_cameras(); ++k) {
    r->images.push_back(test::render_sphere(r->rig.cameras[k].camera, test::composed_T_pano_cam(r->rig, k), kRadius,
                                            test::corner_texture, CV_8UC1));
  }
  PanoramaStitcher stitcher(r->rig, *r->uspm, CV_8UC1);
  cv::Mat pano;
  stitcher.stitch(r->images, pano);
  detect_pano_features(pano, stitcher.mask(), stitcher.source_camera(), *r->uspm, r->rig, FeatureOptions{},
                       &r->features);
  MatcherOptions mo;
  mo.range_filter = range_filter;
  r->matcher = std::make_unique<CrossCameraMatcher>(r->rig, *r->uspm, mo);
  r->matcher->set_images(r->images);
  r->matcher->match(r->features, &r->tri, &r->matches);
  return r;
}

// Depth of the sphere along feature t's reference ray (the truth).
double true_depth(const Run& r, const TriangulatedFeature& t) {
  Vec3 b;
  EXPECT_TRUE(r.rig.cameras[t.ref_cam].camera.unproject(t.ref_uv_px, &b));
  const Transform T = test::composed_T_pano_cam(r.rig, t.ref_cam);
  const Vec3 o = T.translation(), d = T.linear() * b;
  const double B = 2.0 * o.dot(d), C = o.squaredNorm() - kRadius * kRadius;
  return 0.5 * (-B + std::sqrt(B * B - 4.0 * C));
}

void check_against_truth(const Run& r, const char* name, bool expect_raw) {
  int ok = 0, within3 = 0, rectified = 0, raw = 0;
  for (const TriangulatedFeature& t : r.tri) {
    for (int i = 0; i < t.num_matches; ++i) {
      rectified += r.matches[t.first_match + i].rectified;
      raw += !r.matches[t.first_match + i].rectified;
    }
    if (!t.result.ok()) continue;
    ++ok;
    const double d = true_depth(r, t);
    // Inverse depth is the calibrated quantity (see the triangulation tests): 1/d error vs its σ.
    const double err = std::abs(t.result.inverse_depth - 1.0 / d);
    within3 += err <= 3.0 * t.result.inverse_depth_sigma;
  }
  ASSERT_GT(ok, 30) << name;
  // Matching on a resampled synthetic texture is a sub-pixel process with ~0.1–0.3 px errors; with
  // the 0.5 px model, at least 95 % must fall inside 3σ (a gross mismatch lands far outside).
  EXPECT_GE(within3, 0.95 * ok) << name;
  EXPECT_GT(rectified, 0) << name;
  if (expect_raw) {
    EXPECT_GT(raw, 0) << name;
  }
  std::printf("[ figures  ] %-14s %zu features, %d triangulated, %.1f %% inside 3σ(1/d), "
              "%d rectified + %d raw matches\n",
              name, r.features.features.size(), ok, 100.0 * within3 / ok, rectified, raw);
}

TEST(CrossCameraMatcher, FisheyeRingDepthsAgreeWithTheSphereThroughCylindricalRectification) {
  const auto r = run("seeker_omni4");
  // All six pairs: neighbours 90° apart, and opposite cameras too, since 2 × 105° > 180° makes
  // 210° lenses facing away from each other overlap at the sides.
  EXPECT_EQ(r->matcher->rectified_pairs().size(), 6u);
  check_against_truth(*r, "seeker_omni4", false);
}

// HOFA's range is a necessary condition (the true point must lie in camera j's field of view), so
// switching it off (the ablation) must not find true correspondences the range would exclude: it
// only searches more. Both agree with the sphere, and the range keeps every correct depth.
TEST(CrossCameraMatcher, TheRangeFilterNeverExcludesACorrectDepth) {
  const auto on = run("seeker_omni4", true);
  const auto off = run("seeker_omni4", false);
  check_against_truth(*on, "range on", false);
  check_against_truth(*off, "range off", false);
  // The features triangulated within 3σ of the truth without the range, by feature index: each is
  // triangulated with it too (the same reference ray; at most its matches differ).
  std::vector<char> good_on(on->features.features.size(), 0);
  for (const TriangulatedFeature& t : on->tri) {
    if (t.result.ok()) good_on[static_cast<std::size_t>(t.feature)] = 1;
  }
  int good_off = 0, missed = 0;
  for (const TriangulatedFeature& t : off->tri) {
    if (!t.result.ok() || std::abs(t.result.inverse_depth - 1.0 / true_depth(*off, t)) > 3.0 * t.result.inverse_depth_sigma) {
      continue;
    }
    ++good_off;
    missed += !good_on[static_cast<std::size_t>(t.feature)];
  }
  std::printf("[ figures  ] range off: %d correct depths, %d of them not triangulated with the range\n", good_off,
              missed);
  EXPECT_GT(good_off, 30);
  EXPECT_EQ(missed, 0);
}

TEST(CrossCameraMatcher, ParallelPinholeStereoSearchesTheRawImages) {
  const auto r = run("hetero_mix");
  EXPECT_EQ(r->matcher->rectified_pair_index(0, 1), -1);  // cam0/cam1 look the same way
  check_against_truth(*r, "hetero_mix", true);
}

TEST(CrossCameraMatcher, ResultsDoNotDependOnTheThreadCount) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const auto a = run("seeker_omni4");
  cv::setNumThreads(2);
  const auto b = run("seeker_omni4");
  cv::setNumThreads(threads);
  ASSERT_EQ(a->tri.size(), b->tri.size());
  for (std::size_t i = 0; i < a->tri.size(); ++i) {
    EXPECT_EQ(a->tri[i].feature, b->tri[i].feature);
    EXPECT_EQ(a->tri[i].result.depth_m, b->tri[i].result.depth_m);  // bitwise
  }
}

// The real EuRoC V1_01 stereo frame 0 (../shared): the room is smooth surfaces (floor, road mat,
// padded walls, a checkerboard), so a triangulated point whose depth differs by more than 30 %
// from the median of its panorama neighbours (≥ 3 within 60 px) is a wrong match. Without the
// verification (ratio test, forward–backward check) ten such points pass the score gate; with
// it, none.
struct EurocFrame {
  std::vector<TriangulatedFeature> tri;
  PanoFeatureSet features;
};

EurocFrame triangulate_euroc_frame(const MatcherOptions& options) {
  const std::filesystem::path dataset = test::shared_dir() / "data" / "euroc_v101_micro";
  const Rig rig = load_euroc_rig(dataset);
  EurocFrames frames(dataset, rig);
  std::vector<cv::Mat> images;
  frames.load(0, images);
  PanoramaSpec spec;
  spec.radius_m = 3.0;
  spec.fov_h_rad = 150.0 / 180.0 * std::numbers::pi;
  spec.fov_v_rad = 100.0 / 180.0 * std::numbers::pi;
  spec.width_px = 1200;
  spec.height_px = 800;
  const Uspm uspm(rig, spec);
  PanoramaStitcher stitcher(rig, uspm, CV_8UC1);
  cv::Mat pano;
  stitcher.stitch(images, pano);
  EurocFrame f;
  detect_pano_features(pano, stitcher.mask(), stitcher.source_camera(), uspm, rig, FeatureOptions{}, &f.features);
  CrossCameraMatcher matcher(rig, uspm, options);
  matcher.set_images(images);
  std::vector<FeatureMatch> matches;
  matcher.match(f.features, &f.tri, &matches);
  return f;
}

int depths_unlike_their_neighbours(const EurocFrame& f, int* triangulated) {
  std::vector<std::pair<Vec2, double>> pts;
  for (const TriangulatedFeature& t : f.tri) {
    if (t.result.ok()) pts.emplace_back(f.features.features[t.feature].uv_pano, t.result.depth_m);
  }
  *triangulated = static_cast<int>(pts.size());
  int unlike = 0;
  for (const auto& [uv, d] : pts) {
    std::vector<double> near;
    for (const auto& [uv2, d2] : pts) {
      const double dist = (uv2 - uv).norm();
      if (dist > 0.0 && dist < 60.0) near.push_back(d2);
    }
    if (near.size() < 3) continue;
    std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
    const double median = near[near.size() / 2];
    unlike += std::abs(d - median) > 0.3 * median ? 1 : 0;
  }
  return unlike;
}

TEST(CrossCameraMatcherReal, EurocStereoFrameHasNoDepthUnlikeItsNeighbours) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  int verified = 0, unverified = 0;
  const int unlike = depths_unlike_their_neighbours(triangulate_euroc_frame(MatcherOptions{}), &verified);
  MatcherOptions off;
  off.max_score_ratio = 1.0;
  off.forward_backward_px = 0.0;
  const int unlike_off = depths_unlike_their_neighbours(triangulate_euroc_frame(off), &unverified);
  std::printf("[ figures ] EuRoC V1_01 frame 0: verified %d triangulated, %d unlike their neighbours; unverified %d, "
              "%d unlike\n",
              verified, unlike, unverified, unlike_off);
  EXPECT_EQ(unlike, 0);
  EXPECT_GT(verified, 60);       // measured 110: the check costs a few good matches, not most
  EXPECT_GT(unlike_off, 0);      // the control: the check is what removes them (measured 10)
}

}  // namespace
}  // namespace sb
