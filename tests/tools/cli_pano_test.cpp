// spherebench pano, run as a user runs it: on a synthetic ASL dataset of the sphere scene (where
// every depth is known) and on the real EuRoC frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "spherebench/vio/panorama/uspm.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/run_spherebench.h"
#include "support/sphere_scene.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb {
namespace {

namespace fs = std::filesystem;
constexpr double kRadius = 1.5;

// Runs `spherebench pano ARGS…`; stdout and stderr in the result.
test::ProgramRun pano(std::vector<std::string> args) {
  args.insert(args.begin(), "pano");
  return test::run_spherebench(args);
}

// An ASL dataset of the seeker_omni4 rig inside the textured sphere: 2 frames, Kalibr camchain.
fs::path make_sphere_dataset() {
  const fs::path root = test::temp_path("dataset");
  fs::remove_all(root);
  const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  PanoramaSpec spec;
  spec.radius_m = kRadius;
  const Uspm uspm(rig, spec);  // its frame: body origin, like cam0 — where the sphere is centred
  for (int k = 0; k < 4; ++k) {
    const fs::path cam = root / "mav0" / ("cam" + std::to_string(k));
    fs::create_directories(cam / "data");
    std::ofstream csv(cam / "data.csv");
    csv << "#timestamp [ns],filename\n";
    const cv::Mat img = test::render_sphere(rig.cameras[k].camera, uspm.T_pano_cam(k), kRadius,
                                            test::corner_texture, CV_8UC1);
    for (long t : {1000000000L, 1050000000L}) {
      csv << t << "," << t << ".png\n";
      cv::imwrite((cam / "data" / (std::to_string(t) + ".png")).string(), img);
    }
  }
  save_kalibr_camchain(rig, root / "camchain-imucam.yaml");
  return root;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    rows.push_back(cols);
  }
  return rows;
}

TEST(CliPano, DepthsOfTheSphereSceneAgreeWithTruth) {
  const fs::path data = make_sphere_dataset();
  const fs::path out = test::temp_path("out");
  const test::ProgramRun r = pano({data.string(), "-o", out.string(), "--frame", "1", "--set", "panorama.radius_m=1.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"panorama.png", "mask.png", "source_camera.png", "features.png", "features.csv", "pano.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  const cv::Mat pano = cv::imread((out / "panorama.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(pano.cols, 1536);
  EXPECT_EQ(pano.rows, 768);
  const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  PanoramaSpec spec;
  spec.radius_m = kRadius;
  const Uspm uspm(rig, spec);
  int ok = 0, within3 = 0;
  for (const auto& row : read_csv(out / "features.csv")) {
    ASSERT_EQ(row.size(), 18u);
    if (row[17] != "ok") continue;
    ++ok;
    const int cam = std::stoi(row[3]);
    Vec3 hit;
    ASSERT_TRUE(test::sphere_hit(rig.cameras[cam].camera, uspm.T_pano_cam(cam), kRadius,
                                 Vec2(std::stod(row[4]), std::stod(row[5])), &hit));
    const double truth = (kRadius * hit - uspm.T_pano_cam(cam).translation()).norm();
    // Inverse depth is the calibrated quantity; ≥ 95 % inside 3σ, as in the matcher test.
    within3 += std::abs(std::stod(row[12]) - 1.0 / truth) <= 3.0 * std::stod(row[13]);
  }
  EXPECT_GT(ok, 300);
  EXPECT_GE(within3, 0.95 * ok);
  std::printf("[ figures  ] pano on the sphere dataset: %d triangulated, %.1f %% inside 3σ(1/d)\n", ok,
              100.0 * within3 / std::max(ok, 1));
}

TEST(CliPano, RealEurocFrameTriangulatesPlausibleDepths) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path out = test::temp_path("out");
  const test::ProgramRun r =
      pano({(test::shared_dir() / "data/euroc_v101_micro").string(), "-o", out.string(), "--set",
            "panorama.fov_h_deg=150", "--set", "panorama.fov_v_deg=100", "--set", "panorama.width_px=1200", "--set",
            "panorama.height_px=800", "--set", "panorama.radius_m=3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("not found; row skipped"), std::string::npos);  // the slice's 4 missing cam1 files
  int ok = 0, inside_room = 0;
  for (const auto& row : read_csv(out / "features.csv")) {
    if (row[17] != "ok") continue;
    ++ok;
    const double d = std::stod(row[10]);
    inside_room += d > 0.3 && d < 8.0;  // the Vicon room of V1_01 is about 8 m across
  }
  EXPECT_GT(ok, 40);
  EXPECT_EQ(inside_room, ok);
}

TEST(CliPano, FrameOutOfRangeIsAnErrorGivingTheRange) {
  const fs::path data = make_sphere_dataset();
  const test::ProgramRun r = pano({data.string(), "-o", test::temp_path("unused").string(), "--frame", "5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0…1"), std::string::npos) << r.err;
}

TEST(CliPano, UnknownConfigKeyIsAnErrorNamingIt) {
  const fs::path data = make_sphere_dataset();
  const test::ProgramRun r = pano({data.string(), "-o", test::temp_path("unused").string(), "--set", "panorama.radius=2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("radius"), std::string::npos) << r.err;
}

TEST(CliPano, MissingDatasetIsAnErrorNamingIt) {
  const test::ProgramRun r = pano({"/nonexistent/dataset", "-o", test::temp_path("unused").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/dataset"), std::string::npos) << r.err;
}

TEST(CliPano, HelpDescribesTheOutputs) {
  const test::ProgramRun r = pano({"--help"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* s : {"panorama.png", "features.csv", "--set"}) EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace sb
