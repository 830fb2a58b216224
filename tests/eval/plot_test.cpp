// The plot helpers (estimator/eval/plot.h): same input, same pixels; the series, bars, axes and
// legend are drawn; degenerate input (no data, one point, NaN gaps) still renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "spherebench/eval/plot.h"
#include "rig/rig_test_util.h"

namespace sb::eval {
namespace {

// Pixels whose `channel` exceeds both others by ≥ 40: the series colours and their anti-aliased
// blends with the white background (a 50 % blend of (0, 0, 200) is (128, 128, 228)), never the
// black text, grey grid or white paper.
int count_dominant(const cv::Mat& img, int channel) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      const int others = std::max(p[(channel + 1) % 3], p[(channel + 2) % 3]);
      n += p[channel] - others >= 40;
    }
  }
  return n;
}

int count_exact(const cv::Mat& img, const cv::Vec3b& bgr) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) n += img.at<cv::Vec3b>(r, c) == bgr;
  }
  return n;
}

LinePlot sine_plot() {
  LinePlot plot;
  plot.title = "sine";
  plot.x_label = "t [s]";
  plot.y_label = "y [m]";
  PlotSeries s{"sin", {}, {}, cv::Scalar(200, 0, 0), 2};
  for (int k = 0; k <= 200; ++k) {
    s.x.push_back(0.05 * k);
    s.y.push_back(std::sin(0.05 * k));
  }
  s.y[100] = std::numeric_limits<double>::quiet_NaN();  // a gap
  plot.series = {s, PlotSeries{"level", {0.0, 10.0}, {0.5, 0.5}, cv::Scalar(0, 0, 200), 1}};
  return plot;
}

TEST(LinePlot, RenderingIsDeterministicAndDrawsTheSeries) {
  const cv::Mat a = render_line_plot(sine_plot());
  const cv::Mat b = render_line_plot(sine_plot());
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(a.cols, 960);
  EXPECT_EQ(a.rows, 540);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // Both series appear along their length (~900 px of sine, ~880 px of level line, plus legend).
  EXPECT_GT(count_dominant(a, 0), 900);  // blue sine
  EXPECT_GT(count_dominant(a, 2), 800);  // red level line
  // Axes and text are black.
  EXPECT_GT(count_exact(a, cv::Vec3b(0, 0, 0)), 2000);
  // The PNG holds exactly these pixels.
  const auto file = test::temp_path("sine.png");
  write_plot_png(file, sine_plot());
  EXPECT_EQ(cv::norm(cv::imread(file.string(), cv::IMREAD_COLOR), a, cv::NORM_INF), 0.0);
}

TEST(LinePlot, DegenerateInputStillRenders) {
  LinePlot empty;
  EXPECT_EQ(render_line_plot(empty).cols, 960);
  LinePlot one;
  one.series = {PlotSeries{"one", {1.0}, {2.0}, cv::Scalar(0, 150, 0), 2}};
  one.equal_axes = true;
  EXPECT_GT(count_dominant(render_line_plot(one), 1), 10);  // the green dot
  LinePlot far;  // values far outside a fixed y range are clipped, not overflowed
  far.y_range = PlotRange{0.0, 1.0};
  far.series = {PlotSeries{"", {0.0, 1.0, 2.0}, {0.5, 1e30, -1e30}, cv::Scalar(0, 0, 0), 1}};
  EXPECT_EQ(render_line_plot(far).rows, 540);
  LinePlot huge;  // a data range that overflows doubles falls back to [0, 1] instead of looping
  huge.series = {PlotSeries{"", {0.0, 1.0}, {-1e308, 1e308}, cv::Scalar(0, 0, 0), 1}};
  EXPECT_EQ(render_line_plot(huge).rows, 540);
}

BarPlot two_bars() {
  BarPlot plot;
  plot.title = "bars";
  plot.y_label = "ATE (m)";
  Bar a;
  a.group = "room";
  a.series = "four cameras";
  a.value = 2.0;
  a.low = 1.5;
  a.high = 2.5;
  a.samples = {1.5, 2.0, 2.5};
  Bar b = a;
  b.series = "stereo";
  b.value = 1.0;
  b.low = b.high = std::numeric_limits<double>::quiet_NaN();
  b.samples.clear();
  plot.bars = {a, b};
  return plot;
}

TEST(BarPlot, BarAreasAreProportionalToTheirValuesFromZero) {
  const cv::Mat a = render_bar_plot(two_bars());
  EXPECT_EQ(cv::norm(a, render_bar_plot(two_bars()), cv::NORM_INF), 0.0);
  // Series colours in order of first appearance (the palette's first two); equal widths, so the
  // filled areas are in the values' ratio, 2, up to the legend's two colour samples (~200 px each
  // against ~46 000 px of the smaller bar) and the whisker crossing the first: within 2 %.
  const int first = count_exact(a, cv::Vec3b(180, 90, 30)), second = count_exact(a, cv::Vec3b(40, 130, 230));
  ASSERT_GT(second, 10000);
  EXPECT_NEAR(static_cast<double>(first) / second, 2.0, 0.04);
  // Whisker, sample circles, axes and text are black.
  EXPECT_GT(count_exact(a, cv::Vec3b(0, 0, 0)), 1500);
  const auto file = test::temp_path("bars.png");
  write_bar_plot_png(file, two_bars());
  EXPECT_EQ(cv::norm(cv::imread(file.string(), cv::IMREAD_COLOR), a, cv::NORM_INF), 0.0);
}

TEST(BarPlot, NoBarsStillRenders) { EXPECT_EQ(render_bar_plot(BarPlot{}).rows, 540); }

}  // namespace
}  // namespace sb::eval
