// The off-screen context: MuJoCo renders into it with no display and no GPU.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include "spherebench/render/osmesa_context.h"

namespace sb::sim {
namespace {

// A red box 2 m in front of a fixed camera; the camera looks along its −Z axis (MuJoCo).
constexpr const char* kScene = R"(
<mujoco>
  <visual><global offwidth="64" offheight="48"/><quality shadowsize="0" offsamples="0"/></visual>
  <worldbody>
    <light pos="0 0 5" dir="0 0 -1"/>
    <camera name="cam" pos="0 0 0" xyaxes="1 0 0 0 1 0"/>
    <geom type="box" size="0.5 0.5 0.1" pos="0 0 -2" rgba="1 0 0 1"/>
  </worldbody>
</mujoco>)";

struct ModelDeleter { void operator()(mjModel* m) const { mj_deleteModel(m); } };
struct DataDeleter { void operator()(mjData* d) const { mj_deleteData(d); } };

TEST(OsMesaContext, MuJoCoRendersASceneOffScreen) {
  OsMesaContext gl(64, 48);
  std::array<char, 1000> error{};
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  ASSERT_EQ(mj_makeEmptyFileVFS(&vfs, "scene.xml", static_cast<int>(std::strlen(kScene))), 0);
  std::memcpy(vfs.filedata[vfs.nfile - 1], kScene, std::strlen(kScene));
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML("scene.xml", &vfs, error.data(), error.size()));
  mj_deleteVFS(&vfs);
  ASSERT_TRUE(m) << error.data();
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());

  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  mjv_defaultScene(&scn);
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjr_defaultContext(&con);
  mjv_makeScene(m.get(), &scn, 100);
  mjr_makeContext(m.get(), &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = mj_name2id(m.get(), mjOBJ_CAMERA, "cam");
  mjv_updateScene(m.get(), d.get(), &opt, nullptr, &cam, mjCAT_ALL, &scn);
  const mjrRect viewport{0, 0, 64, 48};
  mjr_render(viewport, &scn, &con);
  std::vector<unsigned char> rgb(64 * 48 * 3);
  mjr_readPixels(rgb.data(), nullptr, viewport, &con);
  mjr_freeContext(&con);
  mjv_freeScene(&scn);

  // The box fills the centre of the view: red dominates there; the corners see the background.
  const auto px = [&](int x, int y) { return &rgb[3 * (y * 64 + x)]; };
  const unsigned char* centre = px(32, 24);
  EXPECT_GT(centre[0], 100);
  EXPECT_LT(centre[1], centre[0] / 2);
  const unsigned char* corner = px(1, 1);
  EXPECT_LT(corner[0], 60);
}

}  // namespace
}  // namespace sb::sim
