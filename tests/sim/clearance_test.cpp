// The rig's clearance along a trajectory (render/clearance.h) and the simulator's refusal of a
// trajectory that leaves its scene or grazes its geometry: every shipped scenario is clear; the
// room's figure-8 at 4 m amplitude (a new user's first try) and a circle that passes 5 cm from a
// wall are refused naming the time, the camera and the geom, before anything is written; a
// trajectory outside the room is refused as outside; `--allow-collisions` renders it anyway.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rig/rig_test_util.h"
#include "spherebench/core/common/error.h"
#include "spherebench/render/clearance.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "support/run_spherebench.h"

namespace sb::sim {
namespace {

namespace fs = std::filesystem;

fs::path repo_dir() { return test::rigs_dir().parent_path(); }
ScenarioDirs dirs() { return ScenarioDirs{test::rigs_dir(), repo_dir() / "models"}; }

std::optional<ClearanceViolation> violation(const Scenario& s) {
  const MjScene scene = MjScene::from_file(s.scene_file.string());
  return find_clearance_violation(scene, Trajectory(s.trajectory), s.rig, s.clearance_m, s.imu_period_ns);
}

// The default rig in the room on the given trajectory section.
Scenario room_scenario(const std::string& trajectory) {
  return parse_scenario("name: t\nscene: room\nrig: seeker_omni4\ntrajectory:\n" + trajectory, "t.yaml", repo_dir(),
                        dirs());
}

TEST(Clearance, EveryShippedScenarioKeepsItsCamerasClearOfItsScene) {
  for (const char* name : {"seeker_omni4_room.yaml", "seeker_omni4_waypoints.yaml", "euroc_stereo_room.yaml",
                           "tumvi_stereo_room.yaml", "hetero_mix_corridor.yaml", "quad_fisheye_omni_corridor.yaml",
                           "hilti2022_alphasense_hall.yaml", "updown_mix_room.yaml", "studies/room.yaml", "studies/corridor.yaml",
                           "studies/hall.yaml"}) {
    const Scenario s = load_scenario(repo_dir() / "scenarios" / name, dirs());
    const std::optional<ClearanceViolation> v = violation(s);
    EXPECT_FALSE(v) << name << ": t = " << v->t_ns << " ns, camera " << v->camera << ", " << v->geom;
  }
}

TEST(Clearance, AFigureEightWiderThanTheRoomIsCaughtAtTheFirstWallItNears) {
  // x amplitude 4 m in a room whose walls are at x = ±3 m: the first sample within 0.1 m of the
  // room's geometry (its furniture, before the walls), long before the rig would pass through it.
  const Scenario s = room_scenario("  kind: figure8\n  duration_s: 20\n  centre_m: [0, 0, 1.2]\n"
                                   "  amplitude_m: [4, 2, 0]\n  frequency_hz: [0.1, 0.1, 0]\n");
  const std::optional<ClearanceViolation> v = violation(s);
  ASSERT_TRUE(v);
  EXPECT_FALSE(v->outside);
  EXPECT_LT(v->distance_m, 0.1);
  EXPECT_EQ(v->geom, "cabinet");  // at x = 2.53-2.97 m, reached at t = 1.025 s
  EXPECT_GT(v->t_ns, 0);
}

TEST(Clearance, ACircleGrazingAWallNamesThatWall) {
  // Radius 2.92 m about x = 0: the body comes within 0.08 m of wall_px (its inner face at x = 3),
  // the cameras (on a 5 cm ring, heading along y there) up to 3.5 cm nearer; with clearance_m
  // 0.03 the same circle passes.
  Scenario s = room_scenario("  kind: circle\n  duration_s: 10\n  centre_m: [0, 0, 1.2]\n  amplitude_m: [2.92, 0.5, 0]\n"
                             "  frequency_hz: [0.1, 0.1, 0]\n");
  const std::optional<ClearanceViolation> v = violation(s);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->geom, "wall_px");
  EXPECT_GT(v->distance_m, 0.03);
  EXPECT_LT(v->distance_m, 0.0825);  // the rays over-estimate a plane's distance by at most 3 %
  s.clearance_m = 0.03;
  EXPECT_FALSE(violation(s));
}

TEST(Clearance, ATrajectoryOutsideTheRoomIsOutside) {
  const Scenario s = room_scenario("  kind: circle\n  duration_s: 2\n  centre_m: [10, 0, 1.2]\n  amplitude_m: [0, 0, 0]\n");
  const std::optional<ClearanceViolation> v = violation(s);
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->outside);
  EXPECT_EQ(v->t_ns, 0);
}

TEST(Clearance, TheSimulatorRefusesBeforeWritingAndAllowCollisionsRendersAnyway) {
  const fs::path dir = test::temp_path("case");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "wide.yaml";
  test::write_text(file, "name: wide\nscene: room\nrig: seeker_omni4\nlandmarks: {count: 10}\nrender: {supersample: 1}\n"
                         "output: {depth: false, masks: false}\ntrajectory:\n  kind: circle\n  duration_s: 0.2\n"
                         "  centre_m: [2.9, 0, 1.2]\n  amplitude_m: [0, 0, 0]\n");
  const fs::path out = dir / "out";
  const test::ProgramRun refused = test::run_spherebench({"sim", file.string(), "-o", out.string(), "--quiet"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find(file.string() + ": trajectory: at t = 0.000 s the centre of cam"), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("from geom 'wall_px' of the room scene, within clearance_m 0.1 m"), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--allow-collisions"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));  // nothing written
  const test::ProgramRun allowed =
      test::run_spherebench({"sim", file.string(), "-o", out.string(), "--quiet", "--allow-collisions"});
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_TRUE(fs::is_regular_file(out / "mav0" / "cam0" / "data.csv"));
}

}  // namespace
}  // namespace sb::sim
