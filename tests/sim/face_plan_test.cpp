// The renderer's face plan, without GL: how many faces each field of view gets, and that every
// pixel of every camera lands on a face (a ray that no face holds would render black).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "spherebench/core/camera/camera.h"
#include "spherebench/render/face_plan.h"

namespace sb::sim {
namespace {

Camera make(std::string_view model, std::vector<double> k, std::string_view distortion, std::vector<double> d) {
  return Camera::from_kalibr(model, k, distortion, d, 640, 480);
}
Camera pinhole_90deg() { return make("pinhole", {320, 320, 319.5, 239.5}, "none", {}); }
// Kannala–Brandt equidistant, r = f·θ with f = 200: the 640-pixel width reaches 80° at its edge,
// the corners 90°.
Camera kb4_180deg() { return make("pinhole", {200, 200, 319.5, 239.5}, "equidistant", {0, 0, 0, 0}); }
// The seeker_omni4 preset's double sphere: 106.8° at the horizontal edge, 122° in the corners.
Camera ds_wide() { return make("ds", {-0.2, 0.6, 150, 150, 319.5, 239.5}, "none", {}); }
// Equidistant with f = 120: the horizontal edge is 153° off-axis, beyond the side faces' reach.
Camera kb4_300deg() { return make("pinhole", {120, 120, 319.5, 239.5}, "equidistant", {0, 0, 0, 0}); }

TEST(FacePlan, ANarrowCameraGetsOneFace) {
  EXPECT_EQ(plan_faces(pinhole_90deg(), 1).size(), 1u);
}

TEST(FacePlan, AFisheyeWithinOneTwentyFiveDegreesGetsFrontAndSideFaces) {
  for (const Camera& cam : {kb4_180deg(), ds_wide()}) {
    ASSERT_LT(cam.fov().max_half_angle_rad, 123.0 * std::numbers::pi / 180.0);
    EXPECT_EQ(plan_faces(cam, 1).size(), 5u);
  }
}

TEST(FacePlan, ALensBeyondOneTwentyFiveDegreesAlsoGetsTheBackFace) {
  const Camera cam = kb4_300deg();
  ASSERT_GT(cam.fov().max_half_angle_rad + 2.0 * std::numbers::pi / 180.0, 125.26 * std::numbers::pi / 180.0);
  EXPECT_EQ(plan_faces(cam, 1).size(), 6u);
}

TEST(FacePlan, EveryLiftablePixelLandsOnAFace) {
  // The image corners of wide lenses lie on the side faces' diagonals, the farthest they reach.
  for (const Camera& cam : {pinhole_90deg(), kb4_180deg(), ds_wide(), kb4_300deg()}) {
    for (const int supersample : {1, 2}) {
      const std::vector<FaceSpec> faces = plan_faces(cam, supersample);
      int lifted = 0, missed = 0;
      for (int v = 0; v < cam.height_px(); v += 3) {
        for (int u = 0; u < cam.width_px(); u += 3) {
          Vec3 b;
          if (!cam.unproject(Vec2(u, v), &b)) continue;
          ++lifted;
          missed += locate_on_faces(faces, b) < 0 ? 1 : 0;
        }
      }
      EXPECT_GT(lifted, 1000);
      EXPECT_EQ(missed, 0) << "supersample " << supersample;
    }
  }
}

TEST(FacePlan, ARayIsLocatedOnTheFaceItIsMostNearlyAheadOf) {
  const std::vector<FaceSpec> faces = plan_faces(kb4_300deg(), 1);
  Vec2 px;
  double range_per_z = 0.0;
  EXPECT_EQ(locate_on_faces(faces, Vec3(0.1, -0.1, 1.0).normalized(), &px, &range_per_z), 0);  // front
  // Along the front face's axis the range equals the planar depth.
  EXPECT_EQ(locate_on_faces(faces, Vec3::UnitZ(), &px, &range_per_z), 0);
  EXPECT_DOUBLE_EQ(range_per_z, 1.0);
  EXPECT_GT(locate_on_faces(faces, Vec3(1.0, 0.0, 0.2).normalized()), 0);  // a side face
  EXPECT_EQ(locate_on_faces(faces, -Vec3::UnitZ()), 5);                    // the back face
}

}  // namespace
}  // namespace sb::sim
