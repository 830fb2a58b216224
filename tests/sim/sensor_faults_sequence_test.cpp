// A generated sequence with every camera effect and fault a scenario can ask for, checked against
// the exact truth the simulator knows: the written camchain's clock offsets and line delay, the
// per-frame truth (capture instants, gains), and the faulty files exactly as a faulty logger
// writes them. The tracks are reprojected from the scenario's own trajectory (exact at any
// instant, not only at the ground truth's samples).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/motion/trajectory.h"
#include "spherebench/render/landmarks.h"
#include "spherebench/sim/sequence_generator.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::sim {
namespace {

namespace fs = std::filesystem;

// EuRoC stereo in the room: 0.2 s at rest and 1.0 s of motion (25 frame instants). cam0 has a
// declared 4 ms clock offset, a rolling shutter and 4 ms of blur; cam1 jitters, runs 2 ms late
// without saying so, vignettes, and suffers every frame fault; the IMU every IMU fault.
constexpr const char* kEffects = R"(cameras:
  timeshift_cam_imu_s: [0.004, 0.0]
  frame_jitter_s: [0.0, 0.0005]
  exposure_s: [0.004, 0.0]
  blur_samples: 3
  line_delay_s: [3.0e-5, 0.0]
  vignetting: [0.0, 0.3]
  auto_exposure: {target_mean: 100, time_constant_s: 0.1}
faults:
  imu:
    duplicate_at_s: [0.3]
    out_of_order_at_s: [0.5]
    nan_at_s: [0.7]
    gaps: [{at_s: 0.9, duration_s: 0.02}]
    saturation: {gyro_radps: 0.1}
  cameras:
    - camera: 1
      dropped_at_s: [0.3]
      black_at_s: [0.5]
      saturated_at_s: [0.6]
      dead: [{from_s: 0.8, to_s: 0.9}]
      delay_s: 0.002
)";

std::string scenario_text() {
  return test::edited_scenario("euroc_stereo_room.yaml", {{"duration_s", "1.0"},
                                                           {"static_start_s", "0.2"},
                                                           {"supersample", "1"},
                                                           {"count", "400"},
                                                           {"depth", "false"},
                                                           {"masks", "false"}}) +
         kEffects;
}

const fs::path& sequence() {
  static const fs::path dir = test::generated_sequence("sensor_faults", scenario_text());
  return dir;
}

Scenario scenario() {
  const fs::path root = fs::path(SPHEREBENCH_RIGS_DIR).parent_path();
  return load_scenario(sequence() / "sim.yaml", ScenarioDirs{SPHEREBENCH_RIGS_DIR, root / "models"});
}

struct FrameRow {
  TimeNs t_ns = 0, t_capture_ns = 0, exposure_ns = 0;
  double line_delay_ns = 0.0, gain = 0.0;
  std::string fault;
};

std::vector<FrameRow> frames_truth(int cam) {
  std::vector<FrameRow> out;
  std::istringstream in(test::read_text(sequence() / "mav0" / ("cam" + std::to_string(cam)) / "frames_truth.csv"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    FrameRow r;
    row >> r.t_ns >> r.t_capture_ns >> r.exposure_ns >> r.line_delay_ns >> r.gain >> r.fault;
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::vector<std::string> out;
  std::istringstream in(test::read_text(file));
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

TimeNs stamp_of(const std::string& row) { return std::stoll(row.substr(0, row.find(','))); }

// The worst distance of camera k's truth tracks from the projection at each row's time, starting
// from each frame's capture instant as frames_truth.csv gives it.
double worst_track_error_px(int k, const Trajectory& trajectory, const Rig& rig, long* n) {
  std::map<int, Vec3> lm;
  for (const auto& l : read_landmarks_csv(sequence() / "landmarks.csv")) lm[l.id] = l.p_world;
  std::map<TimeNs, FrameRow> truth;
  for (const FrameRow& r : frames_truth(k)) truth[r.t_ns] = r;
  const Transform T_body_cam = rig.cameras[static_cast<std::size_t>(k)].T_body_cam();
  const auto pose = [&](TimeNs t) { return trajectory.at(t).T_world_body * T_body_cam; };
  double worst = 0.0;
  for (const TrackObservation& o :
       read_tracks_csv(sequence() / "mav0" / ("cam" + std::to_string(k)) / "tracks.csv")) {
    const FrameRow& f = truth.at(o.t_ns);
    Vec2 uv = o.uv_px;
    // The row-time equation solved again from the observation itself: a fixed point moves < 1e-6 px.
    EXPECT_TRUE(project_at_row_time(rig.cameras[static_cast<std::size_t>(k)].camera, pose, lm.at(o.id),
                                    f.t_capture_ns, f.line_delay_ns, &uv));
    worst = std::max(worst, (uv - o.uv_px).norm());
    ++*n;
  }
  return worst;
}

TEST(SensorEffects, TheCamchainCarriesTheDeclaredClockOffsetsAndLineDelay) {
  const Rig rig = load_kalibr_camchain(sequence() / "camchain-imucam.yaml");
  EXPECT_EQ(rig.cameras[0].timeshift_cam_imu_s, 0.004);
  EXPECT_EQ(rig.cameras[1].timeshift_cam_imu_s, 0.0);  // cam1's 2 ms delay is undeclared
  ASSERT_TRUE(rig.cameras[0].line_delay_s.has_value());
  EXPECT_EQ(*rig.cameras[0].line_delay_s, 3.0e-5);
  EXPECT_FALSE(rig.cameras[1].line_delay_s.has_value());
}

TEST(SensorEffects, FramesAreCapturedAtTheStampPlusTheCamchainOffset) {
  const std::vector<FrameRow> f = frames_truth(0);
  ASSERT_GE(f.size(), 20u);
  for (const FrameRow& r : f) {
    EXPECT_EQ(r.t_capture_ns, r.t_ns + 4'000'000) << r.t_ns;
    EXPECT_EQ(r.exposure_ns, 4'000'000);
    EXPECT_EQ(r.line_delay_ns, 30'000.0);
  }
}

TEST(SensorEffects, RollingShutterTracksAreTheRowTimeProjectionsOfTheLandmarks) {
  const Scenario sc = scenario();
  const Trajectory trajectory(sc.trajectory);
  const Rig rig = load_kalibr_camchain(sequence() / "camchain-imucam.yaml");
  long n = 0;
  const double worst = worst_track_error_px(0, trajectory, rig, &n);
  EXPECT_GT(n, 500);
  // The writer prints the pixels shortest round-trip: the fixed point comes back to 1e-6 px.
  EXPECT_LT(worst, 1e-5);
  std::printf("[ figures  ] cam0 (4 ms offset, rolling shutter): %ld tracks, worst row-time reprojection %.1e px\n",
              n, worst);
}

TEST(SensorEffects, JitterAndTheUndeclaredDelayAreInTheFrameTruth) {
  const std::vector<FrameRow> f = frames_truth(1);
  ASSERT_GE(f.size(), 20u);
  double sum2 = 0.0;
  int n = 0;
  std::set<TimeNs> distinct;
  for (const FrameRow& r : f) {
    const TimeNs jitter = r.t_capture_ns - r.t_ns - 2'000'000;
    EXPECT_LE(std::abs(jitter), 1'500'000) << r.t_ns;  // truncated at 3σ = 1.5 ms
    sum2 += static_cast<double>(jitter) * static_cast<double>(jitter);
    distinct.insert(jitter);
    ++n;
  }
  const double sigma_ms = std::sqrt(sum2 / n) * 1e-6;
  // ~25 draws of σ = 0.5 ms: the sample σ lies in [0.3, 0.7] ms with > 99 % probability.
  EXPECT_GT(sigma_ms, 0.3);
  EXPECT_LT(sigma_ms, 0.7);
  EXPECT_EQ(distinct.size(), f.size());  // every frame its own draw
  // The tracks follow the true capture instants, jitter and undeclared delay included.
  const Scenario sc = scenario();
  const Rig rig = load_kalibr_camchain(sequence() / "camchain-imucam.yaml");
  long tracks = 0;
  EXPECT_LT(worst_track_error_px(1, Trajectory(sc.trajectory), rig, &tracks), 1e-5);
  EXPECT_GT(tracks, 300);
}

TEST(Faults, ImuRowsAreWrittenAsAFaultyLoggerWritesThem) {
  const std::vector<std::string> rows = lines_of(sequence() / "mav0" / "imu0" / "data.csv");
  const std::vector<std::string> truth = lines_of(sequence() / "mav0" / "imu0" / "truth.csv");
  // truth.csv stays complete: 1.2 s at 200 Hz.
  EXPECT_EQ(truth.size(), 241u);
  int repeats = 0, decreasing = 0, nan_rows = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const TimeNs a = stamp_of(rows[i - 1]), b = stamp_of(rows[i]);
    repeats += a == b;
    decreasing += b < a;
  }
  for (const std::string& r : rows) nan_rows += r.find("nan") != std::string::npos;
  EXPECT_EQ(repeats, 1);
  EXPECT_EQ(decreasing, 1);
  EXPECT_EQ(nan_rows, 1);
  // The 20 ms gap at 0.9 s removes 4 samples (0.900 … 0.915 s); the duplicate adds one.
  EXPECT_EQ(rows.size(), truth.size() - 4 + 1);
  std::set<TimeNs> stamps;
  for (const std::string& r : rows) stamps.insert(stamp_of(r));
  for (const TimeNs t : {900'000'000LL, 905'000'000LL, 910'000'000LL, 915'000'000LL}) EXPECT_FALSE(stamps.count(t)) << t;
  EXPECT_TRUE(stamps.count(920'000'000LL));
  // Saturation: no gyro reading beyond 0.1 rad/s, and some at exactly ±0.1.
  int clipped = 0;
  for (const std::string& r : rows) {
    if (r.find("nan") != std::string::npos) continue;
    std::string s = r;
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream in(s);
    double t, gx, gy, gz;
    in >> t >> gx >> gy >> gz;
    for (const double g : {gx, gy, gz}) {
      EXPECT_LE(std::abs(g), 0.1);
      clipped += std::abs(g) == 0.1;
    }
  }
  EXPECT_GT(clipped, 0);
}

TEST(Faults, CameraFramesAreDroppedKilledBlackenedAndSaturatedAsAsked) {
  const fs::path cam1 = sequence() / "mav0" / "cam1";
  std::set<TimeNs> listed;
  for (const std::string& r : lines_of(cam1 / "data.csv")) listed.insert(stamp_of(r));
  std::set<TimeNs> tracked;
  for (const TrackObservation& o : read_tracks_csv(cam1 / "tracks.csv")) tracked.insert(o.t_ns);
  // Dropped at 0.3 s: listed, no file, no tracks.
  EXPECT_TRUE(listed.count(300'000'000));
  EXPECT_FALSE(fs::exists(cam1 / "data" / "300000000.png"));
  EXPECT_FALSE(tracked.count(300'000'000));
  // Dead over [0.8, 0.9] s: frames 0.80, 0.85, 0.90 neither listed nor written.
  for (const TimeNs t : {800'000'000LL, 850'000'000LL, 900'000'000LL}) {
    EXPECT_FALSE(listed.count(t)) << t;
    EXPECT_FALSE(fs::exists(cam1 / "data" / (std::to_string(t) + ".png"))) << t;
  }
  EXPECT_TRUE(listed.count(950'000'000));
  // Black at 0.5 s and saturated at 0.6 s: every pixel 0 / 255, and no tracks.
  const cv::Mat black = cv::imread((cam1 / "data" / "500000000.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat white = cv::imread((cam1 / "data" / "600000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(black.empty());
  ASSERT_FALSE(white.empty());
  EXPECT_EQ(cv::countNonZero(black), 0);
  EXPECT_EQ(cv::countNonZero(white != 255), 0);
  EXPECT_FALSE(tracked.count(500'000'000));
  EXPECT_FALSE(tracked.count(600'000'000));
  EXPECT_TRUE(tracked.count(550'000'000));  // a clean frame between them has its tracks
  // cam0 has no faults: every frame listed with its file.
  for (const std::string& r : lines_of(sequence() / "mav0" / "cam0" / "data.csv")) {
    EXPECT_TRUE(fs::exists(sequence() / "mav0" / "cam0" / "data" / (std::to_string(stamp_of(r)) + ".png")));
  }
}

TEST(Faults, FaultsCsvListsEveryInjectedFault) {
  std::map<std::string, int> kinds;
  for (const std::string& r : lines_of(sequence() / "faults.csv")) {
    std::istringstream in(r);
    std::string sensor, kind;
    std::getline(in, sensor, ',');
    std::getline(in, kind, ',');
    ++kinds[sensor + "/" + kind];
  }
  const std::map<std::string, int> expected = {
      {"imu0/duplicate", 1}, {"imu0/out_of_order", 1}, {"imu0/nan", 1}, {"imu0/gap", 1},
      {"imu0/saturation", 1}, {"cam1/dropped", 1},     {"cam1/black", 1}, {"cam1/saturated", 1},
      {"cam1/dead", 3},       {"cam1/delay", 1}};
  EXPECT_EQ(kinds, expected);
  // The frame truth names the same faults.
  std::map<std::string, int> frame_faults;
  for (const FrameRow& r : frames_truth(1)) ++frame_faults[r.fault];
  EXPECT_EQ(frame_faults["dropped"], 1);
  EXPECT_EQ(frame_faults["dead"], 3);
  EXPECT_EQ(frame_faults["black"], 1);
  EXPECT_EQ(frame_faults["saturated"], 1);
}

TEST(SensorEffects, TheSameScenarioAndSeedGiveByteIdenticalFiles) {
  // Blur, rolling shutter, jitter, auto-exposure and every fault rendered again: the same bytes.
  const fs::path again = test::temp_path("sensor_faults_again");
  fs::remove_all(again);
  generate_sequence(scenario(), again, "test");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(sequence())) {
    if (!e.is_regular_file() || e.path().filename() == "sim.yaml") continue;  // the echo names its source
    const fs::path rel = fs::relative(e.path(), sequence());
    ASSERT_TRUE(fs::exists(again / rel)) << rel;
    EXPECT_EQ(test::read_text(e.path()), test::read_text(again / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 60);
  fs::remove_all(again);
}

TEST(SensorEffects, AutoExposureDrivesEachCamerasMeanToTheTarget) {
  const std::vector<FrameRow> f = frames_truth(0);
  std::set<double> gains;
  for (const FrameRow& r : f) gains.insert(r.gain);
  EXPECT_GT(gains.size(), 5u);  // the gain moves
  // After ~1 s (10 time constants) the image mean sits at the target (100): within 3 gray levels,
  // what one frame of motion changes the scene's mean by.
  const FrameRow& last = f.back();
  const cv::Mat img = cv::imread((sequence() / "mav0" / "cam0" / "data" / (std::to_string(last.t_ns) + ".png")).string(),
                                 cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_NEAR(cv::mean(img)[0], 100.0, 3.0);
  std::printf("[ figures  ] auto-exposure: gain %.3f -> %.3f, last image mean %.1f (target 100)\n", f.front().gain,
              last.gain, cv::mean(img)[0]);
}

}  // namespace
}  // namespace sb::sim
