// The patches of the direct front-end (SVO's conventions): an 8×8 patch is aligned, and a 10×10
// patch with a 1 px border around it carries the gradients of the inverse-compositional
// alignment. Patch pixel (i, j) of a patch centred at c sits at c + (j − 3.5, i − 3.5) (the
// border patch: c + (j − 4.5, i − 4.5)), so a patch centre lies between four pixels.
//
// Sampling is bilinear on float images. With `wrap_u` the columns are periodic (a 360° panorama):
// column u and u + W are the same; rows never wrap.
#pragma once

#include <array>
#include <cmath>

#include <opencv2/core.hpp>

#include "spherebench/core/common/types.h"

namespace sb::frontend {

inline constexpr int kPatchSize = 8;
inline constexpr int kPatchArea = kPatchSize * kPatchSize;
inline constexpr int kBorderPatchSize = kPatchSize + 2;
inline constexpr int kBorderPatchArea = kBorderPatchSize * kBorderPatchSize;
inline constexpr double kPatchHalf = 0.5 * (kPatchSize - 1);              // 3.5
inline constexpr double kBorderPatchHalf = 0.5 * (kBorderPatchSize - 1);  // 4.5

using BorderPatch = std::array<float, kBorderPatchArea>;  // row-major, 10×10
using Patch = std::array<float, kPatchArea>;               // row-major, 8×8

// True when every bilinear tap of a square patch of `size` px centred at uv is inside `image`
// (columns always inside with wrap_u).
inline bool patch_inside(const cv::Mat& image, const Vec2& uv, int size, bool wrap_u) {
  const double half = 0.5 * (size - 1);
  const bool rows_in = uv.y() - half >= 0.0 && uv.y() + half < image.rows - 1;
  const bool cols_in = wrap_u || (uv.x() - half >= 0.0 && uv.x() + half < image.cols - 1);
  return rows_in && cols_in;
}

// Bilinear sample of a CV_32FC1 image; the caller guarantees the 2×2 taps exist (patch_inside).
inline float sample_bilinear(const cv::Mat& image, double x, double y, bool wrap_u) {
  const double fx = std::floor(x), fy = std::floor(y);
  const float ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
  const int y0 = static_cast<int>(fy);
  int x0 = static_cast<int>(fx), x1 = x0 + 1;
  if (wrap_u) {
    const int w = image.cols;
    x0 = ((x0 % w) + w) % w;
    x1 = x0 + 1 == w ? 0 : x0 + 1;
  }
  const float* r0 = image.ptr<float>(y0);
  const float* r1 = image.ptr<float>(y0 + 1);
  return (1.0f - ay) * ((1.0f - ax) * r0[x0] + ax * r0[x1]) + ay * ((1.0f - ax) * r1[x0] + ax * r1[x1]);
}

}  // namespace sb::frontend
