// The scenario loader (sim/scenario.h): the shipped scenarios, defaults, degree conversion, rig
// files relative to the scenario, the echo round trip, and one test per kind of bad input, each
// checking that the message names the file, the field and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "spherebench/core/rig/rig_presets.h"
#include "rig/rig_test_util.h"
#include "spherebench/sim/scenario.h"

namespace sb::sim {
namespace {

std::filesystem::path repo_dir() { return test::rigs_dir().parent_path(); }
std::filesystem::path scenarios_dir() { return repo_dir() / "scenarios"; }
ScenarioDirs dirs() { return ScenarioDirs{test::rigs_dir(), repo_dir() / "models"}; }

const std::vector<std::string>& shipped() {
  static const std::vector<std::string> files = {
      "euroc_stereo_room.yaml",         "tumvi_stereo_room.yaml",  "hilti2022_alphasense_hall.yaml",
      "quad_fisheye_omni_corridor.yaml", "seeker_omni4_room.yaml", "hetero_mix_corridor.yaml",
      "seeker_omni4_waypoints.yaml",    "updown_mix_room.yaml"};
  return files;
}

// A minimal valid scenario; tests append or replace lines.
const char* kMinimal =
    "name: t\n"
    "scene: room\n"
    "rig: euroc_stereo\n"
    "trajectory:\n"
    "  kind: circle\n";

// Writes `yaml` to a per-test file and loads it; returns the file path through `file`.
Scenario load_text(const std::string& yaml, std::filesystem::path* file = nullptr) {
  const std::filesystem::path f = test::temp_path("scenario.yaml");
  test::write_text(f, yaml);
  if (file) *file = f;
  return load_scenario(f, dirs());
}

// Expects loading `yaml` to fail with a message containing the file name and every one of `parts`.
::testing::AssertionResult fails_with(const std::string& yaml, std::initializer_list<std::string_view> parts) {
  const std::filesystem::path f = test::temp_path("scenario.yaml");
  test::write_text(f, yaml);
  const std::string file = f.string();
  auto result = test::throws_input_error_containing([&] { load_scenario(f, dirs()); }, parts);
  if (!result) return result;
  return test::throws_input_error_containing([&] { load_scenario(f, dirs()); }, {file + ": "});
}

std::string waypoint_yaml(const std::vector<double>& t_s) {
  std::string y = "name: w\nscene: room\nrig: euroc_stereo\ntrajectory:\n  kind: waypoints\n  waypoints:\n";
  for (double t : t_s) {
    y += "    - {t_s: " + std::to_string(t) + ", p_m: [0, 0, 1], rpy_deg: [0, 0, 0]}\n";
  }
  return y;
}

struct Box {
  Vec3 lo, hi;
};
// The scene extents stated in scenario.h.
Box scene_box(const std::string& scene) {
  if (scene == "room" || scene == "tiles" || scene == "plain") return {Vec3(-3.0, -2.5, 0.0), Vec3(3.0, 2.5, 3.0)};
  if (scene == "corridor") return {Vec3(-10.0, -1.0, 0.0), Vec3(10.0, 1.0, 2.5)};
  return {Vec3(-15.0, -10.0, 0.0), Vec3(15.0, 10.0, 8.0)};
}

TEST(Scenario, EveryShippedScenarioLoads) {
  for (const std::string& f : shipped()) {
    SCOPED_TRACE(f);
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(scenarios_dir() / f, dirs()));
    EXPECT_EQ(s.name + ".yaml", f);
    EXPECT_FALSE(s.rig.cameras.empty());
    EXPECT_EQ(s.scene_file, repo_dir() / "models" / (s.scene + ".xml"));
    EXPECT_GT(s.trajectory.duration_s, 0.0);
  }
}

TEST(Scenario, EveryRigPresetHasAShippedScenario) {
  for (const std::string& preset : rig_preset_names()) {
    bool found = false;
    for (const std::string& f : shipped()) {
      found = found || load_scenario(scenarios_dir() / f, dirs()).rig_preset == preset;
    }
    EXPECT_TRUE(found) << "no shipped scenario uses rig preset " << preset;
  }
}

// Parametric paths stay within centre ± amplitude per axis; waypoints are checked pose by pose.
TEST(Scenario, ShippedTrajectoriesStayHalfAMetreFromTheWalls) {
  for (const std::string& f : shipped()) {
    SCOPED_TRACE(f);
    const Scenario s = load_scenario(scenarios_dir() / f, dirs());
    const Box box = scene_box(s.scene);
    std::vector<std::pair<Vec3, Vec3>> extents;  // lo, hi
    if (s.trajectory.kind == TrajectorySpec::Kind::kWaypoints) {
      for (const auto& w : s.trajectory.waypoints) extents.emplace_back(w.p_world_m, w.p_world_m);
    } else {
      extents.emplace_back(s.trajectory.centre_m - s.trajectory.amplitude_m,
                           s.trajectory.centre_m + s.trajectory.amplitude_m);
    }
    for (const auto& [lo, hi] : extents) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(lo[i], box.lo[i] + 0.5) << "axis " << i;
        EXPECT_LE(hi[i], box.hi[i] - 0.5) << "axis " << i;
      }
    }
  }
}

// The truth matrix's scenarios (scenarios/studies/truth_matrix/): every scene x motion, each within
// half a metre of the walls on its parametric extent or at each waypoint, like the shipped ones.
TEST(Scenario, EveryTruthMatrixScenarioLoadsAndStaysHalfAMetreFromTheWalls) {
  int files = 0;
  for (const std::string scene : {"room", "corridor", "hall", "tiles", "plain"}) {
    for (const std::string motion : {"walk", "fast", "rotate", "hover"}) {
      const std::string f = scene + "_" + motion + ".yaml";
      SCOPED_TRACE(f);
      Scenario s;
      ASSERT_NO_THROW(s = load_scenario(scenarios_dir() / "studies" / "truth_matrix" / f, dirs()));
      ++files;
      EXPECT_EQ(s.scene, scene);
      EXPECT_TRUE(s.output.depth);  // the track cells' truth
      const Box box = scene_box(s.scene);
      Vec3 lo = s.trajectory.centre_m - s.trajectory.amplitude_m, hi = s.trajectory.centre_m + s.trajectory.amplitude_m;
      if (s.trajectory.kind == TrajectorySpec::Kind::kWaypoints) {
        lo = hi = s.trajectory.waypoints.front().p_world_m;
        for (const auto& w : s.trajectory.waypoints) {
          lo = lo.cwiseMin(w.p_world_m);
          hi = hi.cwiseMax(w.p_world_m);
        }
      }
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(lo[i], box.lo[i] + 0.5) << "axis " << i;
        EXPECT_LE(hi[i], box.hi[i] - 0.5) << "axis " << i;
      }
    }
  }
  EXPECT_EQ(files, 20);
}

TEST(Scenario, AnotherRigFliesItWithItsOwnCameraTiming) {
  Scenario s = load_text(kMinimal);  // euroc_stereo: two cameras
  Rig rig = test::load_preset_rig("seeker_omni4");
  rig.cameras[2].timeshift_cam_imu_s = 0.003;
  use_rig(s, rig);
  ASSERT_EQ(s.effects.cameras.size(), 4u);
  EXPECT_EQ(s.effects.cameras[2].timeshift_cam_imu_s, 0.003);
  EXPECT_EQ(s.rig.cameras.size(), 4u);
}

TEST(ScenarioErrors, PerCameraSettingsDoNotCarryOverToARigOfAnotherCameraCount) {
  const Rig four = test::load_preset_rig("seeker_omni4");
  for (const std::string& section : {std::string("cameras:\n  exposure_s: [0.004, 0]\n"),
                                     std::string("render:\n  camera_gains: [1.0, 0.8]\n"),
                                     std::string("faults:\n  cameras:\n    - {camera: 1, dropped_at_s: [2]}\n")}) {
    Scenario s = load_text(std::string(kMinimal) + section);
    if (section.rfind("faults", 0) == 0) {
      Rig one = four;
      one.cameras.erase(one.cameras.begin() + 1, one.cameras.end());
      EXPECT_TRUE(test::throws_input_error_containing([&] { use_rig(s, one); }, {"faults.cameras", "set for the scenario's 2 cameras"}));
      continue;
    }
    const std::string key = section.rfind("cameras", 0) == 0 ? "cameras" : "render.camera_gains";
    EXPECT_TRUE(test::throws_input_error_containing([&] { use_rig(s, four); },
                                                    {s.source, key + ": set for the scenario's 2 cameras", "(4 cameras)"}))
        << section;
  }
}

TEST(Scenario, DefaultIsSeekerOmni4InTheRoom) {
  const Scenario s = load_scenario(scenarios_dir() / "seeker_omni4_room.yaml", dirs());
  EXPECT_EQ(s.name, "seeker_omni4_room");
  EXPECT_EQ(s.scene, "room");
  EXPECT_EQ(s.rig_preset, "seeker_omni4");
  EXPECT_EQ(s.rig_file, rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  EXPECT_EQ(s.imu_file, rig_preset_imu(test::rigs_dir(), "seeker_omni4"));
  EXPECT_EQ(s.rig.cameras.size(), 4u);
  EXPECT_EQ(s.camera_rate_hz, 20.0);
  EXPECT_EQ(s.camera_period_ns, 50'000'000);
  EXPECT_EQ(s.imu_rate_hz, 200.0);
  EXPECT_EQ(s.imu_period_ns, 5'000'000);
  EXPECT_EQ(s.imu.rate_hz, 200.0);
  EXPECT_EQ(s.trajectory.static_start_s, 2.0);
  EXPECT_NEAR(s.trajectory.static_start_s + s.trajectory.duration_s, 20.0, 1.0);  // "about 20 s"
  EXPECT_TRUE(s.trajectory.kind == TrajectorySpec::Kind::kCircle ||
              s.trajectory.kind == TrajectorySpec::Kind::kFigure8);
  EXPECT_EQ(s.trajectory.centre_m, Vec3(0.0, 0.0, 1.2));
  EXPECT_TRUE(s.noise.imu);
  EXPECT_EQ(s.noise.pixel_sigma_px, 0.0);
  // The default writes images, IMU and truth but no per-frame depth or masks (1.2 MB per image,
  // ~1.9 GB for 20 s), and renders without supersampling to stay above 0.5x real time.
  EXPECT_FALSE(s.output.depth);
  EXPECT_FALSE(s.output.masks);
  EXPECT_EQ(s.render.supersample, 1);
}

TEST(Scenario, OmittedKeysTakeTheirDefaults) {
  const Scenario s = load_text(kMinimal);
  const TrajectorySpec spec;
  EXPECT_EQ(s.seed, 0u);
  EXPECT_EQ(s.camera_rate_hz, 20.0);
  EXPECT_EQ(s.camera_period_ns, 50'000'000);
  EXPECT_EQ(s.imu_rate_hz, 200.0);  // the euroc_stereo imu.yaml update_rate
  EXPECT_EQ(s.imu_period_ns, 5'000'000);
  EXPECT_FALSE(s.imu_explicit);
  EXPECT_EQ(s.trajectory.duration_s, spec.duration_s);
  EXPECT_EQ(s.trajectory.static_start_s, spec.static_start_s);
  EXPECT_EQ(s.trajectory.amplitude_m, spec.amplitude_m);
  EXPECT_EQ(s.trajectory.attitude_amplitude_rad, spec.attitude_amplitude_rad);
  EXPECT_EQ(s.render.supersample, 2);
  EXPECT_EQ(s.render.brightness, 1.0);
  EXPECT_TRUE(s.render.brightness_schedule.empty());
  EXPECT_EQ(s.noise.pixel_sigma_px, 0.0);
  EXPECT_TRUE(s.noise.imu);
  EXPECT_EQ(s.landmarks.count, 2000);
  EXPECT_TRUE(s.output.depth);
  EXPECT_TRUE(s.output.masks);
}

TEST(Scenario, ValuesAreReadAndDegreesBecomeRadians) {
  const Scenario s = load_text(
      "name: v\nseed: 18446744073709551615\nscene: hall\nrig: tumvi_stereo\ncamera_rate_hz: 40\n"
      "imu_rate_hz: 400\n"
      "trajectory:\n  kind: lissajous\n  duration_s: 7.5\n  static_start_s: 0\n  centre_m: [1, 2, 3]\n"
      "  amplitude_m: [0.5, 0.25, 0]\n  frequency_hz: [0.1, 0.2, 0.3]\n  phase_rad: [0, -1, 3.5]\n"
      "  attitude_amplitude_deg: [180, 90, 45]\n  attitude_frequency_hz: [1, 2, 3]\n"
      "render:\n  supersample: 4\n  brightness: 0.5\n  brightness_schedule:\n"
      "    - {t_s: 1, gain: 2}\n    - {t_s: 3, gain: 0.5}\n"
      "noise:\n  pixel_sigma_px: 0.7\n  imu: false\n"
      "landmarks:\n  count: 10\n  min_depth_m: 0.5\n  max_depth_m: 5\n"
      "output:\n  depth: false\n  masks: False\n");
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.scene, "hall");
  EXPECT_EQ(s.camera_period_ns, 25'000'000);
  EXPECT_EQ(s.imu_period_ns, 2'500'000);
  EXPECT_EQ(s.imu.rate_hz, 400.0);
  EXPECT_EQ(s.trajectory.kind, TrajectorySpec::Kind::kLissajous);
  EXPECT_EQ(s.trajectory.duration_s, 7.5);
  EXPECT_EQ(s.trajectory.centre_m, Vec3(1, 2, 3));
  EXPECT_EQ(s.trajectory.phase_rad, Vec3(0, -1, 3.5));
  EXPECT_DOUBLE_EQ(s.trajectory.attitude_amplitude_rad.x(), std::numbers::pi);
  EXPECT_DOUBLE_EQ(s.trajectory.attitude_amplitude_rad.y(), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(s.trajectory.attitude_amplitude_rad.z(), std::numbers::pi / 4);
  EXPECT_EQ(s.render.supersample, 4);
  ASSERT_EQ(s.render.brightness_schedule.size(), 2u);
  EXPECT_EQ(s.render.brightness_schedule[1].gain, 0.5);
  EXPECT_EQ(s.noise.pixel_sigma_px, 0.7);
  EXPECT_FALSE(s.noise.imu);
  EXPECT_EQ(s.landmarks.count, 10);
  EXPECT_FALSE(s.output.depth);
  EXPECT_FALSE(s.output.masks);
  // brightness × gain, linear between keys, held outside.
  EXPECT_DOUBLE_EQ(brightness_at(s.render, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(brightness_at(s.render, 2.0), 0.5 * 1.25);
  EXPECT_DOUBLE_EQ(brightness_at(s.render, 10.0), 0.25);
}

TEST(Scenario, WaypointsConvertDegreesAndSetTheDuration) {
  const Scenario s = load_scenario(scenarios_dir() / "seeker_omni4_waypoints.yaml", dirs());
  ASSERT_EQ(s.trajectory.kind, TrajectorySpec::Kind::kWaypoints);
  ASSERT_GE(s.trajectory.waypoints.size(), 4u);
  EXPECT_EQ(s.trajectory.waypoints.front().t_s, 0.0);
  EXPECT_EQ(s.trajectory.duration_s, s.trajectory.waypoints.back().t_s);
  EXPECT_DOUBLE_EQ(s.trajectory.waypoints[1].rpy_rad.z(), 45.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(s.trajectory.waypoints[1].p_world_m, Vec3(1.5, -1.2, 1.3));
}

TEST(Scenario, RigAndImuFilesResolveRelativeToTheScenario) {
  const std::filesystem::path dir = test::temp_path("case");
  std::filesystem::remove_all(dir);  // a previous run's files
  std::filesystem::create_directories(dir / "calib");
  std::filesystem::copy_file(rig_preset_camchain(test::rigs_dir(), "hetero_mix"), dir / "calib" / "chain.yaml");
  std::filesystem::copy_file(rig_preset_imu(test::rigs_dir(), "tumvi_stereo"), dir / "calib" / "imu.yaml");
  test::write_text(dir / "s.yaml", "name: f\nscene: corridor\nrig: calib/chain.yaml\ntrajectory:\n  kind: figure8\n");
  const Scenario s = load_scenario(dir / "s.yaml", dirs());
  EXPECT_TRUE(s.rig_preset.empty());
  EXPECT_EQ(s.rig_file, dir / "calib" / "chain.yaml");
  EXPECT_EQ(s.imu_file, dir / "calib" / "imu.yaml");  // beside the camchain
  EXPECT_TRUE(test::rigs_bitwise_equal(s.rig, test::load_preset_rig("hetero_mix")));
  EXPECT_EQ(s.imu.accel_white_mps2_per_rthz, test::load_preset_imu("tumvi_stereo").accel_white_mps2_per_rthz);

  test::write_text(dir / "t.yaml", std::string(kMinimal) + "imu: calib/imu.yaml\n");
  const Scenario t = load_scenario(dir / "t.yaml", dirs());
  EXPECT_TRUE(t.imu_explicit);
  EXPECT_EQ(t.imu_file, dir / "calib" / "imu.yaml");
}

TEST(Scenario, EchoParsesBackToTheSameScenario) {
  for (const std::string& f : shipped()) {
    SCOPED_TRACE(f);
    const Scenario a = load_scenario(scenarios_dir() / f, dirs());
    const std::string echo = format_scenario_echo(a, "spherebench 0.1.0 \"test\"\nopencv 4");
    const Scenario b = parse_scenario(echo, a.source, "/nonexistent", dirs());
    EXPECT_EQ(format_scenario_echo(b, "spherebench 0.1.0 \"test\"\nopencv 4"), echo);
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.seed, a.seed);
    EXPECT_EQ(b.rig_file, a.rig_file);
    EXPECT_EQ(b.camera_period_ns, a.camera_period_ns);
    EXPECT_EQ(b.imu_period_ns, a.imu_period_ns);
    EXPECT_EQ(b.trajectory.centre_m, a.trajectory.centre_m);
    EXPECT_EQ(b.trajectory.waypoints.size(), a.trajectory.waypoints.size());
    EXPECT_EQ(b.render.brightness_schedule.size(), a.render.brightness_schedule.size());
    EXPECT_EQ(b.trajectory.attitude_amplitude_rad, a.trajectory.attitude_amplitude_rad);
    for (std::size_t i = 0; i < a.trajectory.waypoints.size(); ++i) {
      EXPECT_EQ(b.trajectory.waypoints[i].rpy_rad, a.trajectory.waypoints[i].rpy_rad);
      EXPECT_EQ(b.trajectory.waypoints[i].p_world_m, a.trajectory.waypoints[i].p_world_m);
    }
  }
  EXPECT_NE(format_scenario_echo(load_text(kMinimal), "v1").find("software: \"v1\""), std::string::npos);
}

TEST(Scenario, ExactPeriods) {
  TimeNs p = 0;
  EXPECT_TRUE(exact_period_ns(20.0, &p));
  EXPECT_EQ(p, 50'000'000);
  EXPECT_TRUE(exact_period_ns(200.0, &p));
  EXPECT_EQ(p, 5'000'000);
  EXPECT_TRUE(exact_period_ns(400.0, &p));
  EXPECT_EQ(p, 2'500'000);
  EXPECT_TRUE(exact_period_ns(12.5, &p));
  EXPECT_EQ(p, 80'000'000);
  EXPECT_FALSE(exact_period_ns(30.0, &p));
  EXPECT_FALSE(exact_period_ns(0.0, &p));
  EXPECT_FALSE(exact_period_ns(-20.0, &p));
  EXPECT_FALSE(exact_period_ns(3e9, &p));
}

TEST(Scenario, SceneNamesResolveUnderTheModelsDir) {
  EXPECT_EQ(scene_names(), (std::vector<std::string>{"room", "corridor", "hall", "tiles", "plain"}));
  EXPECT_EQ(scene_model_file("/m", "corridor"), std::filesystem::path("/m/corridor.xml"));
  EXPECT_TRUE(test::throws_input_error_containing([] { scene_model_file("/m", "garden"); },
                                                  {"unknown scene 'garden'", "room corridor hall tiles"}));
}

// ---- one test per kind of bad input ----

TEST(ScenarioErrors, MissingFile) {
  const std::filesystem::path f = test::temp_path("absent.yaml");
  EXPECT_TRUE(test::throws_input_error_containing([&] { load_scenario(f, dirs()); },
                                                  {f.string(), "file not found"}));
}

TEST(ScenarioErrors, MalformedYaml) {
  EXPECT_TRUE(fails_with("name: t\ntrajectory: [1, 2\n", {"malformed YAML at line"}));
}

TEST(ScenarioErrors, UnknownKey) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "camera_rate: 20\n",
                         {"unknown field 'camera_rate'", "expected one of:", "camera_rate_hz"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  supersampling: 2\n",
                         {"render: unknown field 'supersampling'", "supersample", "brightness_schedule"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "  radius_m: 2\n",
                         {"trajectory: unknown field 'radius_m'", "amplitude_m"}));
}

TEST(ScenarioErrors, DuplicateKey) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "noise:\n  imu: true\n  imu: false\n",
                         {"noise: duplicate field 'imu'"}));
}

TEST(ScenarioErrors, WrongType) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "camera_rate_hz: fast\n",
                         {"camera_rate_hz: expected a number, got 'fast'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "output:\n  depth: yes please\n",
                         {"output.depth: expected true or false, got 'yes please'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "seed: -3\n",
                         {"seed: expected a non-negative integer below 2^64, got '-3'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "  centre_m: [0, 1]\n",
                         {"trajectory.centre_m: expected a list of 3 numbers", "got 2 values"}));
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: euroc_stereo\ntrajectory: circle\n",
                         {"trajectory: expected a mapping"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  supersample: 1.5\n",
                         {"render.supersample: expected an integer, got '1.5'"}));
}

TEST(ScenarioErrors, MissingRequiredKey) {
  // Required: name, scene, rig, trajectory and trajectory.kind.
  EXPECT_TRUE(fails_with("scene: room\nrig: euroc_stereo\ntrajectory:\n  kind: circle\n",
                         {"missing required field 'name'"}));
  EXPECT_TRUE(fails_with("name: t\nrig: euroc_stereo\ntrajectory:\n  kind: circle\n",
                         {"missing required field 'scene'"}));
  EXPECT_TRUE(fails_with("name: t\nscene: room\ntrajectory:\n  kind: circle\n",
                         {"missing required field 'rig'"}));
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: euroc_stereo\n",
                         {"missing required field 'trajectory'"}));
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: euroc_stereo\ntrajectory:\n  duration_s: 3\n",
                         {"trajectory: missing required field 'kind'"}));
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: euroc_stereo\ntrajectory:\n  kind: waypoints\n",
                         {"trajectory: missing required field 'waypoints'"}));
}

TEST(ScenarioErrors, NegativeDuration) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "  duration_s: -5\n",
                         {"trajectory.duration_s: expected a value > 0 seconds, got '-5'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "  static_start_s: -1\n",
                         {"trajectory.static_start_s: expected a value >= 0 seconds, got '-1'"}));
}

TEST(ScenarioErrors, RateNotDividingOneSecond) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "camera_rate_hz: 30\n",
                         {"camera_rate_hz: expected a rate whose period 1e9 / rate is a whole number of "
                          "nanoseconds", "got '30'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "imu_rate_hz: 300\n",
                         {"imu_rate_hz: expected a rate whose period", "got '300'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "camera_rate_hz: 0\n",
                         {"camera_rate_hz: expected a value > 0 Hz, got '0'"}));
  for (const char* ok : {"20", "200", "400"}) {
    EXPECT_NO_THROW(load_text(std::string(kMinimal) + "camera_rate_hz: " + ok + "\nimu_rate_hz: " + ok + "\n"));
  }
}

TEST(ScenarioErrors, UnknownScene) {
  EXPECT_TRUE(fails_with("name: t\nscene: garden\nrig: euroc_stereo\ntrajectory:\n  kind: circle\n",
                         {"scene: unknown scene 'garden', expected one of: room corridor hall"}));
}

TEST(ScenarioErrors, UnknownRigPreset) {
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: euroc_mono\ntrajectory:\n  kind: circle\n",
                         {"rig: unknown rig preset 'euroc_mono', expected one of:", "seeker_omni4",
                          "camchain path"}));
}

TEST(ScenarioErrors, RigFileNotFound) {
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: calib/none.yaml\ntrajectory:\n  kind: circle\n",
                         {"rig: Kalibr camchain file", "none.yaml not found"}));
}

TEST(ScenarioErrors, WaypointsNotIncreasing) {
  EXPECT_TRUE(fails_with(waypoint_yaml({0, 1, 3, 2}),
                         {"trajectory.waypoints[3].t_s: expected strictly increasing t_s"}));
  EXPECT_TRUE(fails_with(waypoint_yaml({0, 1, 1, 2}),
                         {"trajectory.waypoints[2].t_s: expected strictly increasing t_s"}));
  EXPECT_TRUE(fails_with(waypoint_yaml({0.5, 1, 2, 3}),
                         {"trajectory.waypoints[0].t_s: expected 0 for the first waypoint"}));
}

TEST(ScenarioErrors, TooFewWaypoints) {
  EXPECT_TRUE(fails_with(waypoint_yaml({0, 1, 2}),
                         {"trajectory.waypoints: expected at least 4 waypoints, got 3"}));
}

TEST(ScenarioErrors, WaypointKeysDoNotMix) {
  EXPECT_TRUE(fails_with(waypoint_yaml({0, 1, 2, 3}) + "  duration_s: 3\n",
                         {"trajectory.duration_s: not used with kind: waypoints"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "  waypoints: []\n",
                         {"trajectory.waypoints: only used with kind: waypoints"}));
}

TEST(ScenarioErrors, NonPositiveBrightness) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  brightness: 0\n",
                         {"render.brightness: expected a value > 0", "got '0'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  brightness_schedule:\n    - {t_s: 0, gain: -1}\n",
                         {"render.brightness_schedule[0].gain: expected a value > 0", "got '-1'"}));
}

TEST(ScenarioErrors, CameraGainsNeedOnePositiveGainPerRigCamera) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  camera_gains: [1, 0.5, 2]\n",
                         {"render.camera_gains: expected one gain per rig camera (2), got 3"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  camera_gains: [1, 0]\n",
                         {"render.camera_gains[1]: expected a value > 0", "got '0'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  camera_gains: 2\n",
                         {"render.camera_gains: expected a list of one gain > 0 per camera"}));
}

TEST(Scenario, CameraGainsScaleEachCameraAndEchoLosslessly) {
  const Scenario s = load_text(std::string(kMinimal) + "render:\n  camera_gains: [0.7, 1.3]\n");
  EXPECT_EQ(camera_gain(s.render, 0), 0.7);
  EXPECT_EQ(camera_gain(s.render, 1), 1.3);
  const std::string echo = format_scenario_echo(s, "v1");
  EXPECT_NE(echo.find("camera_gains: [0.7, 1.3]"), std::string::npos) << echo;
  const Scenario b = parse_scenario(echo, s.source, "/nonexistent", dirs());
  EXPECT_EQ(b.render.camera_gains, s.render.camera_gains);
  // Without the key every camera has gain 1.
  EXPECT_EQ(camera_gain(load_text(kMinimal).render, 1), 1.0);
}

TEST(ScenarioErrors, OutOfRangeValues) {
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "render:\n  supersample: 5\n",
                         {"render.supersample: expected an integer in [1, 4], got '5'"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "landmarks:\n  min_depth_m: 3\n  max_depth_m: 2\n",
                         {"landmarks.max_depth_m: expected max_depth_m (2) > min_depth_m (3)"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "  amplitude_m: [1, -1, 0]\n",
                         {"trajectory.amplitude_m: expected 3 values >= 0"}));
  EXPECT_TRUE(fails_with("name: a/b\nscene: room\nrig: euroc_stereo\ntrajectory:\n  kind: circle\n",
                         {"name: expected a non-empty name of letters, digits"}));
  EXPECT_TRUE(fails_with("name: t\nscene: room\nrig: euroc_stereo\ntrajectory:\n  kind: spiral\n",
                         {"trajectory.kind: expected one of: circle figure8 lissajous waypoints, got 'spiral'"}));
}

TEST(Scenario, CameraEffectsAreReadPerCameraAndEchoLosslessly) {
  const Scenario s = load_text(std::string(kMinimal) +
                               "cameras:\n  timeshift_cam_imu_s: [0.001, -0.002]\n  frame_jitter_s: 0.0001\n"
                               "  exposure_s: [0.004, 0]\n  blur_samples: 7\n  line_delay_s: [3.0e-5, 0]\n"
                               "  shutter_bands: 32\n  vignetting: 0.25\n"
                               "  auto_exposure: {target_mean: 90, time_constant_s: 0.2}\n"
                               "faults:\n  imu:\n    nan_at_s: [1.5, 2.5]\n    gaps: [{at_s: 3, duration_s: 0.05}]\n"
                               "  cameras:\n    - {camera: 1, dropped_at_s: [2], delay_s: 0.003, dead: [{from_s: 4, to_s: 5}]}\n");
  ASSERT_EQ(s.effects.cameras.size(), 2u);
  EXPECT_EQ(s.effects.cameras[0].exposure_s, 0.004);
  EXPECT_EQ(s.effects.cameras[1].exposure_s, 0.0);
  EXPECT_EQ(s.effects.cameras[1].blur_samples, 7);  // a scalar applies to every camera
  EXPECT_EQ(s.effects.cameras[1].frame_jitter_s, 0.0001);
  EXPECT_TRUE(s.effects.auto_exposure.enabled);
  EXPECT_EQ(s.effects.auto_exposure.target_mean, 90.0);
  EXPECT_EQ(s.effects.auto_exposure.max_gain, 4.0);  // the default
  // The rig as the written camchain will describe it.
  EXPECT_EQ(s.rig.cameras[1].timeshift_cam_imu_s, -0.002);
  ASSERT_TRUE(s.rig.cameras[0].line_delay_s.has_value());
  EXPECT_EQ(*s.rig.cameras[0].line_delay_s, 3.0e-5);
  EXPECT_FALSE(s.rig.cameras[1].line_delay_s.has_value());
  EXPECT_EQ(s.faults.imu.nan_at_s, (std::vector<double>{1.5, 2.5}));
  ASSERT_NE(s.faults.camera(1), nullptr);
  EXPECT_EQ(s.faults.camera(1)->delay_s, 0.003);
  EXPECT_EQ(s.faults.camera(0), nullptr);
  const std::string echo = format_scenario_echo(s, "v1");
  const Scenario b = parse_scenario(echo, s.source, "/nonexistent", dirs());
  EXPECT_EQ(format_scenario_echo(b, "v1"), echo);
  EXPECT_EQ(b.effects.cameras[0].line_delay_s, 3.0e-5);
  EXPECT_EQ(b.faults.camera(1)->dead.size(), 1u);
}

TEST(Scenario, PerCameraGainSchedulesInterpolateAndEchoLosslessly) {
  const Scenario s = load_text(std::string(kMinimal) +
                               "cameras:\n  gain_schedules: [[], [{t_s: 1, gain: 1}, {t_s: 3, gain: 0.5}]]\n");
  EXPECT_TRUE(s.effects.cameras[0].gain_schedule.empty());
  EXPECT_EQ(interpolate_gain(s.effects.cameras[0].gain_schedule, 2.0), 1.0);
  const std::vector<GainKey>& g = s.effects.cameras[1].gain_schedule;
  EXPECT_EQ(interpolate_gain(g, 0.0), 1.0);   // held before the first key
  EXPECT_EQ(interpolate_gain(g, 2.0), 0.75);  // linear between keys
  EXPECT_EQ(interpolate_gain(g, 9.0), 0.5);   // held after the last
  const Scenario b = parse_scenario(format_scenario_echo(s, "v1"), s.source, "/nonexistent", dirs());
  EXPECT_EQ(b.effects.cameras[1].gain_schedule.size(), 2u);
  EXPECT_EQ(b.effects.cameras[1].gain_schedule[1].gain, 0.5);
  EXPECT_TRUE(fails_with(std::string(kMinimal) + "cameras:\n  gain_schedules: [[]]\n",
                         {"cameras.gain_schedules: expected a list of one schedule per rig camera (2)"}));
  EXPECT_TRUE(fails_with(std::string(kMinimal) +
                             "cameras:\n  gain_schedules: [[], [{t_s: 2, gain: 1}, {t_s: 1, gain: 1}]]\n",
                         {"cameras.gain_schedules[1][1].t_s: expected strictly increasing t_s"}));
}

TEST(Scenario, WithoutTheSectionsEveryEffectAndFaultIsOff) {
  const Scenario s = load_text(kMinimal);
  for (const CameraEffect& c : s.effects.cameras) {
    EXPECT_FALSE(c.blurred());
    EXPECT_FALSE(c.rolling());
    EXPECT_EQ(c.frame_jitter_s, 0.0);
    EXPECT_EQ(c.vignetting, 0.0);
  }
  EXPECT_FALSE(s.effects.auto_exposure.enabled);
  EXPECT_FALSE(s.faults.any());
  EXPECT_TRUE(s.output.images);
}

TEST(ScenarioErrors, BadCameraEffectsNameTheKey) {
  const std::string m = kMinimal;
  EXPECT_TRUE(fails_with(m + "cameras:\n  blur_samples: 4\n", {"cameras.blur_samples: expected an odd number"}));
  EXPECT_TRUE(fails_with(m + "cameras:\n  exposure_s: [0.001, 0.002, 0.003]\n",
                         {"cameras.exposure_s: expected one value, or a list of one value per rig camera (2)"}));
  EXPECT_TRUE(fails_with(m + "cameras:\n  exposure_s: [0.001, -1]\n",
                         {"cameras.exposure_s[1]: expected a value >= 0 seconds"}));
  EXPECT_TRUE(fails_with(m + "cameras:\n  vignetting: 2\n", {"cameras.vignetting: expected a falloff k in [0, 1]"}));
  EXPECT_TRUE(fails_with(m + "render:\n  supersample: 4\ncameras:\n  exposure_s: 0.01\n  blur_samples: 21\n",
                         {"cameras.blur_samples: expected supersample² × blur_samples ≤ 256"}));
  EXPECT_TRUE(fails_with(m + "cameras:\n  auto_exposure: {min_gain: 2, max_gain: 1}\n",
                         {"cameras.auto_exposure.max_gain: expected max_gain (1) >= min_gain (2)"}));
  EXPECT_TRUE(fails_with(m + "cameras:\n  shutter: rolling\n", {"cameras", "shutter"}));
  EXPECT_TRUE(fails_with(m + "cameras:\n  timeshift_cam_imu_s: 5\n",
                         {"cameras.timeshift_cam_imu_s: expected a clock offset in seconds within ±1 s"}));
}

TEST(ScenarioErrors, BadFaultsNameTheKey) {
  const std::string m = kMinimal;
  EXPECT_TRUE(fails_with(m + "faults:\n  cameras:\n    - {camera: 2}\n",
                         {"faults.cameras[0].camera: expected an integer in [0, 1], got '2'"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  imu:\n    nan_at_s: [3, 2]\n",
                         {"faults.imu.nan_at_s[1]: expected strictly increasing times"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  imu:\n    gaps: [{at_s: 1, duration_s: 0}]\n",
                         {"faults.imu.gaps[0].duration_s: expected a value > 0 seconds"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  cameras:\n    - {camera: 1}\n    - {camera: 1}\n",
                         {"faults.cameras[1].camera: camera 1 has a second entry"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  cameras:\n    - {camera: 0, dead: [{from_s: 3, to_s: 2}]}\n",
                         {"faults.cameras[0].dead[0].to_s: expected to_s >= from_s (3)"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  imu:\n    jitter: 1\n", {"faults.imu", "jitter"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  imu:\n    gaps: {at_s: 1, duration_s: 0.1}\n",
                         {"faults.imu.gaps: expected a list of {at_s, duration_s}"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  imu:\n    gaps: [{at_s: 1, length_s: 0.1}]\n",
                         {"faults.imu.gaps[0]", "length_s"}));
  EXPECT_TRUE(fails_with(m + "faults:\n  cameras:\n    - {camera: 0, dead: [3, 4]}\n",
                         {"faults.cameras[0].dead[0]"}));
}

ImuSample sample(TimeNs t) {
  ImuSample s;
  s.t_ns = t;
  s.gyro_radps = Vec3(0.1, -0.2, 0.3);
  s.accel_mps2 = Vec3(0.0, 0.0, 9.81);
  return s;
}

TEST(FaultInjection, ImuFaultsOutsideTheStreamOrOverlappingAreErrors) {
  std::vector<ImuSample> m;
  for (int i = 0; i < 10; ++i) m.push_back(sample(i * 5'000'000));
  std::vector<FaultEvent> events;
  ImuFaults f;
  f.nan_at_s = {1.0};
  EXPECT_TRUE(test::throws_input_error_containing([&] { apply_imu_faults(m, f, &events); },
                                                  {"faults: imu.nan_at_s: t = 1 s is after the last sample"}));
  ImuFaults g;
  g.out_of_order_at_s = {0.045};
  EXPECT_TRUE(test::throws_input_error_containing([&] { apply_imu_faults(m, g, &events); },
                                                  {"the last sample has no successor"}));
  ImuFaults h;
  h.gaps = {{0.01, 0.01}};
  h.duplicate_at_s = {0.01};
  EXPECT_TRUE(test::throws_input_error_containing([&] { apply_imu_faults(m, h, &events); }, {"lies in a gap"}));
}

TEST(FaultInjection, ImuFaultsRewriteTheStreamAsTheLoggerWould) {
  std::vector<ImuSample> m;
  for (int i = 0; i < 10; ++i) m.push_back(sample(i * 5'000'000));
  ImuFaults f;
  f.duplicate_at_s = {0.006};    // hits 10 ms
  f.out_of_order_at_s = {0.02};  // 20 ms and 25 ms swapped
  f.gaps = {{0.035, 0.01}};      // 35 and 40 ms not written
  f.gyro_range_radps = 0.25;     // 0.3 clipped
  std::vector<FaultEvent> events;
  const std::vector<ImuSample> out = apply_imu_faults(m, f, &events);
  std::vector<TimeNs> t;
  for (const ImuSample& s : out) t.push_back(s.t_ns / 1'000'000);
  EXPECT_EQ(t, (std::vector<TimeNs>{0, 5, 10, 10, 15, 25, 20, 30, 45}));
  for (const ImuSample& s : out) EXPECT_EQ(s.gyro_radps, Vec3(0.1, -0.2, 0.25));
  ASSERT_EQ(events.size(), 4u);  // duplicate, out_of_order, gap, saturation (by time)
  EXPECT_EQ(events[0].kind, "saturation");
  EXPECT_EQ(events[0].t_ns, 0);
}

TEST(FaultInjection, TwoFaultsOnOneFrameAreAnError) {
  CameraFaults f;
  f.camera = 1;
  f.black_at_s = {0.1};
  f.dropped_at_s = {0.1};
  const std::vector<TimeNs> stamps = {0, 50'000'000, 100'000'000, 150'000'000};
  EXPECT_TRUE(test::throws_input_error_containing([&] { camera_frame_faults(&f, stamps); },
                                                  {"the frame stamped 0.1 s is already dropped"}));
  CameraFaults g;
  g.dead = {{0.05, 0.1}};
  g.saturated_at_s = {0.12};
  const std::vector<FrameFault> v = camera_frame_faults(&g, stamps);
  EXPECT_EQ(v, (std::vector<FrameFault>{FrameFault::none, FrameFault::dead, FrameFault::dead, FrameFault::saturated}));
}

}  // namespace
}  // namespace sb::sim
