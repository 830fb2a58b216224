#include "spherebench/eval/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spherebench/core/common/error.h"

namespace sb::eval {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFontScale = 0.45;
constexpr double kLabelFontScale = 0.5;
constexpr double kTitleFontScale = 0.6;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kWhite(255, 255, 255);

// Margins around the plot area, in pixels.
constexpr int kLeft = 80, kRight = 20, kTop = 40, kBottom = 55;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  double span() const { return hi - lo; }
};

// Widens an empty or single-valued range and pads it by 4 % on each side; a range too wide for
// doubles (|values| near 1e308) falls back to [0, 1].
Range padded(Range r) {
  if (!r.valid() || !std::isfinite(r.span()) || !std::isfinite(1.1 * r.span())) return {0.0, 1.0};
  if (r.span() <= 0.0) {
    const double half = r.lo == 0.0 ? 1.0 : 0.5 * std::abs(r.lo);
    return {r.lo - half, r.hi + half};
  }
  const double pad = 0.04 * r.span();
  return {r.lo - pad, r.hi + pad};
}

// A 1-2-5 step giving about `target` intervals over the span.
double nice_step(double span, int target) {
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  char buf[48];
  if (std::abs(v) < 0.5 * step) v = 0.0;  // no "-0"
  if (std::abs(v) >= 1e6 || (decimals > 6)) std::snprintf(buf, sizeof(buf), "%.3g", v);
  else std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

cv::Size text_size(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline);
}

void put_text(cv::Mat& img, const std::string& s, cv::Point org, double scale, const cv::Scalar& colour) {
  cv::putText(img, s, org, kFont, scale, colour, 1, cv::LINE_AA);
}

// nice_step gives 4–16 intervals; tick loops also stop at kMaxTicks whatever the rounding.
constexpr int kMaxTicks = 40;

// Horizontal grid lines, ticks and labels of the y axis over [lo, hi] in `area`.
void draw_y_ticks(cv::Mat& img, const cv::Rect& area, double lo, double hi) {
  const double ys = nice_step(hi - lo, 6);
  int ticks = 0;
  for (double k = std::ceil(lo / ys - 1e-9); k <= std::floor(hi / ys + 1e-9) && ticks < kMaxTicks; k += 1.0, ++ticks) {
    const double v = k * ys;
    const int w = area.y + static_cast<int>(std::lround((hi - v) / (hi - lo) * area.height));
    cv::line(img, {area.x, w}, {area.x + area.width, w}, kGrid, 1);
    cv::line(img, {area.x - 5, w}, {area.x, w}, kBlack, 1);
    const std::string s = tick_label(v, ys);
    const cv::Size ts = text_size(s, kTickFontScale);
    put_text(img, s, {area.x - 8 - ts.width, w + ts.height / 2}, kTickFontScale, kBlack);
  }
}

void draw_title_and_labels(cv::Mat& img, const cv::Rect& area, const std::string& title, const std::string& x_label,
                           const std::string& y_label) {
  if (!title.empty()) {
    const cv::Size ts = text_size(title, kTitleFontScale);
    put_text(img, title, {area.x + (area.width - ts.width) / 2, kTop - 14}, kTitleFontScale, kBlack);
  }
  if (!x_label.empty()) {
    const cv::Size ts = text_size(x_label, kLabelFontScale);
    put_text(img, x_label, {area.x + (area.width - ts.width) / 2, img.rows - 10}, kLabelFontScale, kBlack);
  }
  if (!y_label.empty()) {
    // Drawn horizontally into a strip, then rotated to read bottom-up.
    const cv::Size ts = text_size(y_label, kLabelFontScale);
    cv::Mat strip(ts.height + 8, ts.width + 4, CV_8UC3, kWhite);
    put_text(strip, y_label, {2, ts.height + 2}, kLabelFontScale, kBlack);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + (area.height - rotated.rows) / 2);
    const int h = std::min(rotated.rows, img.rows - y0);
    if (h > 0 && rotated.cols <= img.cols) {
      rotated(cv::Rect(0, 0, rotated.cols, h)).copyTo(img(cv::Rect(4, y0, rotated.cols, h)));
    }
  }
}

struct LegendEntry {
  std::string label;
  cv::Scalar colour_bgr;
  int thickness_px = 2;
};

// The legend, top right inside the plot area.
void draw_legend(cv::Mat& img, const cv::Rect& area, const std::vector<LegendEntry>& listed) {
  int text_w = 0;
  for (const LegendEntry& e : listed) text_w = std::max(text_w, text_size(e.label, kTickFontScale).width);
  if (listed.empty()) return;
  constexpr int kRow = 18, kSample = 26;
  const int w = text_w + kSample + 18, h = kRow * static_cast<int>(listed.size()) + 8;
  const cv::Rect box(area.x + area.width - w - 8, area.y + 8, w, h);
  cv::rectangle(img, box, kWhite, cv::FILLED);
  cv::rectangle(img, box, cv::Scalar(120, 120, 120), 1);
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const int yk = box.y + 4 + kRow * static_cast<int>(k) + kRow / 2;
    cv::line(img, {box.x + 6, yk}, {box.x + 6 + kSample, yk}, listed[k].colour_bgr, listed[k].thickness_px, cv::LINE_AA);
    put_text(img, listed[k].label, {box.x + 12 + kSample, yk + 5}, kTickFontScale, kBlack);
  }
}

}  // namespace

cv::Mat render_line_plot(const LinePlot& plot) {
  cv::Mat img(plot.height_px, plot.width_px, CV_8UC3, kWhite);
  const cv::Rect area(kLeft, kTop, std::max(10, plot.width_px - kLeft - kRight),
                      std::max(10, plot.height_px - kTop - kBottom));
  Range xr, yr;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xr.add(s.x[i]);
        yr.add(s.y[i]);
      }
    }
  }
  xr = padded(xr);
  const bool fixed_y = plot.y_range && plot.y_range->max > plot.y_range->min &&
                       std::isfinite(plot.y_range->max - plot.y_range->min);
  yr = fixed_y ? Range{plot.y_range->min, plot.y_range->max} : padded(yr);
  if (plot.equal_axes) {
    // Grow the axis with fewer units per pixel about its centre.
    const double ux = xr.span() / area.width, uy = yr.span() / area.height;
    if (ux > uy) {
      const double c = 0.5 * (yr.lo + yr.hi), h = 0.5 * ux * area.height;
      yr = {c - h, c + h};
    } else {
      const double c = 0.5 * (xr.lo + xr.hi), h = 0.5 * uy * area.width;
      xr = {c - h, c + h};
    }
  }
  auto px = [&](double x) { return (x - xr.lo) / xr.span() * area.width; };
  auto py = [&](double y) { return (yr.hi - y) / yr.span() * area.height; };

  // Grid, ticks and tick labels.
  const double xs = nice_step(xr.span(), 8);
  int ticks = 0;
  for (double k = std::ceil(xr.lo / xs - 1e-9); k <= std::floor(xr.hi / xs + 1e-9) && ticks < kMaxTicks; k += 1.0, ++ticks) {
    const double v = k * xs;
    const int u = area.x + static_cast<int>(std::lround(px(v)));
    cv::line(img, {u, area.y}, {u, area.y + area.height}, kGrid, 1);
    cv::line(img, {u, area.y + area.height}, {u, area.y + area.height + 5}, kBlack, 1);
    const std::string s = tick_label(v, xs);
    put_text(img, s, {u - text_size(s, kTickFontScale).width / 2, area.y + area.height + 20}, kTickFontScale, kBlack);
  }
  draw_y_ticks(img, area, yr.lo, yr.hi);

  // Series, drawn in the plot area's sub-image so that lines clip at its border. Coordinates are
  // fixed point with 4 fractional bits (cv::line's `shift`) for smooth anti-aliased curves.
  cv::Mat inner = img(area);
  constexpr int kShift = 4;
  constexpr double kScale = 1 << kShift;
  auto to_point = [&](double x, double y) {
    // Clamp far-outside points so the fixed-point coordinates cannot overflow.
    const double u = std::clamp(px(x), -1e5, 1e5), v = std::clamp(py(y), -1e5, 1e5);
    return cv::Point(static_cast<int>(std::lround(u * kScale)), static_cast<int>(std::lround(v * kScale)));
  };
  for (const PlotSeries& s : plot.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    bool have_prev = false;
    cv::Point prev;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const cv::Point p = to_point(s.x[i], s.y[i]);
      if (have_prev) cv::line(inner, prev, p, s.colour_bgr, s.thickness_px, cv::LINE_AA, kShift);
      else if (n == 1 || i + 1 == n || !std::isfinite(s.y[i + 1])) {
        cv::circle(inner, p, s.thickness_px * static_cast<int>(kScale), s.colour_bgr, cv::FILLED, cv::LINE_AA, kShift);
      }
      prev = p;
      have_prev = true;
    }
  }
  cv::rectangle(img, area, kBlack, 1);

  draw_title_and_labels(img, area, plot.title, plot.x_label, plot.y_label);

  std::vector<LegendEntry> legend;
  for (const PlotSeries& series : plot.series) {
    if (!series.label.empty()) legend.push_back({series.label, series.colour_bgr, series.thickness_px});
  }
  draw_legend(img, area, legend);
  return img;
}

cv::Mat render_bar_plot(const BarPlot& plot) {
  static const cv::Scalar kPalette[] = {{180, 90, 30}, {40, 130, 230}, {60, 160, 60}, {50, 50, 200},
                                        {170, 100, 150}, {80, 120, 140}, {190, 120, 220}, {128, 128, 128}};
  cv::Mat img(plot.height_px, plot.width_px, CV_8UC3, kWhite);
  const cv::Rect area(kLeft, kTop, std::max(10, plot.width_px - kLeft - kRight),
                      std::max(10, plot.height_px - kTop - kBottom));
  // Series colours in order of first appearance; groups are runs of bars with the same group.
  std::vector<std::string> series;
  Range yr;
  yr.add(0.0);
  for (const Bar& b : plot.bars) {
    if (std::find(series.begin(), series.end(), b.series) == series.end()) series.push_back(b.series);
    yr.add(b.value);
    yr.add(b.high);
    for (const double v : b.samples) yr.add(v);
  }
  const Range padded_y = padded(yr);
  // Headroom above the tallest bar for the legend (top right): a row per series.
  const double legend_rows = static_cast<double>(series.size());
  const double lo = std::min(0.0, padded_y.lo),
               hi = padded_y.hi + (padded_y.hi - lo) * std::min(1.0, 0.06 * legend_rows + 0.04);
  draw_y_ticks(img, area, lo, hi);
  const auto py = [&](double y) {
    return area.y + static_cast<int>(std::lround((hi - std::clamp(y, lo, hi)) / (hi - lo) * area.height));
  };
  std::size_t groups = 0;
  for (std::size_t i = 0; i < plot.bars.size(); ++i) groups += (i == 0 || plot.bars[i].group != plot.bars[i - 1].group);
  // Slots: one per bar plus one gap between groups.
  const double slot = static_cast<double>(area.width) / static_cast<double>(plot.bars.size() + groups);
  double x = 0.5 * slot;
  std::size_t group_start = 0;
  const auto label_group = [&](std::size_t first, double x0, double x1) {
    const std::string& g = plot.bars[first].group;
    const cv::Size ts = text_size(g, kTickFontScale);
    put_text(img, g, {area.x + static_cast<int>(0.5 * (x0 + x1)) - ts.width / 2, area.y + area.height + 20},
             kTickFontScale, kBlack);
  };
  double group_x0 = x;
  for (std::size_t i = 0; i < plot.bars.size(); ++i) {
    const Bar& b = plot.bars[i];
    if (i > 0 && b.group != plot.bars[i - 1].group) {
      label_group(group_start, group_x0, x);
      x += slot;
      group_start = i;
      group_x0 = x;
    }
    const std::size_t colour = static_cast<std::size_t>(std::find(series.begin(), series.end(), b.series) - series.begin());
    const cv::Scalar c = kPalette[colour % (sizeof(kPalette) / sizeof(kPalette[0]))];
    const int u0 = area.x + static_cast<int>(x + 0.12 * slot), u1 = area.x + static_cast<int>(x + 0.88 * slot);
    if (std::isfinite(b.value)) cv::rectangle(img, cv::Point(u0, py(b.value)), cv::Point(u1, py(0.0)), c, cv::FILLED);
    const int um = (u0 + u1) / 2;
    if (std::isfinite(b.low) && std::isfinite(b.high)) {
      cv::line(img, {um, py(b.low)}, {um, py(b.high)}, kBlack, 1, cv::LINE_AA);
      cv::line(img, {um - 4, py(b.low)}, {um + 4, py(b.low)}, kBlack, 1, cv::LINE_AA);
      cv::line(img, {um - 4, py(b.high)}, {um + 4, py(b.high)}, kBlack, 1, cv::LINE_AA);
    }
    for (const double v : b.samples) {
      if (std::isfinite(v)) cv::circle(img, {um, py(v)}, 3, kBlack, 1, cv::LINE_AA);
    }
    x += slot;
  }
  if (!plot.bars.empty()) label_group(group_start, group_x0, x);
  cv::rectangle(img, area, kBlack, 1);
  draw_title_and_labels(img, area, plot.title, "", plot.y_label);
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (!series[k].empty()) legend.push_back({series[k], kPalette[k % (sizeof(kPalette) / sizeof(kPalette[0]))], 8});
  }
  draw_legend(img, area, legend);
  return img;
}

void write_bar_plot_png(const std::filesystem::path& file, const BarPlot& plot) {
  if (!cv::imwrite(file.string(), render_bar_plot(plot))) throw InputError(file.string() + ": cannot write PNG");
}

void write_bar_plots_png(const std::filesystem::path& file, const std::vector<BarPlot>& plots) {
  std::vector<cv::Mat> images;
  for (const BarPlot& p : plots) images.push_back(render_bar_plot(p));
  if (images.empty()) return;
  cv::Mat stacked;
  cv::vconcat(images, stacked);
  if (!cv::imwrite(file.string(), stacked)) throw InputError(file.string() + ": cannot write PNG");
}

void write_plot_png(const std::filesystem::path& file, const LinePlot& plot) {
  if (!cv::imwrite(file.string(), render_line_plot(plot))) throw InputError(file.string() + ": cannot write PNG");
}

void write_plots_png(const std::filesystem::path& file, const std::vector<LinePlot>& plots) {
  std::vector<cv::Mat> images;
  for (const LinePlot& p : plots) images.push_back(render_line_plot(p));
  cv::Mat stacked;
  if (images.empty()) return;
  cv::vconcat(images, stacked);
  if (!cv::imwrite(file.string(), stacked)) throw InputError(file.string() + ": cannot write PNG");
}

}  // namespace sb::eval
