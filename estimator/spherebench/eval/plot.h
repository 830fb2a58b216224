// A tiny line- and bar-plot renderer on OpenCV drawing primitives, for the evaluation's PNG figures: axes
// with 1-2-5 ticks and labels, a title, axis labels, a legend, and polylines clipped to the plot
// area. Non-finite points break a line. The output depends only on the input (no fonts or clocks
// from the system), so the same data gives the same pixels.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sb::eval {

struct PlotSeries {
  std::string label;  // empty: not listed in the legend
  std::vector<double> x, y;
  cv::Scalar colour_bgr = cv::Scalar(180, 90, 30);
  int thickness_px = 2;
};

struct PlotRange {
  double min = 0.0, max = 1.0;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  int width_px = 960;
  int height_px = 540;
  bool equal_axes = false;             // the same units per pixel on both axes (top views)
  std::optional<PlotRange> y_range;    // default: the data's range
};

// Bars in groups (consecutive bars with the same group share a label under them), coloured by
// series (in order of first appearance, listed in the legend), each with an optional whisker
// [low, high] and its samples drawn as circles: e.g. a mean ATE over seeds with the seeds' spread.
struct Bar {
  std::string group, series;
  double value = 0.0;
  double low = std::numeric_limits<double>::quiet_NaN(), high = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> samples;
};

struct BarPlot {
  std::string title, y_label;
  std::vector<Bar> bars;  // the y axis starts at 0, with headroom above the bars for the legend
  int width_px = 960;
  int height_px = 540;
};

cv::Mat render_bar_plot(const BarPlot& plot);
void write_bar_plot_png(const std::filesystem::path& file, const BarPlot& plot);
// Several bar plots stacked vertically (widths must agree) into one PNG.
void write_bar_plots_png(const std::filesystem::path& file, const std::vector<BarPlot>& plots);

// A CV_8UC3 image of the plot.
cv::Mat render_line_plot(const LinePlot& plot);
// Writes render_line_plot(plot) as PNG; failure is an InputError naming the file.
void write_plot_png(const std::filesystem::path& file, const LinePlot& plot);
// Several plots stacked vertically (widths must agree) into one PNG.
void write_plots_png(const std::filesystem::path& file, const std::vector<LinePlot>& plots);

}  // namespace sb::eval
