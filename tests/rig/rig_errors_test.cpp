// Bad calibration input: every case must be an sb::InputError whose message names the file, the
// camera and the field, and says what was expected, so a user can fix the file without the code.
// Each bad file is a valid camchain with one edit in cam1 (or a small inline IMU / EuRoC file).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

using test::throws_input_error_containing;

// The euroc_stereo preset, shortened to the fields that matter.
const std::string kValidCamchain = R"(cam0:
  camera_model: pinhole
  intrinsics: [458.654, 457.296, 367.215, 248.375]
  distortion_model: radtan
  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
  resolution: [752, 480]
  T_cam_imu:
  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.06522290953550844]
  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.020706385492708257]
  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.008054602460028365]
  - [0.0, 0.0, 0.0, 1.0]
  timeshift_cam_imu: 0.0
  cam_overlaps: [1]
  rostopic: /cam0/image_raw
cam1:
  camera_model: pinhole
  intrinsics: [457.587, 456.134, 379.999, 255.238]
  distortion_model: radtan
  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.555907e-05]
  resolution: [752, 480]
  T_cam_imu:
  - [0.0125552670891, 0.999598781151, -0.0253898008918, -0.04490198068248875]
  - [-0.999755099723, 0.0130119051815, 0.0179005838253, -0.02056977125891314]
  - [0.0182237714554, 0.0251588363115, 0.999517347078, -0.008638135126030141]
  - [0.0, 0.0, 0.0, 1.0]
  timeshift_cam_imu: 0.0
  cam_overlaps: [0]
  rostopic: /cam1/image_raw
)";

// `text` with the first occurrence of `from` inside cam1's section replaced by `to`.
std::string edit_cam1(std::string text, const std::string& from, const std::string& to) {
  const std::size_t cam1 = text.find("\ncam1:\n");
  const std::size_t at = text.find(from, cam1);
  if (cam1 == std::string::npos || at == std::string::npos) {
    ADD_FAILURE() << "test setup: '" << from << "' not found in cam1";
    return text;
  }
  return text.replace(at, from.size(), to);
}
std::string edit_cam1(const std::string& from, const std::string& to) { return edit_cam1(kValidCamchain, from, to); }

// 1-based line number of the first line of `text` that contains `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

const char* const kCam1Intrinsics = "intrinsics: [457.587, 456.134, 379.999, 255.238]";

TEST(RigErrors, BaseCamchainIsValid) {
  const Rig rig = parse_kalibr_camchain(kValidCamchain, "valid.yaml");
  EXPECT_EQ(rig.cameras.size(), 2u);
}

TEST(RigErrors, MissingCamchainFileNamesThePath) {
  const std::filesystem::path file = test::temp_path("missing_camchain_imucam.yaml");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)load_kalibr_camchain(file); },
                                            {file.string(), "file not found"}));
}

TEST(RigErrors, MissingImuFileNamesThePath) {
  const std::filesystem::path file = test::temp_path("missing_imu.yaml");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)load_kalibr_imu(file); }, {file.string(), "file not found"}));
}

TEST(RigErrors, UnbalancedBracketIsMalformedYamlWithLineNumber) {
  const std::string text = edit_cam1(kCam1Intrinsics, "intrinsics: [457.587, 456.134, 379.999, 255.238]]");
  const std::string line = "line " + std::to_string(line_of(text, "255.238]]"));
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_malformed.yaml"); },
                                            {"bad_malformed.yaml", "malformed YAML", line}));
}

// parse_yaml blanks an OpenCV "%YAML:1.0" first line; the line numbers must still be the file's.
TEST(RigErrors, MalformedYamlAfterOpenCvHeaderKeepsTheFileLineNumber) {
  const std::string text =
      "%YAML:1.0\n" + edit_cam1(kCam1Intrinsics, "intrinsics: [457.587, 456.134, 379.999, 255.238]]");
  const std::string line = "line " + std::to_string(line_of(text, "255.238]]"));
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_malformed_cv.yaml"); },
                                            {"bad_malformed_cv.yaml", "malformed YAML", line}));
}

TEST(RigErrors, UnknownCameraModelNamesCameraAndAllowedModels) {
  const std::string text = edit_cam1("camera_model: pinhole", "camera_model: pinhol");
  EXPECT_TRUE(throws_input_error_containing(
      [&] { (void)parse_kalibr_camchain(text, "bad_camera_model.yaml"); },
      {"bad_camera_model.yaml", "cam1", "camera_model", "'pinhol'", "expected one of: pinhole, omni, ds, eucm"}));
}

TEST(RigErrors, UnknownDistortionModelNamesCameraAndAllowedModels) {
  // EuRoC's spelling, a likely mistake when copying from a sensor.yaml.
  const std::string text = edit_cam1("distortion_model: radtan", "distortion_model: radial-tangential");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_distortion_model.yaml"); },
                                            {"bad_distortion_model.yaml", "cam1", "distortion_model",
                                             "'radial-tangential'", "expected one of: none, radtan, equidistant, fov"}));
}

TEST(RigErrors, DistortionNotAllowedForModelNamesTheAllowedOne) {
  const std::string text = edit_cam1(edit_cam1("camera_model: pinhole", "camera_model: ds"), kCam1Intrinsics,
                                     "intrinsics: [-0.2, 0.6, 150.0, 150.0, 319.5, 239.5]");
  EXPECT_TRUE(throws_input_error_containing(
      [&] { (void)parse_kalibr_camchain(text, "bad_ds_radtan.yaml"); },
      {"bad_ds_radtan.yaml", "cam1", "distortion_model", "'radtan'", "camera_model 'ds'", "expected one of: none"}));
}

TEST(RigErrors, WrongNumberOfIntrinsicsSaysHowMany) {
  const std::string text = edit_cam1(kCam1Intrinsics, "intrinsics: [457.587, 456.134, 379.999]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_intrinsics_count.yaml"); },
                                            {"bad_intrinsics_count.yaml", "cam1", "intrinsics", "pinhole-radtan",
                                             "expects 4 values [fu fv pu pv]", "got 3"}));
}

TEST(RigErrors, WrongNumberOfDistortionCoeffsSaysHowMany) {
  const std::string text = edit_cam1("-3.555907e-05]", "-3.555907e-05, 0.0]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_coeffs_count.yaml"); },
                                            {"bad_coeffs_count.yaml", "cam1", "distortion_coeffs",
                                             "expects 4 values [k1 k2 p1 p2]", "got 5"}));
}

TEST(RigErrors, NonOrthonormalRotationInTCamImu) {
  const std::string text = edit_cam1("- [0.0125552670891,", "- [0.0225552670891,");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_rotation.yaml"); },
                                            {"bad_rotation.yaml", "cam1.T_cam_imu", "rotation is not orthonormal",
                                             "expected < 1e-06"}));
}

TEST(RigErrors, ReflectionInTCamImu) {
  // Negating the first row keeps RᵀR = I but makes det R = −1.
  const std::string text = edit_cam1(
      "- [0.0125552670891, 0.999598781151, -0.0253898008918,",
      "- [-0.0125552670891, -0.999598781151, 0.0253898008918,");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_reflection.yaml"); },
                                            {"bad_reflection.yaml", "cam1.T_cam_imu", "determinant", "expected +1"}));
}

TEST(RigErrors, TCamImuLastRowNotHomogeneous) {
  const std::string text = edit_cam1("- [0.0, 0.0, 0.0, 1.0]", "- [0.0, 0.0, 0.1, 1.0]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_last_row.yaml"); },
                                            {"bad_last_row.yaml", "cam1.T_cam_imu",
                                             "expected the last row to be [0, 0, 0, 1]"}));
}

TEST(RigErrors, MissingResolution) {
  const std::string text = edit_cam1("  resolution: [752, 480]\n", "");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_no_resolution.yaml"); },
                                            {"bad_no_resolution.yaml", "cam1", "missing required field 'resolution'"}));
}

TEST(RigErrors, ResolutionWithThreeValues) {
  const std::string text = edit_cam1("resolution: [752, 480]", "resolution: [752, 480, 3]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_resolution.yaml"); },
                                            {"bad_resolution.yaml", "cam1.resolution", "expected [width, height]",
                                             "got 3 values"}));
}

TEST(RigErrors, NegativeFocalLengthNamesFv) {
  const std::string text = edit_cam1(kCam1Intrinsics, "intrinsics: [457.587, -456.134, 379.999, 255.238]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_focal.yaml"); },
                                            {"bad_focal.yaml", "cam1", "intrinsics[1] (fv)", "must be > 0",
                                             "-456.134"}));
}

TEST(RigErrors, NonNumericIntrinsicNamesTheIndex) {
  const std::string text = edit_cam1(kCam1Intrinsics, "intrinsics: [457.587, 456.134, abc, 255.238]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_number.yaml"); },
                                            {"bad_number.yaml", "cam1.intrinsics[2]", "expected a number", "'abc'"}));
}

TEST(RigErrors, UnknownPerCameraKeyListsTheKnownOnes) {
  const std::string text = edit_cam1("  intrinsics:", "  intrinsic:");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_key.yaml"); },
                                            {"bad_key.yaml", "cam1", "unknown field 'intrinsic'", "expected one of:",
                                             " intrinsics "}));
}

TEST(RigErrors, CameraKeysWithAGap) {
  std::string text = kValidCamchain;
  text.replace(text.find("\ncam1:\n"), 7, "\ncam2:\n");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_gap.yaml"); },
                                            {"bad_gap.yaml", "missing 'cam1'", "cam0 … cam1 without gaps"}));
}

TEST(RigErrors, TCamImuOnSomeCamerasOnly) {
  std::string text = kValidCamchain;
  const std::size_t cam1 = text.find("\ncam1:\n");
  const std::size_t from = text.find("  T_cam_imu:\n", cam1);
  const std::size_t to = text.find("  timeshift_cam_imu:", from);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.erase(from, to - from);
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_partial_imu.yaml"); },
                                            {"bad_partial_imu.yaml", "cam1", "missing T_cam_imu",
                                             "other cameras have it"}));
}

TEST(RigErrors, CamOverlapsIndexOutOfRange) {
  const std::string text = edit_cam1("cam_overlaps: [0]", "cam_overlaps: [2]");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_overlaps.yaml"); },
                                            {"bad_overlaps.yaml", "cam1.cam_overlaps", "camera index 2 out of range",
                                             "expected another camera, 0…1"}));
}

TEST(RigErrors, TcnCnm1DisagreeingWithTCamImuNamesBothCameras) {
  // cam1's T_cn_cnm1 must equal T_cam1_imu · T_imu_cam0; a 1 cm error in it is caught.
  Rig rig = parse_kalibr_camchain(kValidCamchain, "valid.yaml");
  Transform T = rig.cameras[1].T_cam_imu * rig.cameras[0].T_imu_cam();
  T.translation().x() += 0.01;
  std::ostringstream row;
  row.precision(17);
  const Eigen::Matrix4d M = T.matrix();
  std::string block = "  T_cn_cnm1:\n";
  for (int r = 0; r < 4; ++r) {
    row.str("");
    row << "  - [" << M(r, 0) << ", " << M(r, 1) << ", " << M(r, 2) << ", " << M(r, 3) << "]\n";
    block += row.str();
  }
  const std::string text = edit_cam1("  timeshift_cam_imu: 0.0\n", block + "  timeshift_cam_imu: 0.0\n");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_chain.yaml"); },
                                            {"bad_chain.yaml", "cam1.T_cn_cnm1", "disagrees with T_cam_imu",
                                             "cam1", "cam0", "expected < 1e-06"}));
}

TEST(RigErrors, NonNumericLineDelayNamesTheField) {
  const std::string text = edit_cam1("  timeshift_cam_imu: 0.0\n", "  line_delay: fast\n  timeshift_cam_imu: 0.0\n");
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_camchain(text, "bad_delay.yaml"); },
                                            {"bad_delay.yaml", "cam1.line_delay", "expected a number", "fast"}));
}

TEST(RigErrors, ImuFileWithMissingKey) {
  const std::string text = R"(imu0:
  accelerometer_noise_density: 0.002
  accelerometer_random_walk: 0.003
  gyroscope_noise_density: 0.00016968
  update_rate: 200.0
)";
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_imu(text, "bad_imu_missing.yaml"); },
                                            {"bad_imu_missing.yaml", "imu0",
                                             "missing required field 'gyroscope_random_walk'"}));
}

TEST(RigErrors, ImuFileWithNegativeDensity) {
  const std::string text = R"(accelerometer_noise_density: -0.002
accelerometer_random_walk: 0.003
gyroscope_noise_density: 0.00016968
gyroscope_random_walk: 1.9393e-05
update_rate: 200.0
)";
  EXPECT_TRUE(throws_input_error_containing([&] { (void)parse_kalibr_imu(text, "bad_imu_negative.yaml"); },
                                            {"bad_imu_negative.yaml", "accelerometer_noise_density",
                                             "expected a value > 0", "-0.002"}));
}

TEST(RigErrors, EurocSensorYamlWithBrokenTbs) {
  const std::string cam0 = R"(%YAML:1.0
sensor_type: camera
T_BS:
  cols: 4
  rows: 4
  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375]
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";
  // cam1's T_BS lost its last value (15 instead of 16).
  const std::string cam1 = R"(%YAML:1.0
sensor_type: camera
T_BS:
  cols: 4
  rows: 4
  data: [0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556,
         0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024,
        -0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038,
         0.0, 0.0, 0.0]
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [457.587, 456.134, 379.999, 255.238]
distortion_model: radial-tangential
distortion_coefficients: [-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05]
)";
  const std::filesystem::path dataset = test::temp_path("bad_euroc_tbs");
  test::write_text(dataset / "mav0" / "cam0" / "sensor.yaml", cam0);
  test::write_text(dataset / "mav0" / "cam1" / "sensor.yaml", cam1);
  const std::filesystem::path bad = dataset / "mav0" / "cam1" / "sensor.yaml";
  EXPECT_TRUE(throws_input_error_containing([&] { (void)load_euroc_rig(dataset); },
                                            {bad.string(), "T_BS", "expected 16 values in data", "got 15"}));
}

}  // namespace
}  // namespace sb
