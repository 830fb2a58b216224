// Line-oriented projection queries through a rig's cameras: the answers are the camera models'
// own, comments and blank lines are skipped, and every bad line is an error naming the input and
// the line.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "spherebench/core/rig/camera_queries.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

using test::throws_input_error_containing;

std::string project(const Rig& rig, const std::string& input) {
  std::istringstream in(input);
  std::ostringstream out;
  project_point_lines(rig, in, "points.txt", out);
  return out.str();
}

std::string unproject(const Rig& rig, const std::string& input) {
  std::istringstream in(input);
  std::ostringstream out;
  unproject_pixel_lines(rig, in, "pixels.txt", out);
  return out.str();
}

TEST(CameraQueries, ProjectionRoundTripsThroughTheExactPrintedPixel) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  Vec2 uv;
  ASSERT_TRUE(rig.cameras[1].camera.project_to_image(Vec3(0.3, -0.2, 1.0), &uv));
  std::istringstream printed(project(rig, "# a comment\n\ncam1 0.3 -0.2 1.0\n"));
  double u = 0.0, v = 0.0;
  int valid = 0;
  printed >> u >> v >> valid;
  // %.17g reads back as the same double.
  EXPECT_EQ(u, uv.x());
  EXPECT_EQ(v, uv.y());
  EXPECT_EQ(valid, 1);
  std::istringstream bearing(unproject(rig, "1 " + std::to_string(u) + " " + std::to_string(v) + "\n"));
  double bx = 0.0, by = 0.0, bz = 0.0;
  bearing >> bx >> by >> bz >> valid;
  EXPECT_EQ(valid, 1);
  // std::to_string keeps 6 decimals of the pixel: the bearing agrees to ~1e-6 px / f ≈ 1e-8.
  EXPECT_NEAR(bx, Vec3(0.3, -0.2, 1.0).normalized().x(), 1e-7);
  EXPECT_NEAR(by, Vec3(0.3, -0.2, 1.0).normalized().y(), 1e-7);
  EXPECT_NEAR(bz, Vec3(0.3, -0.2, 1.0).normalized().z(), 1e-7);
}

TEST(CameraQueries, PointsOutsideTheModelOrImageAreNanAndInvalid) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  EXPECT_EQ(project(rig, "0 0 0 -1\n"), "nan nan 0\n");  // straight behind a 213° lens
  EXPECT_EQ(unproject(rig, "cam0 -100 -100\n"), "nan nan nan 0\n");
}

TEST(CameraQueries, BadLinesNameTheInputAndTheLine) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  EXPECT_TRUE(throws_input_error_containing([&] { project(rig, "0 1 2 3\n\n0 1 two 3\n"); },
                                            {"points.txt line 3", "'two' is not a finite number", "CAM X Y Z"}));
  EXPECT_TRUE(throws_input_error_containing([&] { project(rig, "0 1 2\n"); },
                                            {"points.txt line 1", "expected 'CAM X Y Z'", "got '0 1 2'"}));
  EXPECT_TRUE(throws_input_error_containing([&] { unproject(rig, "cam4 1 2\n"); },
                                            {"pixels.txt line 1", "unknown camera 'cam4'", "expected 0…3 or cam0…"}));
  EXPECT_TRUE(throws_input_error_containing([&] { unproject(rig, "0 inf 2\n"); },
                                            {"pixels.txt line 1", "'inf' is not a finite number", "CAM U V"}));
}

}  // namespace
}  // namespace sb
