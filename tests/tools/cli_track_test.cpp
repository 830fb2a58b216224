// `spherebench track` as a user runs it: its help, its errors for bad input, and runs of both
// front-ends (HOFA, the default, and KLT with --set frontend.kind=klt) on the real EuRoC V1_01
// slice in ../shared (two pinhole cameras, ground truth, four images listed in cam1/data.csv but
// missing), where there is no depth truth: the run completes, reports the missing images, and
// writes its files.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "support/run_spherebench.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb {
namespace {

namespace fs = std::filesystem;

test::ProgramRun track(std::vector<std::string> args) {
  args.insert(args.begin(), "track");
  return test::run_spherebench(args);
}

TEST(CliTrack, HelpDescribesTheOutputs) {
  const test::ProgramRun r = track({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--poses", "--max-frames", "--overlay-every", "observations.csv", "tracks.yaml",
                        "truth_errors.csv", "points.csv"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

TEST(CliTrack, MissingDatasetIsNamed) {
  const test::ProgramRun r = track({test::temp_path("nothing").string(), "-o", test::temp_path("o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such dataset folder"), std::string::npos) << r.err;
}

TEST(CliTrack, UnknownPoseSourceIsAnError) {
  const test::ProgramRun r =
      track({test::temp_path("nothing").string(), "--poses", "filter", "-o", test::temp_path("o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--poses: expected truth or imu, got 'filter'"), std::string::npos) << r.err;
}

TEST(CliTrack, UnknownFrontendKeyIsAnError) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const test::ProgramRun r = track({(test::shared_dir() / "data" / "euroc_v101_micro").string(), "--set",
                                    "frontend.cell_size=3", "-o", test::temp_path("o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frontend: unknown field 'cell_size'"), std::string::npos) << r.err;
}

TEST(CliTrack, RealEurocSliceIsTrackedAndItsMissingImagesReported) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r =
      track({(test::shared_dir() / "data" / "euroc_v101_micro").string(), "--quiet", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The four rows of cam1/data.csv whose image is missing: one warning each.
  std::size_t missing = 0;
  for (std::size_t at = r.err.find("not found; row skipped"); at != std::string::npos;
       at = r.err.find("not found; row skipped", at + 1)) {
    ++missing;
  }
  EXPECT_EQ(missing, 4u) << r.err;
  for (const char* f : {"observations.csv", "points.csv", "tracks.yaml", "timing.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "truth_errors.csv"));  // no depth maps in a real dataset
  const YAML::Node y = YAML::LoadFile((out / "tracks.yaml").string());
  EXPECT_EQ(y["frontend"].as<std::string>(), "hofa");  // the default
  std::printf("[ figures ] EuRoC V1_01 slice: %d frames, %d points, %d observations, median lifetime %s frames\n",
              y["frames"].as<int>(), y["points"].as<int>(), y["observations"].as<int>(),
              y["lifetime_frames"]["median"].as<std::string>().c_str());
  EXPECT_EQ(y["frames"].as<int>(), 95);  // the frames both cameras have
  // The slice starts nearly at rest: the points found in the first frame stay tracked.
  EXPECT_GT(y["points"].as<int>(), 20);
  EXPECT_GT(y["lifetime_frames"]["median"].as<double>(), 50.0);
}

TEST(CliTrack, KltOnTheRealEurocSliceRunsAndTracksYamlSaysSo) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun r = track({(test::shared_dir() / "data" / "euroc_v101_micro").string(), "--quiet", "--set",
                                    "frontend.kind=klt", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"observations.csv", "points.csv", "tracks.yaml", "timing.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  const YAML::Node y = YAML::LoadFile((out / "tracks.yaml").string());
  std::printf("[ figures ] EuRoC V1_01 slice, KLT: %d frames, %d points, %d observations, median lifetime %s frames, "
              "%s ms/frame median\n",
              y["frames"].as<int>(), y["points"].as<int>(), y["observations"].as<int>(),
              y["lifetime_frames"]["median"].as<std::string>().c_str(),
              y["stage_ms_median"]["total"].as<std::string>().c_str());
  EXPECT_EQ(y["frontend"].as<std::string>(), "klt");
  EXPECT_EQ(y["config"]["frontend"]["kind"].as<std::string>(), "klt");
  EXPECT_EQ(y["frames"].as<int>(), 95);
  EXPECT_EQ(y["seeds"]["created"].as<int>(), 0);  // KLT holds no depth-filter seeds
  // Two cameras of up to 200 tracks each over 95 frames, nearly at rest: measured 299 points and
  // 24329 observations, median lifetime 95 frames (the whole slice); bounds about a third.
  EXPECT_GT(y["points"].as<int>(), 100);
  EXPECT_GT(y["observations"].as<int>(), 8000);
  EXPECT_GT(y["lifetime_frames"]["median"].as<double>(), 30.0);
  // points.csv: one row per point, no seed ("none"), its range columns nan.
  const std::string points = test::read_text(out / "points.csv");
  EXPECT_NE(points.find(",none,nan,nan,nan,nan,0,nan,nan,"), std::string::npos) << points.substr(0, 400);
  EXPECT_EQ(points.find(",interval,"), std::string::npos);
}

}  // namespace
}  // namespace sb
