// Panorama synthesis against exact truth. Each camera images a textured sphere of radius r centred
// on the panorama frame, by ray casting through its own camera model; the texture is a known
// smooth function of direction, so the panorama must reproduce it pixel by pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/panorama_truth.h"
#include "support/sphere_scene.h"
#include "support/test_paths.h"

namespace sb {
namespace {

constexpr double kRadius = 3.0;

double texture(const Vec3& n) { return test::smooth_texture(n); }

struct Stitched {
  Rig rig;
  Uspm uspm;
  PanoramaStitcher stitcher;
  cv::Mat pano;
};

Stitched stitch_preset(const std::string& name, int width = 720, int height = 360) {
  Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), name));
  PanoramaSpec spec;
  spec.radius_m = kRadius;
  spec.width_px = width;
  spec.height_px = height;
  Uspm uspm(rig, spec);
  PanoramaStitcher stitcher(rig, uspm, CV_32FC1);
  std::vector<cv::Mat> images;
  for (int k = 0; k < uspm.num_cameras(); ++k) {
    // Each camera sees the sphere from the pose composed from the rig file (not Uspm's own).
    images.push_back(test::render_sphere(rig.cameras[k].camera, test::composed_T_pano_cam(rig, k), kRadius,
                                         texture, CV_32FC1));
  }
  cv::Mat pano;
  stitcher.stitch(images, pano);
  return {std::move(rig), std::move(uspm), std::move(stitcher), pano};
}

class StitcherOnPresets : public ::testing::TestWithParam<std::string> {};

TEST_P(StitcherOnPresets, PanoramaReproducesTheSphereTextureAwayFromMaskEdges) {
  const Stitched s = stitch_preset(GetParam());
  // Mask edges: within 2 px of an unseen pixel the bilinear footprint may touch pixels outside a
  // camera's liftable area. Elsewhere the error is bilinear interpolation (h²/8·T″ ≈ 0.01) plus the
  // 1/32 px table quantisation (≤ 2 gray/px × 1/64 px ≈ 0.03): far below the 0.5 contract.
  cv::Mat inner;
  cv::erode(s.stitcher.mask(), inner, cv::Mat::ones(5, 5, CV_8U));
  double worst = 0.0;
  int tested = 0;
  for (int v = 0; v < s.pano.rows; ++v) {
    for (int u = 0; u < s.pano.cols; ++u) {
      if (!inner.at<std::uint8_t>(v, u)) continue;
      const double truth = texture(s.uspm.direction_from_pixel(Vec2(u, v)));
      worst = std::max(worst, std::abs(s.pano.at<float>(v, u) - truth));
      ++tested;
    }
  }
  EXPECT_LT(worst, 0.5);
  EXPECT_GT(tested, 1000);
  std::printf("[ figures  ] %-22s %6.2f %% of the panorama seen, worst |pano − texture| %.3f gray\n",
              GetParam().c_str(), 100.0 * cv::countNonZero(s.stitcher.mask()) / static_cast<double>(s.pano.total()), worst);
}

TEST_P(StitcherOnPresets, NoSeamWhereTheSourceCameraChanges) {
  const Stitched s = stitch_preset(GetParam());
  cv::Mat inner;
  cv::erode(s.stitcher.mask(), inner, cv::Mat::ones(5, 5, CV_8U));
  const cv::Mat& src = s.stitcher.source_camera();
  double worst = 0.0;
  int seam_pixels = 0;
  for (int v = 0; v < s.pano.rows; ++v) {
    for (int u = 0; u + 1 < s.pano.cols; ++u) {
      if (src.at<std::uint8_t>(v, u) == src.at<std::uint8_t>(v, u + 1)) continue;
      if (!inner.at<std::uint8_t>(v, u) || !inner.at<std::uint8_t>(v, u + 1)) continue;
      ++seam_pixels;
      // Across the seam the step must be the texture's own step, to the same 0.5 contract.
      const double step = s.pano.at<float>(v, u + 1) - s.pano.at<float>(v, u);
      const double truth = texture(s.uspm.direction_from_pixel(Vec2(u + 1, v))) -
                           texture(s.uspm.direction_from_pixel(Vec2(u, v)));
      worst = std::max(worst, std::abs(step - truth));
    }
  }
  EXPECT_GT(seam_pixels, 0);  // every preset has overlapping cameras
  EXPECT_LT(worst, 0.5);
  std::printf("[ figures  ] %-22s %d seam pixel pairs, worst step error %.3f gray\n", GetParam().c_str(),
              seam_pixels, worst);
}

INSTANTIATE_TEST_SUITE_P(AllPresets, StitcherOnPresets, ::testing::ValuesIn(rig_preset_names()),
                         [](const auto& p) { return p.param; });

TEST(PanoramaStitcher, SourceIsTheCameraWithTheSmallestOffAxisAngle) {
  const Stitched s = stitch_preset("seeker_omni4", 360, 180);
  for (int v = 0; v < 180; v += 7) {
    for (int u = 0; u < 360; u += 5) {
      const int src = s.stitcher.source_camera().at<std::uint8_t>(v, u);
      if (src == PanoramaStitcher::kNoCamera) continue;
      const Vec3 X = kRadius * s.uspm.direction_from_pixel(Vec2(u, v));
      const Vec3 Xs = test::composed_T_cam_pano(s.rig, src) * X;
      for (int k = 0; k < 4; ++k) {
        const Vec3 Xk = test::composed_T_cam_pano(s.rig, k) * X;
        Vec2 uv;
        if (k == src || !s.rig.cameras[k].camera.project_to_image(Xk, &uv)) continue;
        EXPECT_GE(Xs.z() / Xs.norm(), Xk.z() / Xk.norm()) << u << "," << v;
      }
    }
  }
}

TEST(PanoramaStitcher, FourFisheyeRingSeesTheWholeSphereBandAroundTheHorizon) {
  const Stitched s = stitch_preset("seeker_omni4", 360, 180);
  // 210° lenses on a ring: every azimuth is seen within ±60° of the horizon.
  for (int v = 30; v < 150; ++v) {
    for (int u = 0; u < 360; ++u) EXPECT_EQ(s.stitcher.mask().at<std::uint8_t>(v, u), 255) << u << "," << v;
  }
}

TEST(PanoramaStitcher, OutputIsBitIdenticalForOneAndTwoThreads) {
  Stitched s = stitch_preset("hilti2022_alphasense");
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  cv::Mat one;
  s.stitcher.stitch(one);
  cv::setNumThreads(2);
  cv::Mat two;
  s.stitcher.stitch(two);
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::norm(one, two, cv::NORM_INF), 0.0);
  EXPECT_EQ(std::memcmp(one.data, two.data, one.total() * one.elemSize()), 0);
}

TEST(PanoramaStitcher, StitchingAgainAllocatesNothing) {
  Stitched s = stitch_preset("seeker_omni4", 360, 180);
  const uchar* pano_data = s.pano.data;
  const uchar* slot_data = s.stitcher.camera_slot(2).data;
  for (int i = 0; i < 3; ++i) s.stitcher.stitch(s.pano);
  EXPECT_EQ(s.pano.data, pano_data);
  EXPECT_EQ(s.stitcher.camera_slot(2).data, slot_data);
}

TEST(PanoramaStitcher, ImageOfTheWrongSizeIsRejectedNamingTheCamera) {
  Stitched s = stitch_preset("seeker_omni4", 360, 180);
  std::vector<cv::Mat> images(4, cv::Mat::zeros(480, 640, CV_32FC1));
  images[3] = cv::Mat::zeros(480, 600, CV_32FC1);
  try {
    s.stitcher.stitch(images, s.pano);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cam3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sb
