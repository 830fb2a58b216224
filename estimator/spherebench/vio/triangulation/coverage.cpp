#include "spherebench/vio/triangulation/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Whole number of steps in span_deg, or InputError naming the option.
int steps_in(double span_deg, double step_deg, const char* name) {
  const double n = span_deg / step_deg;
  if (!(step_deg > 0.0) || !(std::abs(n - std::round(n)) < 1e-9) || n < 1.0) {
    throw InputError(std::string("coverage: ") + name + " " + format_shortest(step_deg) + " deg must divide " +
                     format_shortest(span_deg) + " deg into whole steps");
  }
  return static_cast<int>(std::round(n));
}

// What the rig sees of the point depth_m along a direction (rig frame): the cameras whose images
// it projects into (their indices in `cams`, their observations in `obs`) and, when two or more
// do, the triangulation of their exact pixels. The camera poses are computed once; the buffers
// are reserved for every camera, so a direction allocates nothing.
class RigViewer {
 public:
  RigViewer(const Rig& rig, const Mat3& R_body_rig, const CoverageOptions& o)
      : rig_(rig), R_body_rig_(R_body_rig), o_(o) {
    for (const RigCamera& c : rig.cameras) {
      T_body_cam_.push_back(c.T_body_cam());
      T_cam_body_.push_back(T_body_cam_.back().inverse(Eigen::Isometry));
    }
    t_.min_parallax_rad = o.min_parallax_deg * kDeg;
    obs.reserve(rig.cameras.size());
    cams.reserve(rig.cameras.size());
  }

  void view(const Vec3& direction_rig) {
    obs.clear();
    cams.clear();
    result = TriangulationResult{};
    const Vec3 p_body = R_body_rig_ * direction_rig * o_.depth_m;
    for (std::size_t k = 0; k < rig_.cameras.size(); ++k) {
      const Camera& camera = rig_.cameras[k].camera;
      Vec2 uv;
      if (!camera.project_to_image(T_cam_body_[k] * p_body, &uv)) continue;
      const std::optional<TriangulationObservation> ob =
          observation_from_pixel(camera, T_body_cam_[k], uv, o_.pixel_sigma_px);
      if (!ob) continue;
      obs.push_back(*ob);
      cams.push_back(static_cast<int>(k));
    }
    if (obs.size() >= 2) result = triangulate(obs, t_);
  }

  std::vector<TriangulationObservation> obs;
  std::vector<int> cams;
  TriangulationResult result;

 private:
  const Rig& rig_;
  Mat3 R_body_rig_;
  const CoverageOptions& o_;
  std::vector<Transform> T_body_cam_, T_cam_body_;
  TriangulationOptions t_;
};

}  // namespace

Vec3 coverage_direction(double azimuth_rad, double elevation_rad) {
  return Vec3(std::cos(elevation_rad) * std::cos(azimuth_rad), std::cos(elevation_rad) * std::sin(azimuth_rad),
              std::sin(elevation_rad));
}

CoveragePoint coverage_at(const Rig& rig, const Mat3& R_body_rig, const Vec3& direction_rig,
                          const CoverageOptions& o) {
  RigViewer v(rig, R_body_rig, o);
  v.view(direction_rig);
  CoveragePoint p;
  p.cameras_seeing = static_cast<int>(v.cams.size());
  p.triangulated = v.result.ok();
  p.depth_sigma_m = p.triangulated ? v.result.depth_sigma_m : std::numeric_limits<double>::quiet_NaN();
  return p;
}

Mat3 coverage_rig_frame(const Rig& rig, const std::optional<Vec3>& up_body) {
  if (rig.cameras.empty()) throw InputError("coverage: the rig has no cameras");
  Vec3 up = Vec3::Zero();
  if (up_body) {
    up = *up_body;
  } else {
    for (const RigCamera& c : rig.cameras) up -= c.T_body_cam().linear().col(1);
  }
  if (!(up.norm() > 1e-6)) {
    throw InputError("coverage: the cameras' image-down axes cancel out: no up direction (give one)");
  }
  up.normalize();
  const Vec3 axis0 = rig.cameras[0].T_body_cam().linear().col(2);
  Vec3 forward = axis0 - axis0.dot(up) * up;
  if (!(forward.norm() > 1e-6)) {
    throw InputError("coverage: cam0's optical axis is vertical: no forward direction on the horizon");
  }
  forward.normalize();
  Mat3 R;
  R.col(0) = forward;
  R.col(1) = up.cross(forward);
  R.col(2) = up;
  return R;
}

CoverageMap compute_coverage(const Rig& rig, const CoverageOptions& o) {
  if (!(o.depth_m > 0.0)) throw InputError("coverage: depth_m must be > 0, got " + format_shortest(o.depth_m));
  if (!(o.pixel_sigma_px > 0.0)) {
    throw InputError("coverage: pixel_sigma_px must be > 0, got " + format_shortest(o.pixel_sigma_px));
  }
  if (!(o.min_parallax_deg >= 0.0 && o.min_parallax_deg < 90.0)) {
    throw InputError("coverage: min_parallax_deg must be in [0, 90), got " + format_shortest(o.min_parallax_deg));
  }
  const int rows = steps_in(180.0, o.cell_deg, "cell_deg");
  const int cols = 2 * rows;
  const int horizon_steps = steps_in(360.0, o.horizon_step_deg, "horizon_step_deg");
  const std::size_t n = rig.cameras.size();

  CoverageMap m;
  m.width = cols;
  m.height = rows;
  m.R_body_rig = coverage_rig_frame(rig, o.up_body);
  m.depth_sigma_m.assign(static_cast<std::size_t>(rows * cols), std::numeric_limits<float>::quiet_NaN());
  m.cameras_seeing.assign(static_cast<std::size_t>(rows * cols), 0);
  m.overlap_sphere = Eigen::MatrixXd::Zero(static_cast<int>(n), static_cast<int>(n));
  m.overlap_horizon_deg = Eigen::MatrixXd::Zero(static_cast<int>(n), static_cast<int>(n));

  RigViewer v(rig, m.R_body_rig, o);

  const double cell = o.cell_deg * kDeg;
  double covered = 0.0, seen = 0.0;
  for (int r = 0; r < rows; ++r) {
    const double el_top = std::numbers::pi / 2 - r * cell, el_bottom = el_top - cell;
    const double solid = cell * (std::sin(el_top) - std::sin(el_bottom)) / (4.0 * std::numbers::pi);
    const double el = 0.5 * (el_top + el_bottom);
    for (int c = 0; c < cols; ++c) {
      const double az = -std::numbers::pi + (c + 0.5) * cell;
      v.view(coverage_direction(az, el));
      const std::size_t idx = static_cast<std::size_t>(r * cols + c);
      m.cameras_seeing[idx] = static_cast<std::uint8_t>(std::min<std::size_t>(v.cams.size(), 255));
      if (!v.cams.empty()) seen += solid;
      for (std::size_t a = 0; a < v.cams.size(); ++a) {
        for (std::size_t b = a; b < v.cams.size(); ++b) m.overlap_sphere(v.cams[a], v.cams[b]) += solid;
      }
      if (v.result.ok()) {
        m.depth_sigma_m[idx] = static_cast<float>(v.result.depth_sigma_m);
        covered += solid;
      }
    }
  }
  m.overlap_sphere = m.overlap_sphere.selfadjointView<Eigen::Upper>();
  m.sphere_fraction = covered;
  m.sphere_seen_fraction = seen;

  const double step = o.horizon_step_deg * kDeg;
  int on_horizon = 0;
  std::vector<double> sigmas;
  for (int s = 0; s < horizon_steps; ++s) {
    const double az = -std::numbers::pi + (s + 0.5) * step;
    v.view(coverage_direction(az, 0.0));
    for (std::size_t a = 0; a < v.cams.size(); ++a) {
      for (std::size_t b = a; b < v.cams.size(); ++b) m.overlap_horizon_deg(v.cams[a], v.cams[b]) += o.horizon_step_deg;
    }
    if (v.result.ok()) {
      ++on_horizon;
      sigmas.push_back(v.result.depth_sigma_m);
    }
  }
  m.overlap_horizon_deg = m.overlap_horizon_deg.selfadjointView<Eigen::Upper>();
  m.horizon_fraction = static_cast<double>(on_horizon) / horizon_steps;
  if (sigmas.empty()) {
    m.horizon_median_depth_sigma_m = std::numeric_limits<double>::quiet_NaN();
  } else {
    std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<long>(sigmas.size() / 2), sigmas.end());
    m.horizon_median_depth_sigma_m = sigmas[sigmas.size() / 2];
  }
  return m;
}

}  // namespace sb
