#include "spherebench/render/procedural_texture.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace sb::sim {
namespace {

std::uint64_t mix(std::uint64_t x) {  // SplitMix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unit(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return static_cast<double>(mix(seed ^ mix(a * 0x100000001B3ull + b)) >> 11) * 0x1.0p-53;
}

// Smooth value noise on a periodic lattice of `cells` cells (tileable texture).
double value_noise(std::uint64_t seed, double x, double y, int cells) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  auto v = [&](int i, int j) {
    return unit(seed, static_cast<std::uint64_t>((i % cells + cells) % cells),
                static_cast<std::uint64_t>((j % cells + cells) % cells));
  };
  const double a = v(x0, y0) + sx * (v(x0 + 1, y0) - v(x0, y0));
  const double b = v(x0, y0 + 1) + sx * (v(x0 + 1, y0 + 1) - v(x0, y0 + 1));
  return a + sy * (b - a);
}

}  // namespace

cv::Mat make_procedural_texture(int size_px, std::uint64_t seed, const cv::Vec3f& tint) {
  cv::Mat gray(size_px, size_px, CV_32FC1);
  for (int r = 0; r < size_px; ++r) {
    for (int c = 0; c < size_px; ++c) {
      double v = 0.0, amp = 0.5;
      for (int o = 0; o < 4; ++o) {
        const int cells = 4 << o;
        v += amp * value_noise(seed + o, c * cells / static_cast<double>(size_px),
                               r * cells / static_cast<double>(size_px), cells);
        amp *= 0.5;
      }
      gray.at<float>(r, c) = static_cast<float>(60.0 + 110.0 * v);
    }
  }
  // Sharp blobs and strokes: corners for FAST, unique patches for matching.
  const int n_blobs = size_px * size_px / 900;
  for (int i = 0; i < n_blobs; ++i) {
    const cv::Point p(static_cast<int>(unit(seed, 1000 + i, 1) * size_px), static_cast<int>(unit(seed, 1000 + i, 2) * size_px));
    const double level = unit(seed, 1000 + i, 3) < 0.5 ? 15.0 : 240.0;
    const int kind = static_cast<int>(unit(seed, 1000 + i, 4) * 3);
    const int s = 3 + static_cast<int>(unit(seed, 1000 + i, 5) * size_px / 40);
    if (kind == 0) {
      cv::rectangle(gray, cv::Rect(p.x, p.y, s, s), cv::Scalar(level), cv::FILLED);
    } else if (kind == 1) {
      const cv::Point q(p.x + static_cast<int>((unit(seed, 1000 + i, 6) - 0.5) * 4 * s),
                        p.y + static_cast<int>((unit(seed, 1000 + i, 7) - 0.5) * 4 * s));
      cv::line(gray, p, q, cv::Scalar(level), std::max(1, s / 4));
    } else {
      std::vector<cv::Point> tri = {p, p + cv::Point(s, s / 3), p + cv::Point(s / 4, s)};
      cv::fillConvexPoly(gray, tri, cv::Scalar(level));
    }
  }
  cv::Mat out(size_px, size_px, CV_8UC3);
  for (int r = 0; r < size_px; ++r) {
    for (int c = 0; c < size_px; ++c) {
      const float g = gray.at<float>(r, c);
      out.at<cv::Vec3b>(r, c) = cv::Vec3b(cv::saturate_cast<uchar>(g * tint[0]), cv::saturate_cast<uchar>(g * tint[1]),
                                          cv::saturate_cast<uchar>(g * tint[2]));
    }
  }
  return out;
}

}  // namespace sb::sim
