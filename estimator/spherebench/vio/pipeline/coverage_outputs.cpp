#include "spherebench/vio/pipeline/coverage_outputs.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_writer.h"
#include "spherebench/core/rig/dataset_rig.h"

namespace sb::vio {
namespace {

std::ofstream open_for_writing(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string() + ": cannot write");
  return out;
}

std::string pct(double fraction) { return format_significant(100.0 * fraction, 4); }

}  // namespace

CoverageRun run_coverage(const Rig& full_rig, const std::string& rig_name, const std::vector<int>& cameras,
                         const CoverageOptions& options, const std::filesystem::path& output_dir,
                         std::ostream& summary) {
  const Rig rig = cameras.empty() ? full_rig : select_cameras(full_rig, cameras, "--cameras");
  CoverageRun run;
  run.rig_name = rig_name;
  for (const RigCamera& c : rig.cameras) run.cameras += (run.cameras.empty() ? "" : ",") + c.label;
  run.options = options;
  run.map = compute_coverage(rig, options);
  std::filesystem::create_directories(output_dir);
  write_coverage_yaml(output_dir / "coverage.yaml", run, rig);
  write_coverage_csv(output_dir / "coverage.csv", run);
  write_coverage_png(output_dir / "coverage.png", run);
  write_coverage_summary(summary, run, rig);
  summary << "coverage: wrote " << output_dir.string() << "/{coverage.yaml, coverage.csv, coverage.png}\n";
  return run;
}

void write_coverage_yaml(const std::filesystem::path& file, const CoverageRun& run, const Rig& rig) {
  const CoverageMap& m = run.map;
  const CoverageOptions& o = run.options;
  std::ostringstream y;
  y << "# spherebench camera coverage: where cross-camera triangulation of a point depth_m away succeeds\n"
    << "rig: " << yaml_quoted(run.rig_name) << "\ncameras: [";
  for (std::size_t k = 0; k < rig.cameras.size(); ++k) y << (k ? ", " : "") << rig.cameras[k].label;
  y << "]\ndepth_m: " << yaml_number(o.depth_m) << "\npixel_sigma_px: " << yaml_number(o.pixel_sigma_px)
    << "\nmin_parallax_deg: " << yaml_number(o.min_parallax_deg) << "\ncell_deg: " << yaml_number(o.cell_deg)
    << "\nhorizon_step_deg: " << yaml_number(o.horizon_step_deg) << "\nR_body_rig:   # columns: forward, left, up\n";
  for (int r = 0; r < 3; ++r) {
    y << "  - [" << yaml_number(m.R_body_rig(r, 0)) << ", " << yaml_number(m.R_body_rig(r, 1)) << ", "
      << yaml_number(m.R_body_rig(r, 2)) << "]\n";
  }
  y << "horizon_fraction: " << yaml_number(m.horizon_fraction)
    << "\nhorizon_triangulated_deg: " << yaml_number(m.horizon_fraction * 360.0)
    << "\nhorizon_median_depth_sigma_m: " << yaml_number(m.horizon_median_depth_sigma_m)
    << "\nsphere_fraction: " << yaml_number(m.sphere_fraction)
    << "\nsphere_seen_fraction: " << yaml_number(m.sphere_seen_fraction)
    << "\noverlap_horizon_deg:   # both cameras see (diagonal: each camera alone)\n";
  for (int i = 0; i < m.overlap_horizon_deg.rows(); ++i) {
    y << "  - [";
    for (int j = 0; j < m.overlap_horizon_deg.cols(); ++j) y << (j ? ", " : "") << yaml_number(m.overlap_horizon_deg(i, j));
    y << "]\n";
  }
  y << "overlap_sphere_fraction:\n";
  for (int i = 0; i < m.overlap_sphere.rows(); ++i) {
    y << "  - [";
    for (int j = 0; j < m.overlap_sphere.cols(); ++j) y << (j ? ", " : "") << yaml_number(m.overlap_sphere(i, j));
    y << "]\n";
  }
  open_for_writing(file) << y.str();
}

void write_coverage_csv(const std::filesystem::path& file, const CoverageRun& run) {
  const CoverageMap& m = run.map;
  const double cell = run.options.cell_deg;
  std::string s = "# azimuth_deg, elevation_deg, cameras_seeing, depth_sigma_m (cell centres, rig frame; nan: not triangulated)\n";
  s.reserve(s.size() + m.depth_sigma_m.size() * 32);
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r * m.width + c);
      append_shortest(s, -180.0 + (c + 0.5) * cell);
      s += ',';
      append_shortest(s, 90.0 - (r + 0.5) * cell);
      s += ',';
      append_integer(s, m.cameras_seeing[i]);
      s += ',';
      append_shortest(s, static_cast<double>(m.depth_sigma_m[i]));
      s += '\n';
    }
  }
  open_for_writing(file) << s;
}

void write_coverage_png(const std::filesystem::path& file, const CoverageRun& run) {
  const CoverageMap& m = run.map;
  const double d = run.options.depth_m;
  // σ on a log scale from 1 % (blue) to 100 % (red) of the depth.
  cv::Mat scale(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) scale.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat jet;
  cv::applyColorMap(scale, jet, cv::COLORMAP_JET);
  cv::Mat cells(m.height, m.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r * m.width + c);
      const float sigma = m.depth_sigma_m[i];
      if (std::isfinite(sigma)) {
        const double t = std::clamp((std::log10(sigma / d) + 2.0) / 2.0, 0.0, 1.0);
        cells.at<cv::Vec3b>(r, c) = jet.at<cv::Vec3b>(0, static_cast<int>(std::lround(255.0 * t)));
      } else if (m.cameras_seeing[i] > 0) {
        cells.at<cv::Vec3b>(r, c) = cv::Vec3b(110, 110, 110);
      }
    }
  }
  const int px = std::max(1, 1080 / std::max(1, m.width));
  const int top = 40, bottom = 40;
  cv::Mat canvas(m.height * px + top + bottom, m.width * px, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat map;
  cv::resize(cells, map, cv::Size(m.width * px, m.height * px), 0, 0, cv::INTER_NEAREST);
  map.copyTo(canvas(cv::Rect(0, top, map.cols, map.rows)));
  const int horizon_y = top + map.rows / 2;
  for (int x = 0; x < map.cols; x += 12) {
    cv::line(canvas, {x, horizon_y}, {std::min(map.cols - 1, x + 6), horizon_y}, cv::Scalar(255, 255, 255), 1);
  }
  const std::string title = run.rig_name + " (" + run.cameras + ") at " + format_shortest(d) + " m: horizon " +
                            pct(m.horizon_fraction) + " % triangulated, sphere " + pct(m.sphere_fraction) + " %";
  cv::putText(canvas, title, {8, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const std::string legend = "azimuth -180..180 (0: cam0), elevation 90..-90 deg; depth sigma (log) " +
                             format_shortest(0.01 * d) + " m blue .. " + format_shortest(d) +
                             " m red; grey: one camera; black: none";
  cv::putText(canvas, legend, {8, canvas.rows - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  if (!cv::imwrite(file.string(), canvas)) throw InputError(file.string() + ": cannot write PNG");
}

void write_coverage_summary(std::ostream& out, const CoverageRun& run, const Rig& rig) {
  const CoverageMap& m = run.map;
  out << "coverage: " << run.rig_name << " (" << run.cameras << ") at " << format_shortest(run.options.depth_m)
      << " m, pixel sigma " << format_shortest(run.options.pixel_sigma_px) << " px, parallax >= "
      << format_shortest(run.options.min_parallax_deg) << " deg\n"
      << "coverage: horizon " << pct(m.horizon_fraction) << " % triangulated ("
      << format_significant(m.horizon_fraction * 360.0, 4) << " deg; median depth sigma "
      << format_significant(m.horizon_median_depth_sigma_m, 3) << " m), sphere " << pct(m.sphere_fraction)
      << " % triangulated, " << pct(m.sphere_seen_fraction) << " % seen\n";
  for (int i = 0; i < m.overlap_horizon_deg.rows(); ++i) {
    for (int j = i + 1; j < m.overlap_horizon_deg.cols(); ++j) {
      if (m.overlap_horizon_deg(i, j) <= 0.0 && m.overlap_sphere(i, j) <= 0.0) continue;
      out << "coverage: " << rig.cameras[static_cast<std::size_t>(i)].label << " + "
          << rig.cameras[static_cast<std::size_t>(j)].label << " both see " << format_significant(m.overlap_horizon_deg(i, j), 4)
          << " deg of the horizon, " << pct(m.overlap_sphere(i, j)) << " % of the sphere\n";
    }
  }
}

}  // namespace sb::vio
