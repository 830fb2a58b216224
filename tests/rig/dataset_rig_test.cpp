// The rig of a dataset folder: its camera count must match the dataset's camera folders, and a
// subset of its cameras is chosen by index (a stereo pair of a multi-camera rig).
#include <gtest/gtest.h>

#include <filesystem>

#include "rig/rig_test_util.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/kalibr_io.h"

namespace sb {
namespace {

namespace fs = std::filesystem;

// A dataset folder with `cameras` empty camera folders and the seeker_omni4 camchain (4 cameras).
fs::path dataset_with(int cameras) {
  const fs::path d = test::temp_path("dataset_" + std::to_string(cameras));
  fs::remove_all(d);
  for (int k = 0; k < cameras; ++k) fs::create_directories(d / "mav0" / ("cam" + std::to_string(k)));
  fs::copy_file(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"), d / "camchain-imucam.yaml");
  return d;
}

TEST(DatasetRig, TheDatasetsOwnCamchainWithAsManyFoldersIsLoaded) {
  const DatasetRig r = load_dataset_rig(dataset_with(4), "");
  EXPECT_EQ(r.rig.cameras.size(), 4u);
  EXPECT_EQ(r.source.filename(), "camchain-imucam.yaml");
}

TEST(DatasetRig, ACameraCountUnlikeTheFoldersNamesBoth) {
  const fs::path d = dataset_with(2);
  EXPECT_TRUE(test::throws_input_error_containing([&] { load_dataset_rig(d, ""); },
                                                  {"camchain-imucam.yaml", "the rig has 4 cameras", d.string(),
                                                   "2 camera folders", "mav0/cam1", "--cameras"}));
}

TEST(SelectCameras, KeepsTheChosenCamerasInOrderWithTheirLabels) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  const Rig pair = select_cameras(rig, {2, 0}, "--cameras");
  ASSERT_EQ(pair.cameras.size(), 2u);
  EXPECT_EQ(pair.cameras[0].label, "cam2");
  EXPECT_EQ(pair.cameras[1].label, "cam0");
  EXPECT_TRUE(pair.cameras[0].T_cam_imu.isApprox(rig.cameras[2].T_cam_imu, 0.0));
  for (const RigCamera& c : pair.cameras) {
    for (const int o : c.overlaps) EXPECT_TRUE(o == 0 || o == 1) << c.label;
  }
  EXPECT_EQ(select_cameras(rig, {}, "--cameras").cameras.size(), 4u);  // empty: all
}

TEST(SelectCameras, AnIndexOutsideTheRigOrRepeatedIsAnError) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  EXPECT_TRUE(test::throws_input_error_containing([&] { select_cameras(rig, {0, 4}, "--cameras"); },
                                                  {"--cameras: camera 4 is not in the rig", "0 … 3"}));
  EXPECT_TRUE(test::throws_input_error_containing([&] { select_cameras(rig, {1, 1}, "--cameras"); },
                                                  {"--cameras: camera 1 is listed twice"}));
}

TEST(ParseCameraList, ReadsCommaSeparatedIndicesAndRefusesAnythingElse) {
  EXPECT_EQ(parse_camera_list("0,1,3", "--cameras"), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(parse_camera_list("2", "--cameras"), (std::vector<int>{2}));
  for (const char* bad : {"", "0,", ",1", "a,b", "-1", "0 1", "1.5"}) {
    EXPECT_TRUE(test::throws_input_error_containing([&] { parse_camera_list(bad, "--cameras"); },
                                                    {"--cameras: expected camera indices separated by commas"}))
        << bad;
  }
}

}  // namespace
}  // namespace sb
