// Reading EuRoC/ASL camera frames: the real EuRoC V1_01 slice in ../shared (cam1 lists 4 rows without
// an image), and one temporary dataset per bad-input case, each asserting that the InputError names
// the file, the line (where there is one) and what was expected.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/euroc_io.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

namespace fs = std::filesystem;
using test::throws_input_error_containing;

fs::path euroc_dataset() { return test::shared_dir() / "data" / "euroc_v101_micro"; }

constexpr TimeNs kFirstT = 1403715273262142976;
constexpr TimeNs kLastT = 1403715277962142976;

// ---------------------------------------------------------------------------------------------
// The real EuRoC slice.

TEST(EurocImagesReal, Cam0Lists95RowsCam1Lists99With4MissingFiles) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const EurocCameraStream cam0(euroc_dataset() / "mav0" / "cam0");
  const EurocCameraStream cam1(euroc_dataset() / "mav0" / "cam1");
  EXPECT_EQ(cam0.rows_listed(), 95u);
  EXPECT_EQ(cam0.entries().size(), 95u);
  EXPECT_TRUE(cam0.warnings().empty());
  EXPECT_EQ(cam1.rows_listed(), 99u);
  EXPECT_EQ(cam1.entries().size(), 95u);
  EXPECT_EQ(cam1.missing_files(), 4u);
  const std::vector<std::string> missing = {"1403715278012143104.png", "1403715278062142976.png",
                                            "1403715278112143104.png", "1403715278162142976.png"};
  ASSERT_EQ(cam1.warnings().size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string& w = cam1.warnings()[i];
    EXPECT_NE(w.find(missing[i]), std::string::npos) << w;
    EXPECT_NE(w.find("cam1/data.csv"), std::string::npos) << w;
    EXPECT_NE(w.find("line " + std::to_string(97 + i)), std::string::npos) << w;  // header is line 1
    EXPECT_NE(w.find("not found"), std::string::npos) << w;
  }
}

TEST(EurocImagesReal, Has95SynchronisedFramesWithKnownFirstAndLastTimestamps) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  const EurocFrames frames(euroc_dataset(), rig);
  ASSERT_EQ(frames.num_cameras(), 2);
  ASSERT_EQ(frames.size(), 95u);
  EXPECT_EQ(frames.t_ns(0), kFirstT);
  EXPECT_EQ(frames.t_ns(94), kLastT);
  EXPECT_EQ(frames.unmatched(0), 0u);
  EXPECT_EQ(frames.unmatched(1), 0u);
  EXPECT_EQ(frames.warnings().size(), 4u);  // the 4 missing cam1 files, nothing else
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames.t_ns(i), frames.t_ns(i - 1));
  EXPECT_EQ(frames.image_file(0, 1).filename(), "1403715273262142976.png");
  EXPECT_EQ(frames.image_file(0, 1).parent_path().parent_path().filename(), "cam1");
}

TEST(EurocImagesReal, ImagesAre752x480Gray8AndEqualImread) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  EurocFrames frames(euroc_dataset(), rig);
  std::vector<cv::Mat> images;
  for (std::size_t f : {std::size_t{0}, std::size_t{47}, frames.size() - 1}) {
    frames.load(f, images);
    ASSERT_EQ(images.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(images[k].type(), CV_8UC1) << "frame " << f << " cam" << k;
      EXPECT_EQ(images[k].cols, 752);
      EXPECT_EQ(images[k].rows, 480);
      const cv::Mat ref = cv::imread(frames.image_file(f, k).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(cv::norm(images[k], ref, cv::NORM_INF), 0.0) << "frame " << f << " cam" << k;
    }
  }
  EXPECT_GT(cv::norm(images[0], images[1], cv::NORM_L1), 0.0);  // left and right differ
}

TEST(EurocImagesReal, LoadReusesTheVectorsBuffers) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  EurocFrames frames(euroc_dataset(), rig);
  std::vector<cv::Mat> images;
  frames.load(0, images);
  const uchar* p0 = images[0].data;
  const uchar* p1 = images[1].data;
  frames.load(1, images);
  EXPECT_EQ(images[0].data, p0);
  EXPECT_EQ(images[1].data, p1);
}

TEST(EurocImagesReal, LookupByTimestamp) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const Rig rig = load_euroc_rig(euroc_dataset());
  const EurocFrames frames(euroc_dataset(), rig);
  EXPECT_EQ(frames.find(kFirstT), std::optional<std::size_t>(0));
  EXPECT_EQ(frames.find(kLastT), std::optional<std::size_t>(94));
  EXPECT_EQ(frames.find(frames.t_ns(10)), std::optional<std::size_t>(10));
  EXPECT_FALSE(frames.find(kFirstT + 1).has_value());
  EXPECT_FALSE(frames.find(kFirstT - 1).has_value());

  constexpr TimeNs kMs = 1'000'000;
  EXPECT_EQ(frames.find_nearest(frames.t_ns(10) + 300'000, kMs), std::optional<std::size_t>(10));
  EXPECT_EQ(frames.find_nearest(frames.t_ns(11) - 300'000, kMs), std::optional<std::size_t>(11));
  EXPECT_FALSE(frames.find_nearest(frames.t_ns(10) + 2 * kMs, kMs).has_value());
  // Inclusive tolerance, also before the first and after the last frame.
  EXPECT_EQ(frames.find_nearest(kFirstT - kMs, kMs), std::optional<std::size_t>(0));
  EXPECT_FALSE(frames.find_nearest(kFirstT - kMs - 1, kMs).has_value());
  EXPECT_EQ(frames.find_nearest(kLastT + kMs, kMs), std::optional<std::size_t>(94));
  EXPECT_FALSE(frames.find_nearest(kLastT + kMs + 1, kMs).has_value());
  // Exactly midway between two frames: the earlier one.
  const TimeNs gap = frames.t_ns(11) - frames.t_ns(10);
  ASSERT_EQ(gap % 2, 0);
  EXPECT_EQ(frames.find_nearest(frames.t_ns(10) + gap / 2, gap), std::optional<std::size_t>(10));
  EXPECT_EQ(frames.find_nearest(frames.t_ns(10) + gap / 2 + 1, gap), std::optional<std::size_t>(11));
}

// ---------------------------------------------------------------------------------------------
// Temporary datasets.

Rig rig_of(int cameras, int w, int h) {
  Rig rig;
  const std::vector<double> intr = {300.0, 300.0, (w - 1) / 2.0, (h - 1) / 2.0};
  for (int k = 0; k < cameras; ++k) {
    rig.cameras.push_back(RigCamera{"cam" + std::to_string(k),
                                    Camera::from_kalibr("pinhole", intr, "none", {}, w, h),
                                    Transform::Identity(), 0.0, {}, "", std::nullopt});
  }
  return rig;
}

// A dataset under the test's temp folder; each camera gets data.csv and the PNGs it is told to.
struct TempDataset {
  fs::path root = test::temp_path("dataset");
  fs::path cam_dir(int k) const { return root / "mav0" / ("cam" + std::to_string(k)); }
  fs::path csv(int k) const { return cam_dir(k) / "data.csv"; }
  fs::path image(int k, const std::string& name) const { return cam_dir(k) / "data" / name; }
  void write_csv(int k, const std::string& rows) const {
    test::write_text(csv(k), "#timestamp [ns],filename\n" + rows);
  }
  void write_png(int k, const std::string& name, const cv::Mat& img) const {
    fs::create_directories(image(k, name).parent_path());
    ASSERT_TRUE(cv::imwrite(image(k, name).string(), img));
  }
  // Rows t,t.png for each t, with a gray w×h PNG for each.
  void write_camera(int k, const std::vector<TimeNs>& ts, int w = 16, int h = 12) const {
    std::string rows;
    for (TimeNs t : ts) {
      const std::string name = std::to_string(t) + ".png";
      rows += std::to_string(t) + "," + name + "\n";
      write_png(k, name, cv::Mat(h, w, CV_8UC1, cv::Scalar(static_cast<double>(t % 200))));
    }
    write_csv(k, rows);
  }
};

TEST(EurocImagesTemp, SynthesisedStereoLoadsAndDropsUnmatchedTimestamps) {
  TempDataset d;
  d.write_camera(0, {100, 200, 300, 400});
  d.write_camera(1, {100, 250, 300, 400, 500});
  EurocFrames frames(d.root, rig_of(2, 16, 12));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames.timestamps(), (std::vector<TimeNs>{100, 300, 400}));
  EXPECT_EQ(frames.unmatched(0), 1u);  // 200
  EXPECT_EQ(frames.unmatched(1), 2u);  // 250, 500
  ASSERT_EQ(frames.warnings().size(), 2u);
  EXPECT_NE(frames.warnings()[1].find("cam1/data.csv: 2 timestamp(s)"), std::string::npos)
      << frames.warnings()[1];
  std::vector<cv::Mat> images;
  frames.load(1, images);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].at<uchar>(0, 0), 100);  // 300 % 200
  EXPECT_EQ(images[1].type(), CV_8UC1);
  // mav0/ itself is accepted too.
  EXPECT_EQ(EurocFrames(d.root / "mav0", rig_of(2, 16, 12)).size(), 3u);
}

TEST(EurocImagesTemp, WithMinCamerasAFrameMissingACameraGoesOnWithoutIt) {
  // Three cameras, two needed: 200 lacks cam2 (kept, cam2 absent), 300 has only cam0 (dropped).
  TempDataset d;
  d.write_camera(0, {100, 200, 300, 400});
  d.write_camera(1, {100, 200, 400});
  d.write_camera(2, {100, 400});
  EurocFrames frames(d.root, rig_of(3, 16, 12), RepeatedStamps::skip, 2);
  EXPECT_EQ(frames.timestamps(), (std::vector<TimeNs>{100, 200, 400}));
  EXPECT_EQ(frames.absent(0), 0u);
  EXPECT_EQ(frames.absent(1), 0u);
  EXPECT_EQ(frames.absent(2), 1u);  // 200
  EXPECT_EQ(frames.unmatched(0), 1u);  // 300
  EXPECT_TRUE(frames.image_file(1, 2).empty());
  std::vector<cv::Mat> images;
  frames.load(1, images);
  ASSERT_EQ(images.size(), 3u);
  EXPECT_FALSE(images[0].empty());
  EXPECT_FALSE(images[1].empty());
  EXPECT_TRUE(images[2].empty());  // the absent camera
  bool warned = false;
  for (const std::string& w : frames.warnings()) {
    warned = warned || w.find("cam2/data.csv: 1 synchronised frame(s) without an image of cam2") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  // The default needs every camera: only 100 and 400.
  EXPECT_EQ(EurocFrames(d.root, rig_of(3, 16, 12)).timestamps(), (std::vector<TimeNs>{100, 400}));
}

TEST(EurocImagesTemp, ToleratesCrlfSpacesAndBlankLines) {
  TempDataset d;
  d.write_camera(0, {1, 2});
  test::write_text(d.csv(0), "#timestamp [ns],filename\r\n1, 1.png\r\n\r\n 2 ,2.png \r\n");
  const EurocCameraStream s(d.cam_dir(0));
  ASSERT_EQ(s.entries().size(), 2u);
  EXPECT_EQ(s.entries()[1].t_ns, 2);
  EXPECT_EQ(s.entries()[1].line, 4);
  EXPECT_EQ(s.entries()[1].file.filename(), "2.png");
}

TEST(EurocImagesTemp, MissingFileIsSkippedWithAWarning) {
  TempDataset d;
  d.write_camera(0, {1, 2, 3});
  fs::remove(d.image(0, "2.png"));
  const EurocCameraStream s(d.cam_dir(0));
  EXPECT_EQ(s.rows_listed(), 3u);
  ASSERT_EQ(s.entries().size(), 2u);
  ASSERT_EQ(s.warnings().size(), 1u);
  EXPECT_NE(s.warnings()[0].find("data.csv: line 3: image file"), std::string::npos) << s.warnings()[0];
  EXPECT_NE(s.warnings()[0].find("2.png not found"), std::string::npos) << s.warnings()[0];
}

TEST(EurocImagesTemp, RowWithThreeFieldsNamesFileAndLine) {
  TempDataset d;
  d.write_camera(0, {1});
  d.write_csv(0, "1,1.png\n2,2.png,extra\n");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocCameraStream s(d.cam_dir(0)); },
                                            {d.csv(0).string(), "line 3", "expected 2 comma-separated fields",
                                             "got 3"}));
}

TEST(EurocImagesTemp, RowWithOneFieldNamesFileAndLine) {
  TempDataset d;
  d.write_csv(0, "12345\n");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocCameraStream s(d.cam_dir(0)); },
                                            {d.csv(0).string(), "line 2", "expected 2 comma-separated fields",
                                             "got 1"}));
}

TEST(EurocImagesTemp, EmptyFilenameNamesFileAndLine) {
  TempDataset d;
  d.write_csv(0, "1,\n");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocCameraStream s(d.cam_dir(0)); },
                                            {d.csv(0).string(), "line 2", "expected a non-empty image filename"}));
}

TEST(EurocImagesTemp, NonIntegerTimestampNamesFileLineAndValue) {
  for (const std::string bad : {"12a3", "1.5e9", "-5", "", "99999999999999999999"}) {
    TempDataset d;
    d.write_csv(0, "1,1.png\n" + bad + ",x.png\n");
    EXPECT_TRUE(throws_input_error_containing(
        [&] { EurocCameraStream s(d.cam_dir(0)); },
        {d.csv(0).string(), "line 3", "expected a non-negative integer timestamp in nanoseconds",
         "'" + bad + "'"}))
        << "timestamp '" << bad << "'";
  }
}

TEST(EurocImagesTemp, StrictRefusesARepeatedTimestampNamingBothLines) {
  TempDataset d;
  d.write_csv(0, "10,a.png\n20,b.png\n20,c.png\n");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocCameraStream s(d.cam_dir(0), RepeatedStamps::refuse); },
                                            {d.csv(0).string(), "line 4", "at line 3", "repeats",
                                             "expected strictly increasing timestamps"}));
}

TEST(EurocImagesTemp, RepeatedTimestampKeepsTheFirstRowAndIsCountedAndReported) {
  TempDataset d;
  d.write_camera(0, {10, 20, 30});
  d.write_csv(0, "10,10.png\n20,20.png\n20,30.png\n30,30.png\n");
  const EurocCameraStream s(d.cam_dir(0));
  ASSERT_EQ(s.entries().size(), 3u);
  EXPECT_EQ(s.entries()[1].file.filename(), "20.png");  // the first row of t = 20
  EXPECT_EQ(s.rows_listed(), 3u);
  EXPECT_EQ(s.missing_files(), 0u);
  EXPECT_EQ(s.report().repeated_stamps_skipped, 1);
  EXPECT_EQ(s.report().first_repeated_line, 4);
  ASSERT_EQ(s.warnings().size(), 1u);
  EXPECT_NE(s.warnings()[0].find(d.csv(0).string() + ": 1 row with a repeated timestamp skipped (the first at line 4 "
                                                      "repeats line 3"),
            std::string::npos)
      << s.warnings()[0];
  // The synchronised frames see each timestamp once, and carry the warning.
  d.write_camera(1, {10, 20, 30});
  const EurocFrames frames(d.root, rig_of(2, 16, 12));
  EXPECT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames.stream(0).report().repeated_stamps_skipped, 1);
  ASSERT_EQ(frames.warnings().size(), 1u);
  EXPECT_NE(frames.warnings()[0].find("repeated timestamp"), std::string::npos);
}

TEST(EurocImagesTemp, DecreasingTimestampNamesBothLines) {
  TempDataset d;
  d.write_csv(0, "10,a.png\n30,b.png\n\n20,c.png\n");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocCameraStream s(d.cam_dir(0)); },
                                            {d.csv(0).string(), "line 5", "timestamp 20 ns is less than timestamp 30 ns",
                                             "at line 3", "expected strictly increasing timestamps"}));
}

TEST(EurocImagesTemp, MissingDataCsvNamesTheFile) {
  TempDataset d;
  d.write_camera(0, {1, 2});
  fs::create_directories(d.cam_dir(1));
  EXPECT_TRUE(throws_input_error_containing([&] { EurocFrames f(d.root, rig_of(2, 16, 12)); },
                                            {d.csv(1).string(), "file not found", "expected the image list"}));
}

TEST(EurocImagesTemp, HeaderOnlyCsvIsAnError) {
  TempDataset d;
  d.write_csv(0, "");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocCameraStream s(d.cam_dir(0)); },
                                            {d.csv(0).string(), "no image rows", "expected"}));
}

TEST(EurocImagesTemp, MissingCameraFolderNamesItAndTheRigSize) {
  TempDataset d;
  d.write_camera(0, {1});
  d.write_camera(1, {1});
  EXPECT_TRUE(throws_input_error_containing([&] { EurocFrames f(d.root, rig_of(3, 16, 12)); },
                                            {"cam2", "camera folder not found", "the rig has 3 cameras"}));
}

TEST(EurocImagesTemp, NotADatasetFolder) {
  const fs::path p = test::temp_path("nothing_here");
  EXPECT_TRUE(throws_input_error_containing([&] { EurocFrames f(p, rig_of(1, 16, 12)); },
                                            {p.string(), "expected a folder containing mav0/"}));
}

TEST(EurocImagesTemp, NoCommonTimestampIsAnError) {
  TempDataset d;
  d.write_camera(0, {1, 3});
  d.write_camera(1, {2, 4});
  EXPECT_TRUE(throws_input_error_containing([&] { EurocFrames f(d.root, rig_of(2, 16, 12)); },
                                            {"mav0", "no timestamp is common to 2 of the 2 cameras",
                                             "expected identical t_ns"}));
}

TEST(EurocImagesTemp, WrongImageSizeNamesCameraFileExpectedAndActual) {
  TempDataset d;
  d.write_camera(0, {1, 2}, 16, 12);
  d.write_camera(1, {1, 2}, 16, 12);
  d.write_png(1, "2.png", cv::Mat(12, 20, CV_8UC1, cv::Scalar(0)));
  EurocFrames frames(d.root, rig_of(2, 16, 12));
  std::vector<cv::Mat> images;
  frames.load(0, images);
  EXPECT_TRUE(throws_input_error_containing([&] { frames.load(1, images); },
                                            {d.image(1, "2.png").string(), "cam1", "image is 20x12 px",
                                             "expected 16x12"}));
}

TEST(EurocImagesTemp, CorruptPngNamesTheFile) {
  TempDataset d;
  d.write_camera(0, {1, 2});
  test::write_text(d.image(0, "2.png"), "this is not a PNG file, just garbage bytes \x01\x02\x03");
  EurocFrames frames(d.root, rig_of(1, 16, 12));
  std::vector<cv::Mat> images;
  frames.load(0, images);
  EXPECT_TRUE(throws_input_error_containing([&] { frames.load(1, images); },
                                            {d.image(0, "2.png").string(), "cam0", "cannot decode image",
                                             "expected a readable 8-bit grayscale image"}));
}

TEST(EurocImagesTemp, TruncatedPngNamesTheFile) {
  TempDataset d;
  d.write_camera(0, {1});
  std::string bytes = test::read_text(d.image(0, "1.png"));
  test::write_text(d.image(0, "1.png"), bytes.substr(0, bytes.size() / 2));
  EurocFrames frames(d.root, rig_of(1, 16, 12));
  std::vector<cv::Mat> images;
  EXPECT_TRUE(throws_input_error_containing([&] { frames.load(0, images); },
                                            {d.image(0, "1.png").string(), "cam0", "cannot decode image"}));
}

TEST(EurocImagesTemp, EmptyImageFileNamesTheFile) {
  TempDataset d;
  d.write_camera(0, {1});
  test::write_text(d.image(0, "1.png"), "");
  EurocFrames frames(d.root, rig_of(1, 16, 12));
  std::vector<cv::Mat> images;
  EXPECT_TRUE(throws_input_error_containing([&] { frames.load(0, images); },
                                            {d.image(0, "1.png").string(), "cam0", "empty",
                                             "expected an 8-bit grayscale image"}));
}

// TUM-VI's `_16` exports: 16-bit grayscale PNGs, read by their high byte with one warning.
TEST(EurocImagesTemp, SixteenBitImageIsScaledToEightBitsWithOneWarningPerCamera) {
  TempDataset d;
  d.write_camera(0, {1, 2});
  cv::Mat sixteen(12, 16, CV_16UC1, cv::Scalar(1000));
  sixteen.at<std::uint16_t>(3, 4) = 65535;
  sixteen.at<std::uint16_t>(5, 6) = 200 * 257;  // an 8-bit 200 stored as v·257 comes back exactly
  d.write_png(0, "1.png", sixteen);
  d.write_png(0, "2.png", sixteen);
  EurocFrames frames(d.root, rig_of(1, 16, 12));
  std::vector<cv::Mat> images;
  frames.load(0, images);
  ASSERT_EQ(images[0].type(), CV_8UC1);
  EXPECT_EQ(images[0].at<std::uint8_t>(0, 0), 3);  // 1000 >> 8
  EXPECT_EQ(images[0].at<std::uint8_t>(3, 4), 255);
  EXPECT_EQ(images[0].at<std::uint8_t>(5, 6), 200);
  frames.load(1, images);
  ASSERT_EQ(frames.warnings().size(), 1u);
  EXPECT_NE(frames.warnings()[0].find("image is 16-bit; scaled to 8 bits"), std::string::npos) << frames.warnings()[0];
}

TEST(EurocImagesTemp, SixteenBitColourImageIsRejected) {
  TempDataset d;
  d.write_camera(0, {1});
  d.write_png(0, "1.png", cv::Mat(12, 16, CV_16UC3, cv::Scalar(1000, 1000, 1000)));
  EurocFrames frames(d.root, rig_of(1, 16, 12));
  std::vector<cv::Mat> images;
  EXPECT_TRUE(throws_input_error_containing([&] { frames.load(0, images); },
                                            {d.image(0, "1.png").string(), "cam0", "16-bit",
                                             "expected 8-bit grayscale"}));
}

TEST(EurocImagesTemp, ColourImageIsConvertedToGrayWithOneWarningPerCamera) {
  TempDataset d;
  d.write_camera(0, {1, 2});
  const cv::Mat bgr(12, 16, CV_8UC3, cv::Scalar(10, 20, 30));
  d.write_png(0, "1.png", bgr);
  d.write_png(0, "2.png", bgr);
  EurocFrames frames(d.root, rig_of(1, 16, 12));
  ASSERT_TRUE(frames.warnings().empty());
  std::vector<cv::Mat> images;
  frames.load(0, images);
  frames.load(1, images);
  ASSERT_EQ(images[0].type(), CV_8UC1);
  // OpenCV's BGR→gray: 0.299 R + 0.587 G + 0.114 B = 0.299·30 + 0.587·20 + 0.114·10 = 21.85.
  EXPECT_EQ(images[0].at<uchar>(5, 5), 22);
  ASSERT_EQ(frames.warnings().size(), 1u);
  EXPECT_NE(frames.warnings()[0].find("1.png: cam0: image has 3 channels; converted to gray"),
            std::string::npos)
      << frames.warnings()[0];
}

}  // namespace
}  // namespace sb
