// The USPM operator against exact truth: round trips, the sphere constraint, the paper's erratum,
// Jacobians, the radius precondition. No renderer: analytic points only.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "spherebench/core/common/error.h"
#include "spherebench/vio/panorama/uspm.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/numeric_jacobian.h"
#include "support/test_paths.h"

namespace sb {
namespace {

Rig preset(const std::string& name) {
  return load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), name));
}

PanoramaSpec small_spec(double radius_m) {
  PanoramaSpec spec;
  spec.radius_m = radius_m;
  spec.width_px = 512;
  spec.height_px = 256;
  return spec;
}

class UspmOnPresets : public ::testing::TestWithParam<std::string> {};

TEST_P(UspmOnPresets, ForwardInvertsInverseOverTheWholePanorama) {
  // 1e-9 px: both directions are closed form; the observed error is rounding (~1e-12 px).
  const Rig rig = preset(GetParam());
  const Uspm uspm(rig, small_spec(3.0));
  double worst = 0.0;
  for (int v = 0; v < 256; v += 3) {
    for (int u = 0; u < 512; u += 3) {
      for (int k = 0; k < uspm.num_cameras(); ++k) {
        const Vec2 uv(u, v);
        const Vec2 back = uspm.forward(k, uspm.inverse(k, uv));
        worst = std::max(worst, (back - uv).norm());
      }
    }
  }
  EXPECT_LT(worst, 1e-9);
  std::printf("[ figures  ] %-22s forward∘inverse worst %.2e px\n", GetParam().c_str(), worst);
}

TEST_P(UspmOnPresets, PointOnTheSphereMapsToOnePixelFromEveryCameraThatSeesIt) {
  const Rig rig = preset(GetParam());
  const Uspm uspm(rig, small_spec(3.0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> az(-std::numbers::pi, std::numbers::pi), el(-1.4, 1.4);
  int multi = 0;
  double worst = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double theta = az(rng), phi = el(rng);
    const Vec3 n(std::cos(phi) * std::sin(theta), std::sin(phi), std::cos(phi) * std::cos(theta));
    const Vec3 X_pano = uspm.spec().radius_m * n;
    const Vec2 expected = uspm.pixel_from_direction(n);
    int seen = 0;
    for (int k = 0; k < uspm.num_cameras(); ++k) {
      const Vec3 X_cam = uspm.T_cam_pano(k) * X_pano;
      Vec2 uv_cam;
      if (!rig.cameras[k].camera.project_to_image(X_cam, &uv_cam)) continue;
      ++seen;
      // Through the camera model too: pixel -> bearing -> panorama.
      Vec3 b;
      ASSERT_TRUE(rig.cameras[k].camera.unproject(uv_cam, &b));
      worst = std::max(worst, (uspm.forward(k, b) - expected).norm());
    }
    multi += seen >= 2;
  }
  // 1e-9 px: closed forms plus the camera round trip (≤ 3e-13 rad, ×W/2π px/rad ≈ 3e-11 px).
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(multi, 0) << "no direction seen by two cameras";
  std::printf("[ figures  ] %-22s same pixel from all cameras: worst %.2e px (%d multi-camera points)\n",
              GetParam().c_str(), worst, multi);
}

TEST_P(UspmOnPresets, ForwardJacobianMatchesNumericalDifferentiation) {
  // Relative 1e-6, Ridders' extrapolation (~1e-10 relative accuracy); bearings over the whole
  // sphere, so > 90° off every optical axis, away from the poles and the ±180° seam.
  const Rig rig = preset(GetParam());
  const Uspm uspm(rig, small_spec(3.0));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int tested = 0;
  while (tested < 500) {
    const Vec3 b = Vec3(u(rng), u(rng), u(rng)).normalized() * 1.7;
    for (int k = 0; k < uspm.num_cameras(); ++k) {
      Mat23 J;
      const Vec2 uv = uspm.forward(k, b, &J);
      const Vec3 dir = uspm.direction_from_pixel(uv);
      if (std::abs(dir.y()) > 0.95 || std::abs(std::atan2(dir.x(), dir.z())) > 3.0) continue;
      bool ok = false;
      const Mat23 Jn = test::ridders_jacobian<2, 3>(
          [&](const Vec3& x, Vec2* out) { *out = uspm.forward(k, x); return true; }, b, 1e-3, &ok);
      ASSERT_TRUE(ok);
      worst = std::max(worst, test::relative_error(J, Jn));
      EXPECT_LT(test::relative_error(J, Jn), 1e-6) << GetParam() << " cam " << k;
      ++tested;
    }
  }
  std::printf("[ figures  ] %-22s d(uv)/d(bearing) worst relative error %.2e\n", GetParam().c_str(), worst);
}

INSTANTIATE_TEST_SUITE_P(AllPresets, UspmOnPresets, ::testing::ValuesIn(rig_preset_names()),
                         [](const auto& p) { return p.param; });

TEST(Uspm, PapersPrintedInverseDoesNotInvertTheForward) {
  // The paper prints x = |cos φ| cos θ, z = |cos φ| sin θ. With θ = atan(x/z) in the forward,
  // that inverse sends azimuth θ to π/2 − θ; ours returns θ.
  const Rig rig = preset("seeker_omni4");
  const Uspm uspm(rig, small_spec(3.0));
  const Vec2 uv(300.0, 100.0);
  const double theta = ((uv.x() + 0.5) / 512 - 0.5) * 2.0 * std::numbers::pi;
  const double phi = ((uv.y() + 0.5) / 256 - 0.5) * std::numbers::pi;
  const Vec3 paper(std::abs(std::cos(phi)) * std::cos(theta), std::sin(phi),
                   std::abs(std::cos(phi)) * std::sin(theta));
  const Vec2 via_paper = uspm.pixel_from_direction(paper);
  const Vec2 via_ours = uspm.pixel_from_direction(uspm.direction_from_pixel(uv));
  EXPECT_GT((via_paper - uv).norm(), 10.0);  // tens of pixels off
  EXPECT_LT((via_ours - uv).norm(), 1e-9);   // rounding only
}

TEST(Uspm, FullTurnOfAzimuthUsesEveryColumnAcrossTheSeam) {
  const Rig rig = preset("seeker_omni4");
  const Uspm uspm(rig, small_spec(3.0));
  // Just left and right of straight back (θ = ±180°): the first and the last columns.
  const Vec2 left = uspm.pixel_from_direction(Vec3(-1e-3, 0.0, -1.0).normalized());
  const Vec2 right = uspm.pixel_from_direction(Vec3(1e-3, 0.0, -1.0).normalized());
  EXPECT_LT(left.x(), 0.0);
  EXPECT_GT(right.x(), 510.0);
  EXPECT_TRUE(uspm.in_panorama(left));
  EXPECT_TRUE(uspm.in_panorama(right));
  // Straight ahead is the centre column, straight right a quarter turn further.
  EXPECT_NEAR(uspm.pixel_from_direction(Vec3::UnitZ()).x(), 255.5, 1e-12);
  EXPECT_NEAR(uspm.pixel_from_direction(Vec3::UnitX()).x(), 255.5 + 128.0, 1e-9);
}

TEST(Uspm, PanoramaOfLessThanAFullTurnRoundTrips) {
  // θ_h and φ_v are free: a 200° × 100° panorama of the front of the rig.
  const Rig rig = preset("hetero_mix");
  PanoramaSpec spec = small_spec(4.0);
  spec.fov_h_rad = 200.0 * std::numbers::pi / 180.0;
  spec.fov_v_rad = 100.0 * std::numbers::pi / 180.0;
  const Uspm uspm(rig, spec);
  for (int v = 0; v < 256; v += 5) {
    for (int u = 0; u < 512; u += 5) {
      const Vec2 uv(u, v);
      EXPECT_LT((uspm.pixel_from_direction(uspm.direction_from_pixel(uv)) - uv).norm(), 1e-9);
    }
  }
  // 100° left is the left edge of the 200° span.
  const double a = 100.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(uspm.pixel_from_direction(Vec3(-std::sin(a), 0.0, std::cos(a))).x(), -0.5, 1e-9);
  EXPECT_FALSE(uspm.in_panorama(uspm.pixel_from_direction(-Vec3::UnitZ())));
}

TEST(Uspm, RadiusInsideTheRigIsRejectedNamingTheCamera) {
  const Rig rig = preset("quad_fisheye_omni");  // cameras 6 cm from the body origin
  try {
    Uspm uspm(rig, small_spec(0.05));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("radius_m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cam0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("eq. 2"), std::string::npos) << msg;
  }
}

TEST(Uspm, DefaultPanoramaFrameIsCentredOnCam0) {
  const Rig rig = preset("seeker_omni4");
  const Uspm uspm(rig, small_spec(3.0));
  // cam0's optical axis is the panorama's centre column and middle row.
  const Vec2 uv = uspm.forward(0, Vec3::UnitZ());
  EXPECT_NEAR(uv.x(), 255.5, 1e-9);
  EXPECT_NEAR(uv.y(), 127.5, 1e-9);
  EXPECT_LT(uspm.T_body_pano().translation().norm(), 1e-15);
}

}  // namespace
}  // namespace sb
