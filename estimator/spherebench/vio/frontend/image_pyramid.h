// Image pyramids for the direct front-end: level 0 is the image as float gray levels, each next
// level halves it by the mean of 2×2 blocks (SVO's halfSample), so a pixel centre x at level l
// is x·2^l + (2^l − 1)/2 at level 0. On a panorama whose columns wrap (360° of azimuth) the mean
// keeps the wrap: an even width W halves to W/2 columns covering the same 360°.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/core/common/types.h"

namespace sb::frontend {

// `levels` ≥ 1; a level is made only while both sides stay ≥ 8 px. Reuses `out`'s storage.
void build_pyramid(const cv::Mat& gray8, int levels, std::vector<cv::Mat>* out);

// A pixel centre at level 0 expressed at `level`, and back.
inline Vec2 to_level(const Vec2& uv0, int level) {
  const double s = static_cast<double>(1 << level);
  return (uv0 + Vec2::Constant(0.5)) / s - Vec2::Constant(0.5);
}
inline Vec2 from_level(const Vec2& uv_level, int level) {
  const double s = static_cast<double>(1 << level);
  return (uv_level + Vec2::Constant(0.5)) * s - Vec2::Constant(0.5);
}

}  // namespace sb::frontend
