// Exact equivalences between camera models, both directions, over grids of rays and pixels that
// reach beyond 90° off-axis wherever the models allow it:
//   EUCM(α, β = 1, f)      = Mei(ξ = α/(1 − α), f/(1 − α)):  α ρ + (1 − α) z = (1 − α)(z + ξ‖p‖)
//                             with ρ = ‖p‖, and the domains z > −w‖p‖ coincide (w = ξ for ξ ≤ 1,
//                             i.e. α ≤ 0.5, else 1/ξ = (1 − α)/α);
//   DS(ξ = 0, α, f)        = EUCM(α, β = 1, f):  d2 = ‖p‖ and the DS domain weight w2 = w1;
//   pinhole-radtan(0, 0, 0, 0) = pinhole;
//   Mei(ξ = 0)             = pinhole:  z + 0·‖p‖ = z and the domain is z > 0;
//   KB4(0, 0, 0, 0)        = the equidistant model r_px = f·θ (written out here, up to 179°).
// Each pair is compared on the same rays (project) and on the same pixels (unproject); both
// models must agree on where they are defined.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>

#include "camera/ray_grid.h"
#include "spherebench/core/camera/camera.h"

namespace sb {
namespace {

using test::for_each_ray;
using V = std::vector<double>;

Camera make(std::string_view model, V intrinsics, std::string_view distortion_model = "none", V distortion = {}) {
  return Camera::from_kalibr(model, intrinsics, distortion_model, distortion, 1280, 1024);
}

// A model as two functions, so that a written-out model can stand on either side.
struct Side {
  std::function<bool(const Vec3&, Vec2*)> project;
  std::function<bool(const Vec2&, Vec3*)> unproject;
};
Side side(const Camera& c) {
  return {[&c](const Vec3& p, Vec2* uv) { return c.project(p, uv); },
          [&c](const Vec2& uv, Vec3* b) { return c.unproject(uv, b); }};
}

struct Figures {
  double worst_px = 0.0, worst_rel = 0.0, max_radius = 0.0, worst_rad = 0.0;
  int rays = 0;
};

// Rays up to theta_max (at depths 0.3–10 m) must project to the same pixel in both; the pixels
// of those rays, and a ring of pixels 1.2x farther out than the outermost ray's, must lift to the
// same bearing in both, or be refused by both.
Figures compare(const Side& a, const Side& b, double theta_max, const std::string& what) {
  Figures f;
  std::vector<Vec2> pixels;
  for_each_ray(theta_max, 60, 48, [&](const Vec3& r, double theta, int index) {
    const Vec3 p = (0.3 + 1.2 * (index % 9)) * r;
    Vec2 uv_a, uv_b;
    const bool ok_a = a.project(p, &uv_a), ok_b = b.project(p, &uv_b);
    ASSERT_TRUE(ok_a) << what << " theta " << theta;
    ASSERT_TRUE(ok_b) << what << " theta " << theta;
    f.worst_px = std::max(f.worst_px, (uv_a - uv_b).norm());
    pixels.push_back(uv_a);
    if (index > 0) {
      const double radius = (uv_a - pixels.front()).norm();
      f.worst_rel = std::max(f.worst_rel, (uv_a - uv_b).norm() / radius);
      f.max_radius = std::max(f.max_radius, radius);
    }
    ++f.rays;
  });
  const Vec2 centre = pixels.front();  // the axis ray's pixel: the principal point
  const std::size_t n = pixels.size();
  for (std::size_t i = n - 48; i < n; ++i) pixels.push_back(centre + 1.2 * (pixels[i] - centre));
  for (const Vec2& uv : pixels) {
    Vec3 b_a, b_b;
    const bool ok_a = a.unproject(uv, &b_a), ok_b = b.unproject(uv, &b_b);
    EXPECT_EQ(ok_a, ok_b) << what << " uv " << uv.transpose();
    if (ok_a && ok_b) f.worst_rad = std::max(f.worst_rad, (b_a - b_b).norm());
  }
  return f;
}

// The models differ only in the order of the same floating-point operations (and, for the
// focal-length form, one extra division), so pixels agree to a few ulps of their distance from the
// principal point, amplified near an unbounded domain edge where the denominator cancels
// (measured ≤ 1.0e-14 of that distance; 1e-13 leaves 10x), and, where that distance is largest
// (~5e4 px), within 1e-9 px; bearings agree to a few ulps (measured ≤ 8.4e-15 rad near the
// bounded domain edges, ≤ 1e-15 rad elsewhere; 4e-14 rad leaves ~5x).
constexpr double kTolRelative = 1e-13, kTolPx = 1e-9, kTolRad = 4e-14;

void expect_equivalent(const Side& a, const Side& b, double theta_max, const std::string& what) {
  const Figures f = compare(a, b, theta_max, what);
  EXPECT_LT(f.worst_rel, kTolRelative) << what;
  EXPECT_LT(f.worst_px, kTolPx) << what;
  EXPECT_LT(f.worst_rad, kTolRad) << what;
  std::printf("[ figures  ] %-34s %d rays to %5.1f deg (%6.0f px out): |Δuv| %.2e of the radius, "
              "|Δbearing| %.2e rad\n",
              what.c_str(), f.rays, theta_max * 180.0 / std::numbers::pi, f.max_radius, f.worst_rel, f.worst_rad);
}

// Grid rays stay this far inside a shared domain limit, where the pixel radius of an unbounded
// domain image (α ≤ 0.5, ξ ≤ 1, pinhole) is still below ~5e4 px.
constexpr double kMarginRad = 0.03;

TEST(CameraEquivalence, EucmWithUnitBetaIsMeiWithXiAlphaOverOneMinusAlpha) {
  // α on both branches of the domain weight (0.5 is where they meet), including the TUM-VI fit.
  for (const double alpha : {0.25, 0.4, 0.5, 0.59, 0.6291060881178562, 0.8}) {
    const double fx = 380.0, fy = 376.0, s = 1.0 / (1.0 - alpha);
    const Camera eucm = make("eucm", {alpha, 1.0, fx, fy, 640, 512});
    const Camera mei = make("omni", {alpha * s, s * fx, s * fy, 640, 512});
    // Shared domain limit on the unit sphere: cos θ = −w, w = α/(1 − α) or (1 − α)/α.
    const double w = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
    const double theta_max = std::acos(-w) - kMarginRad;
    ASSERT_GT(theta_max, 0.5 * std::numbers::pi);
    const std::string what = "eucm(a=" + std::to_string(alpha) + ", b=1) vs mei";
    EXPECT_NO_FATAL_FAILURE(expect_equivalent(side(eucm), side(mei), theta_max, what));
  }
}

TEST(CameraEquivalence, DoubleSphereWithZeroXiIsEucmWithUnitBeta) {
  for (const double alpha : {0.3, 0.5, 0.5931177593944744, 0.75}) {
    const Camera ds = make("ds", {0.0, alpha, 350, 352, 640, 512});
    const Camera eucm = make("eucm", {alpha, 1.0, 350, 352, 640, 512});
    const double w = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
    const double theta_max = std::acos(-w) - kMarginRad;
    ASSERT_GT(theta_max, 0.5 * std::numbers::pi);
    const std::string what = "ds(xi=0, a=" + std::to_string(alpha) + ") vs eucm(b=1)";
    EXPECT_NO_FATAL_FAILURE(expect_equivalent(side(ds), side(eucm), theta_max, what));
  }
}

TEST(CameraEquivalence, RadtanWithZeroCoefficientsIsThePinhole) {
  // EuRoC cam0's intrinsics; rays up to 86.6° (pixels up to ~7.6e3 px out).
  const Camera radtan = make("pinhole", {458.654, 457.296, 367.215, 248.375}, "radtan", {0, 0, 0, 0});
  const Camera pinhole = make("pinhole", {458.654, 457.296, 367.215, 248.375});
  const double theta_max = 0.5 * std::numbers::pi - 2.0 * kMarginRad;
  EXPECT_NO_FATAL_FAILURE(expect_equivalent(side(radtan), side(pinhole), theta_max, "pinhole-radtan(0) vs pinhole"));
}

TEST(CameraEquivalence, MeiWithZeroXiIsThePinhole) {
  const Camera mei = make("omni", {0.0, 400, 401, 640, 512});
  const Camera pinhole = make("pinhole", {400, 401, 640, 512});
  const double theta_max = 0.5 * std::numbers::pi - 2.0 * kMarginRad;
  EXPECT_NO_FATAL_FAILURE(expect_equivalent(side(mei), side(pinhole), theta_max, "mei(xi=0) vs pinhole"));
}

TEST(CameraEquivalence, KannalaBrandtWithZeroCoefficientsIsTheEquidistantModel) {
  const double fx = 110.0, fy = 111.0, cx = 640.0, cy = 512.0;
  const Camera kb4 = make("pinhole", {fx, fy, cx, cy}, "equidistant", {0, 0, 0, 0});
  // r_px = f·θ along the ray's azimuth, θ = atan2(‖(x, y)‖, z); lift θ = ‖m‖.
  const Side equidistant{
      [=](const Vec3& p, Vec2* uv) {
        const double r = std::hypot(p.x(), p.y());
        if (r == 0.0) {
          if (!(p.z() > 0.0)) return false;
          *uv = Vec2(cx, cy);
          return true;
        }
        const double theta = std::atan2(r, p.z());
        *uv = Vec2(cx + fx * theta * p.x() / r, cy + fy * theta * p.y() / r);
        return true;
      },
      [=](const Vec2& uv, Vec3* b) {
        const double mx = (uv.x() - cx) / fx, my = (uv.y() - cy) / fy;
        const double theta = std::hypot(mx, my);
        if (!(theta < std::numbers::pi)) return false;
        if (theta == 0.0) {
          *b = Vec3::UnitZ();
          return true;
        }
        *b = Vec3(std::sin(theta) * mx / theta, std::sin(theta) * my / theta, std::cos(theta));
        return true;
      }};
  // To 179°; the outer pixel ring (1.2x) lies beyond θ = π and must be refused by both.
  const double theta_max = std::numbers::pi - 1.0 * std::numbers::pi / 180.0;
  EXPECT_NO_FATAL_FAILURE(expect_equivalent(side(kb4), equidistant, theta_max, "kb4(0) vs equidistant"));
}

}  // namespace
}  // namespace sb
