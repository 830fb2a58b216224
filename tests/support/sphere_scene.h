// An analytic scene for panorama tests: a sphere of radius r around the panorama frame whose
// texture is a known function of direction. Each camera's image is synthesised by ray casting
// through its own camera model, so the correct panorama and correspondences are known exactly.
#pragma once

#include <cmath>
#include <functional>

#include <opencv2/core.hpp>

#include "spherebench/core/camera/camera.h"

namespace sb::test {

// Smooth in the Cartesian direction, so continuous across the ±180° seam and at the poles.
// Gradient ≤ ~250 gray/rad, i.e. ≤ ~2 gray per camera pixel for the preset lenses.
inline double smooth_texture(const Vec3& n) {
  return 128.0 + 40.0 * std::sin(4.0 * n.x() + 1.0) * std::cos(3.0 * n.y()) + 30.0 * n.z() * n.x() +
         20.0 * std::sin(5.0 * n.z());
}

// Corner-rich: blobs of a 3-D product of sines, sharpened and blurred to a few pixels, with a slow
// shading on top so that patches are unique.
inline double corner_texture(const Vec3& n) {
  const double f = 45.0;
  const double s = std::sin(f * n.x() + 0.3) * std::sin(f * n.y() + 1.1) * std::sin(f * n.z() + 2.0);
  return 128.0 + 90.0 * std::tanh(6.0 * s) + 25.0 * std::sin(3.0 * n.x() + 2.0 * n.z());
}

// Where the ray of pixel uv of a camera at T_pano_cam meets the sphere, as a unit direction in P.
inline bool sphere_hit(const Camera& cam, const Transform& T_pano_cam, double radius_m, const Vec2& uv,
                       Vec3* n_pano) {
  Vec3 b;
  if (!cam.unproject(uv, &b)) return false;
  const Vec3 o = T_pano_cam.translation(), d = T_pano_cam.linear() * b;
  const double B = 2.0 * o.dot(d), C = o.squaredNorm() - radius_m * radius_m;
  const double s = 0.5 * (-B + std::sqrt(B * B - 4.0 * C));
  *n_pano = (o + s * d) / radius_m;
  return true;
}

// Camera image of the sphere: lift each pixel, intersect its ray with the sphere
// (|o + s·d| = r with o inside), evaluate the texture at the hit direction. `type` is CV_32FC1 or
// CV_8UC1 (rounded). Pixels that cannot be lifted are 0.
inline cv::Mat render_sphere(const Camera& cam, const Transform& T_pano_cam, double radius_m,
                             const std::function<double(const Vec3&)>& texture, int type) {
  cv::Mat img(cam.height_px(), cam.width_px(), CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      Vec3 b;
      if (!cam.unproject(Vec2(u, v), &b)) continue;
      const Vec3 o = T_pano_cam.translation(), d = T_pano_cam.linear() * b;
      const double B = 2.0 * o.dot(d), C = o.squaredNorm() - radius_m * radius_m;
      const double s = 0.5 * (-B + std::sqrt(B * B - 4.0 * C));
      img.at<float>(v, u) = static_cast<float>(texture((o + s * d) / radius_m));
    }
  }
  if (type == CV_32FC1) return img;
  cv::Mat out;
  img.convertTo(out, type);
  return out;
}

}  // namespace sb::test
