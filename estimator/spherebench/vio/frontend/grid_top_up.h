// New KLT tracks for one camera image (OpenVINS TrackKLT's grid "top-off", Grider_GRID): the
// image is cut into grid_cells x grid_cells cells, each with a share of max_features_per_camera
// (max / cells^2 + 1). Existing tracks claim their pixels first, oldest first; a track within
// min_distance_px of an earlier claim is refused (crowded). Then, only when at least
// min(20, max / 2) tracks are missing, FAST corners (non-maximum suppressed, over the whole image)
// are bucketed by cell, and every cell holding fewer than half its share takes its strongest ones
// — by decreasing FAST response, ties by (v, u) — up to its share, each at least min_distance_px
// from every claim and inside the valid mask, until the camera holds max_features_per_camera.
// Cells are visited row-major, so the result is a total order of the image alone. The chosen
// corners are refined by cornerSubPix (5 x 5 half-window, 20 iterations, OpenVINS') and claimed
// again at the refined pixel, in the same order: kept where that is still valid and far enough
// from every earlier claim.
//
// The claims use a grid of cells of side min_distance / sqrt(2), which hold at most one claim
// each (two pixels in one such cell are closer than the minimum distance), so a claim checks the
// 5 x 5 cells around it. All storage is kept between frames.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/vio/frontend/frontend.h"

namespace sb::frontend {

class GridTopUp {
 public:
  // `valid`: CV_8UC1, non-zero where a track may lie (inside the lens, off the border).
  GridTopUp(const cv::Mat& valid, const KltOptions& options);

  // Starts a frame: nothing claimed.
  void clear();
  // Claims `uv` for an existing track; false (nothing claimed) when it lies within the minimum
  // distance of an earlier claim.
  bool claim(const cv::Point2f& uv);
  // Appends new corners of `image` (CV_8UC1, the valid mask's size) to `out`, at most
  // max_features_per_camera minus the claims so far, and claims them.
  void detect(const cv::Mat& image, std::vector<cv::Point2f>* out);

  int claims() const { return claims_; }

 private:
  bool valid_at(const cv::Point2f& uv) const;
  int cell_of(const cv::Point2f& uv) const;
  std::size_t claim_index(const cv::Point2f& uv) const;
  // Releases the claim of exactly `uv`, if it holds one.
  void unclaim(const cv::Point2f& uv);

  cv::Mat valid_;
  KltOptions options_;
  // Minimum-distance grid: one claimed pixel per cell (x < 0: free).
  float claim_cell_px_ = 1.0f;
  int claim_cols_ = 0, claim_rows_ = 0;
  std::vector<cv::Point2f> claimed_;
  // Top-up grid.
  int cell_w_px_ = 0, cell_h_px_ = 0;
  std::vector<int> cell_count_;
  std::vector<char> cell_has_valid_;
  std::vector<std::vector<int>> buckets_;  // keypoint indexes per cell
  std::vector<cv::KeyPoint> keypoints_;
  std::vector<cv::Point2f> fast_px_;  // the chosen corners before refinement
  int claims_ = 0;
};

}  // namespace sb::frontend
