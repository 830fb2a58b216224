#include "spherebench/vio/frontend/pano_geometry.h"

#include <cmath>
#include <numbers>

#include "spherebench/vio/panorama/pano_stitcher.h"

namespace sb::frontend {

PanoGeometry::PanoGeometry(const Rig& rig, const Uspm& uspm, const cv::Mat& source_camera)
    : rig_(rig), uspm_(uspm), source_(source_camera) {
  wraps_ = uspm.spec().fov_h_rad >= 2.0 * std::numbers::pi - 1e-12;
}

Vec2 PanoGeometry::wrap(const Vec2& uv_pano) const {
  if (!wraps_) return uv_pano;
  const double w = source_.cols;
  return Vec2(uv_pano.x() - w * std::floor((uv_pano.x() + 0.5) / w), uv_pano.y());
}

int PanoGeometry::source_at(const Vec2& uv_pano) const {
  const Vec2 uv = wrap(uv_pano);
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  if (v < 0 || v >= source_.rows || u < 0 || u >= source_.cols) return -1;
  const std::uint8_t s = source_.at<std::uint8_t>(v, u);
  return s == PanoramaStitcher::kNoCamera ? -1 : s;
}

bool PanoGeometry::lift(const Vec2& uv_pano, PanoRay* ray) const {
  const int cam = source_at(uv_pano);
  if (cam < 0) return false;
  ray->cam = cam;
  ray->bearing_cam = uspm_.inverse(cam, wrap(uv_pano));
  return true;
}

bool PanoGeometry::project(const Vec3& p_pano, PanoProjection* out) const {
  for (int k = 0; k < uspm_.num_cameras(); ++k) {
    const Vec3 p_cam = uspm_.T_cam_pano(k) * p_pano;
    Vec2 uv_cam;
    if (!rig_.cameras[k].camera.project_to_image(p_cam, &uv_cam)) continue;
    const Vec2 uv = wrap(uspm_.forward(k, p_cam));
    if (!uspm_.in_panorama(uv) || source_at(uv) != k) continue;
    out->uv_pano = uv;
    out->cam = k;
    out->uv_cam = uv_cam;
    return true;
  }
  return false;
}

Vec3 PanoGeometry::point(const PanoRay& ray, double range_m) const {
  return uspm_.T_pano_cam(ray.cam) * (range_m * ray.bearing_cam);
}

double PanoGeometry::pixel_angle_rad() const { return uspm_.spec().fov_h_rad / uspm_.spec().width_px; }

}  // namespace sb::frontend
