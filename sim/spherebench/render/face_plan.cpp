#include "spherebench/render/face_plan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sb::sim {
namespace {

constexpr int kGuardPx = 2;
constexpr double kSingleFaceMaxRad = 60.0 * std::numbers::pi / 180.0;  // ~120° pinholes
constexpr double kBackFaceRad = 125.26 * std::numbers::pi / 180.0;    // atan2(√2, −1)
constexpr double kBorderMarginRad = 2.0 * std::numbers::pi / 180.0;

Mat3 axes(const Vec3& x, const Vec3& y, const Vec3& z) {
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

FaceSpec make_face(const Mat3& R_cam_face, double x_lo, double x_hi, double y_lo, double y_hi, double f) {
  const double guard = kGuardPx / f;
  FaceSpec s;
  s.R_cam_face = R_cam_face;
  s.px_per_tangent = f;
  s.x_lo = x_lo - guard;
  s.y_lo = y_lo - guard;
  s.width_px = static_cast<int>(std::ceil((x_hi - x_lo) * f)) + 2 * kGuardPx;
  s.height_px = static_cast<int>(std::ceil((y_hi - y_lo) * f)) + 2 * kGuardPx;
  return s;
}

// The tangent-plane bounding box of the image border (half a pixel outside the pixel centres).
FaceSpec border_face(const Camera& camera, double f) {
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
  const int w = camera.width_px(), h = camera.height_px();
  auto extend = [&](double u, double v) {
    Vec3 b;
    if (!camera.unproject(Vec2(u, v), &b) || b.z() <= 0.0) return;
    x_lo = std::min(x_lo, b.x() / b.z());
    x_hi = std::max(x_hi, b.x() / b.z());
    y_lo = std::min(y_lo, b.y() / b.z());
    y_hi = std::max(y_hi, b.y() / b.z());
  };
  for (int u = 0; u < w; ++u) {
    extend(u, -0.5);
    extend(u, h - 0.5);
  }
  for (int v = 0; v < h; ++v) {
    extend(-0.5, v);
    extend(w - 0.5, v);
  }
  return make_face(Mat3::Identity(), x_lo, x_hi, y_lo, y_hi, f);
}

}  // namespace

std::vector<FaceSpec> plan_faces(const Camera& camera, int supersample) {
  const double f = camera.pixels_per_radian() * supersample;
  const FieldOfView& fov = camera.fov();
  const double theta_need = std::min(fov.max_half_angle_rad + kBorderMarginRad, fov.model_max_angle_rad);
  std::vector<FaceSpec> faces;
  if (theta_need <= kSingleFaceMaxRad) {
    faces.push_back(border_face(camera, f));
    return faces;
  }
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  faces.push_back(make_face(Mat3::Identity(), -1, 1, -1, 1, f));
  // Side faces: local +x points to the camera's back. A ray θ off the camera axis reaches
  // x = −cot θ on the face's centre line and x = −√2·cot θ at its corners (y = ±1), so the crop
  // keeps x ≤ −cot θ below 90° and x ≤ −√2·cot θ beyond (cropping a wide lens at −cot θ would cut
  // off the image corners, which lie on the face diagonals).
  const double cot = 1.0 / std::tan(theta_need);
  const double x_max = std::min(1.0, theta_need <= 0.5 * std::numbers::pi ? -cot : -std::sqrt(2.0) * cot);
  for (const Mat3& R : {axes(-Z, Y, X), axes(-Z, -Y, -X), axes(-Z, -X, Y), axes(-Z, X, -Y)}) {
    faces.push_back(make_face(R, -1, x_max, -1, 1, f));
  }
  if (theta_need > kBackFaceRad) faces.push_back(make_face(axes(X, -Y, -Z), -1, 1, -1, 1, f));
  return faces;
}

int locate_on_faces(const std::vector<FaceSpec>& faces, const Vec3& d, Vec2* face_px, double* range_per_z) {
  int best = -1;
  double best_z = 0.0;
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
    const FaceSpec& s = faces[static_cast<std::size_t>(i)];
    const double z = s.R_cam_face.col(2).dot(d);
    if (!(z > best_z)) continue;
    const Vec3 df = s.R_cam_face.transpose() * d;
    const double x = df.x() / df.z(), y = df.y() / df.z();
    const double c = (x - s.x_lo) * s.px_per_tangent - 0.5, r = (y - s.y_lo) * s.px_per_tangent - 0.5;
    if (c < 0 || r < 0 || c > s.width_px - 1 || r > s.height_px - 1) continue;
    best = i;
    best_z = z;
    if (face_px) *face_px = Vec2(c, r);
    if (range_per_z) *range_per_z = d.norm() / df.z();
  }
  return best;
}

}  // namespace sb::sim
