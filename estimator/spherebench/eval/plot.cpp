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
  const double xs = nice_step(xr.span(), 8), ys = nice_step(yr.span(), 6);
  // nice_step gives 4–16 intervals; the loops below also stop at kMaxTicks whatever the rounding.
  constexpr int kMaxTicks = 40;
  int ticks = 0;
  for (double k = std::ceil(xr.lo / xs - 1e-9); k <= std::floor(xr.hi / xs + 1e-9) && ticks < kMaxTicks; k += 1.0, ++ticks) {
    const double v = k * xs;
    const int u = area.x + static_cast<int>(std::lround(px(v)));
    cv::line(img, {u, area.y}, {u, area.y + area.height}, kGrid, 1);
    cv::line(img, {u, area.y + area.height}, {u, area.y + area.height + 5}, kBlack, 1);
    const std::string s = tick_label(v, xs);
    put_text(img, s, {u - text_size(s, kTickFontScale).width / 2, area.y + area.height + 20}, kTickFontScale, kBlack);
  }
  ticks = 0;
  for (double k = std::ceil(yr.lo / ys - 1e-9); k <= std::floor(yr.hi / ys + 1e-9) && ticks < kMaxTicks; k += 1.0, ++ticks) {
    const double v = k * ys;
    const int w = area.y + static_cast<int>(std::lround(py(v)));
    cv::line(img, {area.x, w}, {area.x + area.width, w}, kGrid, 1);
    cv::line(img, {area.x - 5, w}, {area.x, w}, kBlack, 1);
    const std::string s = tick_label(v, ys);
    const cv::Size ts = text_size(s, kTickFontScale);
    put_text(img, s, {area.x - 8 - ts.width, w + ts.height / 2}, kTickFontScale, kBlack);
  }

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

  // Title and axis labels.
  if (!plot.title.empty()) {
    const cv::Size ts = text_size(plot.title, kTitleFontScale);
    put_text(img, plot.title, {area.x + (area.width - ts.width) / 2, kTop - 14}, kTitleFontScale, kBlack);
  }
  if (!plot.x_label.empty()) {
    const cv::Size ts = text_size(plot.x_label, kLabelFontScale);
    put_text(img, plot.x_label, {area.x + (area.width - ts.width) / 2, plot.height_px - 10}, kLabelFontScale, kBlack);
  }
  if (!plot.y_label.empty()) {
    // Drawn horizontally into a strip, then rotated to read bottom-up.
    const cv::Size ts = text_size(plot.y_label, kLabelFontScale);
    cv::Mat strip(ts.height + 8, ts.width + 4, CV_8UC3, kWhite);
    put_text(strip, plot.y_label, {2, ts.height + 2}, kLabelFontScale, kBlack);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + (area.height - rotated.rows) / 2);
    const int h = std::min(rotated.rows, img.rows - y0);
    if (h > 0 && rotated.cols <= img.cols) {
      rotated(cv::Rect(0, 0, rotated.cols, h)).copyTo(img(cv::Rect(4, y0, rotated.cols, h)));
    }
  }

  // Legend, top right inside the plot area.
  std::vector<const PlotSeries*> listed;
  int text_w = 0;
  for (const PlotSeries& s : plot.series) {
    if (s.label.empty()) continue;
    listed.push_back(&s);
    text_w = std::max(text_w, text_size(s.label, kTickFontScale).width);
  }
  if (!listed.empty()) {
    constexpr int kRow = 18, kSample = 26;
    const int w = text_w + kSample + 18, h = kRow * static_cast<int>(listed.size()) + 8;
    const cv::Rect box(area.x + area.width - w - 8, area.y + 8, w, h);
    cv::rectangle(img, box, kWhite, cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(120, 120, 120), 1);
    for (std::size_t k = 0; k < listed.size(); ++k) {
      const int yk = box.y + 4 + kRow * static_cast<int>(k) + kRow / 2;
      cv::line(img, {box.x + 6, yk}, {box.x + 6 + kSample, yk}, listed[k]->colour_bgr, listed[k]->thickness_px,
               cv::LINE_AA);
      put_text(img, listed[k]->label, {box.x + 12 + kSample, yk + 5}, kTickFontScale, kBlack);
    }
  }
  return img;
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
