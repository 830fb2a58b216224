#include "spherebench/core/rig/random_rig.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "spherebench/core/common/counter_rng.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Streams of the draws: one per camera for its model, lens and attitude, one for the rig's size
// and each camera's position.
constexpr std::uint64_t kStreamRig = 0;
constexpr std::uint64_t kStreamCamera = 1;      // + camera index
constexpr std::uint64_t kStreamPosition = 101;  // + camera index
constexpr int kDistortionRetries = 32;
constexpr int kPositionRetries = 4096;

void check(bool ok, const char* field, const std::string& expected, double got) {
  if (!ok) {
    throw InputError(std::string("random rig: ") + field + ": expected " + expected + ", got " +
                     format_shortest(got));
  }
}

// Uniform draws for one (seed, stream, lane): the k-th call returns sample k.
class Draws {
 public:
  Draws(std::uint64_t seed, std::uint64_t stream, std::uint64_t lane) : seed_(seed), stream_(stream), lane_(lane) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * uniform_open01(counter_hash(seed_, stream_, index_++, lane_));
  }
  int integer(int lo, int hi) {  // [lo, hi]
    const int v = lo + static_cast<int>(std::floor(uniform(0.0, 1.0) * (hi - lo + 1)));
    return std::min(v, hi);
  }

 private:
  std::uint64_t seed_, stream_, lane_;
  std::uint64_t index_ = 0;
};

struct Lens {
  std::string camera_model, distortion_model;
  std::vector<double> shape;       // model parameters before the focal/centre block (xi, alpha, …)
  std::vector<double> distortion;  // as Kalibr orders them
  double hfov_deg = 0.0;
  bool pinhole = false;            // a perspective lens: images 4:3
};

Lens draw_lens(int model, Draws& d) {
  Lens l;
  switch (model) {
    case 0:  // pinhole-none
      l = {"pinhole", "none", {}, {}, d.uniform(60, 110), true};
      break;
    case 1:  // pinhole-radtan: barrel distortion as in EuRoC's (k1 −0.28) and milder
      l = {"pinhole", "radtan", {}, {}, d.uniform(60, 100), true};
      l.distortion = {d.uniform(-0.3, 0.05), d.uniform(-0.02, 0.1), d.uniform(-5e-4, 5e-4), d.uniform(-5e-4, 5e-4)};
      break;
    case 2:  // pinhole-equi (Kannala–Brandt)
      l = {"pinhole", "equidistant", {}, {}, d.uniform(120, 220), false};
      l.distortion = {d.uniform(-0.05, 0.05), d.uniform(-0.02, 0.02), d.uniform(-0.005, 0.005), d.uniform(-0.005, 0.005)};
      break;
    case 3:  // pinhole-fov
      l = {"pinhole", "fov", {}, {d.uniform(0.6, 1.1)}, d.uniform(90, 170), false};
      break;
    case 4:  // omni-none (Mei)
      l = {"omni", "none", {d.uniform(0.6, 1.8)}, {}, d.uniform(140, 220), false};
      break;
    case 5:  // omni-radtan
      l = {"omni", "radtan", {d.uniform(0.6, 1.8)}, {}, d.uniform(140, 200), false};
      l.distortion = {d.uniform(-0.1, 0.1), d.uniform(-0.05, 0.05), d.uniform(-2e-4, 2e-4), d.uniform(-2e-4, 2e-4)};
      break;
    case 6:  // ds: TUM-VI's refit is xi −0.17, alpha 0.59
      l = {"ds", "none", {d.uniform(-0.3, 0.1), d.uniform(0.5, 0.65)}, {}, d.uniform(150, 250), false};
      break;
    default:  // eucm
      l = {"eucm", "none", {d.uniform(0.5, 0.7), d.uniform(0.8, 1.3)}, {}, d.uniform(150, 230), false};
      break;
  }
  return l;
}

Camera make_camera(const Lens& l, double f, double cx, double cy, int w, int h) {
  std::vector<double> intrinsics = l.shape;
  intrinsics.insert(intrinsics.end(), {f, f, cx, cy});
  return Camera::from_kalibr(l.camera_model, intrinsics, l.distortion_model, l.distortion, w, h);
}

}  // namespace

bool lens_is_one_to_one(const Camera& c, bool whole_image) {
  const double max_angle = c.fov().model_max_angle_rad;
  const Vec2 centre(c.focal_center().cx(), c.focal_center().cy());
  for (int a = 0; a < 16; ++a) {
    const double az = a * std::numbers::pi / 8.0;
    double last_radius = -1.0;
    for (double theta = 0.25 * kDeg; theta < max_angle; theta += 0.25 * kDeg) {
      const Vec3 ray(std::sin(theta) * std::cos(az), std::sin(theta) * std::sin(az), std::cos(theta));
      Vec2 uv;
      if (!c.project(ray, &uv)) return false;
      if (!c.in_image(uv)) break;
      const double radius = (uv - centre).norm();
      if (!(radius > last_radius)) return false;
      last_radius = radius;
      Vec3 back;  // unit vectors: the chord is the angle to within 1e-18 here
      if (!c.unproject(uv, &back) || (back - ray).norm() > 1e-9) return false;
    }
  }
  if (whole_image) {
    const double w = c.width_px() - 1.0, h = c.height_px() - 1.0;
    for (const Vec2& uv : {Vec2(0, 0), Vec2(w, 0), Vec2(0, h), Vec2(w, h), Vec2(0, 0.5 * h), Vec2(w, 0.5 * h),
                           Vec2(0.5 * w, 0), Vec2(0.5 * w, h)}) {
      Vec3 b;
      if (!c.unproject(uv, &b)) return false;
    }
  }
  return true;
}

namespace {

Camera draw_camera(const RandomRigSpec& s, int k) {
  const std::uint64_t stream = kStreamCamera + static_cast<std::uint64_t>(k);
  Draws d(s.seed, stream, 0);
  const int model = d.integer(0, static_cast<int>(kRandomRigModels.size()) - 1);
  const int width = 8 * static_cast<int>(std::lround(d.uniform(s.min_width_px, s.max_width_px) / 8.0));
  const bool square = d.uniform(0, 1) < 0.5;
  const double cx_offset = d.uniform(-0.02, 0.02), cy_offset = d.uniform(-0.02, 0.02);
  for (int retry = 0; retry <= kDistortionRetries; ++retry) {
    Draws lens_draws(s.seed, stream, 1 + static_cast<std::uint64_t>(retry));
    Lens lens = draw_lens(model, lens_draws);
    if (retry == kDistortionRetries) std::fill(lens.distortion.begin(), lens.distortion.end(), 0.0);
    const int w = std::clamp(width, s.min_width_px, s.max_width_px);
    const int h = (lens.pinhole || !square) ? 2 * static_cast<int>(std::lround(0.375 * w)) : w;
    // r₁(θ): the image radius at unit focal length and a centred principal point.
    const Camera unit = make_camera(lens, 1.0, 0.0, 0.0, 16, 16);
    const double half = std::min(0.5 * lens.hfov_deg * kDeg, 0.95 * unit.fov().model_max_angle_rad);
    Vec2 uv1;
    if (!unit.project(Vec3(std::sin(half), 0.0, std::cos(half)), &uv1) || !(uv1.x() > 0.0)) continue;
    const double f = 0.5 * w / uv1.x();
    const double cx = 0.5 * (w - 1) + cx_offset * w, cy = 0.5 * (h - 1) + cy_offset * h;
    Camera c = make_camera(lens, f, cx, cy, w, h);
    if (lens_is_one_to_one(c, lens.pinhole)) return c;
  }
  throw InputError("random rig: seed " + std::to_string(s.seed) + ": camera " + std::to_string(k) +
                   " has no one-to-one lens after " + std::to_string(kDistortionRetries) + " draws");
}

Mat3 draw_attitude(const RandomRigSpec& s, int k) {
  Draws d(s.seed, kStreamCamera + static_cast<std::uint64_t>(k), 1000);
  const double yaw = d.uniform(0, 360) * kDeg;
  const double pitch_kind = d.uniform(0, 1);
  const double pitch = (pitch_kind < 1.0 / 6.0 ? 90.0 : pitch_kind < 2.0 / 6.0 ? -90.0 : d.uniform(-90, 90)) * kDeg;
  const double roll = d.uniform(-180, 180) * kDeg;
  const Vec3 forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  Vec3 down = -Vec3::UnitZ() + forward.z() * forward;  // world-down minus its component along the axis
  if (down.norm() < 1e-6) down = -Vec3(std::cos(yaw), std::sin(yaw), 0.0);
  down.normalize();
  const Vec3 right = down.cross(forward);
  // Roll: turn the image axes about the optical axis.
  const Vec3 down_rolled = std::cos(roll) * down - std::sin(roll) * right;
  Mat3 R_body_cam;
  R_body_cam.col(1) = down_rolled;
  R_body_cam.col(2) = forward;
  R_body_cam.col(0) = down_rolled.cross(forward);
  return R_body_cam;
}

std::vector<Vec3> draw_positions(const RandomRigSpec& s, int n) {
  Draws rig(s.seed, kStreamRig, 0);
  const double lo = std::log(s.min_baseline_m), hi = std::log(0.5 * s.max_baseline_m);
  double radius = std::exp(rig.uniform(lo, std::max(lo, hi)));
  std::vector<Vec3> p;
  for (int k = 0; k < n; ++k) {
    Draws d(s.seed, kStreamPosition + static_cast<std::uint64_t>(k), 0);
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 256 == 0) radius = std::min(1.1 * radius, 0.5 * s.max_baseline_m);
      if (attempt >= kPositionRetries) {
        throw InputError("random rig: seed " + std::to_string(s.seed) + ": no room for camera " + std::to_string(k) +
                         " at min_baseline_m " + format_shortest(s.min_baseline_m));
      }
      Vec3 x(d.uniform(-1, 1), d.uniform(-1, 1), d.uniform(-1, 1));
      if (x.squaredNorm() > 1.0) continue;
      x *= radius;
      bool clear = true;
      for (const Vec3& q : p) clear = clear && (q - x).norm() >= s.min_baseline_m;
      if (clear) {
        p.push_back(x);
        break;
      }
    }
  }
  return p;
}

}  // namespace

Rig make_random_rig(const RandomRigSpec& s) {
  check(s.min_cameras >= 1 && s.min_cameras <= 16, "min_cameras", "an integer in [1, 16]", s.min_cameras);
  check(s.max_cameras >= s.min_cameras && s.max_cameras <= 16, "max_cameras", "an integer in [min_cameras, 16]",
        s.max_cameras);
  check(s.min_baseline_m > 0.0 && std::isfinite(s.min_baseline_m), "min_baseline_m", "a distance > 0 m",
        s.min_baseline_m);
  check(s.max_baseline_m >= 2.0 * s.min_baseline_m && std::isfinite(s.max_baseline_m), "max_baseline_m",
        "a distance >= 2 x min_baseline_m", s.max_baseline_m);
  check(s.min_width_px >= 64 && s.min_width_px <= 4096, "min_width_px", "an integer in [64, 4096]", s.min_width_px);
  check(s.max_width_px >= s.min_width_px && s.max_width_px <= 4096, "max_width_px",
        "an integer in [min_width_px, 4096]", s.max_width_px);
  Draws rig_draws(s.seed, kStreamRig, 1);
  const int n = rig_draws.integer(s.min_cameras, s.max_cameras);
  const std::vector<Vec3> positions = draw_positions(s, n);
  Rig rig;
  for (int k = 0; k < n; ++k) {
    Transform T_body_cam = Transform::Identity();
    T_body_cam.linear() = draw_attitude(s, k);
    T_body_cam.translation() = positions[static_cast<std::size_t>(k)];
    const std::string label = "cam" + std::to_string(k);
    rig.cameras.push_back(RigCamera{label, draw_camera(s, k), T_body_cam.inverse(Eigen::Isometry), 0.0, {},
                                    "/" + label + "/image_raw", std::nullopt});
  }
  return rig;
}

}  // namespace sb
