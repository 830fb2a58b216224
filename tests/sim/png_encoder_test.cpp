// The simulator's PNG encoder against a real PNG decoder (OpenCV's libpng): files it writes decode
// to exactly the encoded image, gray and colour, at sizes that exercise row padding; bad input is
// refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "spherebench/sim/png_encoder.h"
#include "spherebench/motion/sim_random.h"

namespace sb::sim {
namespace {

// Deterministic pseudo-random image with smooth and noisy parts (the filter and the coder both
// get work).
cv::Mat test_image(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  const int ch = m.channels();
  for (int r = 0; r < rows; ++r) {
    auto* p = m.ptr<std::uint8_t>(r);
    for (int c = 0; c < cols * ch; ++c) {
      const std::uint64_t h = counter_hash(42, 7, static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(c));
      p[c] = static_cast<std::uint8_t>(c % 3 == 0 ? (r + c) & 0xff : h & 0xff);
    }
  }
  return m;
}

cv::Mat write_and_read(const cv::Mat& image, const std::string& name) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("sb_png_encoder_test_" + name + ".png");
  PngEncoder encoder;
  const std::vector<std::uint8_t>& bytes = encoder.encode(image);
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  cv::Mat back = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  std::filesystem::remove(file);
  return back;
}

TEST(PngEncoder, GrayImageDecodesToTheSamePixels) {
  const cv::Mat image = test_image(37, 53, CV_8UC1);
  const cv::Mat back = write_and_read(image, "gray");
  ASSERT_EQ(back.type(), CV_8UC1);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

TEST(PngEncoder, ColourImageDecodesToTheSameBgrPixels) {
  const cv::Mat image = test_image(29, 41, CV_8UC3);
  const cv::Mat back = write_and_read(image, "bgr");
  ASSERT_EQ(back.type(), CV_8UC3);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

TEST(PngEncoder, RoiViewsEncodeTheirOwnPixels) {
  // A view into a bigger image has a row step larger than its width.
  const cv::Mat big = test_image(40, 60, CV_8UC1);
  const cv::Mat view = big(cv::Rect(5, 3, 31, 17));
  const cv::Mat back = write_and_read(view, "roi");
  ASSERT_EQ(back.size(), view.size());
  EXPECT_EQ(cv::norm(back, view, cv::NORM_INF), 0.0);
}

TEST(PngEncoder, SameImageGivesTheSameBytes) {
  const cv::Mat image = test_image(20, 30, CV_8UC1);
  PngEncoder a, b;
  const std::vector<std::uint8_t> first = a.encode(image);
  a.encode(test_image(10, 10, CV_8UC3));  // reuse must not leak state into the next image
  EXPECT_EQ(a.encode(image), first);
  EXPECT_EQ(b.encode(image), first);
}

TEST(PngEncoder, RefusesUnsupportedImageTypes) {
  PngEncoder encoder;
  EXPECT_THROW(encoder.encode(cv::Mat(4, 4, CV_32FC1, cv::Scalar(1.0f))), std::invalid_argument);
  EXPECT_THROW(encoder.encode(cv::Mat(4, 4, CV_16UC1, cv::Scalar(1))), std::invalid_argument);
  EXPECT_THROW(encoder.encode(cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
