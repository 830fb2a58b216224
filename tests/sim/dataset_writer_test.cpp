// The EuRoC/Kalibr dataset writer (sim/dataset_writer.h): a small synthetic dataset written to a
// temporary folder is read back with the project's own readers (EuRoC sensor.yaml, Kalibr
// camchain/imu.yaml, the CSV readers, EurocFrames, read_pfm) and must come back identical; writing
// it twice gives byte-identical files.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "rig/rig_test_util.h"
#include "spherebench/sim/dataset_writer.h"
#include "spherebench/sim/scenario.h"

namespace sb::sim {
namespace {

constexpr int kFrames = 5;
constexpr int kImuSamples = 50;
constexpr TimeNs kT0 = 1'000'000'000;
constexpr TimeNs kCamPeriod = 50'000'000;
constexpr TimeNs kImuPeriod = 5'000'000;

// Everything a synthetic dataset holds, generated once from a fixed seed.
struct Synthetic {
  Rig rig;
  ImuNoise imu;
  std::vector<std::vector<cv::Mat>> images, ranges, masks;  // [cam][frame]
  std::vector<ImuSample> measured, truth;
  std::vector<GroundTruthState> states;
  std::vector<int> landmark_ids;
  std::vector<Vec3> landmarks;
  struct Track {
    int cam;
    TimeNs t_ns;
    int id;
    Vec2 uv;
  };
  std::vector<Track> tracks;
  std::string echo;
};

Vec3 random_vec3(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = u(rng);  // in a fixed order (argument order is unspecified)
  return v;
}

Synthetic make_synthetic(const std::string& preset) {
  Synthetic s;
  s.rig = test::load_preset_rig(preset);
  s.imu = test::load_preset_imu(preset);
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> range(0.1f, 30.0f);
  const std::size_t n = s.rig.cameras.size();
  s.images.resize(n);
  s.ranges.resize(n);
  s.masks.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int w = s.rig.cameras[k].camera.width_px(), h = s.rig.cameras[k].camera.height_px();
    for (int f = 0; f < kFrames; ++f) {
      cv::Mat img(h, w, CV_8UC1), r(h, w, CV_32FC1), m(h, w, CV_8UC1);
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          img.at<uchar>(v, u) = static_cast<uchar>(byte(rng));
          r.at<float>(v, u) = range(rng);
          m.at<uchar>(v, u) = (u + v + f) % 7 == 0 ? 0 : 255;
        }
      }
      // Special values survive bit for bit.
      r.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
      r.at<float>(0, 1) = std::numeric_limits<float>::infinity();
      r.at<float>(0, 2) = -0.0f;
      r.at<float>(h - 1, w - 1) = std::numeric_limits<float>::denorm_min();
      s.images[k].push_back(img);
      s.ranges[k].push_back(r);
      s.masks[k].push_back(m);
    }
  }
  for (int i = 0; i < kImuSamples; ++i) {
    ImuSample t{kT0 + i * kImuPeriod, random_vec3(rng, 2.0), random_vec3(rng, 20.0)};
    ImuSample m = t;
    m.gyro_radps += random_vec3(rng, 0.01);
    m.accel_mps2 += random_vec3(rng, 0.1);
    s.truth.push_back(t);
    s.measured.push_back(m);
    GroundTruthState g;
    g.t_ns = t.t_ns;
    g.p_world = random_vec3(rng, 3.0);
    const Vec3 qv = random_vec3(rng, 1.0);
    const double qw = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    Eigen::Vector4d q(qw, qv.x(), qv.y(), qv.z());
    if (i % 2 == 0) q[0] = -std::abs(q[0]);  // half of them with w < 0
    q.normalize();
    g.q_world_body = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    g.v_world = random_vec3(rng, 1.5);
    g.gyro_bias = random_vec3(rng, 1e-3);
    g.accel_bias = random_vec3(rng, 1e-2);
    s.states.push_back(g);
  }
  for (int i = 0; i < 100; ++i) {
    s.landmark_ids.push_back(3 * i + 1);
    s.landmarks.push_back(random_vec3(rng, 3.0));
  }
  std::uniform_real_distribution<double> px(0.0, 400.0);
  for (std::size_t k = 0; k < n; ++k) {
    for (int f = 0; f < kFrames; ++f) {
      for (int j = 0; j < 10; ++j) {
        s.tracks.push_back({static_cast<int>(k), kT0 + f * kCamPeriod, s.landmark_ids[(7 * j + f) % 100],
                            Vec2::Zero()});
        s.tracks.back().uv.x() = px(rng);
        s.tracks.back().uv.y() = px(rng);
      }
    }
  }
  s.echo = "# echo\nname: synthetic\nseed: 42\n";
  return s;
}

void write_dataset(const Synthetic& s, const std::filesystem::path& root) {
  DatasetWriter w(root, s.rig, s.imu, 20.0);
  for (int f = 0; f < kFrames; ++f) {
    for (std::size_t k = 0; k < s.rig.cameras.size(); ++k) {
      w.write_camera_frame(static_cast<int>(k), kT0 + f * kCamPeriod, s.images[k][f], &s.ranges[k][f],
                           &s.masks[k][f]);
    }
  }
  // Two calls append.
  const std::vector<ImuSample> m1(s.measured.begin(), s.measured.begin() + 20), m2(s.measured.begin() + 20, s.measured.end());
  const std::vector<ImuSample> t1(s.truth.begin(), s.truth.begin() + 20), t2(s.truth.begin() + 20, s.truth.end());
  w.write_imu(m1, t1);
  w.write_imu(m2, t2);
  w.write_ground_truth(s.states);
  w.write_landmarks(s.landmark_ids, s.landmarks);
  for (const auto& t : s.tracks) w.write_track(t.cam, t.t_ns, t.id, t.uv);
  w.finish(s.echo);
}

// All files under `root`, by relative path, with their bytes.
std::map<std::string, std::string> read_tree(const std::filesystem::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) out[std::filesystem::relative(e.path(), root).string()] = test::read_text(e.path());
  }
  return out;
}

bool mats_bitwise_equal(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

// Each test writes its own copy (CTest runs the tests as parallel processes).
class DatasetWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    synthetic_ = std::make_unique<Synthetic>(make_synthetic("euroc_stereo"));
    root_ = std::make_unique<std::filesystem::path>(test::temp_path("a"));
    std::filesystem::remove_all(*root_);
    write_dataset(*synthetic_, *root_);
  }
  std::unique_ptr<Synthetic> synthetic_;
  std::unique_ptr<std::filesystem::path> root_;
};

TEST_F(DatasetWriterTest, WritesTheEurocLayout) {
  const auto& r = *root_;
  for (const char* f : {"mav0/cam0/data.csv", "mav0/cam0/sensor.yaml", "mav0/cam0/tracks.csv", "mav0/cam1/data.csv",
                        "mav0/cam1/sensor.yaml", "mav0/imu0/data.csv", "mav0/imu0/truth.csv", "mav0/imu0/sensor.yaml",
                        "mav0/state_groundtruth_estimate0/data.csv", "mav0/state_groundtruth_estimate0/sensor.yaml",
                        "mav0/body.yaml", "landmarks.csv", "camchain-imucam.yaml", "imu.yaml", "sim.yaml"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(r / f)) << f;
  }
  const std::string name = std::to_string(kT0);
  EXPECT_TRUE(std::filesystem::is_regular_file(r / "mav0/cam1/data" / (name + ".png")));
  EXPECT_TRUE(std::filesystem::is_regular_file(r / "mav0/cam1/depth" / (name + ".pfm")));
  EXPECT_TRUE(std::filesystem::is_regular_file(r / "mav0/cam1/mask" / (name + ".png")));
  const std::string csv = test::read_text(r / "mav0/cam0/data.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n') + 1 + 2 * name.size() + 6),
            "#timestamp [ns],filename\n" + name + "," + name + ".png\n");
  const std::string imu = test::read_text(r / "mav0/imu0/data.csv");
  EXPECT_EQ(imu.substr(0, imu.find('\n')),
            "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
            "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
  const std::string gt = test::read_text(r / "mav0/state_groundtruth_estimate0/data.csv");
  EXPECT_EQ(gt.substr(0, gt.find('\n')),
            "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
            "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
            "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
            "b_a_RS_S_z [m s^-2]");
  EXPECT_EQ(test::read_text(r / "sim.yaml"), synthetic_->echo);
  const std::string sensor = test::read_text(r / "mav0/cam0/sensor.yaml");
  EXPECT_NE(sensor.find("distortion_model: radial-tangential\n"), std::string::npos);
  EXPECT_NE(sensor.find("rate_hz: 20\n"), std::string::npos);
}

TEST_F(DatasetWriterTest, KalibrFilesGiveTheSameRigBitwise) {
  EXPECT_TRUE(test::rigs_bitwise_equal(load_kalibr_camchain(*root_ / "camchain-imucam.yaml"), synthetic_->rig));
  EXPECT_TRUE(test::imus_bitwise_equal(load_kalibr_imu(*root_ / "imu.yaml"), synthetic_->imu));
}

TEST_F(DatasetWriterTest, EurocSensorYamlGivesTheSameRig) {
  const Rig euroc = load_euroc_rig(*root_);
  const Rig& rig = synthetic_->rig;
  ASSERT_EQ(euroc.cameras.size(), rig.cameras.size());
  for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
    SCOPED_TRACE(rig.cameras[k].label);
    const Camera& a = euroc.cameras[k].camera;
    const Camera& b = rig.cameras[k].camera;
    EXPECT_EQ(a.model_name(), b.model_name());
    EXPECT_EQ(a.intrinsics(), b.intrinsics());
    EXPECT_EQ(a.distortion(), b.distortion());
    EXPECT_EQ(a.width_px(), b.width_px());
    EXPECT_EQ(a.height_px(), b.height_px());
    // T_BS = T_imu_cam is inverted back: the rotation (a transpose) exactly, the translation to
    // rounding.
    const Mat4& A = euroc.cameras[k].T_cam_imu.matrix();
    const Mat4& B = rig.cameras[k].T_cam_imu.matrix();
    EXPECT_EQ(Mat3(A.topLeftCorner(3, 3)), Mat3(B.topLeftCorner(3, 3)));
    // Measured ≤ 3.5e-18 m (an ulp of a few-cm translation); 2e-16 m leaves ~60x.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(A(i, 3), B(i, 3), 2e-16) << "t(" << i << ")";
    EXPECT_EQ(A.row(3), B.row(3));
  }
  ImuNoise imu = load_euroc_imu(*root_);
  imu.rostopic = synthetic_->imu.rostopic;  // not an EuRoC sensor.yaml field
  EXPECT_TRUE(test::imus_bitwise_equal(imu, synthetic_->imu));
}

TEST_F(DatasetWriterTest, GroundTruthReadsBackIdentically) {
  const auto gt = read_ground_truth_csv(*root_ / "mav0/state_groundtruth_estimate0/data.csv").rows;
  ASSERT_EQ(gt.size(), synthetic_->states.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const GroundTruthState& e = synthetic_->states[i];
    Eigen::Quaterniond q = e.q_world_body;
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // written with w >= 0
    EXPECT_EQ(gt[i].t_ns, e.t_ns);
    EXPECT_GE(gt[i].q_world_body.w(), 0.0);
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(test::same_bits(gt[i].q_world_body.coeffs()[j], q.coeffs()[j])) << i;
    for (int j = 0; j < 3; ++j) {
      EXPECT_TRUE(test::same_bits(gt[i].p_world[j], e.p_world[j])) << i;
      EXPECT_TRUE(test::same_bits(gt[i].v_world[j], e.v_world[j])) << i;
      EXPECT_TRUE(test::same_bits(gt[i].gyro_bias[j], e.gyro_bias[j])) << i;
      EXPECT_TRUE(test::same_bits(gt[i].accel_bias[j], e.accel_bias[j])) << i;
    }
  }
}

TEST_F(DatasetWriterTest, ImuReadsBackIdentically) {
  const auto measured = read_imu_csv(*root_ / "mav0/imu0/data.csv").rows;
  const auto truth = read_imu_csv(*root_ / "mav0/imu0/truth.csv").rows;
  ASSERT_EQ(measured.size(), synthetic_->measured.size());
  ASSERT_EQ(truth.size(), synthetic_->truth.size());
  for (std::size_t i = 0; i < measured.size(); ++i) {
    for (const auto& [got, want] : {std::pair{&measured[i], &synthetic_->measured[i]},
                                    std::pair{&truth[i], &synthetic_->truth[i]}}) {
      EXPECT_EQ(got->t_ns, want->t_ns);
      for (int j = 0; j < 3; ++j) {
        EXPECT_TRUE(test::same_bits(got->gyro_radps[j], want->gyro_radps[j])) << i;
        EXPECT_TRUE(test::same_bits(got->accel_mps2[j], want->accel_mps2[j])) << i;
      }
    }
  }
}

TEST_F(DatasetWriterTest, FramesReadBackWithIdenticalPixels) {
  EurocFrames frames(*root_, synthetic_->rig);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(frames.warnings().empty());
  std::vector<cv::Mat> images;
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_EQ(frames.t_ns(f), kT0 + f * kCamPeriod);
    frames.load(f, images);
    for (std::size_t k = 0; k < synthetic_->rig.cameras.size(); ++k) {
      EXPECT_TRUE(mats_bitwise_equal(images[k], synthetic_->images[k][f])) << "cam" << k << " frame " << f;
    }
  }
}

TEST_F(DatasetWriterTest, DepthAndMasksRoundTripExactly) {
  for (std::size_t k = 0; k < synthetic_->rig.cameras.size(); ++k) {
    for (int f = 0; f < kFrames; ++f) {
      const std::string name = std::to_string(kT0 + f * kCamPeriod);
      const std::filesystem::path dir = *root_ / "mav0" / ("cam" + std::to_string(k));
      EXPECT_TRUE(mats_bitwise_equal(read_pfm(dir / "depth" / (name + ".pfm")), synthetic_->ranges[k][f]));
      const cv::Mat mask = cv::imread((dir / "mask" / (name + ".png")).string(), cv::IMREAD_UNCHANGED);
      EXPECT_TRUE(mats_bitwise_equal(mask, synthetic_->masks[k][f]));
    }
  }
}

TEST_F(DatasetWriterTest, TracksAndLandmarksReadBackIdentically) {
  const auto lm = read_landmarks_csv(*root_ / "landmarks.csv");
  ASSERT_EQ(lm.size(), synthetic_->landmarks.size());
  for (std::size_t i = 0; i < lm.size(); ++i) {
    EXPECT_EQ(lm[i].id, synthetic_->landmark_ids[i]);
    EXPECT_EQ(lm[i].p_world, synthetic_->landmarks[i]);
  }
  for (std::size_t k = 0; k < synthetic_->rig.cameras.size(); ++k) {
    const auto tracks = read_tracks_csv(*root_ / "mav0" / ("cam" + std::to_string(k)) / "tracks.csv");
    std::size_t j = 0;
    for (const auto& t : synthetic_->tracks) {
      if (t.cam != static_cast<int>(k)) continue;
      ASSERT_LT(j, tracks.size());
      EXPECT_EQ(tracks[j].t_ns, t.t_ns);
      EXPECT_EQ(tracks[j].id, t.id);
      EXPECT_EQ(tracks[j].uv_px, t.uv);
      ++j;
    }
    EXPECT_EQ(j, tracks.size());
  }
}

TEST_F(DatasetWriterTest, WritingTwiceGivesByteIdenticalFiles) {
  const std::filesystem::path second = test::temp_path("b");
  std::filesystem::remove_all(second);
  write_dataset(make_synthetic("euroc_stereo"), second);
  const auto a = read_tree(*root_);
  const auto b = read_tree(second);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 40u);
  for (const auto& [path, bytes] : a) {
    const auto it = b.find(path);
    ASSERT_NE(it, b.end()) << path;
    EXPECT_TRUE(bytes == it->second) << path << " differs";
  }
}

// Every preset's calibration (all camera models) survives both the Kalibr and the EuRoC files.
TEST(DatasetWriterCalibration, EveryPresetRoundTrips) {
  for (const std::string& preset : rig_preset_names()) {
    SCOPED_TRACE(preset);
    const Rig rig = test::load_preset_rig(preset);
    const ImuNoise imu = test::load_preset_imu(preset);
    const std::filesystem::path root = test::temp_path(preset);
    std::filesystem::remove_all(root);
    {
      DatasetWriter w(root, rig, imu, 20.0);
      w.finish("name: x\n");
    }
    EXPECT_TRUE(test::rigs_bitwise_equal(load_kalibr_camchain(root / "camchain-imucam.yaml"), rig));
    EXPECT_TRUE(test::imus_bitwise_equal(load_kalibr_imu(root / "imu.yaml"), imu));
    const Rig euroc = load_euroc_rig(root);
    ASSERT_EQ(euroc.cameras.size(), rig.cameras.size());
    for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
      EXPECT_EQ(euroc.cameras[k].camera.model_name(), rig.cameras[k].camera.model_name()) << k;
      EXPECT_EQ(euroc.cameras[k].camera.intrinsics(), rig.cameras[k].camera.intrinsics()) << k;
      EXPECT_EQ(euroc.cameras[k].camera.distortion(), rig.cameras[k].camera.distortion()) << k;
      const Mat4 d = euroc.cameras[k].T_cam_imu.matrix() - rig.cameras[k].T_cam_imu.matrix();
      EXPECT_LE(d.cwiseAbs().maxCoeff(), 1e-15) << k;
    }
    ImuNoise euroc_imu = load_euroc_imu(root);
    euroc_imu.rostopic = imu.rostopic;  // not an EuRoC sensor.yaml field
    EXPECT_TRUE(test::imus_bitwise_equal(euroc_imu, imu));
  }
}

TEST(DatasetWriterCalibration, SensorYamlNamesKalibrModels) {
  const Rig rig = test::load_preset_rig("hetero_mix");
  const std::filesystem::path root = test::temp_path("hm");
  std::filesystem::remove_all(root);
  DatasetWriter w(root, rig, test::load_preset_imu("hetero_mix"), 20.0);
  w.finish("");
  const std::string ds = test::read_text(root / "mav0/cam3/sensor.yaml");
  EXPECT_NE(ds.find("camera_model: ds\n"), std::string::npos);
  EXPECT_NE(ds.find("Kalibr names"), std::string::npos);
  const std::string kb = test::read_text(root / "mav0/cam2/sensor.yaml");
  EXPECT_NE(kb.find("distortion_model: equidistant\n"), std::string::npos);
}

TEST(DatasetWriterEcho, SimYamlHoldsTheScenarioEcho) {
  const std::filesystem::path repo = test::rigs_dir().parent_path();
  const Scenario s = load_scenario(repo / "scenarios" / "seeker_omni4_room.yaml",
                                   ScenarioDirs{test::rigs_dir(), repo / "models"});
  const std::string echo = format_scenario_echo(s, "spherebench test");
  const std::filesystem::path root = test::temp_path("echo");
  std::filesystem::remove_all(root);
  DatasetWriter w(root, s.rig, s.imu, s.camera_rate_hz);
  w.finish(echo);
  EXPECT_EQ(test::read_text(root / "sim.yaml"), echo);
  const Scenario back = load_scenario(root / "sim.yaml", ScenarioDirs{test::rigs_dir(), repo / "models"});
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.rig_preset, "seeker_omni4");
}

TEST(DatasetWriterErrors, RefusesANonEmptyFolder) {
  const std::filesystem::path root = test::temp_path("full");
  test::write_text(root / "old.txt", "x");
  const Rig rig = test::load_preset_rig("euroc_stereo");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { DatasetWriter w(root, rig, test::load_preset_imu("euroc_stereo"), 20.0); },
      {root.string(), "output folder is not empty"}));
}

TEST(DatasetWriterErrors, RejectsMisuse) {
  const Rig rig = test::load_preset_rig("euroc_stereo");
  const std::filesystem::path root = test::temp_path("misuse");
  std::filesystem::remove_all(root);
  DatasetWriter w(root, rig, test::load_preset_imu("euroc_stereo"), 20.0);
  const cv::Mat ok(480, 752, CV_8UC1, cv::Scalar(7));
  EXPECT_THROW(w.write_camera_frame(0, 10, cv::Mat(480, 640, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(w.write_camera_frame(0, 10, cv::Mat(480, 752, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(w.write_camera_frame(2, 10, ok), std::invalid_argument);
  const cv::Mat bad_range(480, 752, CV_64FC1);
  EXPECT_THROW(w.write_camera_frame(0, 10, ok, &bad_range), std::invalid_argument);
  w.write_camera_frame(0, 10, ok);
  EXPECT_THROW(w.write_camera_frame(0, 10, ok), std::invalid_argument);
  ImuSample a{100, Vec3::Zero(), Vec3(0, 0, 9.81)};
  ImuSample nan = a;
  nan.t_ns = 200;
  nan.gyro_radps.x() = std::nan("");
  EXPECT_THROW(w.write_imu({a, a}, {a, a}), std::invalid_argument);
  EXPECT_THROW(w.write_imu({nan}, {nan}), std::invalid_argument);
  GroundTruthState g;
  g.q_world_body.coeffs() << 0.0, 0.0, 0.0, 0.5;
  EXPECT_THROW(w.write_ground_truth({g}), std::invalid_argument);
  w.write_track(0, 10, 1, Vec2(1, 2));
  EXPECT_THROW(w.write_track(0, 10, 1, Vec2(1, 2)), std::invalid_argument);
  EXPECT_THROW(w.write_track(0, 5, 2, Vec2(1, 2)), std::invalid_argument);
  EXPECT_THROW(w.write_landmarks({1, 1}, {Vec3::Zero(), Vec3::Zero()}), std::invalid_argument);
  w.finish("");
  EXPECT_THROW(w.write_track(0, 20, 1, Vec2(1, 2)), std::logic_error);
  EXPECT_THROW(w.finish(""), std::logic_error);
}

TEST(Pfm, ReadsBothByteOrdersAndRejectsBadFiles) {
  // A 2x1 big-endian map: rows bottom first, so the file's single row is row 0.
  const std::filesystem::path be = test::temp_path("be.pfm");
  std::string bytes = "Pf\n2 1\n1.0\n";
  for (float v : {1.5f, -2.0f}) {
    const auto u = std::bit_cast<std::uint32_t>(v);
    for (int b = 3; b >= 0; --b) bytes += static_cast<char>((u >> (8 * b)) & 0xff);
  }
  test::write_text(be, bytes);
  const cv::Mat m = read_pfm(be);
  ASSERT_EQ(m.size(), cv::Size(2, 1));
  EXPECT_EQ(m.at<float>(0, 0), 1.5f);
  EXPECT_EQ(m.at<float>(0, 1), -2.0f);

  // Rows are stored bottom to top.
  cv::Mat img(2, 1, CV_32FC1);
  img.at<float>(0, 0) = 1.0f;
  img.at<float>(1, 0) = 2.0f;
  const std::filesystem::path le = test::temp_path("le.pfm");
  write_pfm(le, img);
  const std::string le_bytes = test::read_text(le);
  EXPECT_EQ(le_bytes.substr(0, 10), "Pf\n1 2\n-1\n");
  float first = 0.0f;
  std::memcpy(&first, le_bytes.data() + 10, 4);
  EXPECT_EQ(first, 2.0f);

  const auto bad = [&](const std::string& name, const std::string& text, std::string_view what) {
    const std::filesystem::path f = test::temp_path(name);
    test::write_text(f, text);
    EXPECT_TRUE(test::throws_input_error_containing([&] { read_pfm(f); }, {f.string(), what})) << name;
  };
  bad("colour.pfm", "PF\n1 1\n-1\n123456789012", "colour PFM");
  bad("magic.pfm", "P5\n1 1\n255\nx", "not a PFM file");
  bad("short.pfm", "Pf\n2 2\n-1\n1234", "PFM data is 4 bytes, expected 16");
  bad("header.pfm", "Pf\n0 2\n-1\n", "expected a positive integer width");
  bad("scale.pfm", "Pf\n1 1\n0\n1234", "non-zero scale");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_pfm(test::temp_path("none.pfm")); }, {"file not found"}));
}

}  // namespace
}  // namespace sb::sim
