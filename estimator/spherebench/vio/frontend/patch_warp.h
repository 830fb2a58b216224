// The affine warp of a reference patch into the current view (SVO's getWarpMatrixAffine and
// warpAffine). A_cur_ref is the Jacobian of the map "reference pixel → current pixel" at the
// reference pixel, for the feature's 3-D point held at its reference range: taken by finite
// differences of ±h px (h = 5·2^level in SVO) through the map, so it works for any camera model
// and for the USPM panorama alike. The search level is where the warp's area ratio det(A) falls to
// ≤ 3 (each level divides it by 4), so that the patch covers about the same scene area in both
// images.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/vio/frontend/patch.h"

namespace sb::frontend {

// `map(uv_ref, &uv_cur)` maps a reference pixel to the current image (false where it cannot, e.g.
// the shifted pixel does not lift). Central differences of ±h px. Empty when a map call fails.
template <typename Map>
std::optional<Mat2> affine_from_map(const Map& map, const Vec2& uv_ref, double h) {
  Vec2 pu, mu, pv, mv;
  if (!map(Vec2(uv_ref + Vec2(h, 0)), &pu) || !map(Vec2(uv_ref - Vec2(h, 0)), &mu) ||
      !map(Vec2(uv_ref + Vec2(0, h)), &pv) || !map(Vec2(uv_ref - Vec2(0, h)), &mv)) {
    return std::nullopt;
  }
  Mat2 A;
  A.col(0) = (pu - mu) / (2.0 * h);
  A.col(1) = (pv - mv) / (2.0 * h);
  return A;
}

// The pyramid level at which to align: the lowest l ≤ max_level with det(A)/4^l ≤ 3.
int search_level(const Mat2& A_cur_ref, int max_level);

// The reference patch as it should appear at `level` of the current pyramid: border patch pixel
// offset d (current level-`level` pixels) samples the reference image `ref_image` (the reference
// pyramid level `ref_level`) at uv_ref + A_ref_cur·d·2^level, expressed at ref_level. uv_ref is at
// level 0 of the reference. False (patch untouched) if A is singular or a sample leaves the image.
bool warp_patch(const cv::Mat& ref_image, int ref_level, const Vec2& uv_ref, const Mat2& A_cur_ref, int level,
                bool wrap_u, BorderPatch* out);

// Where reference patches are sampled: level l of `pyramid`, whose pixel (0, 0) is pixel
// origins[l] of the reference view's level l — a crop around the feature kept after its keyframe
// is gone — or the whole reference pyramid when `origins` is empty. Columns wrap with wrap_u.
struct ReferenceView {
  const std::vector<cv::Mat>& pyramid;
  std::span<const Vec2> origins = {};
  bool wrap_u = false;
};

// warp_patch from the reference view's level min(level, top), uv_ref at the view's level 0.
bool warp_reference(const ReferenceView& ref, const Vec2& uv_ref, const Mat2& A_cur_ref, int level, BorderPatch* out);

// Crops of every level of `pyramid` around uv (level 0), radius_px at each level (columns modulo
// the width with wrap_u, rows clamped), with their origins: a ReferenceView of the feature alone.
void crop_reference(const std::vector<cv::Mat>& pyramid, const Vec2& uv, int radius_px, bool wrap_u,
                    std::vector<cv::Mat>* crops, std::vector<Vec2>* origins);

}  // namespace sb::frontend
