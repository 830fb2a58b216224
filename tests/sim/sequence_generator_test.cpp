// The whole generator on a short scenario: byte-identical reruns, and the exported files agree
// with one another as truth must (calibration + ground truth + landmarks reproduce the tracks;
// the rendered range at each track pixel is the landmark's distance).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/sim/dataset_writer.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "support/test_paths.h"

namespace sb::sim {
namespace {

namespace fs = std::filesystem;

// A folder unique to the running test: CTest runs tests in parallel processes.
fs::path test_dir(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::path(::testing::TempDir()) / ("sb_sim_" + std::string(info->name()) + "_" + suffix);
}

// The default scenario, shortened to 0.3 s of motion after 0.1 s at rest (9 frames × 4 cameras),
// with supersample 1 to keep the test short and depth maps and masks switched on.
Scenario short_scenario() {
  const fs::path root = fs::path(SPHEREBENCH_RIGS_DIR).parent_path();
  std::ifstream in(root / "scenarios" / "seeker_omni4_room.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  auto set = [&](const std::string& key, const std::string& value) {
    const std::size_t at = text.find(key + ":");
    ASSERT_NE(at, std::string::npos) << key;
    const std::size_t end = text.find_first_of("#\n", at);
    text.replace(at, end - at, key + ": " + value + " ");
  };
  set("duration_s", "0.3");
  set("static_start_s", "0.1");
  set("supersample", "1");
  set("count", "300");
  set("depth", "true");
  set("masks", "true");
  set("rgb", "true");
  const fs::path file = test_dir("scenario.yaml");
  std::ofstream(file) << text;
  ScenarioDirs dirs;
  dirs.rigs_dir = SPHEREBENCH_RIGS_DIR;
  dirs.models_dir = root / "models";
  return load_scenario(file, dirs);
}

fs::path generated() {
  const fs::path out = test_dir("a");
  fs::remove_all(out);
  generate_sequence(short_scenario(), out, "test");
  return out;
}

std::string bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(SequenceGenerator, SameScenarioAndSeedGiveByteIdenticalFiles) {
  const fs::path a = generated();
  const fs::path b = test_dir("b");
  fs::remove_all(b);
  generate_sequence(short_scenario(), b, "test");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(bytes(e.path()), bytes(b / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 140);  // 36 images, 36 colour images, 36 depth maps, 36 masks, CSVs, YAMLs
}

TEST(SequenceGenerator, ColourImagesAreWrittenBesideTheGrayOnes) {
  const fs::path d = generated();
  const fs::path cam = d / "mav0" / "cam1";
  int n = 0;
  for (const auto& e : fs::directory_iterator(cam / "data")) {
    const cv::Mat c = cv::imread((cam / "rgb" / e.path().filename()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(c.empty()) << e.path().filename();
    EXPECT_EQ(c.type(), CV_8UC3);
    ++n;
  }
  EXPECT_EQ(n, 9);
}

TEST(SequenceGenerator, ExportedCalibrationAndGroundTruthReproduceTheTracks) {
  // Only the written files: Kalibr T_cam_imu, the EuRoC ground truth (w-first quaternion), the
  // landmarks and each camera's model. Any inversion or axis flip shows up as pixels of error;
  // %.17g files make the agreement exact to rounding (1e-6 px).
  const fs::path d = generated();
  const Rig rig = load_kalibr_camchain(d / "camchain-imucam.yaml");
  std::map<TimeNs, GroundTruthState> gt;
  for (const auto& s : read_ground_truth_csv(d / "mav0/state_groundtruth_estimate0/data.csv").rows) gt[s.t_ns] = s;
  std::map<int, Vec3> lm;
  for (const auto& l : read_landmarks_csv(d / "landmarks.csv")) lm[l.id] = l.p_world;
  double worst = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
    for (const auto& o : read_tracks_csv(d / "mav0" / ("cam" + std::to_string(k)) / "tracks.csv")) {
      ASSERT_TRUE(gt.count(o.t_ns)) << o.t_ns;  // frames fall on IMU samples (no time shift here)
      const GroundTruthState& s = gt[o.t_ns];
      Transform T_world_body = Transform::Identity();
      T_world_body.linear() = s.q_world_body.toRotationMatrix();
      T_world_body.translation() = s.p_world;
      const Vec3 p_cam = (T_world_body * rig.cameras[k].T_body_cam()).inverse(Eigen::Isometry) * lm.at(o.id);
      Vec2 uv;
      ASSERT_TRUE(rig.cameras[k].camera.project(p_cam, &uv));
      worst = std::max(worst, (uv - o.uv_px).norm());
      ++n;
    }
  }
  EXPECT_GT(n, 1000);
  // The files carry full double precision, so re-projection agrees to rounding (measured
  // 2.3e-13 px); 2e-11 px leaves ~90x.
  EXPECT_LT(worst, 2e-11);
  std::printf("[ figures  ] %ld track observations reprojected from the exported files, worst %.2e px\n", n, worst);
}

TEST(SequenceGenerator, RenderedRangeAtTrackPixelsIsTheLandmarkDistance) {
  // Ties the images to the truth: the depth map at each observation's pixel (nearest pixel centre)
  // equals the distance to the landmark. Within half a pixel the surface moves by about
  // range·0.5/f·tan(incidence) (~5 mm at 2 m for f = 150 px/rad, 45°), so the median must be < 5 mm;
  // pixels on a depth edge can be off by the step, hence 90 % within 2 cm.
  const fs::path d = generated();
  const Rig rig = load_kalibr_camchain(d / "camchain-imucam.yaml");
  std::map<TimeNs, GroundTruthState> gt;
  for (const auto& s : read_ground_truth_csv(d / "mav0/state_groundtruth_estimate0/data.csv").rows) gt[s.t_ns] = s;
  std::map<int, Vec3> lm;
  for (const auto& l : read_landmarks_csv(d / "landmarks.csv")) lm[l.id] = l.p_world;
  std::vector<double> err;
  for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
    const fs::path cam = d / "mav0" / ("cam" + std::to_string(k));
    std::map<TimeNs, cv::Mat> depth;
    for (const auto& o : read_tracks_csv(cam / "tracks.csv")) {
      if (!depth.count(o.t_ns)) depth[o.t_ns] = read_pfm(cam / "depth" / (std::to_string(o.t_ns) + ".pfm"));
      const GroundTruthState& s = gt.at(o.t_ns);
      Transform T_world_body = Transform::Identity();
      T_world_body.linear() = s.q_world_body.toRotationMatrix();
      T_world_body.translation() = s.p_world;
      const Vec3 c = (T_world_body * rig.cameras[k].T_body_cam()).translation();
      const int u = static_cast<int>(std::lround(o.uv_px.x())), v = static_cast<int>(std::lround(o.uv_px.y()));
      err.push_back(std::abs(depth[o.t_ns].at<float>(v, u) - (lm.at(o.id) - c).norm()));
    }
  }
  ASSERT_GT(err.size(), 1000u);
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.005);
  EXPECT_LT(err[err.size() * 9 / 10], 0.02);
  std::printf("[ figures  ] rendered range at %zu track pixels: median error %.2f mm, 90th percentile %.2f mm\n",
              err.size(), 1000.0 * err[err.size() / 2], 1000.0 * err[err.size() * 9 / 10]);
}

}  // namespace
}  // namespace sb::sim
