// Multi-view triangulation from unit bearings: exactness on noise-free rays (narrow stereo and
// wide rigs with points > 90° off both optical axes), calibration of the predicted depth σ under
// pixel noise, the analytic Jacobian, every gate, and the gain from extra views.
//
// Random numbers: std::mt19937_64 with fixed seeds, turned into uniforms by taking the top 53 bits
// and into Gaussians by Box–Muller here, because the standard distributions differ between
// standard libraries and would make the figures below platform-dependent.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "spherebench/core/camera/camera.h"
#include "spherebench/core/common/chi2.h"
#include "support/numeric_jacobian.h"
#include "spherebench/vio/triangulation/triangulate.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in (0, 1): the top 53 bits, offset by half a step so that log() below never sees 0.
  double uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }
  Vec2 gaussian2() {
    const double a = gaussian();
    return Vec2(a, gaussian());
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

Camera pinhole() {
  const std::vector<double> k{500, 500, 319.5, 239.5};
  return Camera::from_kalibr("pinhole", k, "none", {}, 640, 480);
}
Camera fisheye() {
  const std::vector<double> k{-0.2, 0.6, 150, 150, 319.5, 239.5};
  return Camera::from_kalibr("ds", k, "none", {}, 640, 480);
}

// Camera pose: rotated by `yaw` about the camera y axis (y is down, so positive yaw turns the
// optical axis from +z towards +x), centred at `centre`.
Transform pose(double yaw, const Vec3& centre) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitY()).toRotationMatrix();
  T.translation() = centre;
  return T;
}

Vec3 exact_bearing(const Transform& T_ref_cam, const Vec3& X_ref) {
  return (T_ref_cam.inverse(Eigen::Isometry) * X_ref).normalized();
}

TriangulationObservation exact_observation(const Transform& T_ref_cam, const Vec3& X_ref,
                                           double sigma_rad = 1e-3) {
  return TriangulationObservation::with_angular_sigma(T_ref_cam, exact_bearing(T_ref_cam, X_ref),
                                                      sigma_rad);
}

double off_axis_angle(const Transform& T_ref_cam, const Vec3& X_ref) {
  const Vec3 b = exact_bearing(T_ref_cam, X_ref);
  return std::atan2(b.head<2>().norm(), b.z());
}

bool sees(const Camera& camera, const Transform& T_ref_cam, const Vec3& X_ref) {
  Vec2 uv;
  return camera.project_to_image(T_ref_cam.inverse(Eigen::Isometry) * X_ref, &uv);
}

// Noise-free options: the narrow stereo's farthest points (20 m over 10 cm, 0.29°) sit below the
// default 1° parallax gate, which is about noise, not exactness.
TriangulationOptions noise_free_options() {
  TriangulationOptions o;
  o.min_parallax_rad = 0.1 * kDeg;
  return o;
}

// Exact bearings carry only rounding (~1e-16 rad), which each geometry amplifies by about
// depth/parallax: ≈ 4000 for the narrow stereo's 20 m over 10 cm (measured 4.6e-13 m; 2e-11 m
// leaves ~40x), ~1 for the wide fisheye pairs (measured 2.5e-16 m at 90° apart, 5.0e-15 m back to
// back, where a few points lie nearly along the baseline; 2e-14 m and 2e-13 m leave ~80x and ~40x).
constexpr double kNarrowStereoTolM = 2e-11, kFisheyes90TolM = 2e-14, kBackToBackTolM = 2e-13;

// ---------------------------------------------------------------------------------------------
// Noise-free exactness.

TEST(TriangulationNoiseFree, PinholeStereoTenCentimetreBaselineRecoversThePoint) {
  const Camera cam = pinhole();
  const Transform T0 = Transform::Identity();
  const Transform T1 = pose(0.0, Vec3(0.1, 0.0, 0.0));
  Rng rng(11);
  double worst = 0.0;
  int tested = 0;
  while (tested < 1000) {
    Vec3 b;
    ASSERT_TRUE(cam.unproject(Vec2(rng.uniform(0, 639), rng.uniform(0, 479)), &b));
    const Vec3 X = rng.uniform(0.5, 20.0) * b;
    if (!sees(cam, T1, X)) continue;
    const std::array obs{exact_observation(T0, X), exact_observation(T1, X)};
    const TriangulationResult r = triangulate(obs, noise_free_options());
    ASSERT_TRUE(r.ok()) << describe(r) << " X " << X.transpose();
    worst = std::max(worst, (r.point_ref - X).norm());
    EXPECT_LT((r.point_ref - X).norm(), kNarrowStereoTolM) << X.transpose();
    ++tested;
  }
  std::printf("[ figures  ] stereo noise-free worst error %.3g m over %d points\n", worst, tested);
}

// Cameras 90° apart can both see a point more than 90° off their axes only where it lies behind
// both image planes and inside both fields of view (±106.8° horizontally here): a wedge whose size
// scales with the offset between the centres. With cam1 1 m to the right of and 1 m behind cam0
// the points are 0.5–1.7 m away, 90–122° off-axis, and the rays cross at 48–135°.
TEST(TriangulationNoiseFree, FisheyesNinetyDegreesApartRecoverPointsBeyondNinetyDegreesOffAxis) {
  const Camera cam = fisheye();
  const Transform T0 = Transform::Identity();
  const Transform T1 = pose(0.5 * std::numbers::pi, Vec3(1.0, 0.0, -1.0));
  Rng rng(12);
  double worst = 0.0, min_off_axis = 10.0, max_off_axis = 0.0;
  double min_range = 1e9, max_range = 0.0, min_parallax = 10.0, max_parallax = 0.0;
  int tested = 0;
  for (int draw = 0; draw < 2000000 && tested < 500; ++draw) {
    const Vec3 X(rng.uniform(-1.0, 3.0), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 1.0));
    const double a0 = off_axis_angle(T0, X), a1 = off_axis_angle(T1, X);
    if (a0 <= 0.5 * std::numbers::pi || a1 <= 0.5 * std::numbers::pi) continue;
    if (!sees(cam, T0, X) || !sees(cam, T1, X)) continue;
    min_off_axis = std::min({min_off_axis, a0, a1});
    max_off_axis = std::max({max_off_axis, a0, a1});
    const std::array obs{exact_observation(T0, X), exact_observation(T1, X)};
    const TriangulationResult r = triangulate(obs, noise_free_options());
    ASSERT_TRUE(r.ok()) << describe(r) << " X " << X.transpose();
    min_range = std::min({min_range, X.norm(), (X - T1.translation()).norm()});
    max_range = std::max({max_range, X.norm(), (X - T1.translation()).norm()});
    min_parallax = std::min(min_parallax, r.parallax_rad);
    max_parallax = std::max(max_parallax, r.parallax_rad);
    worst = std::max(worst, (r.point_ref - X).norm());
    EXPECT_LT((r.point_ref - X).norm(), kFisheyes90TolM) << X.transpose();
    ++tested;
  }
  EXPECT_EQ(tested, 500);
  EXPECT_GT(min_off_axis, 0.5 * std::numbers::pi);
  std::printf(
      "[ figures  ] 90-deg fisheyes noise-free worst error %.3g m over %d points (range %.2f–%.2f "
      "m, off-axis %.1f–%.1f deg, parallax %.1f–%.1f deg)\n",
      worst, tested, min_range, max_range, min_off_axis / kDeg, max_off_axis / kDeg,
      min_parallax / kDeg, max_parallax / kDeg);
}

// Back-to-back fisheyes (180° apart), centres 5 cm in front of the rig centre along their own
// axes: points in the ±4.5 cm band around the rig's equator are > 90° off both axes.
TEST(TriangulationNoiseFree, BackToBackFisheyesRecoverPointsBeyondNinetyDegreesOffAxis) {
  const Camera cam = fisheye();
  const Transform T0 = pose(0.0, Vec3(0.0, 0.0, 0.05));
  const Transform T1 = pose(std::numbers::pi, Vec3(0.0, 0.0, -0.05));
  Rng rng(13);
  double worst = 0.0;
  int tested = 0;
  for (int draw = 0; draw < 200000 && tested < 1000; ++draw) {
    const double range = rng.uniform(0.5, 20.0), azimuth = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const Vec3 X(range * std::cos(azimuth), range * std::sin(azimuth), rng.uniform(-0.045, 0.045));
    if (!sees(cam, T0, X) || !sees(cam, T1, X)) continue;
    EXPECT_GT(off_axis_angle(T0, X), 0.5 * std::numbers::pi);
    EXPECT_GT(off_axis_angle(T1, X), 0.5 * std::numbers::pi);
    const std::array obs{exact_observation(T0, X), exact_observation(T1, X)};
    const TriangulationResult r = triangulate(obs, noise_free_options());
    ASSERT_TRUE(r.ok()) << describe(r) << " X " << X.transpose();
    worst = std::max(worst, (r.point_ref - X).norm());
    EXPECT_LT((r.point_ref - X).norm(), kBackToBackTolM) << X.transpose();
    ++tested;
  }
  EXPECT_EQ(tested, 1000);
  std::printf("[ figures  ] 180-deg fisheyes noise-free worst error %.3g m over %d points\n", worst,
              tested);
}

// ---------------------------------------------------------------------------------------------
// Predicted uncertainty under pixel noise.

// Depth is 1/ρ: with e = (ρ̂ − ρ)/σ_ρ and s = σ_ρ/ρ (the predicted σ relative to the true inverse
// depth), d̂ = 1/ρ̂ and σ_d = σ_ρ/ρ̂² give exactly (d − d̂)/σ_d = e(1 + e·s). So the depth's kσ_d
// contract holds only while s is small (s = 0.05 puts 0.4 % of Gaussian e beyond 3σ_d, s = 0.25
// puts 2.3 %), and where it is not, |e| ≤ k still bounds the depth error by kσ_d·(1 + k·s): that
// widened interval is the depth contract for points of any s.

struct NoiseFigures {
  int accepted = 0, drawn = 0, not_converged = 0, behind = 0;
  int within1 = 0, within3 = 0, inv_within1 = 0, inv_within3 = 0;
  // Depth errors inside the widened intervals kσ_d·(1 + k·s), s = σ_ρ/ρ from the true depth.
  int wide_within1 = 0, wide_within3 = 0;
  int max_iterations = 0, total_iterations = 0;  // GN iterations of the accepted points
  double frac(int k) const { return static_cast<double>(k) / accepted; }
};

// Points from random pixels of cam0 at depths 0.5–20 m, kept where cam1 sees them; 0.5 px noise
// on both pixels; default options. The depth error is measured along the first (noisy) ray,
// e = b₀ᵀ(X̂ − X), the same linear functional whose variance σ_d² = b₀ᵀ Σ_X b₀ predicts.
NoiseFigures run_pixel_noise(const Camera& cam0, const Transform& T0, const Camera& cam1,
                             const Transform& T1, std::uint64_t seed, int wanted) {
  constexpr double kSigmaPx = 0.5;
  Rng rng(seed);
  NoiseFigures f;
  while (f.accepted < wanted && f.drawn < 200000) {
    Vec3 b;
    const Vec2 uv0(rng.uniform(0, cam0.width_px() - 1.0), rng.uniform(0, cam0.height_px() - 1.0));
    if (!cam0.unproject(uv0, &b)) continue;
    const Vec3 X = T0 * (rng.uniform(0.5, 20.0) * b);
    Vec2 uv1;
    if (!cam1.project_to_image(T1.inverse(Eigen::Isometry) * X, &uv1)) continue;
    ++f.drawn;
    const auto o0 = observation_from_pixel(cam0, T0, uv0 + kSigmaPx * rng.gaussian2(), kSigmaPx);
    const auto o1 = observation_from_pixel(cam1, T1, uv1 + kSigmaPx * rng.gaussian2(), kSigmaPx);
    if (!o0 || !o1) continue;  // a noisy pixel beyond the model's liftable region
    const std::array obs{*o0, *o1};
    const TriangulationResult r = triangulate(obs);
    if (r.status == TriangulationStatus::kNotConverged) ++f.not_converged;
    if (r.status == TriangulationStatus::kBehindCamera) ++f.behind;
    if (!r.ok()) continue;
    ++f.accepted;
    f.max_iterations = std::max(f.max_iterations, r.iterations);
    f.total_iterations += r.iterations;
    const Vec3 b0 = T0.linear() * o0->bearing_cam;
    const double true_depth = b0.dot(X - T0.translation());
    const double e = r.depth_m - true_depth;
    f.within1 += std::abs(e) <= r.depth_sigma_m;
    f.within3 += std::abs(e) <= 3.0 * r.depth_sigma_m;
    const double s = r.inverse_depth_sigma * true_depth;  // σ_ρ/ρ
    f.wide_within1 += std::abs(e) <= r.depth_sigma_m * (1.0 + s);
    f.wide_within3 += std::abs(e) <= 3.0 * r.depth_sigma_m * (1.0 + 3.0 * s);
    const double e_inv = r.inverse_depth - 1.0 / true_depth;
    f.inv_within1 += std::abs(e_inv) <= r.inverse_depth_sigma;
    f.inv_within3 += std::abs(e_inv) <= 3.0 * r.inverse_depth_sigma;
  }
  return f;
}

void print_figures(const char* name, const NoiseFigures& f) {
  std::printf(
      "[ figures  ] %s: %d accepted of %d drawn; depth within 1σ %.2f%%, 3σ %.2f%% (widened by "
      "σ_ρ/ρ: 1σ %.2f%%, 3σ %.2f%%); inverse depth within 1σ %.2f%%, 3σ %.2f%%; GN iterations mean "
      "%.2f, max %d\n",
      name, f.accepted, f.drawn, 100.0 * f.frac(f.within1), 100.0 * f.frac(f.within3),
      100.0 * f.frac(f.wide_within1), 100.0 * f.frac(f.wide_within3), 100.0 * f.frac(f.inv_within1),
      100.0 * f.frac(f.inv_within3), static_cast<double>(f.total_iterations) / f.accepted,
      f.max_iterations);
}

// Bands for n = 2000 accepted points: a calibrated Gaussian puts 68.3 % inside 1σ with a binomial
// spread of √(0.68·0.32/2000) ≈ 1.0 %; linearisation (σ_d is evaluated at the estimate, and depth
// is a nonlinear function of the angles, ~8 % relative error at the 1° parallax gate) moves the
// fraction by a few more percent, hence 60–76 %. The 3σ fraction of a Gaussian is 99.73 %; the
// same nonlinearity fattens the far tail, so the contract is ≥ 99 %.
constexpr int kNoisePoints = 2000;
constexpr double kMin1Sigma = 0.60, kMax1Sigma = 0.76, kMin3Sigma = 0.99;

TEST(TriangulationNoise, PredictedDepthSigmaIsCalibratedForPinholeStereo) {
  const Camera cam = pinhole();
  const NoiseFigures f =
      run_pixel_noise(cam, Transform::Identity(), cam, pose(0.0, Vec3(0.1, 0.0, 0.0)), 21,
                      kNoisePoints);
  print_figures("pinhole stereo 10 cm, 0.5 px", f);
  ASSERT_EQ(f.accepted, kNoisePoints);
  EXPECT_EQ(f.not_converged, 0);
  EXPECT_GE(f.frac(f.within3), kMin3Sigma);
  EXPECT_GE(f.frac(f.within1), kMin1Sigma);
  EXPECT_LE(f.frac(f.within1), kMax1Sigma);
  EXPECT_GE(f.frac(f.inv_within3), kMin3Sigma);
  EXPECT_GE(f.frac(f.inv_within1), kMin1Sigma);
  EXPECT_LE(f.frac(f.inv_within1), kMax1Sigma);
}

// A pinhole looking +z and a fisheye 20 cm to its right looking +x: the fisheye sees the shared
// points 57–107° off its axis with ~3x coarser and direction-dependent angular resolution, which
// only the per-pixel Σ_b = J Σ_uv Jᵀ captures. That coarseness makes σ_ρ/ρ reach ~25 % at the 1°
// parallax gate, where depth = 1/ρ is far from linear: over all points only ~96.8 % of depth errors
// fall inside 3σ_d, while the inverse depth stays calibrated. So every accepted point is checked:
// the inverse depth against the Gaussian bands, the depth against its widened intervals
// kσ_d·(1 + k·s), which hold wherever |e| ≤ k does (lower bounds, as for the inverse depth), and
// the plain 1σ_d fraction against the upper band, which an overstated σ_d would exceed.
TEST(TriangulationNoise, PredictedSigmaIsCalibratedForPinholePlusFisheye) {
  constexpr int kPoints = 6000;
  const NoiseFigures f = run_pixel_noise(pinhole(), Transform::Identity(), fisheye(),
                                         pose(0.5 * std::numbers::pi, Vec3(0.2, 0.0, 0.0)), 22,
                                         kPoints);
  print_figures("pinhole + fisheye 90 deg, 0.5 px", f);
  ASSERT_EQ(f.accepted, kPoints);
  EXPECT_EQ(f.not_converged, 0);
  EXPECT_GE(f.frac(f.inv_within3), kMin3Sigma);
  EXPECT_GE(f.frac(f.inv_within1), kMin1Sigma);
  EXPECT_LE(f.frac(f.inv_within1), kMax1Sigma);
  EXPECT_GE(f.frac(f.wide_within3), kMin3Sigma);
  EXPECT_GE(f.frac(f.wide_within1), kMin1Sigma);
  EXPECT_LE(f.frac(f.within1), kMax1Sigma);
}

// ---------------------------------------------------------------------------------------------
// Residual Jacobian.

TEST(TriangulationResidual, AnalyticJacobianMatchesCentralDifferences) {
  // Fisheye observations, anisotropic Σ_b from the unprojection Jacobian, bearings up to the edge
  // of the 122° domain, and points away from the solution so that residuals are not zero.
  const Camera cam = fisheye();
  Rng rng(31);
  double worst = 0.0;
  int tested = 0;
  while (tested < 300) {
    const Transform T = pose(rng.uniform(-3.0, 3.0), Vec3(rng.uniform(-0.3, 0.3),
                                                          rng.uniform(-0.3, 0.3),
                                                          rng.uniform(-0.3, 0.3)));
    const auto o = observation_from_pixel(cam, T, Vec2(rng.uniform(0, 639), rng.uniform(0, 479)),
                                          0.5);
    if (!o) continue;
    const Vec3 X = T * (rng.uniform(0.3, 20.0) * o->bearing_cam) +
                   Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
    Vec2 r;
    Mat23 J;
    ASSERT_TRUE(triangulation_residual(*o, X, &r, &J));
    bool ok = false;
    // Step 1e-5 m against points ≥ 0.1 m from the centre: truncation ~(h/d)² ≤ 1e-8 relative and
    // rounding ~1e-16·|r|/h (numeric_jacobian.h); measured ≤ 3.5e-10, so 2e-8 covers the
    // truncation estimate with ~60x over the measured figure.
    const Mat23 Jn = test::numeric_jacobian<2, 3>(
        [&](const Vec3& x, Vec2* out) { return triangulation_residual(*o, x, out); }, X, 1e-5, &ok);
    ASSERT_TRUE(ok);
    const double rel = test::relative_error(J, Jn);
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 2e-8) << "X " << X.transpose();
    ++tested;
  }
  std::printf("[ figures  ] residual Jacobian worst relative error %.3g over %d cases\n", worst,
              tested);
}

// ---------------------------------------------------------------------------------------------
// Gates.

TEST(TriangulationGates, ParallelRaysFailTheParallaxGate) {
  const Vec3 b = Vec3::UnitZ();
  const std::array obs{
      TriangulationObservation::with_angular_sigma(Transform::Identity(), b, 1e-3),
      TriangulationObservation::with_angular_sigma(pose(0.0, Vec3(0.1, 0, 0)), b, 1e-3)};
  const TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kInsufficientParallax) << describe(r);
  EXPECT_EQ(r.parallax_rad, 0.0);  // identical unit vectors: atan2(0, 1) is exactly 0
  EXPECT_NE(describe(r).find("insufficient parallax"), std::string::npos);
}

TEST(TriangulationGates, ParallaxThresholdIsAnOption) {
  // 10 cm baseline, X on the bisector 11.46 m away: the rays cross at 0.5°, below the default 1°.
  const Vec3 X(0.05, 0.0, 0.05 / std::tan(0.25 * kDeg));
  const std::array obs{exact_observation(Transform::Identity(), X),
                       exact_observation(pose(0.0, Vec3(0.1, 0, 0)), X)};
  const TriangulationResult strict = triangulate(obs);
  EXPECT_EQ(strict.status, TriangulationStatus::kInsufficientParallax) << describe(strict);
  // The parallax is computed by atan2 from exact bearings, rounding only (measured 0): 1e-16 rad
  // is ~60 ulps of 8.7e-3 rad.
  EXPECT_NEAR(strict.parallax_rad, 0.5 * kDeg, 1e-16);
  TriangulationOptions loose;
  loose.min_parallax_rad = 0.25 * kDeg;
  const TriangulationResult r = triangulate(obs, loose);
  EXPECT_TRUE(r.ok()) << describe(r, loose);
}

TEST(TriangulationGates, DivergingRaysMeetBehindTheCameras) {
  // The rays' lines meet at z = −1, behind both cameras; the midpoint is caught before GN.
  const Vec3 X(0.05, 0.0, -1.0);
  const Vec3 c1(0.1, 0.0, 0.0);
  const std::array obs{TriangulationObservation::with_angular_sigma(Transform::Identity(),
                                                                    -X.normalized(), 1e-3),
                       TriangulationObservation::with_angular_sigma(pose(0.0, c1),
                                                                    -(X - c1).normalized(), 1e-3)};
  const TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kBehindCamera) << describe(r);
  EXPECT_EQ(r.failed_observation, 0);
  EXPECT_LT(r.gate_value, 0.0);
}

TEST(TriangulationGates, PointBehindOneCameraIsRejected) {
  // cam1's bearing points away from X: the lines still intersect at X, in front of cam0 only.
  const Vec3 X(0.0, 0.0, 5.0);
  const Transform T1 = pose(0.0, Vec3(1.0, 0.0, 0.0));
  TriangulationObservation o1 = exact_observation(T1, X);
  o1.bearing_cam = -o1.bearing_cam;
  const std::array obs{exact_observation(Transform::Identity(), X), o1};
  const TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kBehindCamera) << describe(r);
  EXPECT_EQ(r.failed_observation, 1);
  // The lines meet exactly at X, so cam1's depth is −‖X − c1‖ up to rounding (measured 3.8e-14 m;
  // 2e-12 m leaves ~50x).
  EXPECT_NEAR(r.gate_value, -std::sqrt(26.0), 2e-12);
}

TEST(TriangulationGates, DepthBeyondMaximumIsRejected) {
  // 150 m over a 5 m baseline: 1.9° of parallax, so only the depth gate can reject it.
  const Vec3 X(0.0, 0.0, 150.0);
  const std::array obs{exact_observation(Transform::Identity(), X),
                       exact_observation(pose(0.0, Vec3(5.0, 0.0, 0.0)), X)};
  const TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kDepthOutOfRange) << describe(r);
  EXPECT_EQ(r.failed_observation, 0);
  // Exact bearings; 150 m over 1.9° amplifies rounding (measured 2.8e-14 m; 2e-12 m leaves ~70x).
  EXPECT_NEAR(r.gate_value, 150.0, 2e-12);
  EXPECT_NE(describe(r).find("outside [0.1, 100]"), std::string::npos) << describe(r);
  TriangulationOptions far;
  far.max_depth_m = 200.0;
  EXPECT_TRUE(triangulate(obs, far).ok());
}

TEST(TriangulationGates, DepthBelowMinimumIsRejected) {
  const Vec3 X(0.05, 0.0, 0.05);  // 7 cm from cam0, 7 cm from cam1: the rays cross at 90°
  const std::array obs{exact_observation(Transform::Identity(), X),
                       exact_observation(pose(0.0, Vec3(0.1, 0.0, 0.0)), X)};
  const TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kDepthOutOfRange) << describe(r);
  EXPECT_EQ(r.failed_observation, 0);
  // Exact bearings crossing at 90°; rounding only (measured 0): 1e-15 m is ~70 ulps of 0.07 m.
  EXPECT_NEAR(r.gate_value, std::sqrt(0.005), 1e-15);
}

// Two views of X with cam1's bearing tilted by `tilt` rad out of the epipolar plane, which no
// point can explain, plus a small in-plane tilt so that the midpoint is not the optimum.
std::array<TriangulationObservation, 2> inconsistent_pair(double tilt) {
  const Vec3 X(0.2, -0.1, 3.0);
  const Transform T1 = pose(0.0, Vec3(0.1, 0.0, 0.0));
  TriangulationObservation o0 = exact_observation(Transform::Identity(), X, 1e-3);
  TriangulationObservation o1 = exact_observation(T1, X, 3e-3);
  const Vec3 normal = Vec3::UnitX().cross(X - T1.translation()).normalized();
  const Vec3 in_plane = normal.cross(o1.bearing_cam).normalized();
  o1 = TriangulationObservation::with_angular_sigma(
      T1, (o1.bearing_cam + tilt * normal + 2e-3 * in_plane).normalized(), 3e-3);
  return {o0, o1};
}

TEST(TriangulationGates, InconsistentBearingsFailTheChi2Gate) {
  // 0.06 rad off the epipolar plane against σ = 1 and 3 mrad: χ² ≈ 0.06²/(1e-6 + 9e-6) ≈ 360.
  const auto obs = inconsistent_pair(0.06);
  const TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kChi2TooLarge) << describe(r);
  EXPECT_EQ(r.dof, 1);
  EXPECT_GT(r.gate_value, r.chi2_threshold);
  EXPECT_GT(r.chi2, 100.0);
  // The same data pass with the gate disabled.
  TriangulationOptions no_gate;
  no_gate.chi2_gate_probability = 1.0;
  EXPECT_TRUE(triangulate(obs, no_gate).ok());
}

TEST(TriangulationGates, IterationLimitReportsNotConverged) {
  // Noisy rays: the midpoint is not the optimum, so one GN step cannot meet 1e-12 relative.
  const auto obs = inconsistent_pair(1e-3);
  TriangulationOptions one;
  one.max_iterations = 1;
  const TriangulationResult r = triangulate(obs, one);
  EXPECT_EQ(r.status, TriangulationStatus::kNotConverged) << describe(r, one);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT(r.gate_value, one.step_tolerance);
  const TriangulationResult full = triangulate(obs);
  EXPECT_TRUE(full.ok()) << describe(full);
  EXPECT_LE(full.iterations, 20);
}

TEST(TriangulationGates, FewerThanTwoObservationsAreRejected) {
  const std::array obs{exact_observation(Transform::Identity(), Vec3(0, 0, 2))};
  EXPECT_EQ(triangulate(obs).status, TriangulationStatus::kTooFewObservations);
  EXPECT_EQ(triangulate(std::span<const TriangulationObservation>{}).status,
            TriangulationStatus::kTooFewObservations);
}

TEST(TriangulationGates, NonUnitBearingOrDegenerateCovarianceIsInvalid) {
  const Vec3 X(0.0, 0.0, 2.0);
  std::array obs{exact_observation(Transform::Identity(), X),
                 exact_observation(pose(0.0, Vec3(0.1, 0, 0)), X)};
  obs[1].bearing_cam *= 1.01;
  TriangulationResult r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kInvalidInput);
  EXPECT_EQ(r.failed_observation, 1);
  obs[1] = exact_observation(pose(0.0, Vec3(0.1, 0, 0)), X);
  // Covariance only along the bearing: nothing on the tangent plane to weight the residual by.
  obs[0].bearing_cov = obs[0].bearing_cam * obs[0].bearing_cam.transpose();
  r = triangulate(obs);
  EXPECT_EQ(r.status, TriangulationStatus::kInvalidInput);
  EXPECT_EQ(r.failed_observation, 0);
}

// ---------------------------------------------------------------------------------------------
// Uncertainty and inputs.

TEST(TriangulationUncertainty, MoreObservationsShrinkThePredictedSigma) {
  const Camera cam = pinhole();
  const Vec3 X(0.3, -0.2, 4.0);
  const std::array<Transform, 4> poses{Transform::Identity(), pose(0.0, Vec3(0.1, 0, 0)),
                                       pose(0.0, Vec3(0.0, 0.1, 0)),
                                       pose(0.0, Vec3(-0.1, 0.05, 0))};
  std::vector<TriangulationObservation> obs;
  for (const Transform& T : poses) {
    Vec2 uv;
    ASSERT_TRUE(cam.project_to_image(T.inverse(Eigen::Isometry) * X, &uv));
    const auto o = observation_from_pixel(cam, T, uv, 0.5);
    ASSERT_TRUE(o.has_value());
    obs.push_back(*o);
  }
  double previous_sigma = std::numeric_limits<double>::infinity();
  Mat3 previous_cov = Mat3::Zero();
  for (std::size_t n = 2; n <= obs.size(); ++n) {
    const TriangulationResult r = triangulate(std::span(obs).first(n));
    ASSERT_TRUE(r.ok()) << describe(r);
    std::printf("[ figures  ] %zu views: depth %.6f ± %.4g m, inverse depth σ %.4g 1/m\n", n,
                r.depth_m, r.depth_sigma_m, r.inverse_depth_sigma);
    EXPECT_LT(r.depth_sigma_m, previous_sigma) << n << " views";
    if (n > 2) {
      // Adding a view adds JᵀJ ⪰ 0 to the information at the same (exact) point, so the old
      // covariance minus the new one is positive semi-definite; −1e-15 m² allows rounding.
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(previous_cov - r.point_cov);
      EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-15) << n << " views";
    }
    previous_sigma = r.depth_sigma_m;
    previous_cov = r.point_cov;
  }
}

TEST(TriangulationUncertainty, InverseDepthSigmaFollowsFromTheDepthSigma) {
  const auto obs = inconsistent_pair(1e-3);
  const TriangulationResult r = triangulate(obs);
  ASSERT_TRUE(r.ok()) << describe(r);
  // 1e-15 relative: ρ = 1/d and σ_ρ = σ_d/d² are single floating-point expressions.
  EXPECT_NEAR(r.inverse_depth * r.depth_m, 1.0, 1e-15);
  EXPECT_NEAR(r.inverse_depth_sigma * r.depth_m * r.depth_m / r.depth_sigma_m, 1.0, 1e-15);
  const Vec3 b0 = obs[0].bearing_cam;
  // The depth is b₀ᵀX for cam0 at the origin, up to rounding (measured 0): 1e-14 m is a few tens
  // of ulps of the few-metre depth.
  EXPECT_NEAR(r.depth_m, b0.dot(r.point_ref), 1e-14);
  // 1e-15 m²: σ_d² ≈ 1e-3 m² here, so this is rounding of one sqrt and one square.
  EXPECT_NEAR(r.depth_sigma_m * r.depth_sigma_m, b0.dot(r.point_cov * b0), 1e-15);
}

TEST(TriangulationInputs, PixelObservationUsesTheLocalAngularResolution) {
  // Pinhole at the principal point: Σ_b = (σ/f)²·diag(1, 1, 0) exactly.
  const auto centre = observation_from_pixel(pinhole(), Transform::Identity(),
                                             Vec2(319.5, 239.5), 0.5);
  ASSERT_TRUE(centre.has_value());
  const double s2 = (0.5 / 500.0) * (0.5 / 500.0);
  // 1e-20 rad²: 1e-14 relative to s2 = 1e-6, rounding in the 3x3 inverse of the camera Jacobian.
  EXPECT_NEAR((centre->bearing_cov - Vec3(s2, s2, 0).asDiagonal().toDenseMatrix()).norm(), 0.0,
              1e-20);
  // Fisheye: at 100° off-axis the angle per pixel differs from the centre's, and Σ_b stays on the
  // tangent plane (Σ_b b = 0).
  const Camera fe = fisheye();
  const Vec3 off(std::sin(100 * kDeg), 0.0, std::cos(100 * kDeg));
  Vec2 uv;
  ASSERT_TRUE(fe.project_to_image(off, &uv));
  const auto edge = observation_from_pixel(fe, Transform::Identity(), uv, 0.5);
  const auto mid = observation_from_pixel(fe, Transform::Identity(), Vec2(319.5, 239.5), 0.5);
  ASSERT_TRUE(edge && mid);
  // 1e-18 rad²: Σ_b ~ 1e-5 rad² and bᵀJ = 0 holds to rounding (~1e-16 relative).
  EXPECT_LT((edge->bearing_cov * edge->bearing_cam).norm(), 1e-18);
  const Vec3 radial(std::cos(100 * kDeg), 0.0, -std::sin(100 * kDeg));  // d b / d θ
  const double edge_radial = std::sqrt(radial.dot(edge->bearing_cov * radial));
  const double mid_radial = std::sqrt(mid->bearing_cov(0, 0));
  std::printf("[ figures  ] fisheye radial σ: %.4g mrad at centre, %.4g mrad at 100 deg\n",
              1e3 * mid_radial, 1e3 * edge_radial);
  EXPECT_GT(std::abs(edge_radial / mid_radial - 1.0), 0.1);
}

TEST(TriangulationInputs, UnliftablePixelGivesNoObservation) {
  // Far outside the double-sphere image: beyond the radius where its closed-form lift exists.
  EXPECT_FALSE(observation_from_pixel(fisheye(), Transform::Identity(), Vec2(5000.0, 5000.0), 0.5)
                   .has_value());
}

TEST(TriangulationInputs, ResultsAreDeterministic) {
  const auto obs = inconsistent_pair(1e-3);
  const TriangulationResult a = triangulate(obs), b = triangulate(obs);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.point_ref, b.point_ref);  // bitwise: same code, same inputs
  EXPECT_EQ(a.point_cov, b.point_cov);
  EXPECT_EQ(a.iterations, b.iterations);
}

// ---------------------------------------------------------------------------------------------
// Outlier rejection (the filter's landmark initialisation: rays dropped at 5σ).

// A small rig seen from a short track: 4 wide cameras yawed −60°, −20°, 20° and 60° on a 5 cm
// ring, at 4 positions 2 cm apart, seeing a point 3 m ahead at up to 80° off their axes — the
// geometry of a filter window, where every ray leaves from nearly the same place.
std::vector<TriangulationObservation> small_rig_track(const Vec3& X, double sigma_rad, Rng* rng) {
  std::vector<TriangulationObservation> obs;
  for (int k = 0; k < 4; ++k) {
    for (const double yaw_deg : {-60.0, -20.0, 20.0, 60.0}) {
      const double yaw = yaw_deg * kDeg;
      const Transform T = pose(yaw, Vec3(0.05 * std::sin(yaw) + 0.02 * k, 0.0, 0.05 * std::cos(yaw)));
      if (off_axis_angle(T, X) > 80.0 * kDeg) continue;
      Vec3 b = exact_bearing(T, X);
      const Vec3 t1 = b.unitOrthogonal(), t2 = b.cross(t1);
      const Vec2 n = sigma_rad * rng->gaussian2();
      b = (b + n.x() * t1 + n.y() * t2).normalized();
      obs.push_back(TriangulationObservation::with_angular_sigma(T, b, sigma_rad));
    }
  }
  return obs;
}

// The filter's use: rays dropped at 5σ, no χ² gate (at 0.999 it would refuse one clean point in a
// thousand, which is not what these tests are about).
TriangulationOptions outlier_options() {
  TriangulationOptions o;
  o.min_parallax_rad = 0.1 * kDeg;
  o.outlier_sigma = 5.0;
  o.chi2_gate_probability = 1.0;
  return o;
}

TEST(TriangulationOutliers, RandomRaysAreDroppedAndTheMaskNamesThem) {
  Rng rng(31);
  const double sigma = 1e-3;
  int trials = 0, exact_masks = 0;
  double worst_err = 0.0;
  for (int t = 0; t < 200; ++t) {
    const Vec3 X(rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3), 3.0);
    std::vector<TriangulationObservation> obs = small_rig_track(X, sigma, &rng);
    ASSERT_GE(obs.size(), 6u);
    // Two rays replaced by random directions up to 100° off their camera's axis, at least 10° from
    // the true ray (a wrong match anywhere in a wide fisheye image).
    std::vector<std::uint8_t> truth(obs.size(), 1);
    for (int o = 0; o < 2; ++o) {
      std::size_t i = 0;
      do {
        i = static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(obs.size()) - 1e-9));
      } while (truth[i] == 0);
      Vec3 b;
      do {
        b = Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized();
      } while (b.z() < std::cos(100.0 * kDeg) || b.dot(obs[i].bearing_cam) > std::cos(10.0 * kDeg));
      obs[i] = TriangulationObservation::with_angular_sigma(obs[i].T_ref_cam, b, sigma);
      truth[i] = 0;
    }
    std::vector<std::uint8_t> inlier(obs.size());
    const TriangulationResult r = triangulate(obs, outlier_options(), inlier);
    ASSERT_TRUE(r.ok()) << describe(r, outlier_options());
    ++trials;
    exact_masks += inlier == truth ? 1 : 0;
    worst_err = std::max(worst_err, (r.point_ref - X).norm());
  }
  std::printf("[ figures ] 200 points 3 m away, 2 random rays each: mask exact in %d, worst error %.3g m\n",
              exact_masks, worst_err);
  // Random directions ≥ 10° off lie ≫ 5σ (1 mrad) from the point, and a 1σ-noisy inlier exceeds
  // 5σ with probability exp(−12.5) ≈ 4e-6 per ray: every mask must be exact.
  EXPECT_EQ(exact_masks, trials);
  // 1 mrad rays from a 6 cm × 9 cm cluster at 3 m: the depth σ is about 3 m · 3 m · 1e-3 / 0.1 m
  // ≈ 9 cm, so 0.5 m is beyond 5σ of the worst of 200 points; an outlier left in moves it metres.
  EXPECT_LT(worst_err, 0.5);
}

TEST(TriangulationOutliers, WithoutOutlierSigmaEveryObservationIsKept) {
  Rng rng(32);
  const Vec3 X(0.2, -0.1, 3.0);
  std::vector<TriangulationObservation> obs = small_rig_track(X, 1e-3, &rng);
  std::vector<std::uint8_t> inlier(obs.size(), 0);
  TriangulationOptions o = outlier_options();
  o.outlier_sigma = std::numeric_limits<double>::infinity();
  const TriangulationResult r = triangulate(obs, o, inlier);
  ASSERT_TRUE(r.ok()) << describe(r, o);
  EXPECT_EQ(r.outliers_dropped, 0);
  for (const std::uint8_t k : inlier) EXPECT_EQ(k, 1);
  EXPECT_EQ(r.dof, 2 * static_cast<int>(obs.size()) - 3);
}

TEST(TriangulationOutliers, AnInitialPointReplacesTheMidpointAndReachesTheSameSolution) {
  Rng rng(33);
  const Vec3 X(-0.3, 0.2, 3.0);
  std::vector<TriangulationObservation> obs = small_rig_track(X, 1e-3, &rng);
  const TriangulationResult from_midpoint = triangulate(obs, outlier_options());
  const Vec3 start = X + Vec3(0.2, -0.1, 0.3);
  const TriangulationResult from_start = triangulate(obs, outlier_options(), {}, &start);
  ASSERT_TRUE(from_midpoint.ok());
  ASSERT_TRUE(from_start.ok());
  // Both converge to the same minimum to GN's step tolerance (1e-12 relative over ~3 m).
  EXPECT_LT((from_midpoint.point_ref - from_start.point_ref).norm(), 1e-9);
}

TEST(TriangulationGates, TheChiSquareGateIsTheExactQuantileAtItsProbability) {
  Rng rng(34);
  const Vec3 X(0.1, 0.1, 3.0);
  std::vector<TriangulationObservation> obs = small_rig_track(X, 1e-3, &rng);
  TriangulationOptions o = outlier_options();
  o.chi2_gate_probability = 0.999;
  const TriangulationResult r = triangulate(obs, o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.chi2_threshold, chi2_quantile(0.999, r.dof), 1e-12 * r.chi2_threshold);
  // Against published tables (χ² 0.999 quantiles: 1 dof 10.828, 3 dof 16.266), not the
  // Wilson–Hilferty approximation (11.16 and 16.55), to the tables' 3 decimals.
  const std::array<TriangulationObservation, 2> two{obs[0], obs[obs.size() - 1]};
  EXPECT_NEAR(triangulate(two, o).chi2_threshold, 10.828, 1e-3);
  const std::array<TriangulationObservation, 3> three{obs[0], obs[1], obs[obs.size() - 1]};
  EXPECT_NEAR(triangulate(three, o).chi2_threshold, 16.266, 1e-3);
  o.chi2_gate_probability = 1.0;
  EXPECT_TRUE(std::isinf(triangulate(obs, o).chi2_threshold));
}

}  // namespace
}  // namespace sb
