// spherebench pano: the panorama and cross-camera triangulation of one frame of a dataset.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/vio/triangulation/cross_camera_matcher.h"

namespace sb::cli {
namespace {

constexpr const char* kUsage =
    "usage: spherebench pano DATASET -o OUTDIR [--frame N | --t-ns T] [--rig RIG]\n"
    "                        [--config FILE] [--set section.key=value]...\n"
    "\n"
    "Builds the USPM panorama of one frame of an EuRoC/ASL dataset, detects FAST features on it,\n"
    "matches each across the cameras that see it and triangulates it. Writes to OUTDIR:\n"
    "  panorama.png        the panorama (8-bit gray)\n"
    "  mask.png            255 where a camera sees the panorama pixel\n"
    "  source_camera.png   the camera each panorama pixel comes from (index, 255 = none)\n"
    "  features.png        the panorama with triangulated features coloured by depth and labelled\n"
    "                      (near red → far blue; grey crosses: not triangulated)\n"
    "  features.csv        one row per feature: panorama u, v; reference camera and pixel; unit\n"
    "                      bearing in the panorama frame; matched cameras; depth, σ; inverse depth,\n"
    "                      σ; point in the body frame; triangulation status\n"
    "  pano.yaml           the resolved configuration, the frame, counts and timings\n"
    "\n"
    "  DATASET        folder holding mav0/ (EuRoC/ASL layout)\n"
    "  -o OUTDIR      output folder (created)\n"
    "  --frame N      frame index among the timestamps all cameras share (default 0)\n"
    "  --t-ns T       the frame with this exact timestamp instead\n"
    "  --rig RIG      Kalibr camchain file or preset; default DATASET/camchain-imucam.yaml if it\n"
    "                 exists, else the EuRoC mav0/camK/sensor.yaml files\n"
    "  --config FILE  estimator configuration YAML (default: built-in defaults, as listed in\n"
    "                 scenarios/estimator_default.yaml)\n"
    "  --set K=V      override one configuration key, e.g. --set panorama.width_px=1024\n";

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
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

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image)) throw InputError(file.string() + ": cannot write PNG");
}

}  // namespace

int run_pano(const std::vector<std::string>& args, Streams io) {
  std::string dataset, out_dir, rig_arg, config_file;
  std::vector<std::string> overrides;
  long frame_index = 0;
  std::optional<TimeNs> t_ns;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= args.size()) throw InputError(std::string("option ") + name + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      io.out << kUsage;
      return 0;
    } else if (a == "-o" || a == "--output") {
      out_dir = value("-o");
    } else if (a == "--frame") {
      const std::string v = value("--frame");
      char* end = nullptr;
      frame_index = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || frame_index < 0) throw InputError("--frame: expected a non-negative integer, got '" + v + "'");
    } else if (a == "--t-ns") {
      const std::string v = value("--t-ns");
      char* end = nullptr;
      t_ns = std::strtoll(v.c_str(), &end, 10);
      if (*end != '\0') throw InputError("--t-ns: expected an integer timestamp in ns, got '" + v + "'");
    } else if (a == "--rig") {
      rig_arg = value("--rig");
    } else if (a == "--config") {
      config_file = value("--config");
    } else if (a == "--set") {
      overrides.push_back(value("--set"));
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("unknown option '" + a + "' (see spherebench pano --help)");
    } else if (dataset.empty()) {
      dataset = a;
    } else {
      throw InputError("unexpected argument '" + a + "' (one DATASET only)");
    }
  }
  if (dataset.empty() || out_dir.empty()) {
    io.err << kUsage;
    throw InputError("pano needs DATASET and -o OUTDIR");
  }
  const auto t_start = std::chrono::steady_clock::now();
  EstimatorConfig config = config_file.empty() ? EstimatorConfig{} : load_estimator_config(config_file);
  for (const std::string& o : overrides) apply_override(config, o);

  std::filesystem::path rig_file;
  Rig rig;
  if (!rig_arg.empty()) {
    rig_file = resolve_rig_argument(find_data_dirs().rigs, rig_arg);
    rig = load_kalibr_camchain(rig_file);
  } else if (std::filesystem::is_regular_file(std::filesystem::path(dataset) / "camchain-imucam.yaml")) {
    rig_file = std::filesystem::path(dataset) / "camchain-imucam.yaml";
    rig = load_kalibr_camchain(rig_file);
  } else {
    rig_file = std::filesystem::path(dataset) / "mav0";
    rig = load_euroc_rig(dataset);
  }
  EurocFrames frames(dataset, rig);
  for (const std::string& w : frames.warnings()) io.err << "spherebench pano: warning: " << w << "\n";
  if (frames.size() == 0) throw InputError(dataset + ": no frame is shared by all " + std::to_string(rig.cameras.size()) + " cameras");
  std::size_t frame = static_cast<std::size_t>(frame_index);
  if (t_ns) {
    const auto f = frames.find(*t_ns);
    if (!f) throw InputError("--t-ns: no frame at " + std::to_string(*t_ns) + " ns in " + dataset);
    frame = *f;
  } else if (frame >= frames.size()) {
    throw InputError("--frame: " + std::to_string(frame) + " is out of range, the dataset has " +
                     std::to_string(frames.size()) + " frames (0…" + std::to_string(frames.size() - 1) + ")");
  }
  std::vector<cv::Mat> images;
  frames.load(frame, images);

  const auto t_setup = std::chrono::steady_clock::now();
  const Uspm uspm(rig, config.panorama.to_spec());
  PanoramaStitcher stitcher(rig, uspm, CV_8UC1);
  CrossCameraMatcher matcher(rig, uspm);
  const auto t_tables = std::chrono::steady_clock::now();
  cv::Mat pano;
  stitcher.stitch(images, pano);
  const auto t_pano = std::chrono::steady_clock::now();
  PanoFeatureSet features;
  detect_pano_features(pano, stitcher.mask(), stitcher.source_camera(), uspm, rig, config.features, &features);
  matcher.set_images(images);
  std::vector<TriangulatedFeature> tri;
  std::vector<FeatureMatch> matches;
  matcher.match(features, &tri, &matches);
  const auto t_done = std::chrono::steady_clock::now();

  std::filesystem::create_directories(out_dir);
  const std::filesystem::path out(out_dir);
  write_png(out / "panorama.png", pano);
  write_png(out / "mask.png", stitcher.mask());
  write_png(out / "source_camera.png", stitcher.source_camera());

  // Overlay and CSV.
  cv::Mat overlay;
  cv::cvtColor(pano, overlay, cv::COLOR_GRAY2BGR);
  std::vector<int> tri_of(features.features.size(), -1);
  for (std::size_t i = 0; i < tri.size(); ++i) tri_of[tri[i].feature] = static_cast<int>(i);
  std::ofstream csv(out / "features.csv");
  if (!csv) throw InputError((out / "features.csv").string() + ": cannot open for writing");
  csv << "# id,pano_u,pano_v,ref_cam,ref_u,ref_v,bearing_pano_x,bearing_pano_y,bearing_pano_z,"
         "matched_cams,depth_m,depth_sigma_m,inv_depth_per_m,inv_depth_sigma_per_m,"
         "p_body_x,p_body_y,p_body_z,status\n";
  int n_ok = 0, labelled = 0;
  const int label_every = std::max(1, static_cast<int>(tri.size()) / 120);
  for (std::size_t i = 0; i < features.features.size(); ++i) {
    const PanoFeature& f = features.features[i];
    const cv::Point pt(static_cast<int>(f.uv_pano.x()), static_cast<int>(f.uv_pano.y()));
    Vec2 ref_uv(NAN, NAN);
    for (int v = 0; v < f.num_views; ++v) {
      if (features.views[f.first_view + v].cam == f.source_cam) ref_uv = features.views[f.first_view + v].uv_px;
    }
    std::string cams, status = f.num_views < 2 ? "single_view" : "no_match";
    double depth = NAN, depth_sigma = NAN, inv = NAN, inv_sigma = NAN;
    Vec3 p_body = Vec3::Constant(NAN);
    if (tri_of[i] >= 0) {
      const TriangulatedFeature& t = tri[tri_of[i]];
      for (int m = 0; m < t.num_matches; ++m) {
        if (m > 0) cams += ' ';
        cams += std::to_string(matches[t.first_match + m].cam);
      }
      status = std::string(to_string(t.result.status));
      if (t.result.ok()) {
        depth = t.result.depth_m;
        depth_sigma = t.result.depth_sigma_m;
        inv = t.result.inverse_depth;
        inv_sigma = t.result.inverse_depth_sigma;
        p_body = uspm.T_body_pano() * t.result.point_ref;
        ++n_ok;
      }
    }
    csv << i << "," << fmt(f.uv_pano.x()) << "," << fmt(f.uv_pano.y()) << "," << f.source_cam << ","
        << fmt(ref_uv.x()) << "," << fmt(ref_uv.y()) << "," << fmt(f.n_pano.x()) << "," << fmt(f.n_pano.y())
        << "," << fmt(f.n_pano.z()) << "," << cams << "," << fmt(depth) << "," << fmt(depth_sigma) << ","
        << fmt(inv) << "," << fmt(inv_sigma) << "," << fmt(p_body.x()) << "," << fmt(p_body.y()) << ","
        << fmt(p_body.z()) << "," << status << "\n";
    if (std::isfinite(depth)) {
      const cv::Scalar colour = depth_colour(depth);
      cv::circle(overlay, pt, 4, colour, 2, cv::LINE_AA);
      if (labelled++ % label_every == 0) {
        char label[32];
        std::snprintf(label, sizeof(label), "%.2fm", depth);
        cv::putText(overlay, label, pt + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.35, colour, 1, cv::LINE_AA);
      }
    } else {
      cv::drawMarker(overlay, pt, cv::Scalar(160, 160, 160), cv::MARKER_CROSS, 6, 1);
    }
  }
  write_png(out / "features.png", overlay);

  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::ofstream summary(out / "pano.yaml");
  summary << "# spherebench pano: resolved configuration and results\n"
          << "dataset: " << dataset << "\nrig: " << rig_file.string() << "\nframe: " << frame
          << "\nt_ns: " << frames.t_ns(frame) << "\ncameras: " << rig.cameras.size()
          << "\npanorama_coverage: " << fmt(cv::countNonZero(stitcher.mask()) / static_cast<double>(pano.total()))
          << "\nfeatures: " << features.features.size() << "\nfeatures_multi_view: "
          << std::count_if(features.features.begin(), features.features.end(), [](const PanoFeature& f) { return f.num_views >= 2; })
          << "\nmatched: " << tri.size() << "\ntriangulated: " << n_ok << "\ntiming_ms:\n  load: "
          << fmt(ms(t_start, t_setup)) << "\n  tables: " << fmt(ms(t_setup, t_tables)) << "\n  panorama: "
          << fmt(ms(t_tables, t_pano)) << "\n  features_match_triangulate: " << fmt(ms(t_pano, t_done))
          << "\nconfig:\n";
  std::istringstream cfg(format_estimator_config(config));
  for (std::string line; std::getline(cfg, line);) summary << "  " << line << "\n";

  io.out << "pano: frame " << frame << " (t = " << frames.t_ns(frame) << " ns), " << rig.cameras.size()
         << " cameras, panorama " << pano.cols << "x" << pano.rows << " ("
         << fmt(100.0 * cv::countNonZero(stitcher.mask()) / static_cast<double>(pano.total())) << " % seen); "
         << features.features.size() << " features, " << tri.size() << " matched, " << n_ok
         << " triangulated; panorama " << fmt(ms(t_tables, t_pano)) << " ms, features+matching "
         << fmt(ms(t_pano, t_done)) << " ms -> " << out_dir << "\n";
  return 0;
}

}  // namespace sb::cli
