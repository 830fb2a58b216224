// Kalibr camchain / imu.yaml reading and writing: lossless round trips for every preset, the real
// TUM-VI files (OpenCV %YAML:1.0 header, IMU nested under imu0), camera-only camchains, and every
// camera_model/distortion_model combination Kalibr names.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

using test::imus_bitwise_equal;
using test::load_preset_imu;
using test::load_preset_rig;
using test::rigs_bitwise_equal;

std::string param_name(const ::testing::TestParamInfo<std::string>& p) { return p.param; }

// ---------------------------------------------------------------------------------------------
// Round trips, for every preset.
// ---------------------------------------------------------------------------------------------

class KalibrCamchainPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(KalibrCamchainPreset, WriteThenReadIsExact) {
  const Rig rig = load_preset_rig(GetParam());
  const Rig back = parse_kalibr_camchain(format_kalibr_camchain(rig), "roundtrip_" + GetParam() + ".yaml");
  EXPECT_TRUE(rigs_bitwise_equal(rig, back));
}

TEST_P(KalibrCamchainPreset, SaveThenLoadIsExact) {
  const Rig rig = load_preset_rig(GetParam());
  const std::filesystem::path file = test::temp_path("camchain-imucam.yaml");
  save_kalibr_camchain(rig, file);
  EXPECT_TRUE(rigs_bitwise_equal(rig, load_kalibr_camchain(file)));
}

TEST_P(KalibrCamchainPreset, SecondWriteIsByteIdentical) {
  const Rig rig = load_preset_rig(GetParam());
  const std::string first = format_kalibr_camchain(rig);
  const std::string second = format_kalibr_camchain(parse_kalibr_camchain(first, "first_write.yaml"));
  EXPECT_EQ(first, second);
}

INSTANTIATE_TEST_SUITE_P(AllPresets, KalibrCamchainPreset, ::testing::ValuesIn(rig_preset_names()), param_name);

class KalibrImuPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(KalibrImuPreset, WriteThenReadIsExact) {
  const ImuNoise imu = load_preset_imu(GetParam());
  EXPECT_TRUE(imus_bitwise_equal(imu, parse_kalibr_imu(format_kalibr_imu(imu), "roundtrip_imu.yaml")));
}

TEST_P(KalibrImuPreset, SaveThenLoadIsExact) {
  const ImuNoise imu = load_preset_imu(GetParam());
  const std::filesystem::path file = test::temp_path("imu.yaml");
  save_kalibr_imu(imu, file);
  EXPECT_TRUE(imus_bitwise_equal(imu, load_kalibr_imu(file)));
}

TEST_P(KalibrImuPreset, SecondWriteIsByteIdentical) {
  const ImuNoise imu = load_preset_imu(GetParam());
  const std::string first = format_kalibr_imu(imu);
  EXPECT_EQ(first, format_kalibr_imu(parse_kalibr_imu(first, "first_write_imu.yaml")));
}

INSTANTIATE_TEST_SUITE_P(AllPresets, KalibrImuPreset, ::testing::ValuesIn(rig_preset_names()), param_name);

// Doubles that %.6g or the shortest decimal of a float would not carry: the writer's %.17g must.
TEST(KalibrCamchain, WriteThenReadKeepsAwkwardDoubles) {
  Rig rig = load_preset_rig("euroc_stereo");
  rig.cameras[1].timeshift_cam_imu_s = 0.1 + 0.2;  // 0.30000000000000004
  rig.cameras[0].timeshift_cam_imu_s = -1.0 / 3.0;
  const Rig back = parse_kalibr_camchain(format_kalibr_camchain(rig), "awkward.yaml");
  EXPECT_TRUE(rigs_bitwise_equal(rig, back));
}

// ---------------------------------------------------------------------------------------------
// The real TUM-VI calibration files (OpenVINS config/tum_vi).
// ---------------------------------------------------------------------------------------------

std::filesystem::path tumvi_calib_dir() {
  return test::shared_dir() / "data" / "tumvi_room1_calib_gt" / "calib_openvins_tum_vi";
}

TEST(KalibrCamchain, MissingRostopicDefaultsAndRoundTrips) {
  Rig rig = test::load_preset_rig("seeker_omni4");
  std::string text = format_kalibr_camchain(rig);
  // Drop every rostopic line: the reader's default must equal what the writer then writes.
  std::string stripped;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    if (line.find("rostopic:") == std::string::npos) stripped += line + "\n";
  }
  const Rig read = parse_kalibr_camchain(stripped, "no_topics.yaml");
  EXPECT_EQ(read.cameras[2].rostopic, "/cam2/image_raw");
  EXPECT_TRUE(test::rigs_bitwise_equal(read, parse_kalibr_camchain(format_kalibr_camchain(read), "again.yaml")));
}

// Topics are free text to the reader: one that is not a plain ROS name (spaces, a YAML indicator, a
// comment sign, quotes, a backslash, a NUL byte) is written quoted and reads back unchanged, while a
// plain name stays unquoted as Kalibr writes it.
const std::vector<std::string>& awkward_topics() {
  static const std::vector<std::string> topics = {
      "/cam0/image raw", "a: b", "/cam0 # not a comment", "'single'", "\"double\"", "back\\slash",
      "-leading-dash", std::string("nul\0byte", 8), "tab\tand\nnewline"};
  return topics;
}

TEST(KalibrCamchain, AwkwardRostopicsRoundTrip) {
  for (const std::string& topic : awkward_topics()) {
    Rig rig = test::load_preset_rig("euroc_stereo");
    rig.cameras[1].rostopic = topic;
    const Rig read = parse_kalibr_camchain(format_kalibr_camchain(rig), "awkward_topic.yaml");
    EXPECT_EQ(read.cameras[1].rostopic, topic);
  }
  EXPECT_NE(format_kalibr_camchain(test::load_preset_rig("euroc_stereo")).find("rostopic: /cam1/image_raw\n"),
            std::string::npos);
}

TEST(KalibrImu, AwkwardRostopicsRoundTrip) {
  for (const std::string& topic : awkward_topics()) {
    ImuNoise imu = test::load_preset_imu("euroc_stereo");
    imu.rostopic = topic;
    EXPECT_EQ(parse_kalibr_imu(format_kalibr_imu(imu), "awkward_imu.yaml").rostopic, topic);
  }
}

TEST(KalibrCamchain, LineDelayIsKeptOnRoundTrip) {
  Rig rig = test::load_preset_rig("euroc_stereo");
  rig.cameras[1].line_delay_s = 2.9e-05;
  const Rig read = parse_kalibr_camchain(format_kalibr_camchain(rig), "line_delay.yaml");
  ASSERT_TRUE(read.cameras[1].line_delay_s.has_value());
  EXPECT_EQ(*read.cameras[1].line_delay_s, 2.9e-05);
  EXPECT_FALSE(read.cameras[0].line_delay_s.has_value());
}

TEST(KalibrCamchainRealFile, OpenCvHeaderWithTrailingCommentIsAccepted) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const std::filesystem::path file = tumvi_calib_dir() / "kalibr_imucam_chain.yaml";
  ASSERT_EQ(test::read_text(file).rfind("%YAML:1.0 #", 0), 0u) << "the file no longer starts with the header";
  EXPECT_EQ(load_kalibr_camchain(file).cameras.size(), 2u);
}

TEST(KalibrCamchainRealFile, TumviImucamChainEqualsTumviPreset) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig real = load_kalibr_camchain(tumvi_calib_dir() / "kalibr_imucam_chain.yaml");
  const Rig preset = load_preset_rig("tumvi_stereo");
  ASSERT_EQ(real.cameras.size(), preset.cameras.size());
  for (std::size_t k = 0; k < real.cameras.size(); ++k) {
    const RigCamera& a = real.cameras[k];
    const RigCamera& b = preset.cameras[k];
    EXPECT_EQ(a.camera.model_name(), b.camera.model_name()) << a.label;
    EXPECT_EQ(a.camera.intrinsics(), b.camera.intrinsics()) << a.label;
    EXPECT_EQ(a.camera.distortion(), b.camera.distortion()) << a.label;
    EXPECT_EQ(a.camera.width_px(), b.camera.width_px()) << a.label;
    EXPECT_EQ(a.camera.height_px(), b.camera.height_px()) << a.label;
    EXPECT_EQ(a.T_cam_imu.matrix(), b.T_cam_imu.matrix()) << a.label;
    EXPECT_EQ(a.overlaps, b.overlaps) << a.label;
    EXPECT_EQ(a.rostopic, b.rostopic) << a.label;
  }
}

TEST(KalibrImuRealFile, TumviImuNestedUnderImu0HasBmi160Noise) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const ImuNoise imu = load_kalibr_imu(tumvi_calib_dir() / "kalibr_imu_chain.yaml");
  EXPECT_EQ(imu.accel_white_mps2_per_rthz, 0.0028);
  EXPECT_EQ(imu.accel_walk_mps3_per_rthz, 0.00086);
  EXPECT_EQ(imu.gyro_white_radps_per_rthz, 0.00016);
  EXPECT_EQ(imu.gyro_walk_radps2_per_rthz, 2.2e-5);
  EXPECT_EQ(imu.rate_hz, 200.0);
  EXPECT_EQ(imu.rostopic, "/imu0");
}

// ---------------------------------------------------------------------------------------------
// Camera-only camchain: no T_cam_imu, the body frame is cam0 and T_cn_cnm1 chains the others.
// ---------------------------------------------------------------------------------------------

const char* const kCameraOnlyCamchain = R"(cam0:
  camera_model: pinhole
  intrinsics: [458.654, 457.296, 367.215, 248.375]
  distortion_model: radtan
  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
cam1:
  camera_model: pinhole
  intrinsics: [457.587, 456.134, 379.999, 255.238]
  distortion_model: radtan
  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.555907e-05]
  resolution: [752, 480]
  T_cn_cnm1:
  - [0.9999972564774497, 0.0023120671924201593, 0.0003760081023509921, -0.11007380812713924]
  - [-0.0023171357232846185, 0.9998980485065277, 0.01408983584669731, 0.00039912154701445554]
  - [-0.00034339312058882733, -0.014090668452670353, 0.9999006626381794, -0.0008537025033513196]
  - [0.0, 0.0, 0.0, 1.0]
  rostopic: /cam1/image_raw
cam2:
  camera_model: pinhole
  intrinsics: [500.0, 500.0, 319.5, 239.5]
  distortion_model: none
  distortion_coeffs: []
  resolution: [640, 480]
  T_cn_cnm1:
  - [0.0, 0.0, 1.0, 0.05]
  - [0.0, 1.0, 0.0, 0.0]
  - [-1.0, 0.0, 0.0, -0.11]
  - [0.0, 0.0, 0.0, 1.0]
)";

Mat4 camera_only_T_c1_c0() {
  Mat4 T;
  T << 0.9999972564774497, 0.0023120671924201593, 0.0003760081023509921, -0.11007380812713924,
      -0.0023171357232846185, 0.9998980485065277, 0.01408983584669731, 0.00039912154701445554,
      -0.00034339312058882733, -0.014090668452670353, 0.9999006626381794, -0.0008537025033513196,
      0.0, 0.0, 0.0, 1.0;
  return T;
}

TEST(KalibrCamchainCameraOnly, Cam0IsTheBodyFrame) {
  const Rig rig = parse_kalibr_camchain(kCameraOnlyCamchain, "camera_only.yaml");
  ASSERT_EQ(rig.cameras.size(), 3u);
  EXPECT_EQ(rig.cameras[0].T_cam_imu.matrix(), Mat4::Identity());
}

TEST(KalibrCamchainCameraOnly, Cam1IsTcnCnm1) {
  const Rig rig = parse_kalibr_camchain(kCameraOnlyCamchain, "camera_only.yaml");
  ASSERT_EQ(rig.cameras.size(), 3u);
  // Exact: T_c1_c0 · I multiplies by ones and zeros only.
  EXPECT_EQ(rig.cameras[1].T_cam_imu.matrix(), camera_only_T_c1_c0());
}

TEST(KalibrCamchainCameraOnly, Cam2ComposesTheChain) {
  const Rig rig = parse_kalibr_camchain(kCameraOnlyCamchain, "camera_only.yaml");
  ASSERT_EQ(rig.cameras.size(), 3u);
  Mat4 T_c2_c1;
  T_c2_c1 << 0.0, 0.0, 1.0, 0.05, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, -0.11, 0.0, 0.0, 0.0, 1.0;
  const Mat4 want = T_c2_c1 * camera_only_T_c1_c0();
  // Exact: T_c2_c1 has entries 0 and ±1, so each product entry is one exact term (plus, for the
  // translation, one addition that rounds the same way in any evaluation order).
  EXPECT_EQ(rig.cameras[2].T_cam_imu.matrix(), want);
}

TEST(KalibrCamchainCameraOnly, TimeshiftAndOverlapsDefaultToNone) {
  const Rig rig = parse_kalibr_camchain(kCameraOnlyCamchain, "camera_only.yaml");
  ASSERT_EQ(rig.cameras.size(), 3u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_EQ(c.timeshift_cam_imu_s, 0.0) << c.label;
    EXPECT_TRUE(c.overlaps.empty()) << c.label;
  }
}

// ---------------------------------------------------------------------------------------------
// Every camera_model / distortion_model combination Kalibr names.
// ---------------------------------------------------------------------------------------------

struct ModelCase {
  std::string camera_model, intrinsics, distortion_model, coeffs, model_name;
};

std::string single_camera(const ModelCase& c) {
  return "cam0:\n  camera_model: " + c.camera_model + "\n  intrinsics: " + c.intrinsics +
         "\n  distortion_model: " + c.distortion_model + "\n  distortion_coeffs: " + c.coeffs +
         "\n  resolution: [640, 480]\n";
}

class KalibrCameraModels : public ::testing::TestWithParam<ModelCase> {};

TEST_P(KalibrCameraModels, ParsesToTheNamedModel) {
  const ModelCase& c = GetParam();
  const Rig rig = parse_kalibr_camchain(single_camera(c), "model_" + c.model_name + ".yaml");
  ASSERT_EQ(rig.cameras.size(), 1u);
  EXPECT_EQ(rig.cameras[0].camera.model_name(), c.model_name);
  EXPECT_EQ(rig.cameras[0].camera.kalibr_camera_model(), c.camera_model);
  EXPECT_EQ(rig.cameras[0].camera.kalibr_distortion_model(), c.distortion_model);
}

INSTANTIATE_TEST_SUITE_P(
    AllCombinations, KalibrCameraModels,
    ::testing::Values(
        ModelCase{"pinhole", "[500.0, 501.0, 319.5, 239.5]", "none", "[]", "pinhole-none"},
        ModelCase{"pinhole", "[500.0, 501.0, 319.5, 239.5]", "radtan", "[-0.28, 0.07, 0.0002, 1.7e-05]",
                  "pinhole-radtan"},
        ModelCase{"pinhole", "[190.0, 190.1, 319.5, 239.5]", "equidistant", "[0.0035, 0.0007, -0.002, 0.0002]",
                  "pinhole-equi"},
        ModelCase{"pinhole", "[300.0, 300.0, 319.5, 239.5]", "fov", "[0.9]", "pinhole-fov"},
        ModelCase{"omni", "[1.8, 530.0, 530.0, 319.5, 239.5]", "none", "[]", "omni-none"},
        ModelCase{"omni", "[1.8, 530.0, 530.0, 319.5, 239.5]", "radtan", "[-0.06, 0.17, 0.0007, 0.0006]",
                  "omni-radtan"},
        ModelCase{"ds", "[-0.17, 0.59, 158.0, 158.0, 319.5, 239.5]", "none", "[]", "ds-none"},
        ModelCase{"eucm", "[0.63, 1.04, 191.0, 191.0, 319.5, 239.5]", "none", "[]", "eucm-none"}),
    [](const ::testing::TestParamInfo<ModelCase>& p) {
      std::string n = p.param.model_name;
      for (char& ch : n) {
        if (ch == '-') ch = '_';
      }
      return n;
    });

}  // namespace
}  // namespace sb
