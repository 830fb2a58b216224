#include "spherebench/vio/frontend/grid_top_up.h"

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace sb::frontend {

GridTopUp::GridTopUp(const cv::Mat& valid, const KltOptions& options) : valid_(valid), options_(options) {
  claim_cell_px_ = static_cast<float>(options_.min_distance_px / std::sqrt(2.0));
  claim_cols_ = static_cast<int>(std::ceil(static_cast<float>(valid_.cols) / claim_cell_px_)) + 1;
  claim_rows_ = static_cast<int>(std::ceil(static_cast<float>(valid_.rows) / claim_cell_px_)) + 1;
  claimed_.assign(static_cast<std::size_t>(claim_cols_) * claim_rows_, cv::Point2f(-1.0f, -1.0f));
  const int n = options_.grid_cells;
  cell_w_px_ = (valid_.cols + n - 1) / n;
  cell_h_px_ = (valid_.rows + n - 1) / n;
  cell_count_.assign(static_cast<std::size_t>(n) * n, 0);
  cell_has_valid_.assign(cell_count_.size(), 0);
  for (int v = 0; v < valid_.rows; ++v) {
    const std::uint8_t* row = valid_.ptr<std::uint8_t>(v);
    for (int u = 0; u < valid_.cols; ++u) {
      if (row[u]) cell_has_valid_[static_cast<std::size_t>(v / cell_h_px_) * n + u / cell_w_px_] = 1;
    }
  }
  buckets_.resize(cell_count_.size());
}

void GridTopUp::clear() {
  std::fill(claimed_.begin(), claimed_.end(), cv::Point2f(-1.0f, -1.0f));
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  claims_ = 0;
}

bool GridTopUp::valid_at(const cv::Point2f& uv) const {
  const int u = static_cast<int>(std::lround(uv.x)), v = static_cast<int>(std::lround(uv.y));
  return u >= 0 && v >= 0 && u < valid_.cols && v < valid_.rows && valid_.at<std::uint8_t>(v, u) != 0;
}

int GridTopUp::cell_of(const cv::Point2f& uv) const {
  const int n = options_.grid_cells;
  const int cu = std::clamp(static_cast<int>(uv.x) / cell_w_px_, 0, n - 1);
  const int cv = std::clamp(static_cast<int>(uv.y) / cell_h_px_, 0, n - 1);
  return cv * n + cu;
}

std::size_t GridTopUp::claim_index(const cv::Point2f& uv) const {
  const int cu = std::clamp(static_cast<int>(uv.x / claim_cell_px_), 0, claim_cols_ - 1);
  const int cv = std::clamp(static_cast<int>(uv.y / claim_cell_px_), 0, claim_rows_ - 1);
  return static_cast<std::size_t>(cv) * claim_cols_ + cu;
}

bool GridTopUp::claim(const cv::Point2f& uv) {
  const int cu = std::clamp(static_cast<int>(uv.x / claim_cell_px_), 0, claim_cols_ - 1);
  const int cv = std::clamp(static_cast<int>(uv.y / claim_cell_px_), 0, claim_rows_ - 1);
  const float d2 = static_cast<float>(options_.min_distance_px * options_.min_distance_px);
  // A claim within the distance lies at most ceil(sqrt 2) = 2 cells away.
  for (int j = std::max(0, cv - 2); j <= std::min(claim_rows_ - 1, cv + 2); ++j) {
    for (int i = std::max(0, cu - 2); i <= std::min(claim_cols_ - 1, cu + 2); ++i) {
      const cv::Point2f& q = claimed_[static_cast<std::size_t>(j) * claim_cols_ + i];
      if (q.x < 0.0f) continue;
      const cv::Point2f d = q - uv;
      if (d.x * d.x + d.y * d.y < d2) return false;
    }
  }
  claimed_[claim_index(uv)] = uv;
  ++cell_count_[cell_of(uv)];
  ++claims_;
  return true;
}

void GridTopUp::detect(const cv::Mat& image, std::vector<cv::Point2f>* out) {
  const int max = options_.max_features_per_camera;
  const int missing = max - claims_;
  if (missing <= 0 || missing < std::min(20, max / 2)) return;  // OpenVINS: not worth a detection yet
  const int cells = options_.grid_cells * options_.grid_cells;
  const int share = max / cells + 1;
  const int wanted_below = std::max(1, share / 2);
  bool any = false;
  for (int c = 0; c < cells; ++c) any = any || (cell_has_valid_[c] && cell_count_[c] < wanted_below);
  if (!any) return;

  cv::FAST(image, keypoints_, options_.fast_threshold, true);
  for (std::vector<int>& b : buckets_) b.clear();
  for (std::size_t k = 0; k < keypoints_.size(); ++k) {
    const cv::Point2f& p = keypoints_[k].pt;
    const int c = cell_of(p);
    if (cell_count_[c] < wanted_below && valid_at(p)) buckets_[c].push_back(static_cast<int>(k));
  }
  const std::size_t first_new = out->size();
  for (int c = 0; c < cells && claims_ < max; ++c) {
    std::vector<int>& b = buckets_[c];
    if (b.empty()) continue;
    std::sort(b.begin(), b.end(), [&](int x, int y) {
      const cv::KeyPoint &kx = keypoints_[x], &ky = keypoints_[y];
      if (kx.response != ky.response) return kx.response > ky.response;
      if (kx.pt.y != ky.pt.y) return kx.pt.y < ky.pt.y;
      return kx.pt.x < ky.pt.x;
    });
    for (const int k : b) {
      if (cell_count_[c] >= share || claims_ >= max) break;
      if (claim(keypoints_[k].pt)) out->push_back(keypoints_[k].pt);
    }
  }
  if (out->size() == first_new) return;
  // Refined where FAST found them, then claimed again at the refined pixel: dropped when that
  // left the valid area or came within the minimum distance of an earlier claim.
  fast_px_.assign(out->begin() + static_cast<std::ptrdiff_t>(first_new), out->end());
  cv::Mat corners(static_cast<int>(out->size() - first_new), 1, CV_32FC2, out->data() + first_new);
  cv::cornerSubPix(image, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 0.001));
  for (const cv::Point2f& p : fast_px_) unclaim(p);
  std::size_t kept = first_new;
  for (std::size_t i = first_new; i < out->size(); ++i) {
    const cv::Point2f p = (*out)[i];
    if (valid_at(p) && claim(p)) (*out)[kept++] = p;
  }
  out->resize(kept);
}

void GridTopUp::unclaim(const cv::Point2f& uv) {
  cv::Point2f& q = claimed_[claim_index(uv)];
  if (q != uv) return;
  q = cv::Point2f(-1.0f, -1.0f);
  --cell_count_[cell_of(uv)];
  --claims_;
}

}  // namespace sb::frontend
