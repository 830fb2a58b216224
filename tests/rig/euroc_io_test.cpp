// Reading an EuRoC/ASL dataset's calibration (mav0/camK/sensor.yaml, mav0/imu0/sensor.yaml) from
// the real EuRoC V1_01 slice in ../shared, compared with the euroc_stereo preset.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

std::filesystem::path euroc_dataset() { return test::shared_dir() / "data" / "euroc_v101_micro"; }

TEST(EurocRig, HasTwoPinholeRadtanCameras752x480) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  ASSERT_EQ(rig.cameras.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const RigCamera& c = rig.cameras[k];
    EXPECT_EQ(c.label, "cam" + std::to_string(k));
    EXPECT_EQ(c.camera.model_name(), "pinhole-radtan") << c.label;
    EXPECT_EQ(c.camera.width_px(), 752) << c.label;
    EXPECT_EQ(c.camera.height_px(), 480) << c.label;
  }
}

TEST(EurocRig, IntrinsicsAndDistortionEqualEurocPreset) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  const Rig preset = test::load_preset_rig("euroc_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  ASSERT_EQ(preset.cameras.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(rig.cameras[k].camera.intrinsics(), preset.cameras[k].camera.intrinsics()) << "cam" << k;
    EXPECT_EQ(rig.cameras[k].camera.distortion(), preset.cameras[k].camera.distortion()) << "cam" << k;
  }
}

TEST(EurocRig, TCamImuEqualsEurocPreset) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  const Rig preset = test::load_preset_rig("euroc_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  ASSERT_EQ(preset.cameras.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const Mat4& a = rig.cameras[k].T_cam_imu.matrix();
    const Mat4& b = preset.cameras[k].T_cam_imu.matrix();
    // Both are the rigid inverse [Rᵀ, −Rᵀt] of the same T_BS, computed by two implementations
    // (Eigen here, exactly rounded fsum in rigs/make_presets.py) that may round −Rᵀt differently:
    // a few ulps of |t| < 0.07 m. The rotation part is a transpose and must agree exactly.
    EXPECT_EQ(Mat3(a.topLeftCorner(3, 3)), Mat3(b.topLeftCorner(3, 3))) << "cam" << k;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a(i, 3), b(i, 3), 1e-15) << "cam" << k << " t(" << i << ")";
    EXPECT_EQ(a.row(3), b.row(3)) << "cam" << k;
  }
}

TEST(EurocRig, StereoPairOverlaps) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.cameras[0].overlaps, std::vector<int>{1});
  EXPECT_EQ(rig.cameras[1].overlaps, std::vector<int>{0});
}

TEST(EurocImu, IsAdis16448At200Hz) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const ImuNoise imu = load_euroc_imu(euroc_dataset());
  EXPECT_EQ(imu.gyro_white_radps_per_rthz, 1.6968e-4);
  EXPECT_EQ(imu.gyro_walk_radps2_per_rthz, 1.9393e-5);
  EXPECT_EQ(imu.accel_white_mps2_per_rthz, 2.0e-3);
  EXPECT_EQ(imu.accel_walk_mps3_per_rthz, 3.0e-3);
  EXPECT_EQ(imu.rate_hz, 200.0);
}

TEST(EurocRig, Mav0FolderGivesTheSameRig) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  EXPECT_TRUE(test::rigs_bitwise_equal(load_euroc_rig(euroc_dataset()), load_euroc_rig(euroc_dataset() / "mav0")));
}

// "dataset/mav0/" as typed with shell completion: the trailing slash must not matter.
TEST(EurocRig, Mav0FolderWithTrailingSlashGivesTheSameRig) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const std::filesystem::path with_slash = (euroc_dataset() / "mav0").string() + "/";
  Rig rig;
  ASSERT_NO_THROW(rig = load_euroc_rig(with_slash));
  EXPECT_TRUE(test::rigs_bitwise_equal(load_euroc_rig(euroc_dataset()), rig));
}

TEST(EurocImu, Mav0FolderGivesTheSameImu) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  EXPECT_TRUE(test::imus_bitwise_equal(load_euroc_imu(euroc_dataset()), load_euroc_imu(euroc_dataset() / "mav0")));
}

TEST(EurocRig, FolderWithoutMav0IsInputErrorNamingTheFolder) {
  const std::filesystem::path dir = test::temp_path("not_a_euroc_dataset");
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(test::throws_input_error_containing([&] { (void)load_euroc_rig(dir); },
                                                  {dir.string(), "not an EuRoC/ASL dataset", "mav0/"}));
}

TEST(EurocImu, FolderWithoutMav0IsInputErrorNamingTheFolder) {
  const std::filesystem::path dir = test::temp_path("not_a_euroc_dataset");
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(test::throws_input_error_containing([&] { (void)load_euroc_imu(dir); },
                                                  {dir.string(), "not an EuRoC/ASL dataset", "mav0/"}));
}

TEST(EurocRig, Mav0WithoutCameraFoldersIsInputError) {
  const std::filesystem::path dir = test::temp_path("empty_dataset");
  std::filesystem::create_directories(dir / "mav0");
  EXPECT_TRUE(test::throws_input_error_containing([&] { (void)load_euroc_rig(dir); },
                                                  {(dir / "mav0" / "cam0").string(), "no camera folder"}));
}

}  // namespace
}  // namespace sb
