// Features on the panorama: FAST corners with grid bucketing, kept only where the panorama is valid
// (mask eroded by border_px so that every patch lies on valid pixels), each lifted to its panorama
// direction and mapped to every physical camera that sees it.
//
// Mapping uses the USPM sphere: the feature's sphere point r·n is projected into each camera. For
// the camera the panorama pixel came from this is exact (it is the pixel that was sampled); for
// the others it is the pixel the point would have if it lay at depth r, the starting point for the
// epipolar search. Output is flat, with no per-feature allocation: views of feature i are
// views[first_view, first_view + num_views). Order is deterministic: row-major by grid cell, then
// by decreasing FAST score, ties by (v, u).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/vio/panorama/uspm.h"
#include "spherebench/core/rig/rig.h"

namespace sb {

struct FeatureOptions {
  int fast_threshold = 20;  // [1, 255], FAST intensity threshold (gray levels)
  int cell_px = 24;         // ≥ 4, bucketing grid cell (panorama pixels)
  int max_per_cell = 1;     // ≥ 1, strongest corners kept per cell
  int border_px = 8;        // ≥ 0, distance to the mask edge a corner must keep

  friend bool operator==(const FeatureOptions&, const FeatureOptions&) = default;
};

struct CameraView {
  int cam = 0;
  Vec2 uv_px;         // pixel in that camera
  Vec3 bearing_cam;   // unit bearing of the sphere point in that camera
};

struct PanoFeature {
  Vec2 uv_pano;
  float score = 0.0f;
  Vec3 n_pano;        // unit direction in the panorama frame
  int source_cam = 0; // the camera the panorama pixel was sampled from
  int first_view = 0, num_views = 0;
};

struct PanoFeatureSet {
  std::vector<PanoFeature> features;
  std::vector<CameraView> views;
};

// Detects on an 8-bit panorama. `mask` and `source_camera` are the stitcher's. Reuses `out`'s storage.
void detect_pano_features(const cv::Mat& pano, const cv::Mat& mask, const cv::Mat& source_camera,
                          const Uspm& uspm, const Rig& rig, const FeatureOptions& options,
                          PanoFeatureSet* out);

}  // namespace sb
