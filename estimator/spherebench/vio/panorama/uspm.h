// Unified Spherical Panorama Model (Sphere-VIO §III-A): every camera of a rig maps onto one sphere
// of radius r centred on a virtual panorama frame P, and the sphere onto an equirectangular image.
//
// Forward, camera k bearing b̂ → panorama pixel (eqs. 1–5): q = R_pano_cam·b̂, s from eq. 2,
// p = q·s + t_pano_cam with ‖p‖ = r, n = p/r (eq. 3), azimuth θ = atan2(n_x, n_z) and elevation
// φ = asin(n_y) (eq. 4, with atan2 so that the full 360° works), pixel from eq. 5. Inverse:
// pixel → (θ, φ) → n = (cos φ sin θ, sin φ, cos φ cos θ) → bearing ∝ R_cam_pano·r·n + t_cam_pano.
// Erratum: the paper's inverse writes x = |cos φ| cos θ, z = |cos φ| sin θ, which does not invert
// its own forward θ = atan(x/z); the inverse here does, and tests prove it.
// Frame P is camera-like: z forward (θ = 0), x right, y down (φ < 0 is up). Pixel centres have
// integer coordinates, so eq. 5 becomes u = (θ/θ_h + ½)·W − ½ and the W columns span exactly θ_h
// (likewise v). Eq. 2 needs every camera centre inside the sphere, ‖t_pano_cam‖ < r.
#pragma once

#include <numbers>
#include <optional>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/rig/rig.h"

namespace sb {

struct PanoramaSpec {
  double radius_m = 5.0;                     // r, the sphere radius (the assumed scene depth)
  double fov_h_rad = 2.0 * std::numbers::pi;  // θ_h, the azimuth span (≤ 2π)
  double fov_v_rad = std::numbers::pi;        // φ_v, the elevation span (≤ π)
  int width_px = 1536;
  int height_px = 768;
  // Pose of P in the body frame. Unset: P at the body origin, oriented like cam0 (z along cam0's
  // optical axis, y along cam0's down), so the panorama is centred on cam0's view.
  std::optional<Transform> T_body_pano;
};

class Uspm {
 public:
  // Throws InputError when the spec is invalid or a camera centre is not inside the sphere.
  Uspm(const Rig& rig, const PanoramaSpec& spec);

  // Eqs. 1–5: bearing in camera `cam` (any length; it is normalised) → panorama pixel, with
  // d(uv)/d(bearing) (2×3) on request. Defined for every direction.
  Vec2 forward(int cam, const Vec3& bearing_cam, Mat23* d_uv_d_bearing = nullptr) const;
  // The inverse operator: panorama pixel → unit bearing in camera `cam` of the sphere point there.
  Vec3 inverse(int cam, const Vec2& uv_pano) const;

  // The equirectangular part alone: unit direction in P ↔ panorama pixel (eqs. 4–5).
  Vec2 pixel_from_direction(const Vec3& n_pano, Mat23* d_uv_d_n = nullptr) const;
  Vec3 direction_from_pixel(const Vec2& uv_pano) const;
  // Whether a pixel lies in [−½, W−½) × [−½, H−½), the area the panorama's pixels cover.
  bool in_panorama(const Vec2& uv_pano) const;

  int num_cameras() const { return static_cast<int>(T_pano_cam_.size()); }
  const PanoramaSpec& spec() const { return spec_; }
  const Transform& T_body_pano() const { return T_body_pano_; }
  const Transform& T_pano_cam(int cam) const { return T_pano_cam_[cam]; }
  const Transform& T_cam_pano(int cam) const { return T_cam_pano_[cam]; }

 private:
  PanoramaSpec spec_;
  Transform T_body_pano_;
  std::vector<Transform> T_pano_cam_, T_cam_pano_;
};

}  // namespace sb
