// The files `spherebench pano` writes about one frame (pano_run.h), and its one-line summary:
//   panorama.png        the panorama (8-bit gray)
//   mask.png            255 where a camera sees the panorama pixel
//   source_camera.png   the camera each panorama pixel comes from (index, 255 = none)
//   features.png        the panorama with the triangulated features coloured by depth (near red →
//                       far blue, log scale 0.3–30 m), about 120 of them labelled in metres; grey
//                       crosses: not triangulated
//   features.csv        one row per feature (columns below)
//   pano.yaml           the dataset, rig, frame, counts, timings and the resolved configuration
//
// features.csv: '#' header, then per feature: id, pano_u, pano_v, ref_cam, ref_u, ref_v,
// bearing_pano_x/y/z (unit, panorama frame), matched_cams (space-separated indices), depth_m,
// depth_sigma_m, inv_depth_per_m, inv_depth_sigma_per_m, p_body_x/y/z (body frame), status
// (single_view, no_match, or the triangulation status: ok, …). Numbers are %.10g; nan where a
// feature has no value.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "spherebench/core/common/types.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/triangulation/cross_camera_matcher.h"

namespace sb::vio {

// One row of features.csv: a panorama feature, its cross-camera matches and its triangulation.
struct PanoFeatureRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Vec2 uv_pano = Vec2::Zero();
  int ref_cam = 0;
  Vec2 ref_uv_px = Vec2::Constant(kNaN);  // the feature's pixel in the reference camera
  Vec3 bearing_pano = Vec3::Zero();
  bool matched = false;                  // the matcher found it in another camera
  std::vector<int> matched_cams;
  double depth_m = kNaN, depth_sigma_m = kNaN, inv_depth_per_m = kNaN, inv_depth_sigma_per_m = kNaN;
  Vec3 p_body = Vec3::Constant(kNaN);
  std::string status;
};

// The rows in feature order; triangulated points are brought into the body frame by T_body_pano.
std::vector<PanoFeatureRow> pano_feature_rows(const PanoFeatureSet& features,
                                              const std::vector<TriangulatedFeature>& triangulated,
                                              const std::vector<FeatureMatch>& matches, const Transform& T_body_pano);

// The counts and timings of one frame, for pano.yaml and the summary line.
struct PanoFrameSummary {
  std::string dataset, rig_source;
  std::size_t frame = 0;
  TimeNs t_ns = 0;
  std::size_t cameras = 0;
  int width_px = 0, height_px = 0;
  long seen_pixels = 0;  // panorama pixels some camera sees
  std::size_t features = 0, features_multi_view = 0, matched = 0, triangulated = 0;
  double load_ms = 0.0, tables_ms = 0.0, panorama_ms = 0.0, features_ms = 0.0;  // features: + matching, triangulation
};

// panorama.png, mask.png and source_camera.png into `dir`.
void write_pano_images(const std::filesystem::path& dir, const cv::Mat& pano, const cv::Mat& mask,
                       const cv::Mat& source_camera);
void write_features_csv(const std::filesystem::path& file, const std::vector<PanoFeatureRow>& rows);
void write_features_overlay(const std::filesystem::path& file, const cv::Mat& pano,
                            const std::vector<PanoFeatureRow>& rows);
void write_pano_yaml(const std::filesystem::path& file, const PanoFrameSummary& summary,
                     const EstimatorConfig& config);
// "pano: frame …, N cameras, panorama WxH (P % seen); counts; timings -> <output_dir>\n".
std::string format_pano_summary(const PanoFrameSummary& summary, const std::filesystem::path& output_dir);

}  // namespace sb::vio
