// The spherebench camera command, run as a user runs it: its output equals the library's.
#include <gtest/gtest.h>

#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/random_rig.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/vio/triangulation/coverage.h"
#include "support/run_spherebench.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

namespace sb {
namespace {

std::vector<std::vector<double>> parse_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    std::vector<double> row;
    std::string tok;
    while (ls >> tok) row.push_back(std::strtod(tok.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

const Rig& seeker() {
  static const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  return rig;
}

TEST(CliCamera, ProjectPrintsExactlyWhatTheLibraryComputes) {
  std::ostringstream input;
  std::vector<std::pair<int, Vec3>> queries;
  for (int cam = 0; cam < 4; ++cam) {
    for (int i = 0; i < 50; ++i) {
      const double theta = 2.2 * i / 49.0, psi = 0.37 * i;
      const Vec3 p = (1.0 + i) * Vec3(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi),
                                     std::cos(theta));
      char line[256];
      std::snprintf(line, sizeof(line), "%d %.17g %.17g %.17g\n", cam, p.x(), p.y(), p.z());
      input << line;
      queries.emplace_back(cam, p);
    }
  }
  const test::ProgramRun r = test::run_spherebench({"camera", "project", "seeker_omni4"}, input.str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_rows(r.out);
  ASSERT_EQ(rows.size(), queries.size());
  int valid = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Vec2 uv;
    const bool ok = seeker().cameras[queries[i].first].camera.project_to_image(
        queries[i].second, &uv);
    ASSERT_EQ(rows[i].size(), 3u);
    EXPECT_EQ(rows[i][2], ok ? 1.0 : 0.0);
    if (ok) {
      ++valid;
      EXPECT_EQ(rows[i][0], uv.x());  // %.17g round-trips a double exactly
      EXPECT_EQ(rows[i][1], uv.y());
    } else {
      EXPECT_TRUE(std::isnan(rows[i][0]));
    }
  }
  EXPECT_GT(valid, 100);
  EXPECT_LT(valid, 200);  // rays past 122° are outside the DS domain
}

TEST(CliCamera, UnprojectPrintsExactlyWhatTheLibraryComputes) {
  std::ostringstream input;
  std::vector<Vec2> pixels;
  for (int v = -40; v < 520; v += 37) {
    for (int u = -40; u < 680; u += 41) {
      input << "cam2 " << u << " " << v << "\n";
      pixels.emplace_back(u, v);
    }
  }
  const test::ProgramRun r = test::run_spherebench({"camera", "unproject", "seeker_omni4"}, "# comment line\n\n" + input.str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_rows(r.out);
  ASSERT_EQ(rows.size(), pixels.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Vec3 b;
    const bool ok = seeker().cameras[2].camera.unproject_from_image(pixels[i], &b);
    ASSERT_EQ(rows[i].size(), 4u);
    EXPECT_EQ(rows[i][3], ok ? 1.0 : 0.0);
    if (ok) {
      EXPECT_EQ(rows[i][0], b.x());
      EXPECT_EQ(rows[i][1], b.y());
      EXPECT_EQ(rows[i][2], b.z());
    }
  }
}

TEST(CliCamera, InfoListsEveryCameraWithModelAndFieldOfView) {
  const test::ProgramRun r = test::run_spherebench({"camera", "info", "hetero_mix", "--yaml"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"label: cam0", "label: cam3", "model: pinhole-none", "model: pinhole-equi",
                        "model: ds-none", "fov_horizontal_deg", "p_imu_cam_m", "optical_axis_imu"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
}

TEST(CliCamera, InfoYamlFieldOfViewEqualsTheLibrary) {
  const test::ProgramRun r = test::run_spherebench({"camera", "info", "seeker_omni4", "--yaml"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string key = "fov_horizontal_deg: ";
  const std::size_t pos = r.out.find(key);
  ASSERT_NE(pos, std::string::npos);
  const double printed = std::strtod(r.out.c_str() + pos + key.size(), nullptr);
  EXPECT_EQ(printed, seeker().cameras[0].camera.fov().horizontal_rad * 180.0 / std::numbers::pi);
}

TEST(CliCamera, EverySubcommandPrintsHelp) {
  const std::vector<std::vector<std::string>> cases = {
      {"--help"}, {"camera", "--help"}, {"camera", "info", "--help"}, {"camera", "project", "--help"},
      {"camera", "unproject", "--help"}, {"camera", "coverage", "--help"}, {"camera", "random", "--help"}};
  for (const std::vector<std::string>& args : cases) {
    const test::ProgramRun r = test::run_spherebench(args);
    const std::string shown = ::testing::PrintToString(args);
    EXPECT_EQ(r.exit_code, 0) << shown;
    EXPECT_NE(r.out.find("usage: spherebench"), std::string::npos) << shown;
  }
}

TEST(CliCamera, MalformedInputLineIsAnErrorNamingTheLine) {
  const test::ProgramRun r = test::run_spherebench({"camera", "project", "seeker_omni4"}, "0 1 2 3\n0 1 two 3\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stdin line 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("CAM X Y Z"), std::string::npos) << r.err;
}

TEST(CliCamera, UnknownCameraIsAnErrorNamingIt) {
  const test::ProgramRun r = test::run_spherebench({"camera", "project", "seeker_omni4"}, "cam9 1 2 3\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown camera 'cam9'"), std::string::npos) << r.err;
}

TEST(CliCamera, MissingRigFileIsAnErrorNamingIt) {
  const test::ProgramRun r = test::run_spherebench({"camera", "info", "/nonexistent/rig.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/rig.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
}

TEST(CliCamera, UnknownPresetListsTheKnownOnes) {
  const test::ProgramRun r = test::run_spherebench({"camera", "info", "no_such_rig"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("seeker_omni4"), std::string::npos) << r.err;
}

TEST(CliCamera, CoverageWritesTheLibrarysFiguresAndItsThreeFiles) {
  const std::filesystem::path out = test::temp_path("coverage");
  const test::ProgramRun r =
      test::run_spherebench({"camera", "coverage", "seeker_omni4", "--cameras", "0,1", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CoverageMap m = compute_coverage(select_cameras(seeker(), {0, 1}, "test"), CoverageOptions{});
  const YamlNode y = load_yaml_file(out / "coverage.yaml");
  EXPECT_EQ(y.child("horizon_fraction").as_double(), m.horizon_fraction);  // written shortest: exact
  EXPECT_EQ(y.child("sphere_fraction").as_double(), m.sphere_fraction);
  const YamlNode row0(y.child("overlap_horizon_deg").raw()[0], "coverage.yaml", "overlap_horizon_deg[0]");
  EXPECT_EQ(row0.as_double_list().at(1), m.overlap_horizon_deg(0, 1));
  EXPECT_NE(r.out.find("coverage: horizon 33.94 % triangulated (122.2 deg"), std::string::npos) << r.out;
  // One CSV row per 1° cell of the sphere, after the header.
  std::ifstream csv(out / "coverage.csv");
  long lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 360 * 180);
  const cv::Mat png = cv::imread((out / "coverage.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 1080);
}

TEST(CliCamera, CoverageRefusesACameraTheRigLacks) {
  const test::ProgramRun r = test::run_spherebench(
      {"camera", "coverage", "seeker_omni4", "--cameras", "0,7", "-o", test::temp_path("x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--cameras"), std::string::npos) << r.err;
}

TEST(CliCamera, RandomWritesTheGeneratorsRigAndAnImuThatASimulationCanFly) {
  const std::filesystem::path out = test::temp_path("random");
  const test::ProgramRun r =
      test::run_spherebench({"camera", "random", "--seed", "8", "--max-cameras", "4", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  RandomRigSpec spec;
  spec.seed = 8;
  spec.max_cameras = 4;
  EXPECT_EQ(format_kalibr_camchain(load_kalibr_camchain(out / "camchain-imucam.yaml")),
            format_kalibr_camchain(make_random_rig(spec)));
  EXPECT_EQ(load_kalibr_imu(out / "imu.yaml").rate_hz, 200.0);  // euroc_stereo's ADIS16448
  EXPECT_NE(r.out.find("cam0: ds-none 328x328"), std::string::npos) << r.out;
}

TEST(CliCamera, RandomRefusesASpecOutOfRangeNamingTheOption) {
  const test::ProgramRun r = test::run_spherebench(
      {"camera", "random", "--seed", "1", "--max-cameras", "17", "-o", test::temp_path("x").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("random rig: max_cameras: expected an integer in [min_cameras, 16], got 17"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace sb
