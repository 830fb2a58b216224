#include "spherebench/vio/pipeline/pano_run.h"

#include <algorithm>
#include <chrono>
#include <ostream>

#include <opencv2/core.hpp>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/vio/panorama/uspm.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::size_t select_frame(const EurocFrames& frames, const PanoRunOptions& options, std::size_t cameras) {
  const std::string dataset = options.dataset_dir.string();
  if (frames.size() == 0) {
    throw InputError(dataset + ": no frame is shared by all " + std::to_string(cameras) + " cameras");
  }
  if (options.t_ns) {
    const std::optional<std::size_t> f = frames.find(*options.t_ns);
    if (!f) throw InputError(dataset + ": no frame at t = " + std::to_string(*options.t_ns) + " ns");
    return *f;
  }
  if (options.frame_index >= frames.size()) {
    throw InputError(dataset + ": frame " + std::to_string(options.frame_index) + " is out of range, the dataset has " +
                     std::to_string(frames.size()) + " frames (0…" + std::to_string(frames.size() - 1) + ")");
  }
  return options.frame_index;
}

// The panorama of one frame, its features, their matches and triangulations.
struct PanoFrame {
  cv::Mat pano, mask, source_camera;
  PanoFeatureSet features;
  std::vector<TriangulatedFeature> triangulated;
  std::vector<FeatureMatch> matches;
  Transform T_body_pano = Transform::Identity();
  double tables_ms = 0.0, panorama_ms = 0.0, features_ms = 0.0;
};

PanoFrame process_frame(const Rig& rig, const EstimatorConfig& config, const std::vector<cv::Mat>& images) {
  PanoFrame f;
  const auto t_start = Clock::now();
  const Uspm uspm(rig, config.panorama.to_spec());
  PanoramaStitcher stitcher(rig, uspm, CV_8UC1);
  CrossCameraMatcher matcher(rig, uspm);
  const auto t_tables = Clock::now();
  stitcher.stitch(images, f.pano);
  const auto t_pano = Clock::now();
  detect_pano_features(f.pano, stitcher.mask(), stitcher.source_camera(), uspm, rig, config.features, &f.features);
  matcher.set_images(images);
  matcher.match(f.features, &f.triangulated, &f.matches);
  const auto t_done = Clock::now();
  f.mask = stitcher.mask();
  f.source_camera = stitcher.source_camera();
  f.T_body_pano = uspm.T_body_pano();
  f.tables_ms = ms_between(t_start, t_tables);
  f.panorama_ms = ms_between(t_tables, t_pano);
  f.features_ms = ms_between(t_pano, t_done);
  return f;
}

PanoFrameSummary summarize(const PanoRunOptions& options, const DatasetRig& loaded, std::size_t frame, TimeNs t_ns,
                           const PanoFrame& f) {
  PanoFrameSummary s;
  s.dataset = options.dataset_dir.string();
  s.rig_source = loaded.source.string();
  s.frame = frame;
  s.t_ns = t_ns;
  s.cameras = loaded.rig.cameras.size();
  s.width_px = f.pano.cols;
  s.height_px = f.pano.rows;
  s.seen_pixels = cv::countNonZero(f.mask);
  s.features = f.features.features.size();
  s.features_multi_view = static_cast<std::size_t>(std::count_if(
      f.features.features.begin(), f.features.features.end(), [](const PanoFeature& p) { return p.num_views >= 2; }));
  s.matched = f.triangulated.size();
  s.triangulated = static_cast<std::size_t>(std::count_if(f.triangulated.begin(), f.triangulated.end(),
                                                          [](const TriangulatedFeature& t) { return t.result.ok(); }));
  s.tables_ms = f.tables_ms;
  s.panorama_ms = f.panorama_ms;
  s.features_ms = f.features_ms;
  return s;
}

void write_outputs(const fs::path& out, const PanoFrame& f, const PanoFrameSummary& summary,
                   const EstimatorConfig& config) {
  fs::create_directories(out);
  write_pano_images(out, f.pano, f.mask, f.source_camera);
  const std::vector<PanoFeatureRow> rows = pano_feature_rows(f.features, f.triangulated, f.matches, f.T_body_pano);
  write_features_csv(out / "features.csv", rows);
  write_features_overlay(out / "features.png", f.pano, rows);
  write_pano_yaml(out / "pano.yaml", summary, config);
}

}  // namespace

PanoFrameSummary run_pano(const PanoRunOptions& options, const PanoWarning& warn, std::ostream& summary) {
  const auto t_start = Clock::now();
  const EstimatorConfig config = resolve_estimator_config(options.config_file, options.overrides);
  const DatasetRig loaded = load_dataset_rig(options.dataset_dir, options.rig);
  EurocFrames frames(options.dataset_dir, loaded.rig);
  std::size_t warned = 0;
  auto report_new_warnings = [&] {
    for (; warned < frames.warnings().size(); ++warned) {
      if (warn) warn(frames.warnings()[warned]);
    }
  };
  report_new_warnings();
  const std::size_t frame = select_frame(frames, options, loaded.rig.cameras.size());
  std::vector<cv::Mat> images;
  frames.load(frame, images);
  report_new_warnings();
  const auto t_loaded = Clock::now();

  const PanoFrame f = process_frame(loaded.rig, config, images);

  PanoFrameSummary s = summarize(options, loaded, frame, frames.t_ns(frame), f);
  s.load_ms = ms_between(t_start, t_loaded);
  write_outputs(options.output_dir, f, s, config);
  summary << format_pano_summary(s, options.output_dir);
  return s;
}

}  // namespace sb::vio
