// Parameter validation, failure reporting and field of view of the camera models.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "spherebench/core/camera/camera.h"

namespace sb {
namespace {

// Success when `fn` throws std::invalid_argument whose message contains every string in `parts`.
template <typename Fn>
::testing::AssertionResult throws_invalid(Fn fn, std::initializer_list<const char*> parts) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    for (const char* p : parts) {
      if (std::string(e.what()).find(p) == std::string::npos) {
        return ::testing::AssertionFailure() << "message lacks '" << p << "': " << e.what();
      }
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "expected std::invalid_argument, nothing was thrown";
}

using V = std::vector<double>;

TEST(CameraValidation, NegativeFocalLengthIsRejectedNamingTheField) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("pinhole", V{400, -400, 320, 240}, "none", V{}, 640, 480); },
                 {"intrinsics[1]", "fv", "> 0"}));
}

TEST(CameraValidation, WrongNumberOfIntrinsicsIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("omni", V{400, 400, 320, 240}, "none", V{}, 640, 480); },
                 {"intrinsics", "expects 5", "xi fu fv pu pv", "got 4"}));
}

TEST(CameraValidation, WrongNumberOfDistortionCoefficientsIsRejected) {
  EXPECT_TRUE(throws_invalid(
      [] { Camera::from_kalibr("pinhole", V{400, 400, 320, 240}, "equidistant", V{0.1, 0.2}, 640, 480); },
      {"distortion_coeffs", "expects 4", "k1 k2 k3 k4", "got 2"}));
}

TEST(CameraValidation, UnknownCameraModelIsRejectedListingTheKnownOnes) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("kannala", V{400, 400, 320, 240}, "none", V{}, 640, 480); },
                 {"camera_model", "kannala", "pinhole, omni, ds, eucm"}));
}

TEST(CameraValidation, DistortionNotSupportedByTheModelIsRejected) {
  EXPECT_TRUE(throws_invalid([] {
    Camera::from_kalibr("ds", V{-0.2, 0.6, 150, 150, 320, 240}, "radtan", V{0, 0, 0, 0}, 640, 480);
  }, {"distortion_model", "radtan", "ds", "none"}));
}

TEST(CameraValidation, DoubleSphereAlphaOutsideItsRangeIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("ds", V{-0.2, 1.0, 150, 150, 320, 240}, "none", V{}, 640, 480); },
                 {"intrinsics[1]", "alpha", "[0, 1)"}));
}

TEST(CameraValidation, EucmNonPositiveBetaIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("eucm", V{0.6, 0.0, 150, 150, 320, 240}, "none", V{}, 640, 480); },
                 {"intrinsics[1]", "beta"}));
}

TEST(CameraValidation, MeiNegativeXiIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("omni", V{-0.5, 400, 400, 320, 240}, "none", V{}, 640, 480); },
                 {"intrinsics[0]", "xi"}));
}

TEST(CameraValidation, FovNonPositiveWIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("pinhole", V{400, 400, 320, 240}, "fov", V{0.0}, 640, 480); },
                 {"distortion_coeffs[0]", "w"}));
}

TEST(CameraValidation, NonFiniteParameterIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("pinhole", V{400, NAN, 320, 240}, "none", V{}, 640, 480); },
                 {"intrinsics[1]", "finite"}));
}

TEST(CameraValidation, NonPositiveResolutionIsRejected) {
  EXPECT_TRUE(throws_invalid([] { Camera::from_kalibr("pinhole", V{400, 400, 320, 240}, "none", V{}, 0, 480); },
                 {"resolution", "> 0"}));
}

TEST(CameraFailureReporting, KannalaBrandtRefusesPixelsBeyondItsMaximumAngle) {
  // HILTI cam0's δ(θ) peaks at 91.85°: pixels farther out have no preimage.
  const Camera c = Camera::from_kalibr(
      "pinhole", V{351.31400364193297, 351.4911744656785, 367.8522793375995, 253.8402144980996},
      "equidistant",
      V{-0.03696737352869157, -0.008917880497032812, 0.008912969593422046, -0.0037685977496087313},
      720, 540);
  EXPECT_NEAR(c.fov().model_max_angle_rad * 180.0 / std::numbers::pi, 91.85, 0.01);  // printed value
  Vec3 b;
  EXPECT_FALSE(c.unproject(Vec2(367.85 + 1000.0, 253.84), &b));
  Vec2 uv;
  EXPECT_FALSE(c.project(Vec3(std::sin(1.7), 0.0, std::cos(1.7)), &uv));  // 97.4° > 91.85°
}

TEST(CameraFailureReporting, RadtanRefusesPointsBeyondTheFoldOfAStrongDistortion) {
  // k1 = −1: r(1 − r²) turns at r = 1/√3, so the distortion is not injective beyond it.
  const Camera c = Camera::from_kalibr("pinhole", V{300, 300, 320, 240}, "radtan", V{-1.0, 0, 0, 0}, 640, 480);
  const double r_fold = 1.0 / std::sqrt(3.0);
  // Closed form on both sides, rounding only (measured 1.1e-16 rad).
  EXPECT_NEAR(c.fov().model_max_angle_rad, std::atan(r_fold), 2e-15);
  Vec2 uv;
  EXPECT_TRUE(c.project(Vec3(0.9 * r_fold, 0.0, 1.0), &uv));
  EXPECT_FALSE(c.project(Vec3(1.1 * r_fold, 0.0, 1.0), &uv));
  // The largest distorted radius is r_fold·(1 − r_fold²) = 0.3849; beyond it nothing lifts.
  Vec3 b;
  EXPECT_FALSE(c.unproject(Vec2(320 + 300 * 0.40, 240), &b));
  EXPECT_TRUE(c.unproject(Vec2(320 + 300 * 0.30, 240), &b));
}

TEST(CameraFailureReporting, MeiAboveOneRefusesPixelsOutsideTheLiftDisc) {
  const double xi = 2.0;
  const Camera c = Camera::from_kalibr("omni", V{xi, 500, 500, 640, 360}, "none", V{}, 1280, 720);
  const double r_max = 1.0 / std::sqrt(xi * xi - 1.0);  // lift limit r² < 1/(ξ² − 1)
  Vec3 b;
  EXPECT_TRUE(c.unproject(Vec2(640 + 500 * (1.0 - 1e-8) * r_max, 360), &b));
  // z approaches −1/ξ like √(1 − r²/r_max²) ≈ 1.4e-4 here: inside 1e-3 of the z = −d/ξ boundary.
  EXPECT_NEAR(b.z(), -1.0 / xi, 1e-3);
  EXPECT_FALSE(c.unproject(Vec2(640 + 500 * 1.001 * r_max, 360), &b));
  EXPECT_NEAR(c.fov().model_max_angle_rad, std::acos(-1.0 / xi), 1e-15);  // closed form (measured 0)
}

TEST(CameraFieldOfView, PinholeMatchesTheClosedForm) {
  const Camera c = Camera::from_kalibr("pinhole", V{400, 400, 319.5, 239.5}, "none", V{}, 640, 480);
  // Bisection to 1e-9 rad on each side; the closed form is atan of the half-extent over f.
  EXPECT_NEAR(c.fov().horizontal_rad, 2.0 * std::atan(319.5 / 400.0), 1e-8);
  EXPECT_NEAR(c.fov().vertical_rad, 2.0 * std::atan(239.5 / 400.0), 1e-8);
  EXPECT_NEAR(c.fov().min_half_angle_rad, std::atan(239.5 / 400.0), 1e-8);
  // The corner azimuths are sampled exactly, so the corner angle is found to bisection accuracy.
  EXPECT_NEAR(c.fov().max_half_angle_rad, std::atan(std::hypot(319.5, 239.5) / 400.0), 1e-8);
}

TEST(CameraFieldOfView, EquidistantLensMatchesTheClosedFormBeyondNinetyDegrees) {
  // Zero KB4 coefficients: r_px = f·θ, so the half-extent is (w−1−cx)/f radians (here 166°).
  const Camera c = Camera::from_kalibr("pinhole", V{110, 110, 319.5, 239.5}, "equidistant", V{0, 0, 0, 0}, 640, 480);
  EXPECT_NEAR(c.fov().horizontal_rad, 2.0 * 319.5 / 110.0, 1e-8);  // bisection to 1e-9 per side
  EXPECT_GT(c.fov().horizontal_rad, std::numbers::pi);             // 333° horizontal
  EXPECT_NEAR(c.fov().vertical_rad, 2.0 * 239.5 / 110.0, 1e-8);
}

TEST(CameraFieldOfView, SeekerDesignLensReachesMoreThan206Degrees) {
  const Camera c = Camera::from_kalibr("ds", V{-0.2, 0.6, 150, 150, 319.5, 239.5}, "none", V{}, 640, 480);
  EXPECT_GT(c.fov().horizontal_rad * 180.0 / std::numbers::pi, 206.0);
}

}  // namespace
}  // namespace sb
