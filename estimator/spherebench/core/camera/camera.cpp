#include "spherebench/core/camera/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sb {

Camera::Camera(CameraModel model, int width_px, int height_px)
    : model_(std::move(model)), width_px_(width_px), height_px_(height_px) {
  if (width_px <= 0 || height_px <= 0) {
    std::ostringstream os;
    os << "resolution: expected [width, height] with both > 0, got [" << width_px << ", "
       << height_px << "]";
    throw std::invalid_argument(os.str());
  }
  fov_ = compute_field_of_view(*this);
}

Camera Camera::from_kalibr(std::string_view camera_model, std::span<const double> intrinsics,
                           std::string_view distortion_model, std::span<const double> distortion,
                           int width_px, int height_px) {
  auto bad_distortion = [&](std::string_view allowed) {
    std::ostringstream os;
    os << "distortion_model: '" << distortion_model << "' is not supported with camera_model '"
       << camera_model << "', expected one of: " << allowed;
    return std::invalid_argument(os.str());
  };
  // The model is built (and validated) before the resolution, so errors name the model first.
  if (camera_model == "pinhole") {
    if (distortion_model == "none") return Camera(Pinhole(intrinsics, distortion), width_px, height_px);
    if (distortion_model == "radtan") return Camera(PinholeRadtan(intrinsics, distortion), width_px, height_px);
    if (distortion_model == "equidistant") return Camera(KannalaBrandt4(intrinsics, distortion), width_px, height_px);
    if (distortion_model == "fov") return Camera(PinholeFov(intrinsics, distortion), width_px, height_px);
    throw bad_distortion("none, radtan, equidistant, fov");
  }
  if (camera_model == "omni") {
    if (distortion_model == "none") return Camera(Mei(intrinsics, distortion), width_px, height_px);
    if (distortion_model == "radtan") return Camera(MeiRadtan(intrinsics, distortion), width_px, height_px);
    throw bad_distortion("none, radtan");
  }
  if (camera_model == "ds") {
    if (distortion_model == "none") return Camera(DoubleSphere(intrinsics, distortion), width_px, height_px);
    throw bad_distortion("none");
  }
  if (camera_model == "eucm") {
    if (distortion_model == "none") return Camera(Eucm(intrinsics, distortion), width_px, height_px);
    throw bad_distortion("none");
  }
  std::ostringstream os;
  os << "camera_model: unknown '" << camera_model << "', expected one of: pinhole, omni, ds, eucm";
  throw std::invalid_argument(os.str());
}

bool Camera::unproject(const Vec2& uv_px, Vec3* bearing_cam, Mat32* d_bearing_d_uv) const {
  const bool ok =
      std::visit([&](const auto& m) { return m.unproject(uv_px, bearing_cam); }, model_);
  if (!ok || d_bearing_d_uv == nullptr) return ok;
  Vec2 uv_check;
  Mat23 J;
  if (!project(*bearing_cam, &uv_check, &J)) return false;
  Mat3 M;
  M.topRows<2>() = J;
  M.row(2) = bearing_cam->transpose();
  const Mat3 Minv = M.inverse();
  *d_bearing_d_uv = Minv.leftCols<2>();
  return std::isfinite(d_bearing_d_uv->sum());
}

void Camera::project_batch(std::span<const Vec3> p_cam, std::span<Vec2> uv_px,
                           std::span<std::uint8_t> valid) const {
  if (uv_px.size() < p_cam.size() || valid.size() < p_cam.size()) {
    throw std::invalid_argument("project_batch: output spans are shorter than the input");
  }
  std::visit(
      [&](const auto& m) {
        const std::size_t n = p_cam.size();
        for (std::size_t i = 0; i < n; ++i) valid[i] = m.project(p_cam[i], &uv_px[i]) ? 1 : 0;
      },
      model_);
}

void Camera::unproject_batch(std::span<const Vec2> uv_px, std::span<Vec3> bearing_cam,
                             std::span<std::uint8_t> valid) const {
  if (bearing_cam.size() < uv_px.size() || valid.size() < uv_px.size()) {
    throw std::invalid_argument("unproject_batch: output spans are shorter than the input");
  }
  std::visit(
      [&](const auto& m) {
        const std::size_t n = uv_px.size();
        std::size_t i = 0;
        // Iterative models provide a four-lane form that overlaps the Newton latency of four points.
        if constexpr (requires(const Vec2* u, Vec3* b, bool* ok) { m.unproject4(u, b, ok); }) {
          bool ok[4];
          for (; i + 4 <= n; i += 4) {
            m.unproject4(&uv_px[i], &bearing_cam[i], ok);
            for (int l = 0; l < 4; ++l) valid[i + l] = ok[l] ? 1 : 0;
          }
        }
        for (; i < n; ++i) valid[i] = m.unproject(uv_px[i], &bearing_cam[i]) ? 1 : 0;
      },
      model_);
}

std::string_view Camera::model_name() const {
  return std::visit([](const auto& m) -> std::string_view { return m.kName; }, model_);
}
std::string_view Camera::kalibr_camera_model() const {
  return std::visit([](const auto& m) -> std::string_view { return m.kKalibrCameraModel; }, model_);
}
std::string_view Camera::kalibr_distortion_model() const {
  return std::visit([](const auto& m) -> std::string_view { return m.kKalibrDistortionModel; },
                    model_);
}
std::vector<double> Camera::intrinsics() const {
  return std::visit([](const auto& m) { return m.intrinsics(); }, model_);
}
std::vector<double> Camera::distortion() const {
  return std::visit([](const auto& m) { return m.distortion(); }, model_);
}
const FocalCenter& Camera::focal_center() const {
  return std::visit([](const auto& m) -> const FocalCenter& { return m.focal_center(); }, model_);
}

double Camera::pixels_per_radian() const {
  const FocalCenter& k = focal_center();
  Vec3 b;
  Mat32 J;
  if (!unproject(Vec2(k.cx(), k.cy()), &b, &J)) return k.fx();
  return 1.0 / J.col(0).norm();
}

FieldOfView compute_field_of_view(const Camera& camera) {
  constexpr int kAzimuths = 360;
  constexpr double kStep = 0.5 * std::numbers::pi / 180.0;
  const double model_max =
      std::visit([](const auto& m) { return m.max_angle_rad(); }, camera.model());
  auto ray = [](double theta, double psi) {
    return Vec3(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
  };
  auto sees = [&](double theta, double psi) {
    Vec2 uv;
    return camera.project_to_image(ray(theta, psi), &uv);
  };
  // Edge angle along one azimuth: march, then bisect between the last seen and first unseen ray.
  auto edge = [&](double psi) {
    if (!sees(0.0, psi)) return 0.0;
    double lo = 0.0;
    double hi = model_max;
    for (double t = kStep; t < model_max; t += kStep) {
      if (!sees(t, psi)) {
        hi = t;
        break;
      }
      lo = t;
    }
    if (hi == model_max && sees(std::nextafter(model_max, 0.0), psi)) return model_max;
    while (hi - lo > 1e-9) {
      const double mid = 0.5 * (lo + hi);
      (sees(mid, psi) ? lo : hi) = mid;
    }
    return lo;
  };
  FieldOfView fov;
  fov.model_max_angle_rad = model_max;
  fov.min_half_angle_rad = model_max;
  std::vector<double> azimuths;
  for (int i = 0; i < kAzimuths; ++i) azimuths.push_back(2.0 * std::numbers::pi * i / kAzimuths);
  // The image corners are where the largest angles usually are: add their exact azimuths.
  const double w = camera.width_px() - 1.0, h = camera.height_px() - 1.0;
  for (const Vec2& corner : {Vec2(0, 0), Vec2(w, 0), Vec2(0, h), Vec2(w, h)}) {
    Vec3 b;
    if (camera.unproject(corner, &b) && std::hypot(b.x(), b.y()) > 0.0) {
      azimuths.push_back(std::atan2(b.y(), b.x()));
    }
  }
  for (const double psi : azimuths) {
    const double e = edge(psi);
    fov.max_half_angle_rad = std::max(fov.max_half_angle_rad, e);
    fov.min_half_angle_rad = std::min(fov.min_half_angle_rad, e);
  }
  const double pi = std::numbers::pi;
  fov.horizontal_rad = edge(0.0) + edge(pi);
  fov.vertical_rad = edge(0.5 * pi) + edge(1.5 * pi);
  return fov;
}

}  // namespace sb
