#include "spherebench/core/rig/ring_rig.h"

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void check(bool ok, const char* field, const std::string& expected, double got) {
  if (!ok) {
    throw InputError(std::string("ring rig: ") + field + ": expected " + expected + ", got " + format_shortest(got));
  }
}

}  // namespace

Rig make_ring_rig(const RingRigSpec& s) {
  check(s.cameras >= 1 && s.cameras <= 16, "cameras", "an integer in [1, 16]", s.cameras);
  check(s.yaw_spacing_deg > 0.0 && s.yaw_spacing_deg <= 360.0, "yaw_spacing_deg", "an angle in (0, 360]",
        s.yaw_spacing_deg);
  check(s.tilt_deg > -90.0 && s.tilt_deg < 90.0, "tilt_deg", "an angle in (-90, 90)", s.tilt_deg);
  check(s.fov_deg > 0.0 && s.fov_deg < 360.0, "fov_deg", "an angle in (0, 360)", s.fov_deg);
  check(s.radius_m >= 0.0 && std::isfinite(s.radius_m), "radius_m", "a distance >= 0", s.radius_m);
  check(s.width_px >= 16 && s.width_px <= 8192, "width_px", "an integer in [16, 8192]", s.width_px);
  check(s.height_px >= 16 && s.height_px <= 8192, "height_px", "an integer in [16, 8192]", s.height_px);
  const double f = 0.5 * s.width_px / (0.5 * s.fov_deg * kDeg);
  const std::array<double, 4> intrinsics{f, f, 0.5 * (s.width_px - 1), 0.5 * (s.height_px - 1)};
  const std::array<double, 4> distortion{0.0, 0.0, 0.0, 0.0};
  Rig rig;
  for (int k = 0; k < s.cameras; ++k) {
    const double yaw = k * s.yaw_spacing_deg * kDeg, tilt = s.tilt_deg * kDeg;
    const Vec3 forward(std::cos(yaw) * std::cos(tilt), std::sin(yaw) * std::cos(tilt), std::sin(tilt));
    const Vec3 up = Vec3::UnitZ();
    const Vec3 down = -(up - up.dot(forward) * forward).normalized();
    Mat3 R_body_cam;
    R_body_cam.col(0) = down.cross(forward);  // image right = y × z
    R_body_cam.col(1) = down;
    R_body_cam.col(2) = forward;
    Transform T_body_cam = Transform::Identity();
    T_body_cam.linear() = R_body_cam;
    T_body_cam.translation() = s.radius_m * Vec3(std::cos(yaw), std::sin(yaw), 0.0);
    const std::string label = "cam" + std::to_string(k);
    RigCamera c{label,
                Camera::from_kalibr("pinhole", intrinsics, "equidistant", distortion, s.width_px, s.height_px),
                T_body_cam.inverse(Eigen::Isometry),
                0.0,
                {},
                "/" + label + "/image_raw",
                std::nullopt};
    rig.cameras.push_back(std::move(c));
  }
  return rig;
}

}  // namespace sb
