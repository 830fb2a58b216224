// Double sphere, EUCM, FOV and plain pinhole against references outside this project (radtan,
// Kannala-Brandt and Mei are checked against OpenCV in opencv_crosscheck_test).
//
// 1. Published pixels. The reprojection-calibration/reprojection project (an independent C++
//    implementation) publishes, in its double sphere and unified-model tests, the pixels of five
//    points for fx = fy = 600, c = (360, 240): double sphere ξ = 0.1, α = 0.2; the unified model
//    in the ξ form (the Mei model without distortion) with ξ = 0.1; and double sphere ξ = α = 0,
//    which is the pinhole.
// 2. Published formulas. Basalt (basalt-headers, camera/*.hpp) publishes each model's projection,
//    validity domain and closed-form unprojection, and parameter sets in getTestProjections(), but
//    no projected values; Kalibr's harness publishes only geometries. For those parameter sets the
//    expected pixel and bearing are re-derived below by a few lines of the published formula,
//    written out independently of the library, over a grid of rays from the axis to the edge of
//    the model's domain (beyond 90° wherever the model reaches it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "camera/ray_grid.h"
#include "spherebench/core/camera/camera.h"

namespace sb {
namespace {

using test::for_each_ray;
using test::ray;

// ---------------------------------------------------------------------------------------------
// Published pixels.

// The five points of the published tests (camera frame) and the pixels published for them.
const std::vector<Vec3> kPublishedPoints = {
    {0, 0, 600}, {-360, 0, 600}, {360, 0, 600}, {0, -240, 600}, {0, 240, 600}};
const std::vector<Vec2> kPublishedDoubleSphere = {{360, 240},
                                                  {46.087794035716172, 240},
                                                  {673.91220596428388, 240},
                                                  {360, 26.040025446950779},
                                                  {360, 453.95997455304922}};
const std::vector<Vec2> kPublishedUnifiedXi01 = {{360, 240},
                                                 {37.598189013469323, 240},
                                                 {682.40181098653068, 240},
                                                 {360, 23.33548267325537},
                                                 {360, 456.66451732674466}};
const std::vector<Vec2> kPublishedPinhole = {{360, 240}, {0, 240}, {720, 240}, {360, 0}, {360, 480}};

// The published values carry 17 significant digits (≤ 0.6e-13 px of representation error at
// ~700 px) and were computed in double precision from the same closed forms, so agreement is at
// the rounding level of a ~700 px result: measured ≤ 1.14e-13 px; 1e-11 px leaves ~90x.
constexpr double kPublishedTolPx = 1e-11;

Camera camera(std::string_view model, std::vector<double> intrinsics, int w = 720, int h = 480) {
  return Camera::from_kalibr(model, intrinsics, "none", std::vector<double>{}, w, h);
}

// Worst pixel difference over the published points; also unprojects every published pixel,
// which must give the published point's direction.
void expect_published(const Camera& cam, const std::vector<Vec2>& pixels, const char* what) {
  double worst_px = 0.0, worst_rad = 0.0;
  for (std::size_t i = 0; i < kPublishedPoints.size(); ++i) {
    Vec2 uv;
    ASSERT_TRUE(cam.project(kPublishedPoints[i], &uv)) << what << " point " << i;
    worst_px = std::max(worst_px, (uv - pixels[i]).norm());
    Vec3 b;
    ASSERT_TRUE(cam.unproject(pixels[i], &b)) << what << " pixel " << i;
    worst_rad = std::max(worst_rad, (b - kPublishedPoints[i].normalized()).norm());
  }
  EXPECT_LT(worst_px, kPublishedTolPx) << what;
  // A 1e-13 px input error is 2e-16 rad at f = 600; the lift itself adds a few ulps: measured
  // ≤ 4.0e-16 rad; 1e-14 rad leaves 25x.
  EXPECT_LT(worst_rad, 1e-14) << what;
  std::printf("[ figures  ] published %-34s worst |Δuv| %.2e px, worst |Δbearing| %.2e rad\n", what,
              worst_px, worst_rad);
}

TEST(PublishedPixels, DoubleSphereReproducesTheIndependentImplementation) {
  EXPECT_NO_FATAL_FAILURE(
      expect_published(camera("ds", {0.1, 0.2, 600, 600, 360, 240}), kPublishedDoubleSphere, "ds xi 0.1 alpha 0.2"));
}

TEST(PublishedPixels, UnifiedModelReproducesTheIndependentImplementationInAllThreeForms) {
  // The published unified model is the ξ form: Mei with ξ = 0.1. The same camera is EUCM with
  // β = 1, α = ξ/(1 + ξ) and focal lengths f/(1 + ξ), and double sphere ξ = 0 with that α.
  const double xi = 0.1, alpha = xi / (1.0 + xi), f = 600.0 / (1.0 + xi);
  EXPECT_NO_FATAL_FAILURE(expect_published(camera("omni", {xi, 600, 600, 360, 240}), kPublishedUnifiedXi01, "omni xi 0.1"));
  EXPECT_NO_FATAL_FAILURE(
      expect_published(camera("eucm", {alpha, 1.0, f, f, 360, 240}), kPublishedUnifiedXi01, "eucm alpha 1/11 beta 1"));
  EXPECT_NO_FATAL_FAILURE(
      expect_published(camera("ds", {0.0, alpha, f, f, 360, 240}), kPublishedUnifiedXi01, "ds xi 0 alpha 1/11"));
}

TEST(PublishedPixels, DoubleSphereWithZeroParametersAndThePinholeReproduceThePinholePixels) {
  EXPECT_NO_FATAL_FAILURE(expect_published(camera("ds", {0.0, 0.0, 600, 600, 360, 240}), kPublishedPinhole, "ds xi 0 alpha 0"));
  EXPECT_NO_FATAL_FAILURE(expect_published(
      Camera::from_kalibr("pinhole", std::vector<double>{600, 600, 360, 240}, "none", std::vector<double>{}, 721, 481),
      kPublishedPinhole, "pinhole"));
}

// ---------------------------------------------------------------------------------------------
// Published formulas, written out independently of the library.

struct Focal {
  double fx, fy, cx, cy;
};

// Double sphere (Usenko et al. 2018; Basalt double_sphere_camera.hpp):
//   d1 = ‖p‖, d2 = √(x² + y² + (ξ d1 + z)²), u = fx·x/(α d2 + (1 − α)(ξ d1 + z)) + cx;
//   valid where z > −w2 d1, w1 = α/(1 − α) if α ≤ 0.5 else (1 − α)/α,
//   w2 = (w1 + ξ)/√(2 w1 ξ + ξ² + 1).
bool ds_project(const Focal& k, double xi, double alpha, const Vec3& p, Vec2* uv) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double d1 = std::sqrt(x * x + y * y + z * z);
  const double w1 = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
  const double w2 = (w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0);
  if (!(z > -w2 * d1)) return false;
  const double zeta = xi * d1 + z;
  const double d2 = std::sqrt(x * x + y * y + zeta * zeta);
  const double den = alpha * d2 + (1.0 - alpha) * zeta;
  *uv = Vec2(k.fx * x / den + k.cx, k.fy * y / den + k.cy);
  return true;
}
// Lift: m = ((u − cx)/fx, (v − cy)/fy), r² = ‖m‖² (r² < 1/(2α − 1) when α > 0.5),
//   mz = (1 − α² r²)/(α √(1 − (2α − 1) r²) + 1 − α),
//   bearing = (mz ξ + √(mz² + (1 − ξ²) r²))/(mz² + r²)·(mx, my, mz) − (0, 0, ξ).
bool ds_unproject(const Focal& k, double xi, double alpha, const Vec2& uv, Vec3* b) {
  const double mx = (uv.x() - k.cx) / k.fx, my = (uv.y() - k.cy) / k.fy;
  const double r2 = mx * mx + my * my;
  if (alpha > 0.5 && !(r2 < 1.0 / (2.0 * alpha - 1.0))) return false;
  const double mz = (1.0 - alpha * alpha * r2) / (alpha * std::sqrt(1.0 - (2.0 * alpha - 1.0) * r2) + 1.0 - alpha);
  const double s = (mz * xi + std::sqrt(mz * mz + (1.0 - xi * xi) * r2)) / (mz * mz + r2);
  *b = Vec3(s * mx, s * my, s * mz - xi);
  return true;
}

// EUCM (Khomutenko et al. 2016; Basalt extended_camera.hpp):
//   ρ = √(β (x² + y²) + z²), u = fx·x/(α ρ + (1 − α) z) + cx; valid where z > −w ρ,
//   w = α/(1 − α) if α ≤ 0.5 else (1 − α)/α.
bool eucm_project(const Focal& k, double alpha, double beta, const Vec3& p, Vec2* uv) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double rho = std::sqrt(beta * (x * x + y * y) + z * z);
  const double w = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
  if (!(z > -w * rho)) return false;
  const double den = alpha * rho + (1.0 - alpha) * z;
  *uv = Vec2(k.fx * x / den + k.cx, k.fy * y / den + k.cy);
  return true;
}
// Lift: r² = ‖m‖² (r² < 1/(β(2α − 1)) when α > 0.5),
//   mz = (1 − β α² r²)/(α √(1 − (2α − 1) β r²) + 1 − α), bearing = (mx, my, mz)/‖·‖.
bool eucm_unproject(const Focal& k, double alpha, double beta, const Vec2& uv, Vec3* b) {
  const double mx = (uv.x() - k.cx) / k.fx, my = (uv.y() - k.cy) / k.fy;
  const double r2 = mx * mx + my * my;
  if (alpha > 0.5 && !(r2 < 1.0 / (beta * (2.0 * alpha - 1.0)))) return false;
  const double mz =
      (1.0 - beta * alpha * alpha * r2) / (alpha * std::sqrt(1.0 - (2.0 * alpha - 1.0) * beta * r2) + 1.0 - alpha);
  *b = Vec3(mx, my, mz) / std::sqrt(r2 + mz * mz);
  return true;
}

// FOV (Devernay and Faugeras 2001; Basalt fov_camera.hpp): r_u = √(x² + y²),
//   r_d = atan2(2 r_u tan(w/2), z)/w, u = fx·r_d·x/r_u + cx (on the axis r_d/r_u → 2 tan(w/2)/(w z));
//   valid everywhere except behind the camera on its axis.
bool fov_project(const Focal& k, double w, const Vec3& p, Vec2* uv) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double ru = std::hypot(x, y);
  double s = 0.0;  // r_d / r_u
  if (ru > 1e-12 * std::abs(z)) {
    s = std::atan2(2.0 * ru * std::tan(0.5 * w), z) / (w * ru);
  } else {
    if (!(z > 0.0)) return false;
    s = 2.0 * std::tan(0.5 * w) / (w * z);
  }
  *uv = Vec2(k.fx * s * x + k.cx, k.fy * s * y + k.cy);
  return true;
}
// Lift: r_d = ‖m‖, bearing ∝ (mx sin(r_d w)/(2 r_d tan(w/2)), my sin(r_d w)/(2 r_d tan(w/2)), cos(r_d w)).
bool fov_unproject(const Focal& k, double w, const Vec2& uv, Vec3* b) {
  const double mx = (uv.x() - k.cx) / k.fx, my = (uv.y() - k.cy) / k.fy;
  const double rd = std::hypot(mx, my);
  const double s = rd > 1e-15 ? std::sin(rd * w) / (2.0 * rd * std::tan(0.5 * w)) : w / (2.0 * std::tan(0.5 * w));
  const Vec3 v(s * mx, s * my, std::cos(rd * w));
  *b = v / v.norm();
  return true;
}

// Pinhole: u = fx·x/z + cx, valid for z > 0; lift (mx, my, 1)/‖·‖.
bool pinhole_project(const Focal& k, const Vec3& p, Vec2* uv) {
  if (!(p.z() > 0.0)) return false;
  *uv = Vec2(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
  return true;
}
bool pinhole_unproject(const Focal& k, const Vec2& uv, Vec3* b) {
  const Vec3 v((uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy, 1.0);
  *b = v / v.norm();
  return true;
}

struct Reference {
  std::string name;
  Camera camera;
  std::function<bool(const Vec3&, Vec2*)> project;
  std::function<bool(const Vec2&, Vec3*)> unproject;
};

// Basalt's getTestProjections() sets (Basalt order fx fy cx cy then the model's own parameters,
// given here in Kalibr order) and the geometries of Kalibr's camera test harness.
std::vector<Reference> references() {
  std::vector<Reference> out;
  auto add_ds = [&](std::string name, Focal k, double xi, double alpha, int w, int h) {
    out.push_back({std::move(name), camera("ds", {xi, alpha, k.fx, k.fy, k.cx, k.cy}, w, h),
                   [=](const Vec3& p, Vec2* uv) { return ds_project(k, xi, alpha, p, uv); },
                   [=](const Vec2& uv, Vec3* b) { return ds_unproject(k, xi, alpha, uv, b); }});
  };
  auto add_eucm = [&](std::string name, Focal k, double alpha, double beta, int w, int h) {
    out.push_back({std::move(name), camera("eucm", {alpha, beta, k.fx, k.fy, k.cx, k.cy}, w, h),
                   [=](const Vec3& p, Vec2* uv) { return eucm_project(k, alpha, beta, p, uv); },
                   [=](const Vec2& uv, Vec3* b) { return eucm_unproject(k, alpha, beta, uv, b); }});
  };
  auto add_fov = [&](std::string name, Focal k, double w_rad, int w, int h) {
    out.push_back({std::move(name),
                   Camera::from_kalibr("pinhole", std::vector<double>{k.fx, k.fy, k.cx, k.cy}, "fov",
                                       std::vector<double>{w_rad}, w, h),
                   [=](const Vec3& p, Vec2* uv) { return fov_project(k, w_rad, p, uv); },
                   [=](const Vec2& uv, Vec3* b) { return fov_unproject(k, w_rad, uv, b); }});
  };
  auto add_pinhole = [&](std::string name, Focal k, int w, int h) {
    out.push_back({std::move(name),
                   Camera::from_kalibr("pinhole", std::vector<double>{k.fx, k.fy, k.cx, k.cy}, "none",
                                       std::vector<double>{}, w, h),
                   [=](const Vec3& p, Vec2* uv) { return pinhole_project(k, p, uv); },
                   [=](const Vec2& uv, Vec3* b) { return pinhole_unproject(k, uv, b); }});
  };
  add_ds("basalt_ds", {402.5, 400, 505, 509}, -0.075347, 0.743925, 1024, 1024);
  add_ds("kalibr_ds", {313, 313, 640, 512}, -0.18, 0.59, 1280, 1024);
  add_eucm("basalt_eucm_euroc", {460.76484651566468, 459.4051018049483, 365.8937161309615, 249.33499869752445},
           0.5903365915227143, 1.127468196965374, 752, 480);
  add_eucm("basalt_eucm_tumvi", {191.14799816648748, 191.13150946585135, 254.95857715233118, 256.8815466235898},
           0.6291060871161842, 1.0418067403139693, 512, 512);
  add_eucm("kalibr_eucm", {380, 380, 640, 512}, 0.63, 1.04, 1280, 1024);
  add_fov("basalt_fov", {379.045, 379.008, 505.512, 509.969}, 0.9259487501905697, 752, 480);
  add_fov("kalibr_fov", {400, 400, 320, 240}, 1.0, 640, 480);
  add_pinhole("basalt_pinhole_euroc", {460.76484651566468, 459.4051018049483, 365.8937161309615, 249.33499869752445},
              752, 480);
  add_pinhole("kalibr_pinhole", {400, 400, 320, 240}, 640, 480);
  return out;
}

// Grid rays stay this far inside the reference's domain limit: closer in, the pixel of a model
// whose domain image is unbounded (pinhole, α ≤ 0.5) grows past 1e5 px and the comparison would
// measure the rounding of huge numbers rather than the formulas.
constexpr double kDomainMarginRad = 0.02;

double reference_limit(const Reference& r) {
  return test::domain_limit_rad([&](const Vec3& b) {
    Vec2 uv;
    return r.project(b, &uv);
  });
}

TEST(PublishedFormulas, ProjectionMatchesOverTheWholeDomain) {
  // Both sides evaluate the same closed forms in double, in a different order: they differ by the
  // rounding of the result, a few ulps of the pixel's distance from the principal point (up to
  // ~2e4 px for rays 0.02 rad inside a pinhole's 90° edge). Measured ≤ 8.2e-15 of that distance;
  // 1e-13 leaves 12x.
  constexpr double kTolRelative = 1e-13;
  for (const Reference& r : references()) {
    const double limit = reference_limit(r);
    const Vec2 c(r.camera.focal_center().cx(), r.camera.focal_center().cy());
    double worst = 0.0, max_radius = 0.0;
    int tested = 0;
    for_each_ray(limit - kDomainMarginRad, 60, 48, [&](const Vec3& b, double theta, int index) {
      const Vec3 p = (0.4 + 0.7 * (index % 9)) * b;  // depths 0.4–6 m: the pixel is depth-free
      Vec2 expected, uv;
      ASSERT_TRUE(r.project(p, &expected)) << r.name;
      ASSERT_TRUE(r.camera.project(p, &uv)) << r.name << " theta " << theta;
      if (index == 0) {
        EXPECT_EQ(uv, c) << r.name;  // the axis lands on the principal point exactly
        return;
      }
      const double radius = (expected - c).norm();
      worst = std::max(worst, (uv - expected).norm() / radius);
      max_radius = std::max(max_radius, radius);
      ++tested;
    });
    EXPECT_LT(worst, kTolRelative) << r.name;
    std::printf("[ figures  ] %-22s %d rays up to %.1f deg (%.0f px out): worst |Δuv| %.2e of the radius\n",
                r.name.c_str(), tested, (limit - kDomainMarginRad) * 180.0 / std::numbers::pi, max_radius, worst);
  }
}

TEST(PublishedFormulas, ValidityDomainEdgeMatches) {
  // Just inside the published domain the model projects; just outside it refuses. 1e-6 rad on
  // either side of an edge found to 1e-12 rad.
  for (const Reference& r : references()) {
    const double limit = reference_limit(r);
    if (!(limit < std::numbers::pi - 1e-6)) continue;  // FOV: no edge short of the back pole
    for (int j = 0; j < 16; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / 16;
      Vec2 uv;
      EXPECT_TRUE(r.camera.project(ray(limit - 1e-6, psi), &uv)) << r.name << " psi " << psi;
      EXPECT_FALSE(r.camera.project(ray(limit + 1e-6, psi), &uv)) << r.name << " psi " << psi;
    }
  }
}

TEST(PublishedFormulas, UnprojectionMatchesOverTheWholeDomain) {
  // The pixels of the grid rays, lifted by both: same closed forms, so the difference is
  // rounding, amplified near a bounded domain edge where the lift is steep (DS, EUCM: measured
  // ≤ 1.0e-14 rad; FOV and pinhole ≤ 1e-15 rad); 2e-13 rad leaves 20x over the steepest. The
  // reference lift must also return the grid ray itself, which checks the hand-written reference
  // (measured ≤ 1.8e-14 rad, same bound).
  constexpr double kTolRad = 2e-13;
  for (const Reference& r : references()) {
    const double limit = reference_limit(r);
    double worst = 0.0, worst_ref = 0.0;
    for_each_ray(limit - kDomainMarginRad, 60, 48, [&](const Vec3& b, double theta, int) {
      Vec2 uv;
      ASSERT_TRUE(r.project(b, &uv)) << r.name;
      Vec3 expected, bearing;
      ASSERT_TRUE(r.unproject(uv, &expected)) << r.name << " theta " << theta;
      ASSERT_TRUE(r.camera.unproject(uv, &bearing)) << r.name << " theta " << theta;
      worst = std::max(worst, (bearing - expected).norm());
      worst_ref = std::max(worst_ref, (expected - b).norm());
    });
    EXPECT_LT(worst, kTolRad) << r.name;
    EXPECT_LT(worst_ref, kTolRad) << r.name;
    std::printf("[ figures  ] %-22s lift: worst |Δbearing| %.2e rad (reference round trip %.2e rad)\n",
                r.name.c_str(), worst, worst_ref);
  }
}

TEST(PublishedFormulas, PixelsOutsideThePublishedLiftableDiscAreRefused) {
  // Double sphere and EUCM with α > 0.5 lift only r² < 1/(2α − 1) (β(2α − 1) for EUCM): a pixel
  // 0.1 % beyond that radius has no bearing in either.
  for (const Reference& r : references()) {
    const FocalCenter& k = r.camera.focal_center();
    double r_max = 0.0;
    if (const auto* ds = std::get_if<DoubleSphere>(&r.camera.model())) {
      r_max = std::sqrt(1.0 / (2.0 * ds->alpha() - 1.0));
    } else if (const auto* eucm = std::get_if<Eucm>(&r.camera.model())) {
      r_max = std::sqrt(1.0 / (eucm->beta() * (2.0 * eucm->alpha() - 1.0)));
    } else {
      continue;
    }
    for (int j = 0; j < 16; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / 16;
      const Vec2 uv(k.cx() + k.fx() * 1.001 * r_max * std::cos(psi), k.cy() + k.fy() * 1.001 * r_max * std::sin(psi));
      Vec3 b;
      ASSERT_FALSE(r.unproject(uv, &b)) << r.name;
      EXPECT_FALSE(r.camera.unproject(uv, &b)) << r.name << " psi " << psi;
    }
  }
}

}  // namespace
}  // namespace sb
