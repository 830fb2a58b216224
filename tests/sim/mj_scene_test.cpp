// The rig as MuJoCo's mocap body: added when a scene does not declare it, moved kinematically, its
// pose read back exactly; the rig's own geoms (group 3) are neither drawn into its cameras nor hit
// by the landmark rays.
#include <gtest/gtest.h>

#include "spherebench/render/camera_renderer.h"
#include "spherebench/render/landmarks.h"
#include "spherebench/render/mj_scene.h"

namespace sb::sim {
namespace {

// A wall 3 m ahead (+z); `rig_geom`: the scene declares the rig with a box in group 3 right in
// front of its origin.
MjScene wall_scene(bool declare_rig_with_geom) {
  std::string xml = "<mujoco><worldbody><light directional=\"true\" dir=\"0 0 1\"/>"
                    "<geom type=\"box\" size=\"5 5 0.05\" pos=\"0 0 3\" rgba=\"1 1 1 1\"/>";
  if (declare_rig_with_geom) {
    xml += "<body name=\"spherebench_rig\" mocap=\"true\">"
           "<geom type=\"box\" size=\"0.5 0.5 0.05\" pos=\"0 0 0.5\" group=\"3\" rgba=\"1 0 0 1\"/></body>";
  }
  xml += "</worldbody></mujoco>";
  return MjScene::from_string(xml);
}

TEST(MjScene, AddsTheRigMocapBodyWhenTheSceneDoesNotDeclareIt) {
  MjScene scene = wall_scene(false);
  const int body = mj_name2id(scene.model(), mjOBJ_BODY, MjScene::kRigBodyName);
  ASSERT_GE(body, 0);
  EXPECT_GE(scene.model()->body_mocapid[body], 0);
}

TEST(MjScene, RigPoseReadBackFromMujocoIsTheOneSet) {
  MjScene scene = wall_scene(false);
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(2.3, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  T.translation() = Vec3(1.25, -0.5, 0.75);
  scene.set_rig_pose(T);
  const Transform back = scene.rig_pose();
  // Quaternion → matrix round trip in double: a few ulp.
  EXPECT_LT((back.linear() - T.linear()).norm(), 1e-14);
  EXPECT_LT((back.translation() - T.translation()).norm(), 1e-15);
}

TEST(MjScene, RigGeomsAreHiddenFromTheRigsCamerasAndRays) {
  // The box in group 3 sits 0.5 m in front of the camera; the images and the rays must see the
  // wall at 3 m through it.
  MjScene with_box = wall_scene(true), without_box = wall_scene(false);
  const Camera cam = Camera::from_kalibr("pinhole", std::vector<double>{40, 40, 31.5, 23.5}, "none", {}, 64, 48);
  CameraRenderer renderer(cam, 1);
  CameraImages a, b;
  {
    FaceRenderer gl(with_box, renderer.max_face_width(), renderer.max_face_height());
    renderer.render(gl, Transform::Identity(), 1.0, &a);
  }
  {
    FaceRenderer gl(without_box, renderer.max_face_width(), renderer.max_face_height());
    renderer.render(gl, Transform::Identity(), 1.0, &b);
  }
  EXPECT_EQ(cv::norm(a.gray, b.gray, cv::NORM_INF), 0.0);
  EXPECT_NEAR(a.range_m.at<float>(24, 32), 2.95f, 2e-3f);  // the wall's near face; the renderer's 2 mm depth contract
  std::vector<Observation> seen;
  observe_landmarks(with_box, cam, Transform::Identity(), {Landmark{7, Vec3(0.1, 0.05, 2.95)}}, 0.1, 10.0, &seen);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, 7);
}

TEST(MjScene, CopiedDataCastsTheSameRays) {
  MjScene scene = wall_scene(false);
  const auto copy = scene.copy_data();
  const Camera cam = Camera::from_kalibr("pinhole", std::vector<double>{40, 40, 31.5, 23.5}, "none", {}, 64, 48);
  std::vector<Observation> own, copied;
  const std::vector<Landmark> lms = {{1, Vec3(0.0, 0.0, 2.95)}, {2, Vec3(0.2, 0.1, 4.0)}};  // 2 is behind the wall
  observe_landmarks(scene, cam, Transform::Identity(), lms, 0.1, 10.0, &own);
  observe_landmarks(scene, cam, Transform::Identity(), lms, 0.1, 10.0, &copied, copy.get());
  ASSERT_EQ(own.size(), 1u);
  ASSERT_EQ(copied.size(), 1u);
  EXPECT_EQ(own[0].id, 1);
  EXPECT_EQ(copied[0].id, 1);
}

}  // namespace
}  // namespace sb::sim
