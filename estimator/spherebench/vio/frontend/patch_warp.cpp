#include "spherebench/vio/frontend/patch_warp.h"

#include <algorithm>
#include <cmath>

#include "spherebench/vio/frontend/image_pyramid.h"

namespace sb::frontend {

int search_level(const Mat2& A_cur_ref, int max_level) {
  double det = std::abs(A_cur_ref.determinant());
  int level = 0;
  while (det > 3.0 && level < max_level) {
    ++level;
    det *= 0.25;
  }
  return level;
}

bool warp_patch(const cv::Mat& ref_image, int ref_level, const Vec2& uv_ref, const Mat2& A_cur_ref, int level,
                bool wrap_u, BorderPatch* out) {
  const double det = A_cur_ref.determinant();
  if (!std::isfinite(det) || std::abs(det) < 1e-12) return false;
  // Offsets at the current level scale to level 0 by 2^level, then to the reference level by
  // 2^-ref_level.
  const Mat2 A_ref_cur = A_cur_ref.inverse() * (static_cast<double>(1 << level) / (1 << ref_level));
  const Vec2 c = to_level(uv_ref, ref_level);
  // Reach of the warped corners, for the bounds check.
  const double reach = kBorderPatchHalf * (A_ref_cur.cwiseAbs() * Vec2::Ones()).maxCoeff();
  const bool rows_in = c.y() - reach >= 0.0 && c.y() + reach < ref_image.rows - 1;
  const bool cols_in = wrap_u || (c.x() - reach >= 0.0 && c.x() + reach < ref_image.cols - 1);
  if (!rows_in || !cols_in) return false;
  for (int i = 0; i < kBorderPatchSize; ++i) {
    for (int j = 0; j < kBorderPatchSize; ++j) {
      const Vec2 p = c + A_ref_cur * Vec2(j - kBorderPatchHalf, i - kBorderPatchHalf);
      (*out)[i * kBorderPatchSize + j] = sample_bilinear(ref_image, p.x(), p.y(), wrap_u);
    }
  }
  return true;
}

bool warp_reference(const ReferenceView& ref, const Vec2& uv_ref, const Mat2& A_cur_ref, int level, BorderPatch* out) {
  const int ref_level = std::min(level, static_cast<int>(ref.pyramid.size()) - 1);
  Vec2 uv = uv_ref;
  if (!ref.origins.empty()) uv = from_level(to_level(uv_ref, ref_level) - ref.origins[ref_level], ref_level);
  return warp_patch(ref.pyramid[ref_level], ref_level, uv, A_cur_ref, level, ref.wrap_u, out);
}

void crop_reference(const std::vector<cv::Mat>& pyramid, const Vec2& uv, int radius_px, bool wrap_u,
                    std::vector<cv::Mat>* crops, std::vector<Vec2>* origins) {
  crops->resize(pyramid.size());
  origins->resize(pyramid.size());
  const int side = 2 * radius_px + 2;
  for (std::size_t l = 0; l < pyramid.size(); ++l) {
    const cv::Mat& img = pyramid[l];
    const Vec2 c = to_level(uv, static_cast<int>(l));
    const int u0 = static_cast<int>(std::floor(c.x())) - radius_px, v0 = static_cast<int>(std::floor(c.y())) - radius_px;
    (*origins)[l] = Vec2(u0, v0);
    cv::Mat& crop = (*crops)[l];
    crop.create(side, side, CV_32F);
    for (int i = 0; i < side; ++i) {
      const float* row = img.ptr<float>(std::clamp(v0 + i, 0, img.rows - 1));
      float* dst = crop.ptr<float>(i);
      for (int j = 0; j < side; ++j) {
        int u = u0 + j;
        u = wrap_u ? ((u % img.cols) + img.cols) % img.cols : std::clamp(u, 0, img.cols - 1);
        dst[j] = row[u];
      }
    }
  }
}

}  // namespace sb::frontend
