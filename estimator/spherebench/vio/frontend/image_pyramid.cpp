#include "spherebench/vio/frontend/image_pyramid.h"

#include <stdexcept>

namespace sb::frontend {

void build_pyramid(const cv::Mat& gray8, int levels, std::vector<cv::Mat>* out) {
  if (gray8.type() != CV_8UC1) throw std::invalid_argument("build_pyramid: expected an 8-bit gray image");
  if (levels < 1) throw std::invalid_argument("build_pyramid: levels must be >= 1");
  out->resize(1);
  gray8.convertTo((*out)[0], CV_32F);
  for (int l = 1; l < levels; ++l) {
    const int rows = (*out)[l - 1].rows / 2, cols = (*out)[l - 1].cols / 2;
    if (rows < 8 || cols < 8) break;
    out->emplace_back(rows, cols, CV_32F);
    const cv::Mat& src = (*out)[l - 1];  // after the emplace, which may move the elements
    cv::Mat& dst = out->back();
    for (int v = 0; v < rows; ++v) {
      const float* a = src.ptr<float>(2 * v);
      const float* b = src.ptr<float>(2 * v + 1);
      float* d = dst.ptr<float>(v);
      for (int u = 0; u < cols; ++u) d[u] = 0.25f * (a[2 * u] + a[2 * u + 1] + b[2 * u] + b[2 * u + 1]);
    }
  }
}

}  // namespace sb::frontend
