// The parametric ring rig of the studies: cameras where the spec puts them, upright, with the
// field of view it asks for.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "spherebench/core/rig/ring_rig.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(RingRig, CamerasSitOnTheRingAtTheirYawUprightAndTiltedAsAsked) {
  RingRigSpec s;
  s.cameras = 3;
  s.yaw_spacing_deg = 120.0;
  s.tilt_deg = 10.0;
  s.radius_m = 0.08;
  const Rig rig = make_ring_rig(s);
  ASSERT_EQ(rig.cameras.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const Transform T = rig.cameras[static_cast<std::size_t>(k)].T_body_cam();
    const double yaw = k * 120.0 * kDeg;
    const Vec3 axis(std::cos(yaw) * std::cos(10 * kDeg), std::sin(yaw) * std::cos(10 * kDeg), std::sin(10 * kDeg));
    EXPECT_NEAR((T.linear().col(2) - axis).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR((T.translation() - 0.08 * Vec3(std::cos(yaw), std::sin(yaw), 0.0)).norm(), 0.0, 1e-12) << k;
    // Upright: the image's x axis is horizontal, its y axis points down.
    EXPECT_NEAR(T.linear().col(0).z(), 0.0, 1e-12) << k;
    EXPECT_LT(T.linear().col(1).z(), 0.0) << k;
    EXPECT_NEAR((T.linear().transpose() * T.linear() - Mat3::Identity()).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12) << k;
    EXPECT_EQ(rig.cameras[static_cast<std::size_t>(k)].label, "cam" + std::to_string(k));
  }
}

TEST(RingRig, TheImageWidthSpansTheAskedFieldOfView) {
  for (const double fov : {90.0, 200.0, 250.0}) {
    RingRigSpec s;
    s.cameras = 1;
    s.fov_deg = fov;
    const Rig rig = make_ring_rig(s);  // kept: a reference into the temporary would dangle
    const Camera& c = rig.cameras[0].camera;
    // r = f·θ with f = (w/2)/(fov/2): the edge pixel centres at (w − 1)/2 from the centre lie half
    // a pixel, 0.5/f rad, inside fov/2 on each side.
    const double f = c.focal_center().fx();
    EXPECT_NEAR(c.fov().horizontal_rad, fov * kDeg - 1.0 / f, 1e-3) << fov;
    EXPECT_EQ(c.model_name(), "pinhole-equi");
  }
}

TEST(RingRig, ASpecOutOfRangeIsRefusedNamingTheField) {
  RingRigSpec s;
  s.cameras = 0;
  EXPECT_TRUE(test::throws_input_error_containing([&] { make_ring_rig(s); },
                                                  {"ring rig: cameras: expected an integer in [1, 16], got 0"}));
  s = {};
  s.fov_deg = 360.0;
  EXPECT_TRUE(test::throws_input_error_containing([&] { make_ring_rig(s); }, {"fov_deg", "(0, 360)", "got 360"}));
  s = {};
  s.radius_m = -0.1;
  EXPECT_TRUE(test::throws_input_error_containing([&] { make_ring_rig(s); }, {"radius_m", ">= 0", "-0.1"}));
}

}  // namespace
}  // namespace sb
