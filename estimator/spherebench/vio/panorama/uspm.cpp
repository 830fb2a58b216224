#include "spherebench/vio/panorama/uspm.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "spherebench/core/common/error.h"

namespace sb {

Uspm::Uspm(const Rig& rig, const PanoramaSpec& spec) : spec_(spec) {
  auto bad = [](const std::string& what) { throw InputError("panorama: " + what); };
  if (!(spec.radius_m > 0.0)) bad("radius_m must be > 0");
  if (!(spec.fov_h_rad > 0.0 && spec.fov_h_rad <= 2.0 * std::numbers::pi)) {
    bad("fov_h must be in (0, 360] deg");
  }
  if (!(spec.fov_v_rad > 0.0 && spec.fov_v_rad <= std::numbers::pi)) bad("fov_v must be in (0, 180] deg");
  if (spec.width_px <= 0 || spec.height_px <= 0) bad("width and height must be > 0");
  if (rig.cameras.empty()) bad("the rig has no cameras");
  if (spec.T_body_pano) {
    T_body_pano_ = *spec.T_body_pano;
  } else {
    T_body_pano_ = Transform::Identity();
    T_body_pano_.linear() = rig.cameras.front().T_body_cam().linear();
  }
  T_body_pano_ = nearest_rigid(T_body_pano_);
  const Transform T_pano_body = T_body_pano_.inverse(Eigen::Isometry);
  for (const RigCamera& rc : rig.cameras) {
    const Transform T_pano_cam = T_pano_body * rc.T_body_cam();
    const double dist = T_pano_cam.translation().norm();
    if (!(dist < spec.radius_m)) {
      std::ostringstream os;
      os << "radius_m = " << spec.radius_m << " m must exceed the distance from the panorama centre to "
         << "every camera centre (eq. 2), but " << rc.label << " is " << dist << " m away";
      bad(os.str());
    }
    T_pano_cam_.push_back(T_pano_cam);
    T_cam_pano_.push_back(T_pano_cam.inverse(Eigen::Isometry));
  }
}

Vec2 Uspm::pixel_from_direction(const Vec3& n, Mat23* d_uv_d_n) const {
  const double theta = std::atan2(n.x(), n.z());
  const double phi = std::asin(std::clamp(n.y(), -1.0, 1.0));
  const double su = spec_.width_px / spec_.fov_h_rad, sv = spec_.height_px / spec_.fov_v_rad;
  if (d_uv_d_n != nullptr) {
    const double h2 = n.x() * n.x() + n.z() * n.z();
    const double c = std::sqrt(std::max(1.0 - n.y() * n.y(), 0.0));
    *d_uv_d_n << su * n.z() / h2, 0.0, -su * n.x() / h2, 0.0, sv / c, 0.0;
  }
  return Vec2((theta / spec_.fov_h_rad + 0.5) * spec_.width_px - 0.5,
              (phi / spec_.fov_v_rad + 0.5) * spec_.height_px - 0.5);
}

Vec3 Uspm::direction_from_pixel(const Vec2& uv) const {
  const double theta = ((uv.x() + 0.5) / spec_.width_px - 0.5) * spec_.fov_h_rad;
  const double phi = ((uv.y() + 0.5) / spec_.height_px - 0.5) * spec_.fov_v_rad;
  const double c = std::cos(phi);
  return Vec3(c * std::sin(theta), std::sin(phi), c * std::cos(theta));
}

bool Uspm::in_panorama(const Vec2& uv) const {
  return uv.x() >= -0.5 && uv.x() < spec_.width_px - 0.5 && uv.y() >= -0.5 &&
         uv.y() < spec_.height_px - 0.5;
}

Vec2 Uspm::forward(int cam, const Vec3& bearing_cam, Mat23* d_uv_d_bearing) const {
  const Transform& T = T_pano_cam_[cam];
  const Mat3& R = T.linear();
  const Vec3& t = T.translation();
  const double len = bearing_cam.norm();
  const Vec3 b = bearing_cam / len;
  const Vec3 q = R * b;
  const double a = q.dot(t);
  const double root = std::sqrt(a * a - t.squaredNorm() + spec_.radius_m * spec_.radius_m);
  const double s = root - a;                                     // eq. 2
  const Vec3 p = q * s + t;                                      // eq. 1, ‖p‖ = r
  const Vec3 n = p / spec_.radius_m;                             // eq. 3
  Mat23 d_uv_d_n;
  const Vec2 uv = pixel_from_direction(n, d_uv_d_bearing ? &d_uv_d_n : nullptr);  // eqs. 4–5
  if (d_uv_d_bearing != nullptr) {
    // ds/db = (a/root − 1)·tᵀR; dp/db = R·s + q·ds/db; db/d(bearing) = (I − b bᵀ)/len.
    const Eigen::RowVector3d ds_db = (a / root - 1.0) * (t.transpose() * R);
    const Mat3 dp_db = R * s + q * ds_db;
    const Mat3 db_dbearing = (Mat3::Identity() - b * b.transpose()) / len;
    *d_uv_d_bearing = d_uv_d_n * (dp_db / spec_.radius_m) * db_dbearing;
  }
  return uv;
}

Vec3 Uspm::inverse(int cam, const Vec2& uv_pano) const {
  const Vec3 n = direction_from_pixel(uv_pano);
  return (T_cam_pano_[cam] * (spec_.radius_m * n)).normalized();
}

}  // namespace sb
