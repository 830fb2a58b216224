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
#include "support/panorama_truth.h"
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
      // The sphere point in camera k by the extrinsic composed from the rig file, not Uspm's own.
      const Vec3 X_cam = test::composed_T_cam_pano(rig, k) * X_pano;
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
  // 1e-9 px: closed forms plus the camera round trip, whose worst (Mei ξ ≈ 2, ~3e-13 rad near its
  // domain edge) sets the measured 1.3e-10 px (quad_fisheye_omni); other presets ≤ 1.3e-12 px.
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(multi, 0) << "no direction seen by two cameras";
  std::printf("[ figures  ] %-22s same pixel from all cameras: worst %.2e px (%d multi-camera points)\n",
              GetParam().c_str(), worst, multi);
}

TEST_P(UspmOnPresets, ForwardJacobianMatchesNumericalDifferentiation) {
  // Ridders' extrapolation is accurate to ~1e-11 relative here (measured ≤ 6.6e-12): 5e-10 leaves
  // ~75x. Bearings over the whole sphere, so > 90° off every optical axis, away from the poles and
  // the ±180° seam.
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
      EXPECT_LT(test::relative_error(J, Jn), 5e-10) << GetParam() << " cam " << k;
      ++tested;
    }
  }
  std::printf("[ figures  ] %-22s d(uv)/d(bearing) worst relative error %.2e\n", GetParam().c_str(), worst);
}

TEST_P(UspmOnPresets, CameraExtrinsicsAreTheRigFilesComposedIntoTheCam0OrientedBodyFrame) {
  // Uspm's T_pano_cam against the composition of the file's T_cam_imu (support/panorama_truth.h):
  // both take the nearest rotations (Uspm by SVD, the truth by the polar iteration) and the same
  // camera centres, so they differ by rounding: measured ≤ 8.9e-16 in the rotation and ≤ 2.9e-17 m
  // in the translation; 2e-14 and 1e-15 m leave ~20x and ~35x.
  const Rig rig = preset(GetParam());
  const Uspm uspm(rig, small_spec(3.0));
  double worst_rot = 0.0, worst_t = 0.0;
  for (int k = 0; k < uspm.num_cameras(); ++k) {
    const Transform expected = test::composed_T_pano_cam(rig, k);
    worst_rot = std::max(worst_rot, (uspm.T_pano_cam(k).linear() - expected.linear()).cwiseAbs().maxCoeff());
    worst_t = std::max(worst_t, (uspm.T_pano_cam(k).translation() - expected.translation()).norm());
  }
  EXPECT_LT(worst_rot, 2e-14) << GetParam();
  EXPECT_LT(worst_t, 1e-15) << GetParam();
  std::printf("[ figures  ] %-22s T_pano_cam vs composed from the file: rotation %.2e, translation %.2e m\n",
              GetParam().c_str(), worst_rot, worst_t);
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
  EXPECT_LT((via_ours - uv).norm(), 1e-12);  // rounding only (measured 0; ~20 ulps of 300 px)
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
  EXPECT_NEAR(uspm.pixel_from_direction(Vec3::UnitX()).x(), 255.5 + 128.0, 1e-12);  // measured 0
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
      // Rounding of closed forms (measured ≤ 4.0e-14 px): 2e-12 px leaves 50x.
      EXPECT_LT((uspm.pixel_from_direction(uspm.direction_from_pixel(uv)) - uv).norm(), 2e-12);
    }
  }
  // 100° left is the left edge of the 200° span.
  const double a = 100.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(uspm.pixel_from_direction(Vec3(-std::sin(a), 0.0, std::cos(a))).x(), -0.5, 1e-12);  // measured 0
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
  // Exact up to rounding (measured 0): 1e-12 px is ~20 ulps of 255.5.
  EXPECT_NEAR(uv.x(), 255.5, 1e-12);
  EXPECT_NEAR(uv.y(), 127.5, 1e-12);
  EXPECT_LT(uspm.T_body_pano().translation().norm(), 1e-15);
}

}  // namespace
}  // namespace sb
