// Panorama features on the analytic sphere scene: bucketing, masking, determinism, and the mapping
// of every feature to every camera that sees it (exact here, because the scene lies at radius r).
#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>

#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/panorama_truth.h"
#include "support/sphere_scene.h"
#include "support/test_paths.h"

namespace sb {
namespace {

constexpr double kRadius = 3.0;

struct Scene {
  Rig rig;
  Uspm uspm;
  std::vector<cv::Mat> images;
  cv::Mat pano, mask, source;
};

Scene make_scene(const std::string& preset) {
  Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), preset));
  PanoramaSpec spec;
  spec.radius_m = kRadius;
  spec.width_px = 1024;
  spec.height_px = 512;
  Uspm uspm(rig, spec);
  PanoramaStitcher stitcher(rig, uspm, CV_8UC1);
  std::vector<cv::Mat> images;
  for (int k = 0; k < uspm.num_cameras(); ++k) {
    images.push_back(test::render_sphere(rig.cameras[k].camera, test::composed_T_pano_cam(rig, k), kRadius,
                                         test::corner_texture, CV_8UC1));
  }
  cv::Mat pano;
  stitcher.stitch(images, pano);
  return {std::move(rig), std::move(uspm), images, pano, stitcher.mask().clone(),
          stitcher.source_camera().clone()};
}

const Scene& seeker() {
  static const Scene scene = make_scene("seeker_omni4");
  return scene;
}

PanoFeatureSet detect(const Scene& s, const FeatureOptions& opt) {
  PanoFeatureSet out;
  detect_pano_features(s.pano, s.mask, s.source, s.uspm, s.rig, opt, &out);
  return out;
}

TEST(PanoFeatures, FindsCornersAllAroundTheRing) {
  const PanoFeatureSet f = detect(seeker(), FeatureOptions{});
  EXPECT_GT(f.features.size(), 150u);
  // Every quarter of the azimuth has features (the ring covers 360°).
  int quarter[4] = {0, 0, 0, 0};
  for (const PanoFeature& p : f.features) ++quarter[std::min(3, static_cast<int>(p.uv_pano.x() / 256))];
  for (int q : quarter) EXPECT_GT(q, 20);
}

TEST(PanoFeatures, AtMostMaxPerCellAndOnlyInsideTheErodedMask) {
  FeatureOptions opt;
  opt.cell_px = 48;
  opt.max_per_cell = 2;
  opt.border_px = 6;
  const PanoFeatureSet f = detect(seeker(), opt);
  cv::Mat inner;
  cv::erode(seeker().mask, inner, cv::Mat::ones(13, 13, CV_8U), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  std::map<int, int> per_cell;
  for (const PanoFeature& p : f.features) {
    const int u = static_cast<int>(p.uv_pano.x()), v = static_cast<int>(p.uv_pano.y());
    EXPECT_EQ(inner.at<std::uint8_t>(v, u), 255);
    ++per_cell[(v / 48) * 1000 + u / 48];
  }
  for (const auto& [cell, n] : per_cell) EXPECT_LE(n, 2) << cell;
}

TEST(PanoFeatures, DetectionIsDeterministic) {
  const PanoFeatureSet a = detect(seeker(), FeatureOptions{});
  const PanoFeatureSet b = detect(seeker(), FeatureOptions{});
  ASSERT_EQ(a.features.size(), b.features.size());
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(a.features[i].uv_pano, b.features[i].uv_pano);
    EXPECT_EQ(a.features[i].num_views, b.features[i].num_views);
  }
}

TEST(PanoFeatures, SourceCameraViewIsTheSampledPixelAndItsBearingMapsBackToTheFeature) {
  const Scene& s = seeker();
  const PanoFeatureSet f = detect(s, FeatureOptions{});
  for (const PanoFeature& p : f.features) {
    ASSERT_GE(p.num_views, 1);
    bool has_source = false;
    for (int i = 0; i < p.num_views; ++i) {
      const CameraView& view = f.views[p.first_view + i];
      // The USPM forward of each view's bearing is the feature's pixel: rounding of closed forms
      // and of the view's lift (measured ≤ 2.3e-13 px); 2e-11 px leaves ~90x.
      EXPECT_LT((s.uspm.forward(view.cam, view.bearing_cam) - p.uv_pano).norm(), 2e-11);
      has_source = has_source || view.cam == p.source_cam;
    }
    EXPECT_TRUE(has_source);
  }
}

TEST(PanoFeatures, EveryViewPixelSeesTheFeaturesSpherePoint) {
  // The scene is the sphere, so each view pixel must be the true correspondence: its own ray,
  // lifted by that camera's model and intersected with the sphere from the camera pose composed
  // from the rig file (independently of the USPM formulas and extrinsics), hits the feature's
  // direction. Closed forms plus the seeker lenses' lifts (≤ 2e-14 rad): measured ≤ 7.0e-15 rad;
  // 5e-13 rad leaves ~70x.
  const Scene& s = seeker();
  const PanoFeatureSet f = detect(s, FeatureOptions{});
  int multi = 0;
  double worst = 0.0;
  for (const PanoFeature& p : f.features) {
    multi += p.num_views >= 2;
    for (int i = 0; i < p.num_views; ++i) {
      const CameraView& view = f.views[p.first_view + i];
      Vec3 hit;
      ASSERT_TRUE(test::sphere_hit(s.rig.cameras[view.cam].camera, test::composed_T_pano_cam(s.rig, view.cam), kRadius,
                                   view.uv_px, &hit));
      worst = std::max(worst, (hit - p.n_pano).norm());
    }
  }
  EXPECT_LT(worst, 5e-13);
  EXPECT_GT(multi, 30);
  std::printf("[ figures  ] %zu features, %d seen by ≥ 2 cameras, worst view error %.2e rad\n",
              f.features.size(), multi, worst);
}

TEST(PanoFeatures, RejectsAColourPanorama) {
  const Scene& s = seeker();
  cv::Mat colour;
  cv::cvtColor(s.pano, colour, cv::COLOR_GRAY2BGR);
  PanoFeatureSet out;
  EXPECT_THROW(detect_pano_features(colour, s.mask, s.source, s.uspm, s.rig, FeatureOptions{}, &out),
               std::invalid_argument);
}

}  // namespace
}  // namespace sb
