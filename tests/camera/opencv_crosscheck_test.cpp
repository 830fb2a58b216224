// Our models against OpenCV 4.6 on real parameter sets: radtan vs cv::projectPoints, KB4 vs
// cv::fisheye::projectPoints (z > 0 only: OpenCV's KB4 uses atan(r/z)), Mei ± radtan vs
// cv::omnidir::projectPoints. Both sides evaluate the same closed-form expressions in double, so
// they agree to rounding: measured ≤ 1.3e-13 px (radtan), 2.5e-13 px (KB4), 4.7e-13 px (Mei);
// 2e-11 px leaves 40–150x.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>

#include "camera/test_cameras.h"

namespace sb {
namespace {

constexpr double kTolPx = 2e-11;

// Points on rays up to `max_theta` off-axis, at depths 0.5–20 m, that project into the image.
std::vector<cv::Point3d> points_in_view(const Camera& camera, double max_theta) {
  std::vector<cv::Point3d> out;
  for (int i = 0; i <= 40; ++i) {
    const double theta = max_theta * i / 40.0;
    for (int j = 0; j < 48; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / 48.0;
      const double depth = 0.5 + 19.5 * ((i * 48 + j) % 7) / 6.0;
      const Vec3 p = depth * Vec3(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi),
                                  std::cos(theta));
      Vec2 uv;
      if (camera.project_to_image(p, &uv)) out.emplace_back(p.x(), p.y(), p.z());
    }
  }
  return out;
}

cv::Matx33d camera_matrix(const FocalCenter& k) {
  return cv::Matx33d(k.fx(), 0.0, k.cx(), 0.0, k.fy(), k.cy(), 0.0, 0.0, 1.0);
}

double max_difference(const Camera& camera, const std::vector<cv::Point3d>& points,
                      const std::vector<cv::Point2d>& cv_pixels) {
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec2 uv;
    EXPECT_TRUE(camera.project(Vec3(points[i].x, points[i].y, points[i].z), &uv));
    worst = std::max(worst, (uv - Vec2(cv_pixels[i].x, cv_pixels[i].y)).norm());
  }
  return worst;
}

TEST(OpenCvCrossCheck, RadtanMatchesProjectPoints) {
  for (const auto& nc : test::cameras_of<PinholeRadtan>()) {
    const auto points = points_in_view(nc.camera, 1.2);
    ASSERT_GT(points.size(), 500u) << nc.name;
    std::vector<cv::Point2d> px;
    const std::vector<double> d = nc.camera.distortion();
    cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(),
                      camera_matrix(nc.camera.focal_center()), d, px);
    EXPECT_LT(max_difference(nc.camera, points, px), kTolPx) << nc.name;
  }
}

TEST(OpenCvCrossCheck, KannalaBrandtMatchesFisheyeProjectPointsInFrontOfTheCamera) {
  for (const auto& nc : test::cameras_of<KannalaBrandt4>()) {
    // cv::fisheye is valid only for z > 0; stay 0.5° short of 90°.
    const auto points = points_in_view(nc.camera, 0.5 * std::numbers::pi - 0.0087);
    ASSERT_GT(points.size(), 500u) << nc.name;
    std::vector<cv::Point2d> px;
    cv::fisheye::projectPoints(points, px, cv::Vec3d::zeros(), cv::Vec3d::zeros(),
                               camera_matrix(nc.camera.focal_center()),
                               cv::Vec4d(nc.camera.distortion().data()));
    EXPECT_LT(max_difference(nc.camera, points, px), kTolPx) << nc.name;
  }
}

TEST(OpenCvCrossCheck, OpenCvFisheyeIsWrongBeyondNinetyDegreesWhereOursIsNot) {
  // Documents why our KB4 uses atan2: a ray 100° off-axis. cv::fisheye mirrors it to the wrong
  // side of the image, ours lands on the same side as the ray, beyond the 90° circle.
  const auto nc = test::cameras_of<KannalaBrandt4>().front();
  const double theta = 100.0 * std::numbers::pi / 180.0;
  const cv::Point3d p(std::sin(theta), 0.0, std::cos(theta));
  std::vector<cv::Point2d> px;
  cv::fisheye::projectPoints(std::vector<cv::Point3d>{p}, px, cv::Vec3d::zeros(), cv::Vec3d::zeros(),
                             camera_matrix(nc.camera.focal_center()),
                             cv::Vec4d(nc.camera.distortion().data()));
  Vec2 uv, uv90;
  ASSERT_TRUE(nc.camera.project(Vec3(p.x, p.y, p.z), &uv));
  ASSERT_TRUE(nc.camera.project(Vec3(1.0, 0.0, 0.0), &uv90));
  const double cx = nc.camera.focal_center().cx();
  EXPECT_GT(uv.x(), uv90.x());  // ours: farther out than the 90° ray
  EXPECT_LT(px[0].x, uv90.x()); // OpenCV: folded back inside
  EXPECT_GT(uv.x(), cx);
}

TEST(OpenCvCrossCheck, MeiMatchesOmnidirProjectPoints) {
  auto check = [](const std::string& name, const Camera& camera, double xi) {
    const auto points = points_in_view(camera, camera.fov().max_half_angle_rad);
    ASSERT_GT(points.size(), 500u) << name;
    std::vector<cv::Point2d> px;
    std::vector<double> d = camera.distortion();
    if (d.empty()) d = {0.0, 0.0, 0.0, 0.0};
    cv::Mat K(camera_matrix(camera.focal_center()));
    cv::Mat D(1, 4, CV_64F, d.data());
    cv::omnidir::projectPoints(points, px, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, xi, D);
    EXPECT_LT(max_difference(camera, points, px), kTolPx) << name;
  };
  for (const auto& nc : test::cameras_of<MeiRadtan>()) {
    check(nc.name, nc.camera, std::get<MeiRadtan>(nc.camera.model()).xi());
  }
  for (const auto& nc : test::cameras_of<Mei>()) {
    check(nc.name, nc.camera, std::get<Mei>(nc.camera.model()).xi());
  }
}

TEST(OpenCvCrossCheck, RadtanUnprojectionMatchesUndistortPointsWithTightCriteria) {
  for (const auto& nc : test::cameras_of<PinholeRadtan>()) {
    std::vector<cv::Point2d> px;
    for (int v = 0; v < nc.camera.height_px(); v += 24) {
      for (int u = 0; u < nc.camera.width_px(); u += 24) px.emplace_back(u, v);
    }
    std::vector<cv::Point2d> plane;
    cv::undistortPoints(px, plane, camera_matrix(nc.camera.focal_center()), nc.camera.distortion(),
                        cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-16));
    for (std::size_t i = 0; i < px.size(); ++i) {
      Vec3 b;
      ASSERT_TRUE(nc.camera.unproject(Vec2(px[i].x, px[i].y), &b));
      const Vec3 b_cv = Vec3(plane[i].x, plane[i].y, 1.0).normalized();
      // With 200 iterations and a 1e-16 criterion OpenCV's fixed-point iteration converges as far
      // as our Newton does: measured ≤ 3.3e-16 rad; 2e-14 rad leaves 60x.
      EXPECT_LT((b - b_cv).norm(), 2e-14) << nc.name << " px " << px[i];
    }
  }
}

}  // namespace
}  // namespace sb
