// `spherebench vio` end to end: a short sequence rendered by the real simulator (MuJoCo + OSMesa,
// the default scenario shortened), the filter on its images through the front-end and, with
// --truth-features, on its truth tracks with pixel noise; the files it writes and their figures,
// determinism, and its errors for bad input.
#include <gtest/gtest.h>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "support/generated_sequence.h"
#include "support/run_spherebench.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb {
namespace {

namespace fs = std::filesystem;

// Runs `spherebench vio ARGS…`; stdout and stderr in the result.
test::ProgramRun vio(std::vector<std::string> args) {
  args.insert(args.begin(), "vio");
  return test::run_spherebench(args);
}

// The default scenario shortened to 1.2 s at rest + 2 s of motion (65 frames × 4 cameras),
// generated once for all the test processes (support/generated_sequence.h).
class CliVio : public ::testing::Test {
 protected:
  static fs::path sequence() {
    static const fs::path dir = test::generated_sequence(
        "cli_vio", test::edited_scenario("seeker_omni4_room.yaml", {{"duration_s", "2.0"}, {"static_start_s", "1.2"}}));
    return dir;
  }
  // A fresh copy of the sequence in this test's temporary folder, to edit.
  static fs::path sequence_copy(const std::string& name) {
    const fs::path copy = test::temp_path(name);
    fs::remove_all(copy);
    fs::copy(sequence(), copy, fs::copy_options::recursive);
    return copy;
  }
};

TEST_F(CliVio, HelpDescribesTheOutputs) {
  const test::ProgramRun r = vio({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--truth-features", "--pixel-sigma", "--seed", "--strict", "trajectory.tum", "nees.csv", "vio.yaml"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

TEST_F(CliVio, TruthFeatureRunWritesEveryOutputAndTracksTheTruth) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "-o", out.string()}).exit_code, 0);
  for (const char* f : {"trajectory.tum", "pose_covariance.csv", "covariance_diag.csv", "nees.csv", "vio.yaml",
                        "eval/eval.yaml", "eval/errors.csv", "eval/trajectory_xy.png", "eval/nees.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["frames"].as<int>(), 65);
  const double ate = y["ate_rmse_m"].as<double>();
  std::printf("[ figures ] 3.2 s default-rig sequence, 1 px: ATE %.4f m, mean NEES orientation %.2f position %.2f, "
              "%d landmark updates, %.2f ms/frame median\n",
              ate, y["mean_nees"]["orientation"].as<double>(), y["mean_nees"]["position"].as<double>(),
              y["stats"]["landmarks_used"].as<int>(), y["time_per_frame_ms"]["median"].as<double>());
  // From truth, 2 s of motion with four fisheyes and ~1000 tracked landmarks at 1 px: millimetres;
  // 1 cm would already mean a broken update.
  EXPECT_LT(ate, 0.01);
  EXPECT_GT(y["stats"]["landmarks_used"].as<int>(), 1000);
  // One row per frame in the per-frame files (plus the header line).
  std::istringstream nees(test::read_text(out / "nees.csv"));
  int rows = 0;
  for (std::string line; std::getline(nees, line);) rows += line.empty() || line[0] == '#' ? 0 : 1;
  EXPECT_EQ(rows, 65);
}

TEST_F(CliVio, TruthFeaturesOnACameraSubsetReadOnlyThoseCamerasTracks) {
  const fs::path all = test::temp_path("all"), front = test::temp_path("front"), back = test::temp_path("back");
  for (const fs::path& p : {all, front, back}) fs::remove_all(p);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "-o", all.string()}).exit_code, 0);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "--cameras", "0,1", "-o", front.string()}).exit_code, 0);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "--cameras", "2,3", "-o", back.string()}).exit_code, 0);
  const YAML::Node a = YAML::LoadFile((all / "vio.yaml").string()), f = YAML::LoadFile((front / "vio.yaml").string()),
                   b = YAML::LoadFile((back / "vio.yaml").string());
  EXPECT_EQ(a["cameras"].as<std::vector<std::string>>(), (std::vector<std::string>{"cam0", "cam1", "cam2", "cam3"}));
  EXPECT_EQ(f["cameras"].as<std::vector<std::string>>(), (std::vector<std::string>{"cam0", "cam1"}));
  EXPECT_EQ(b["cameras"].as<std::vector<std::string>>(), (std::vector<std::string>{"cam2", "cam3"}));  // labels kept
  // The two pairs' tracks are the whole rig's between them (each observation belongs to one camera).
  EXPECT_EQ(f["observations_in_tracks"].as<long>() + b["observations_in_tracks"].as<long>(),
            a["observations_in_tracks"].as<long>());
  EXPECT_GT(f["observations_in_tracks"].as<long>(), 0);
  EXPECT_GT(b["observations_in_tracks"].as<long>(), 0);
  // Still millimetres from truth with two cameras (as the whole rig above).
  EXPECT_LT(f["ate_rmse_m"].as<double>(), 0.01);
  EXPECT_LT(b["ate_rmse_m"].as<double>(), 0.01);
}

TEST_F(CliVio, SameSeedGivesTheSameBytesAndAnotherSeedDoesNot) {
  const fs::path a = test::temp_path("a"), b = test::temp_path("b"), c = test::temp_path("c");
  for (const fs::path& p : {a, b, c}) fs::remove_all(p);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "--seed", "7", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "--seed", "7", "-o", b.string()}).exit_code, 0);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "--seed", "8", "-o", c.string()}).exit_code, 0);
  EXPECT_EQ(test::read_text(a / "trajectory.tum"), test::read_text(b / "trajectory.tum"));
  EXPECT_EQ(test::read_text(a / "pose_covariance.csv"), test::read_text(b / "pose_covariance.csv"));
  EXPECT_NE(test::read_text(a / "trajectory.tum"), test::read_text(c / "trajectory.tum"));
}

TEST_F(CliVio, StaticInitialisationFromTheRestingStartWorks) {
  const fs::path out = test::temp_path("static");
  fs::remove_all(out);
  ASSERT_EQ(vio({sequence().string(), "--truth-features", "--quiet", "--init", "static", "-o", out.string()}).exit_code,
            0);
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  // Gravity from 1 s at rest, yaw and position fixed by the first pose; the unknown accelerometer
  // bias tilts the start by ~b/g: a few centimetres over 3 s at most.
  EXPECT_LT(y["ate_rmse_m"].as<double>(), 0.05);
}

// Writes `imu0/data.csv` of a copy of the sequence with three faults that real logs have: no rows
// in the open interval (1.85 s, 1.95 s), a 100 ms gap spanning the camera stamp at 1.9 s; the row
// at 2.5 s with NaN readings; the row at 2.8 s logged twice, the second time with other values.
fs::path sequence_with_imu_faults(const fs::path& sequence, const fs::path& copy) {
  fs::remove_all(copy);
  fs::create_directories(copy);
  fs::copy(sequence, copy, fs::copy_options::recursive);
  const fs::path imu = copy / "mav0" / "imu0" / "data.csv";
  std::istringstream in(test::read_text(imu));
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') {
      out << line << "\n";
      continue;
    }
    const long long t_ns = std::stoll(line.substr(0, line.find(',')));
    if (t_ns > 1'850'000'000 && t_ns < 1'950'000'000) continue;
    if (t_ns == 2'500'000'000) {
      out << t_ns << ",nan,nan,nan,nan,nan,nan\n";
      continue;
    }
    out << line << "\n";
    if (t_ns == 2'800'000'000) out << t_ns << ",1,1,1,1,1,1\n";
  }
  test::write_text(imu, out.str());
  return copy;
}

TEST_F(CliVio, ImuGapNanRowAndRepeatedStampInTheFilesAreSkippedCountedAndReported) {
  const fs::path seq = sequence_with_imu_faults(sequence(), test::temp_path("seq_with_imu_faults"));
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({seq.string(), "--truth-features", "--quiet", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // One warning line per fault, each naming what was skipped or bridged.
  EXPECT_NE(r.err.find("imu0/data.csv: 1 row with a repeated timestamp skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 row with a non-finite reading skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning: no IMU samples for 0.1 s (t_ns 1850000000 to 1950000000)"), std::string::npos)
      << r.err;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  // Every frame is processed: the one at 1.9 s once the sample at 1.95 s has arrived.
  EXPECT_EQ(y["frames"].as<int>(), 65);
  EXPECT_EQ(y["stats"]["imu_repeated_stamps_skipped"].as<int>(), 1);
  EXPECT_EQ(y["stats"]["imu_nonfinite_rows_skipped"].as<int>(), 1);
  // The NaN row leaves a 10 ms interval, within eskf.max_imu_gap_s (50 ms): only the 100 ms one is
  // an event.
  ASSERT_EQ(y["imu_gaps"]["count"].as<int>(), 1);
  EXPECT_EQ(y["imu_gaps"]["events"][0]["t_begin_ns"].as<long long>(), 1'850'000'000);
  EXPECT_EQ(y["imu_gaps"]["events"][0]["t_end_ns"].as<long long>(), 1'950'000'000);
  const double ate = y["ate_rmse_m"].as<double>();
  std::printf("[ figures ] with a 100 ms IMU gap, a NaN row and a repeated stamp: ATE %.4f m, mean NEES position %.2f\n",
              ate, y["mean_nees"]["position"].as<double>());
  // 100 ms without inertial data is bridged by ~1000 landmark updates per frame: the same
  // millimetre-level bound as the clean run; a dropped frame or a reset would break it.
  EXPECT_LT(ate, 0.01);
}

TEST_F(CliVio, StrictRefusesARepeatedImuStamp) {
  const fs::path seq = sequence_with_imu_faults(sequence(), test::temp_path("seq_with_imu_faults"));
  const test::ProgramRun r =
      vio({seq.string(), "--truth-features", "--quiet", "--strict", "-o", test::temp_path("out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("imu0/data.csv"), std::string::npos) << r.err;
}

TEST_F(CliVio, ImagesRunTheFrontEndIntoTheFilterAndWriteEveryOutput) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({sequence().string(), "--quiet", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"trajectory.tum", "pose_covariance.csv", "covariance_diag.csv", "nees.csv", "timing.csv",
                        "vio.yaml", "eval/eval.yaml", "eval/errors.csv", "eval/trajectory_xy.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  EXPECT_EQ(test::read_text(out / "vio.yaml").rfind("# spherebench vio (images)", 0), 0u);
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["frames"].as<int>(), 65);
  EXPECT_EQ(y["init"].as<std::string>(), "static");  // the default on images
  EXPECT_EQ(y["frontend"]["kind"].as<std::string>(), "hofa");
  const double ate = y["ate_rmse_m"].as<double>();
  std::printf("[ figures ] 3.2 s default-rig sequence from images, HOFA: ATE %.4f m, mean NEES orientation %.2f "
              "position %.2f, %.0f observations per frame, %d keyframes, front-end %.2f ms/frame median, filter %.2f\n",
              ate, y["mean_nees"]["orientation"].as<double>(), y["mean_nees"]["position"].as<double>(),
              y["mean_observations_per_frame"].as<double>(), y["frontend"]["keyframes"].as<int>(),
              y["time_per_frame_ms"]["frontend_median"].as<double>(), y["time_per_frame_ms"]["median"].as<double>());
  // 2 cm: the target for the 20 s default sequence from images; this 2 s of motion is inside it
  // (measured 1.5 cm, against 0.2 cm from truth tracks).
  EXPECT_LT(ate, 0.02);
  EXPECT_GT(y["stats"]["landmarks_used"].as<int>(), 500);  // measured 1061
  // timing.csv: one row per frame, the front-end's stages then the filter.
  std::istringstream timing(test::read_text(out / "timing.csv"));
  int rows = 0;
  for (std::string line; std::getline(timing, line);) rows += line.empty() || line[0] == '#' ? 0 : 1;
  EXPECT_EQ(rows, 65);
}

TEST_F(CliVio, ImagesWithTheKltFrontEndRunBehindTheSameCommand) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({sequence().string(), "--quiet", "--set", "frontend.kind=klt", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["frontend"]["kind"].as<std::string>(), "klt");
  EXPECT_EQ(y["frontend"]["seeds_created"].as<int>(), 0);
  const double ate = y["ate_rmse_m"].as<double>();
  std::printf("[ figures ] 3.2 s default-rig sequence from images, KLT: ATE %.4f m, %.0f observations per frame, "
              "front-end %.2f ms/frame median\n",
              ate, y["mean_observations_per_frame"].as<double>(), y["time_per_frame_ms"]["frontend_median"].as<double>());
  EXPECT_LT(ate, 0.02);  // measured 0.3 cm
}

TEST_F(CliVio, ImagesGiveTheSameBytesOnOneAndTwoThreads) {
  const fs::path a = test::temp_path("t1"), b = test::temp_path("t2");
  ASSERT_EQ(vio({sequence().string(), "--quiet", "--threads", "1", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(vio({sequence().string(), "--quiet", "--threads", "2", "-o", b.string()}).exit_code, 0);
  for (const char* f : {"trajectory.tum", "pose_covariance.csv", "nees.csv"}) {
    EXPECT_NO_FATAL_FAILURE(test::expect_same_text(a / f, b / f)) << f;
  }
}

TEST_F(CliVio, ImagesWithoutGroundTruthWriteTheEstimateWithoutErrors) {
  const fs::path copy = sequence_copy("seq_without_truth");
  fs::remove_all(copy / "mav0" / "state_groundtruth_estimate0");
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({copy.string(), "--quiet", "--max-frames", "30", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("state_groundtruth_estimate0/data.csv missing"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("no ground truth"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_regular_file(out / "trajectory.tum"));
  EXPECT_FALSE(fs::exists(out / "eval"));
  EXPECT_FALSE(fs::exists(out / "nees.csv"));
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_FALSE(y["ground_truth"].as<bool>());
  EXPECT_EQ(y["frames"].as<int>(), 30);
  // Initialising from the truth needs one.
  const test::ProgramRun t = vio({copy.string(), "--quiet", "--init", "truth", "-o", test::temp_path("x").string()});
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("init truth starts the filter from the ground truth"), std::string::npos) << t.err;
}

TEST_F(CliVio, ImagesOnACameraSubsetRunTheRigAsAStereoPair) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r =
      vio({sequence().string(), "--quiet", "--cameras", "0,1", "--max-frames", "40", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  ASSERT_EQ(y["cameras"].size(), 2u);
  EXPECT_EQ(y["cameras"][0].as<std::string>(), "cam0");
  EXPECT_EQ(y["cameras"][1].as<std::string>(), "cam1");
  EXPECT_EQ(y["frames"].as<int>(), 40);
  // A camchain whose camera count differs from the dataset's camera folders names both.
  const test::ProgramRun bad = vio({sequence().string(), "--rig", "euroc_stereo", "-o", test::temp_path("x").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("the rig has 2 cameras, but"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("has 4 camera folders"), std::string::npos) << bad.err;
}

// The real EuRoC V1_01 slice (../shared): 4.7 s on the ground with the motors running (the ground
// truth moves 2 mm), four cam1 images listed but missing. The IMU shakes (raw accelerometer sd
// 1.12 m/s²) but its 0.1 s means stand still, so the default static initialisation takes it.
// With the zero-velocity update the images hold the estimate through the stillness test.
TEST_F(CliVio, RealEurocSliceStartsAtRestDespiteMotorVibrationAndHoldsWithinCentimetres) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path euroc = test::shared_dir() / "data" / "euroc_v101_micro";
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({euroc.string(), "--quiet", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("vio: init static: at rest over the first 1 s (201 IMU samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("raw sd 1.12 m/s^2"), std::string::npos) << r.out;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["images_missing"].as<int>(), 4);
  EXPECT_EQ(y["frames"].as<int>(), 95);
  EXPECT_EQ(y["tracking_loss"]["count"].as<int>(), 0);
  const double ate = y["ate_rmse_m"].as<double>();
  const int zupts = y["stats"]["zero_velocity_updates"].as<int>();
  std::printf("[ figures ] EuRoC V1_01 slice from images, init static: ATE %.4f m with %d zero-velocity updates in "
              "95 frames\n",
              ate, zupts);
  // The target: 2 cm. The update fires in most of the 90 frames that have a frame 0.25 s back
  // (median bearing change 0.003–0.1° at rest, limit 0.05°).
  EXPECT_LT(ate, 0.02);
  EXPECT_GT(zupts, 45);
}

// The same slice without the zero-velocity update: at rest nothing moves, so only the stereo
// pair's baseline carries depth. HOFA observes each point in both cameras in the same frame and
// the filter updates from the rig's baseline in most frames; observed in one camera per frame
// (frontend.multi_camera=false, the panorama alone) nothing triangulates and the estimate is the
// IMU's dead reckoning under motor vibration.
TEST_F(CliVio, RealEurocSliceAtRestIsHeldByTheStereoBaselineWithoutTheZeroVelocityUpdate) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path euroc = test::shared_dir() / "data" / "euroc_v101_micro";
  const fs::path out = test::temp_path("stereo"), single = test::temp_path("single");
  ASSERT_EQ(vio({euroc.string(), "--quiet", "--set", "zupt.enabled=false", "-o", out.string()}).exit_code, 0);
  ASSERT_EQ(vio({euroc.string(), "--quiet", "--set", "zupt.enabled=false", "--set", "frontend.multi_camera=false",
                 "-o", single.string()})
                .exit_code,
            0);
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  const YAML::Node s = YAML::LoadFile((single / "vio.yaml").string());
  const double ate = y["ate_rmse_m"].as<double>(), ate_single = s["ate_rmse_m"].as<double>();
  const int updates = y["stats"]["updates"].as<int>(), updates_single = s["stats"]["updates"].as<int>();
  std::printf("[ figures ] EuRoC V1_01 slice without the zero-velocity update: ATE %.4f m with %d visual updates in "
              "95 frames (multi-camera observations); %.4f m with %d updates observed in one camera per frame\n",
              ate, updates, ate_single, updates_single);
  // Targets: < 2 cm with visual updates in most frames (measured 0.32 cm, 53 updates: the first
  // frames carry only new points, which need a second frame). One camera per frame: no update
  // (measured 0), the IMU alone drifts (measured 17.3 cm).
  EXPECT_LT(ate, 0.02);
  EXPECT_GT(updates, 95 / 2);
  EXPECT_EQ(updates_single, 0);
  EXPECT_GT(ate_single, 3.0 * ate);
}

// The test sequence with its IMU cut to start 1.8 s in, 0.6 s into the motion: 29 frames left.
TEST_F(CliVio, MovingStartIsRefusedByStaticAndStartedByTheDynamicInitialisation) {
  const fs::path copy = sequence_copy("moving");
  const fs::path imu = copy / "mav0" / "imu0" / "data.csv";
  std::ifstream in(imu);
  std::string kept, line;
  const long long cut_ns = 1'800'000'000;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || std::stoll(line.substr(0, line.find(','))) >= cut_ns) kept += line + "\n";
  }
  in.close();
  std::ofstream(imu) << kept;
  const test::ProgramRun r = vio({copy.string(), "--quiet", "--init", "static", "-o", test::temp_path("x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("imu0/data.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("standard deviation of the 0.1 s means over the 1 s from t_ns "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the start is not static"), std::string::npos) << r.err;
  // init dynamic aligns the IMU with the first second's KLT tracks; init auto runs the stillness
  // test first, says why it failed, and falls back on the same alignment.
  const fs::path out = test::temp_path("dynamic");
  const test::ProgramRun d = vio({copy.string(), "--quiet", "--init", "dynamic", "-o", out.string()});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(d.out.find("vio: init dynamic: visual-inertial alignment over the first 1 s (21 frames"),
            std::string::npos)
      << d.out;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["frames"].as<int>(), 29);
  const double ate = y["ate_rmse_m"].as<double>();
  const test::ProgramRun a = vio({copy.string(), "--quiet", "--init", "auto", "-o", test::temp_path("auto").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("vio: init auto: dynamic: not at rest ("), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("accelerometer standard deviation of the 0.1 s means"), std::string::npos) << a.out;
  std::printf("[ figures ] moving start (0.6 s into the motion), init dynamic: ATE %.4f m over %d frames; %s\n", ate,
              y["frames"].as<int>(), y["init_choice"].as<std::string>().c_str());
  // Measured 1.79 cm over the 1.4 s (speed 0.59 m/s at the start); on the 20 s default cut the
  // same way at 4 s the alignment's speed is 0.825 against 0.828 m/s true. 3 cm bounds it.
  EXPECT_LT(ate, 0.03);
}

// The test sequence rewritten as TUM-VI exports it: 16-bit PNGs (each 8-bit value v stored as
// v·257) and mocap0/data.csv (t_ns, p xyz, q wxyz) in place of the 17-column ground truth.
TEST_F(CliVio, TumViLayoutWithSixteenBitImagesAndMocapGroundTruthGivesTheSameEstimate) {
  const fs::path copy = sequence_copy("tumvi");
  const fs::path mav0 = copy / "mav0";
  for (int k = 0; k < 4; ++k) {
    for (const auto& e : fs::directory_iterator(mav0 / ("cam" + std::to_string(k)) / "data")) {
      const cv::Mat eight = cv::imread(e.path().string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(eight.type(), CV_8UC1);
      cv::Mat sixteen;
      eight.convertTo(sixteen, CV_16UC1, 257.0);
      ASSERT_TRUE(cv::imwrite(e.path().string(), sixteen));
    }
  }
  const fs::path gt = mav0 / "state_groundtruth_estimate0" / "data.csv";
  std::ifstream in(gt);
  fs::create_directories(mav0 / "mocap0");
  std::ofstream mocap(mav0 / "mocap0" / "data.csv");
  mocap << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::size_t cut = 0;  // the first 8 fields: t, p, q
    for (int f = 0; f < 8; ++f) cut = line.find(',', cut) + 1;
    mocap << line.substr(0, cut - 1) << "\n";
  }
  mocap.close();
  in.close();
  fs::remove_all(mav0 / "state_groundtruth_estimate0");

  const fs::path a = test::temp_path("euroc_layout"), b = test::temp_path("tumvi_layout");
  ASSERT_EQ(vio({sequence().string(), "--quiet", "-o", a.string()}).exit_code, 0);
  const test::ProgramRun r = vio({copy.string(), "--quiet", "-o", b.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("image is 16-bit; scaled to 8 bits"), std::string::npos) << r.err;
  // The same pixels and poses: the same estimate, byte for byte, and the same pose errors.
  test::expect_same_text(a / "trajectory.tum", b / "trajectory.tum");
  const YAML::Node ya = YAML::LoadFile((a / "vio.yaml").string()), yb = YAML::LoadFile((b / "vio.yaml").string());
  EXPECT_NE(yb["ground_truth"].as<std::string>().find("mocap0 (poses only"), std::string::npos);
  EXPECT_EQ(ya["ate_rmse_m"].as<double>(), yb["ate_rmse_m"].as<double>());
  // The mocap attitude goes through a rotation matrix and back (the trajectory reader): the NEES
  // agree to rounding, 1e-15 relative; 1e-9 leaves room and still catches any real difference.
  const double nees_o = ya["mean_nees"]["orientation"].as<double>(), nees_p = ya["mean_nees"]["position"].as<double>();
  EXPECT_NEAR(yb["mean_nees"]["orientation"].as<double>(), nees_o, 1e-9 * nees_o);
  EXPECT_NEAR(yb["mean_nees"]["position"].as<double>(), nees_p, 1e-9 * nees_p);
  EXPECT_NE(r.out.find("full n/a (the ground truth has no velocities or biases)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_regular_file(b / "eval" / "eval.yaml"));
  // Poses alone cannot start the filter from the truth.
  const test::ProgramRun t = vio({copy.string(), "--quiet", "--init", "truth", "-o", test::temp_path("t").string()});
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("mocap0/data.csv: the ground truth has poses only"), std::string::npos) << t.err;
}

TEST_F(CliVio, ImagesInitAutoChoosesStaticAtRestAndSaysWhy) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r =
      vio({sequence().string(), "--quiet", "--init", "auto", "--max-frames", "30", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("vio: init auto: static: at rest over the first 1 s (201 IMU samples"), std::string::npos)
      << r.out;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["init"].as<std::string>(), "auto");
  EXPECT_NE(y["init_choice"].as<std::string>().find("s means spread by"), std::string::npos);
}

TEST_F(CliVio, RealEurocSliceRunsFromTheTruthWithItsMissingImagesCounted) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path euroc = test::shared_dir() / "data" / "euroc_v101_micro";
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({euroc.string(), "--quiet", "--init", "truth", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1403715278012143104.png not found"), std::string::npos) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["images_missing"].as<int>(), 4);
  EXPECT_EQ(y["frames"].as<int>(), 95);  // the frames both cameras have
  const double ate = y["ate_rmse_m"].as<double>();
  std::printf("[ figures ] EuRoC V1_01 slice from images, init truth: ATE %.4f m, %d zero-velocity updates, %.0f "
              "observations per frame\n",
              ate, y["stats"]["zero_velocity_updates"].as<int>(), y["mean_observations_per_frame"].as<double>());
  // The target, 2 cm (measured 0.33 cm, held by the zero-velocity update as with init static).
  EXPECT_LT(ate, 0.02);
}

TEST_F(CliVio, ImagesBlackForHalfASecondAreATrackingLossFromWhichTrackingResumes) {
  // Frames 30–41 (1.5–2.05 s, moving) of every camera replaced by black images of the same size.
  const fs::path copy = sequence_copy("seq_black");
  for (int k = 0; k < 4; ++k) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(copy / "mav0" / ("cam" + std::to_string(k)) / "data")) {
      files.push_back(e.path());
    }
    // In time order: the file names are timestamps in ns without leading zeros.
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      return std::stoll(a.stem().string()) < std::stoll(b.stem().string());
    });
    ASSERT_EQ(files.size(), 65u);
    for (std::size_t f = 30; f <= 41; ++f) {
      const cv::Mat image = cv::imread(files[f].string(), cv::IMREAD_UNCHANGED);
      ASSERT_TRUE(cv::imwrite(files[f].string(), cv::Mat::zeros(image.size(), image.type())));
    }
  }
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = vio({copy.string(), "--quiet", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("tracking lost at t_ns"), std::string::npos) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "vio.yaml").string());
  EXPECT_EQ(y["frames"].as<int>(), 65);
  ASSERT_EQ(y["tracking_loss"]["count"].as<int>(), 1);
  const YAML::Node e = y["tracking_loss"]["events"][0];
  // Lost at the fifth black frame (health.lost_frames 5). The filter re-initialises from the next
  // frame: not at rest, so the dynamic alignment over the next second of KLT tracks (1.75–2.75 s,
  // the black frames' empty ones included), after which the configured front-end resumes.
  EXPECT_EQ(e["t_ns"].as<long>(), 1'700'000'000);
  EXPECT_EQ(e["recovered_t_ns"].as<long>(), 2'800'000'000);
  EXPECT_NE(e["reason"].as<std::string>().find("fewer than 10 observations in 5 frames"), std::string::npos);
  ASSERT_EQ(y["reinitialization"]["tries"].as<int>(), 1);
  EXPECT_EQ(y["reinitialization"]["succeeded"].as<int>(), 1);
  const YAML::Node re = y["reinitialization"]["events"][0];
  EXPECT_EQ(re["t_ns"].as<long>(), 1'750'000'000);
  EXPECT_EQ(re["lost_t_ns"].as<long>(), 1'700'000'000);
  EXPECT_NE(re["how"].as<std::string>().find("auto: dynamic: not at rest"), std::string::npos);
  EXPECT_NE(r.err.find("re-initialised at t_ns 1750000000 after the loss at t_ns 1700000000"), std::string::npos)
      << r.err;
  // The pose is carried by the IMU through the loss and corrected after it: never NaN, and the
  // run stays near the clean run (measured ATE 1.5 cm re-initialised, 1.4 cm carried on the IMU
  // alone, the clean run 1.5 cm).
  const double ate = y["ate_rmse_m"].as<double>();
  std::printf("[ figures ] 12 black frames: one tracking-loss event, ATE %.4f m\n", ate);
  EXPECT_TRUE(std::isfinite(ate));
  EXPECT_LT(ate, 0.03);
}

TEST_F(CliVio, ImagesWithoutImuNameTheMissingFile) {
  const fs::path copy = sequence_copy("seq_without_imu");
  fs::remove_all(copy / "mav0" / "imu0");
  const test::ProgramRun r = vio({copy.string(), "--quiet", "-o", test::temp_path("x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("imu0/data.csv: missing (vio needs the IMU)"), std::string::npos) << r.err;
}

TEST_F(CliVio, ImagesShowProgressWithRateAndEta) {
  const test::ProgramRun r = vio({sequence().string(), "--max-frames", "40", "-o", test::temp_path("out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("vio: frame 40/40, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" frames/s, ETA 0 s"), std::string::npos) << r.err;
}

TEST_F(CliVio, TruthFeatureOptionsAreRefusedOnImages) {
  // Checked before anything is read: any folder name will do.
  const std::string none = test::temp_path("no_sequence").string(), out = test::temp_path("x").string();
  test::ProgramRun r = vio({none, "--pixel-sigma", "0.5", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--pixel-sigma: only with --truth-features"), std::string::npos) << r.err;
  r = vio({none, "--truth-features", "--max-frames", "3", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-frames: only with images"), std::string::npos) << r.err;
  r = vio({none, "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such dataset folder"), std::string::npos) << r.err;
}

TEST_F(CliVio, MissingTracksNameTheFile) {
  const fs::path copy = sequence_copy("seq_without_tracks");
  fs::remove(copy / "mav0" / "cam2" / "tracks.csv");
  const test::ProgramRun r = vio({copy.string(), "--truth-features", "-o", test::temp_path("x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cam2/tracks.csv"), std::string::npos) << r.err;
}

TEST_F(CliVio, MissingSequenceFolderIsNamed) {
  const test::ProgramRun r = vio({test::temp_path("no_sequence").string(), "--truth-features", "-o", test::temp_path("x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such sequence folder"), std::string::npos) << r.err;
}

TEST_F(CliVio, BadFlagValuesAreErrors) {
  // Flags are checked before the sequence is read.
  const std::string no_sequence = test::temp_path("no_sequence").string(), out = test::temp_path("x").string();
  test::ProgramRun r = vio({no_sequence, "--truth-features", "--pixel-sigma", "-1", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--pixel-sigma"), std::string::npos) << r.err;
  r = vio({no_sequence, "--truth-features", "--init", "moving", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--init: expected truth, static, dynamic or auto"), std::string::npos) << r.err;
  r = vio({no_sequence, "--truth-features", "--set", "eskf.policy=sometimes", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("eskf.policy"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sb
