// Cross-camera correspondence and depth for panorama features (Sphere-VIO Parallel Units 2 and 3).
//
// A feature's reference view is its source camera k (the exact ray of the panorama pixel). For each
// other camera j that sees its sphere point, the correspondence is searched along the epipolar
// curve of that ray, over the inverse depths [1/max_depth, 1/min_depth] narrowed by HOFA's range
// (the inverse depths that keep the point inside j's horizontal field of view), by patch ZMSSD
// (zero-mean sum of squared differences, the candidate's contrast scaled to the reference's),
// refined to sub-pixel by a parabola through the best three
// samples, then verified (a unique minimum along the curve, and a forward–backward search that
// returns to the feature; MatcherOptions). Pairs whose optical axes are within parallel_axes_deg search the raw images along the
// projected curve (sampled every pixel). Other pairs are first remapped onto a common cylindrical
// rectification, built once per pair: rectified x along the baseline, rows = angle α about the
// baseline (every epipolar plane is one row), columns = angle β along it, so the search runs along
// a row and patches are compared in one common orientation (as D2SLAM does). Accepted matches are
// triangulated together with the reference view, each with the covariance of 0.5 px (option)
// through its own camera's unprojection Jacobian, in the panorama frame. Pairs are rectified in
// parallel, features matched in parallel; results do not depend on the thread count.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/panorama/uspm.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/triangulation/triangulate.h"

namespace sb {

struct MatcherOptions {
  int patch_radius_px = 4;            // (2r+1)² patches
  double min_depth_m = 0.3;           // search domain along the reference ray
  double max_depth_m = 50.0;
  double max_mean_sq_diff = 400.0;    // accept ZMSSD/pixel below this (gray²; 20 gray RMS)
  // The candidate patch's contrast is scaled to the reference's (cameras differ in exposure) by
  // at most this factor either way; 1: plain ZMSSD.
  double max_gain = 3.0;
  double parallel_axes_deg = 25.0;    // pairs closer than this search the raw images
  double pixel_sigma_px = 0.5;        // matching noise for the triangulation covariance
  // Verification of a match (wrong matches on real wide-baseline images pass the score gate):
  // the best score must be below max_score_ratio × the best one more than 2 samples away along
  // the curve (a unique minimum: repeated texture fails), and searching back from the match
  // along the other camera's epipolar curve must land within forward_backward_px of the feature.
  // 1 and 0 disable them.
  double max_score_ratio = 0.8;
  double forward_backward_px = 1.0;
  // HOFA's adaptive range (inverse_depth_range.h): search camera j only over the inverse depths
  // that keep the point inside j's horizontal field of view, and skip j when there are none.
  // false searches every other camera over the whole domain (the ablation).
  bool range_filter = true;
  TriangulationOptions triangulation;
};

// One rectified camera pair: the common cylinder and both cameras' images on it.
struct RectifiedPair {
  int cam_a = 0, cam_b = 0;       // cam_a < cam_b
  Mat3 R_pano_rect;               // x along C_b − C_a
  double px_per_rad = 0.0;
  double alpha_min = 0.0, beta_min = 0.0;  // angles of pixel (0, 0)
  int width = 0, height = 0;
  cv::Mat map_xy[2], map_frac[2];  // camera image → rectified image, a then b
  cv::Mat image[2];

  Vec2 pixel_of(const Vec3& d_rect) const;     // (col, row) of a direction in the rect frame
  Vec3 direction_of(const Vec2& px) const;     // unit direction in the rect frame
};

struct FeatureMatch {
  int cam = 0;
  Vec2 uv_px;               // matched pixel in that camera
  double mean_sq_diff = 0;  // best gain-compensated ZMSSD per pixel
  bool rectified = false;
};

struct TriangulatedFeature {
  int feature = 0;                // index into PanoFeatureSet::features
  int ref_cam = 0;
  Vec2 ref_uv_px;
  int first_match = 0, num_matches = 0;  // into the matches vector
  TriangulationResult result;     // in the panorama frame; depth along the reference ray
};

class CrossCameraMatcher {
 public:
  CrossCameraMatcher(const Rig& rig, const Uspm& uspm, const MatcherOptions& options = {});

  // Parallel Unit 2: keeps the images (8-bit, one per camera) and remaps every rectified pair.
  void set_images(const std::vector<cv::Mat>& images);
  // Parallel Unit 3: every feature with ≥ 2 views; features without an accepted match are left out.
  void match(const PanoFeatureSet& features, std::vector<TriangulatedFeature>* triangulated,
             std::vector<FeatureMatch>* matches) const;

  const std::vector<RectifiedPair>& rectified_pairs() const { return pairs_; }
  // Index into rectified_pairs() for cameras a, b (any order), or −1 for a raw-search pair.
  int rectified_pair_index(int a, int b) const;

 private:
  // `verify`: apply the ratio test and the forward–backward check (false for the backward search).
  bool search_raw(int k, int j, const Vec3& b_pano, const Vec2& uv_k, double rho_lo, double rho_hi, bool verify,
                  FeatureMatch* out) const;
  bool search_rectified(const RectifiedPair& pair, int k, int j, const Vec3& b_pano, double rho_lo,
                        double rho_hi, FeatureMatch* out) const;

  const Rig& rig_;
  const Uspm& uspm_;
  MatcherOptions options_;
  std::vector<RectifiedPair> pairs_;
  std::vector<int> pair_index_;  // n×n
  std::vector<cv::Mat> images_;
};

}  // namespace sb
