// One interface over every camera model: a Camera holds one model (a std::variant, dispatched with
// std::visit, no virtual calls) plus the image resolution and the field of view derived from both.
//
// Conventions: the camera frame is x right, y down, z along the optical axis. Pixel centres have
// integer coordinates, so the image covers [0, w−1] × [0, h−1] for `in_image` (Kalibr's rule).
// `project` reports whether the model can project the point (its domain), not whether the pixel
// falls in the image; `project_to_image` checks both. `unproject` returns a unit bearing and,
// on request, d(bearing)/d(uv) obtained from the projection Jacobian J at the bearing b by the
// implicit-function theorem: [J; bᵀ]·d(b) = [d(uv); 0] (bᵀd(b) = 0 because ‖b‖ = 1).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "spherebench/core/camera/double_sphere.h"
#include "spherebench/core/camera/eucm.h"
#include "spherebench/core/camera/fov.h"
#include "spherebench/core/camera/kannala_brandt4.h"
#include "spherebench/core/camera/mei.h"
#include "spherebench/core/camera/pinhole.h"

namespace sb {

using CameraModel =
    std::variant<Pinhole, PinholeRadtan, KannalaBrandt4, PinholeFov, Mei, MeiRadtan, DoubleSphere, Eucm>;

// Angles off the optical axis that a camera sees inside its image.
struct FieldOfView {
  double max_half_angle_rad = 0.0;    // largest off-axis angle of any ray landing in the image
  double min_half_angle_rad = 0.0;    // half-angle of the largest axis cone fully in the image
  double horizontal_rad = 0.0;        // full extent in the camera x-z plane through the axis
  double vertical_rad = 0.0;          // full extent in the camera y-z plane through the axis
  double model_max_angle_rad = 0.0;   // limit of the model's projection domain
};

class Camera {
 public:
  // Throws std::invalid_argument for a non-positive resolution.
  Camera(CameraModel model, int width_px, int height_px);

  // Builds the model named by Kalibr's camera_model + distortion_model (pinhole: none, radtan,
  // equidistant, fov; omni: none, radtan; ds: none; eucm: none). Throws std::invalid_argument that
  // names the offending field.
  static Camera from_kalibr(std::string_view camera_model, std::span<const double> intrinsics,
                            std::string_view distortion_model, std::span<const double> distortion,
                            int width_px, int height_px);

  bool project(const Vec3& p_cam, Vec2* uv_px, Mat23* d_uv_d_p = nullptr) const {
    return std::visit([&](const auto& m) { return m.project(p_cam, uv_px, d_uv_d_p); }, model_);
  }
  bool unproject(const Vec2& uv_px, Vec3* bearing_cam, Mat32* d_bearing_d_uv = nullptr) const;

  bool in_image(const Vec2& uv_px) const {
    return uv_px.x() >= 0.0 && uv_px.y() >= 0.0 && uv_px.x() <= width_px_ - 1.0 &&
           uv_px.y() <= height_px_ - 1.0;
  }
  bool project_to_image(const Vec3& p_cam, Vec2* uv_px, Mat23* d_uv_d_p = nullptr) const {
    return project(p_cam, uv_px, d_uv_d_p) && in_image(*uv_px);
  }
  bool unproject_from_image(const Vec2& uv_px, Vec3* bearing_cam,
                            Mat32* d_bearing_d_uv = nullptr) const {
    return in_image(uv_px) && unproject(uv_px, bearing_cam, d_bearing_d_uv);
  }

  // Batch forms: one dispatch, then a tight loop. valid[i] is 1 where the model succeeded.
  void project_batch(std::span<const Vec3> p_cam, std::span<Vec2> uv_px,
                     std::span<std::uint8_t> valid) const;
  void unproject_batch(std::span<const Vec2> uv_px, std::span<Vec3> bearing_cam,
                       std::span<std::uint8_t> valid) const;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  const FieldOfView& fov() const { return fov_; }
  const CameraModel& model() const { return model_; }
  // "pinhole-radtan", "omni-none", … (Kalibr's command-line model names).
  std::string_view model_name() const;
  std::string_view kalibr_camera_model() const;
  std::string_view kalibr_distortion_model() const;
  std::vector<double> intrinsics() const;
  std::vector<double> distortion() const;
  const FocalCenter& focal_center() const;
  // Angular resolution at the principal point: 1/‖d(bearing)/du‖ (pixels per radian).
  double pixels_per_radian() const;

 private:
  CameraModel model_;
  int width_px_ = 0, height_px_ = 0;
  FieldOfView fov_;
};

// Field of view of a camera, found by marching rays outwards from the axis along 360 azimuths plus
// the azimuths of the four image corners, and bisecting the edge of the image (or of the model's
// domain) to 1e-9 rad.
FieldOfView compute_field_of_view(const Camera& camera);

}  // namespace sb
