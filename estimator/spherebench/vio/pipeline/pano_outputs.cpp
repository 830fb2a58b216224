#include "spherebench/vio/pipeline/pano_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb::vio {
namespace {

std::string fmt(double v) { return format_significant(v, 10); }

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image)) throw InputError(file.string() + ": cannot write PNG");
}

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot open for writing");
  return out;
}

// Near red, far blue, on a log scale between 0.3 m and 30 m.
cv::Scalar depth_colour(double depth_m) {
  const double t = std::clamp(std::log(depth_m / 0.3) / std::log(100.0), 0.0, 1.0);
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(static_cast<int>(std::lround(255.0 * (1.0 - t)))));
  cv::Mat bgr;
  cv::applyColorMap(one, bgr, cv::COLORMAP_JET);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

double coverage(const PanoFrameSummary& s) {
  return static_cast<double>(s.seen_pixels) / (static_cast<double>(s.width_px) * static_cast<double>(s.height_px));
}

}  // namespace

std::vector<PanoFeatureRow> pano_feature_rows(const PanoFeatureSet& features,
                                              const std::vector<TriangulatedFeature>& triangulated,
                                              const std::vector<FeatureMatch>& matches, const Transform& T_body_pano) {
  std::vector<int> tri_of(features.features.size(), -1);
  for (std::size_t i = 0; i < triangulated.size(); ++i) tri_of[triangulated[i].feature] = static_cast<int>(i);
  std::vector<PanoFeatureRow> rows;
  rows.reserve(features.features.size());
  for (std::size_t i = 0; i < features.features.size(); ++i) {
    const PanoFeature& f = features.features[i];
    PanoFeatureRow row;
    row.uv_pano = f.uv_pano;
    row.ref_cam = f.source_cam;
    row.bearing_pano = f.n_pano;
    for (int v = 0; v < f.num_views; ++v) {
      if (features.views[f.first_view + v].cam == f.source_cam) row.ref_uv_px = features.views[f.first_view + v].uv_px;
    }
    row.status = f.num_views < 2 ? "single_view" : "no_match";
    if (tri_of[i] >= 0) {
      const TriangulatedFeature& t = triangulated[tri_of[i]];
      row.matched = true;
      for (int m = 0; m < t.num_matches; ++m) row.matched_cams.push_back(matches[t.first_match + m].cam);
      row.status = std::string(to_string(t.result.status));
      if (t.result.ok()) {
        row.depth_m = t.result.depth_m;
        row.depth_sigma_m = t.result.depth_sigma_m;
        row.inv_depth_per_m = t.result.inverse_depth;
        row.inv_depth_sigma_per_m = t.result.inverse_depth_sigma;
        row.p_body = T_body_pano * t.result.point_ref;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void write_pano_images(const std::filesystem::path& dir, const cv::Mat& pano, const cv::Mat& mask,
                       const cv::Mat& source_camera) {
  write_png(dir / "panorama.png", pano);
  write_png(dir / "mask.png", mask);
  write_png(dir / "source_camera.png", source_camera);
}

void write_features_csv(const std::filesystem::path& file, const std::vector<PanoFeatureRow>& rows) {
  std::ofstream csv = open_out(file);
  csv << "# id,pano_u,pano_v,ref_cam,ref_u,ref_v,bearing_pano_x,bearing_pano_y,bearing_pano_z,"
         "matched_cams,depth_m,depth_sigma_m,inv_depth_per_m,inv_depth_sigma_per_m,"
         "p_body_x,p_body_y,p_body_z,status\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PanoFeatureRow& r = rows[i];
    std::string cams;
    for (std::size_t m = 0; m < r.matched_cams.size(); ++m) {
      if (m > 0) cams += ' ';
      cams += std::to_string(r.matched_cams[m]);
    }
    csv << i << "," << fmt(r.uv_pano.x()) << "," << fmt(r.uv_pano.y()) << "," << r.ref_cam << "," << fmt(r.ref_uv_px.x())
        << "," << fmt(r.ref_uv_px.y()) << "," << fmt(r.bearing_pano.x()) << "," << fmt(r.bearing_pano.y()) << ","
        << fmt(r.bearing_pano.z()) << "," << cams << "," << fmt(r.depth_m) << "," << fmt(r.depth_sigma_m) << ","
        << fmt(r.inv_depth_per_m) << "," << fmt(r.inv_depth_sigma_per_m) << "," << fmt(r.p_body.x()) << ","
        << fmt(r.p_body.y()) << "," << fmt(r.p_body.z()) << "," << r.status << "\n";
  }
}

void write_features_overlay(const std::filesystem::path& file, const cv::Mat& pano,
                            const std::vector<PanoFeatureRow>& rows) {
  cv::Mat overlay;
  cv::cvtColor(pano, overlay, cv::COLOR_GRAY2BGR);
  const auto matched = std::count_if(rows.begin(), rows.end(), [](const PanoFeatureRow& r) { return r.matched; });
  const int label_every = std::max(1, static_cast<int>(matched) / 120);
  int labelled = 0;
  for (const PanoFeatureRow& r : rows) {
    const cv::Point pt(static_cast<int>(r.uv_pano.x()), static_cast<int>(r.uv_pano.y()));
    if (!std::isfinite(r.depth_m)) {
      cv::drawMarker(overlay, pt, cv::Scalar(160, 160, 160), cv::MARKER_CROSS, 6, 1);
      continue;
    }
    const cv::Scalar colour = depth_colour(r.depth_m);
    cv::circle(overlay, pt, 4, colour, 2, cv::LINE_AA);
    if (labelled++ % label_every == 0) {
      char label[32];
      std::snprintf(label, sizeof(label), "%.2fm", r.depth_m);
      cv::putText(overlay, label, pt + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.35, colour, 1, cv::LINE_AA);
    }
  }
  write_png(file, overlay);
}

void write_pano_yaml(const std::filesystem::path& file, const PanoFrameSummary& s, const EstimatorConfig& config) {
  std::ofstream y = open_out(file);
  y << "# spherebench pano: resolved configuration and results\n"
    << "dataset: " << s.dataset << "\nrig: " << s.rig_source << "\nframe: " << s.frame << "\nt_ns: " << s.t_ns
    << "\ncameras: " << s.cameras << "\npanorama_coverage: " << fmt(coverage(s)) << "\nfeatures: " << s.features
    << "\nfeatures_multi_view: " << s.features_multi_view << "\nmatched: " << s.matched
    << "\ntriangulated: " << s.triangulated << "\ntiming_ms:\n  load: " << fmt(s.load_ms)
    << "\n  tables: " << fmt(s.tables_ms) << "\n  panorama: " << fmt(s.panorama_ms)
    << "\n  features_match_triangulate: " << fmt(s.features_ms) << "\nconfig:\n";
  std::istringstream cfg(format_estimator_config(config));
  for (std::string line; std::getline(cfg, line);) y << "  " << line << "\n";
}

std::string format_pano_summary(const PanoFrameSummary& s, const std::filesystem::path& output_dir) {
  std::ostringstream out;
  out << "pano: frame " << s.frame << " (t = " << s.t_ns << " ns), " << s.cameras << " cameras, panorama "
      << s.width_px << "x" << s.height_px << " (" << fmt(100.0 * coverage(s)) << " % seen); " << s.features
      << " features, " << s.matched << " matched, " << s.triangulated << " triangulated; panorama "
      << fmt(s.panorama_ms) << " ms, features+matching " << fmt(s.features_ms) << " ms -> " << output_dir.string()
      << "\n";
  return out.str();
}

}  // namespace sb::vio
