// Cross-camera matching and triangulation on the analytic sphere scene: every matched feature's
// true 3-D point is where its reference ray meets the sphere, so depth errors are known exactly.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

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

std::unique_ptr<Run> run(const std::string& preset) {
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
  r->matcher = std::make_unique<CrossCameraMatcher>(r->rig, *r->uspm);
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

}  // namespace
}  // namespace sb
