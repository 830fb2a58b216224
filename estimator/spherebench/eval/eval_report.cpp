#include "spherebench/eval/eval_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <tuple>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_file.h"
#include "spherebench/eval/plot.h"
#include "spherebench/core/io/text_table.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_writer.h"

namespace sb::eval {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string num(double v) { return yaml_number(v); }
std::string quoted(const std::string& s) { return yaml_quoted(s); }

std::string stats_yaml(const ErrorStats& s) {
  std::string out = "{count: ";
  out += std::to_string(s.count);
  out += ", rmse: ";
  out += num(s.rmse);
  out += ", mean: ";
  out += num(s.mean);
  out += ", median: ";
  out += num(s.median);
  out += ", max: ";
  out += num(s.max);
  out += "}";
  return out;
}

std::string nees_yaml(const NeesStats& s) {
  std::string out = "{dof: ";
  out += std::to_string(s.dof);
  out += ", count: ";
  out += std::to_string(s.count);
  out += ", mean: ";
  out += num(s.mean);
  out += ", per_pose_95: [";
  out += num(s.per_pose_95.lower);
  out += ", ";
  out += num(s.per_pose_95.upper);
  out += "], fraction_inside: ";
  out += num(s.fraction_inside);
  out += "}";
  return out;
}

// Yaw of R (rotation about world z of the body x axis), degrees.
double yaw_deg(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)) * kRadToDeg; }
double angle_deg(const Mat3& R) { return Eigen::AngleAxisd(R).angle() * kRadToDeg; }

std::string g4(double v) { return format_significant(v, 4); }

double seconds_since(TimeNs t_ns, TimeNs t0_ns) { return static_cast<double>(t_ns - t0_ns) * 1e-9; }

// The upper end of a NEES panel: the χ² bound stays visible, and a few outliers do not flatten the rest.
double nees_y_max(std::vector<double> v, double upper) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  double p98 = 0.0;
  if (!v.empty()) {
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(0.98 * static_cast<double>(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    p98 = v[k];
  }
  return std::max(1.3 * upper, 1.05 * p98);
}

}  // namespace

void write_eval_yaml(const std::filesystem::path& file, const EvalInputs& inputs, const EvalResult& r) {
  std::string y =
      "# spherebench eval: accuracy (ATE, RPE) and consistency (NEES) of an estimate against ground truth.\n"
      "# Errors: dtheta = Log(R_est^T R_true) (body frame), dp = p_true - p_est (world frame); the\n"
      "# alignment maps the estimate into the truth frame: p_gt = scale * R * p_est + t.\n";
  y += "inputs:\n  gt: ";
  y += quoted(inputs.gt_path) + "\n  gt_format: ";
  y += to_string(inputs.gt_format);
  y += "\n  est: ";
  y += quoted(inputs.est_path) + "\n  est_format: ";
  y += to_string(inputs.est_format);
  y += "\n  covariance: ";
  y += inputs.covariance_path.empty() ? std::string("null") : quoted(inputs.covariance_path);
  y += "\nposes:\n  gt: ";
  y += std::to_string(r.gt_poses);
  y += "\n  est: ";
  y += std::to_string(r.est_poses);
  y += "\n  matched: ";
  y += std::to_string(r.pairs.size());
  y += "\nrepeated_timestamps:  # rows skipped: the first row of each timestamp is kept\n  policy: ";
  y += inputs.repeats == RepeatedStamps::skip ? "skip" : "refuse";
  for (const auto& [name, read] : {std::pair<const char*, const ReadReport*>{"gt", &inputs.gt_read},
                                   std::pair<const char*, const ReadReport*>{"est", &inputs.est_read}}) {
    y += "\n  ";
    y += name;
    y += ": {skipped: ";
    y += std::to_string(read->repeated_stamps_skipped);
    y += ", first_line: ";
    y += read->repeated_stamps_skipped > 0 ? std::to_string(read->first_repeated_line) : std::string("null");
    y += "}";
  }
  y += "\nassociation:\n  max_dt_s: ";
  y += num(inputs.options.max_dt_s);
  y += "\nalignment:\n  mode: ";
  y += to_string(r.alignment.mode);
  y += "\n  R: [";
  for (int i = 0; i < 3; ++i) {
    y += i ? ", [" : "[";
    for (int j = 0; j < 3; ++j) {
      if (j) y += ", ";
      y += num(r.alignment.R(i, j));
    }
    y += "]";
  }
  y += "]\n  t_m: [";
  y += num(r.alignment.t.x());
  y += ", ";
  y += num(r.alignment.t.y());
  y += ", ";
  y += num(r.alignment.t.z());
  y += "]\n  scale: ";
  y += num(r.alignment.scale);
  y += "\n  yaw_deg: ";
  y += num(yaw_deg(r.alignment.R));
  y += "\n  rotation_angle_deg: ";
  y += num(angle_deg(r.alignment.R));
  y += "\ntrajectory_length_m: ";
  y += num(r.gt_length_m);
  y += "\nate:\n  translation_m: ";
  y += stats_yaml(r.ate.translation_m);
  y += "\n  rotation_deg: ";
  y += stats_yaml(r.ate.rotation_deg);
  y += "\nrpe:";
  if (r.rpe.empty()) y += " []";
  for (const RpeSegment& s : r.rpe) {
    y += "\n  - length_m: ";
  y += num(s.length_m);
    y += "\n    translation_m: ";
  y += stats_yaml(s.translation_m);
    y += "\n    rotation_deg: ";
  y += stats_yaml(s.rotation_deg);
  }
  y += "\nnees:";
  if (!r.has_nees) {
    y += " null\n";
  } else {
    y += "\n  covariance_rows: ";
  y += std::to_string(r.covariances);
    y += "\n  orientation: ";
  y += nees_yaml(r.nees.orientation);
    y += "\n  position: ";
  y += nees_yaml(r.nees.position);
    y += "\n  pose: ";
  y += nees_yaml(r.nees.pose);
    y += "\n";
  }
  write_text_file(file, y);
}

void write_errors_csv(const std::filesystem::path& file, const EvalResult& r) {
  std::string text = "# t_ns, translation_error_m, rotation_error_deg";
  if (r.has_nees) text += ", nees_orientation, nees_position, nees_pose";
  text += '\n';
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    text += std::to_string(r.est_matched[k].t_ns);
    std::vector<double> values = {r.ate.translation_error_m[k], r.ate.rotation_error_deg[k]};
    if (r.has_nees) {
      values.push_back(r.nees.per_pose[k].orientation);
      values.push_back(r.nees.per_pose[k].position);
      values.push_back(r.nees.per_pose[k].pose);
    }
    for (double v : values) {
      text += ',';
      if (std::isfinite(v)) append_shortest(text, v);
      else text += "nan";
    }
    text += '\n';
  }
  write_text_file(file, text);
}

void write_eval_plots(const std::filesystem::path& dir, const std::vector<StampedPose>& gt, const EvalResult& r) {
  const cv::Scalar truth_colour(60, 160, 60), est_colour(200, 90, 20), bound_colour(60, 60, 220),
      dof_colour(120, 120, 120);
  {
    LinePlot plot;
    plot.title = "Trajectory, top view (estimate aligned: ";
    plot.title += to_string(r.alignment.mode);
    plot.title += ")";
    plot.x_label = "x [m]";
    plot.y_label = "y [m]";
    plot.equal_axes = true;
    plot.width_px = 800;
    plot.height_px = 800;
    PlotSeries truth{"ground truth", {}, {}, truth_colour, 2};
    for (const StampedPose& p : gt) {
      truth.x.push_back(p.T_world_body.translation().x());
      truth.y.push_back(p.T_world_body.translation().y());
    }
    PlotSeries est{"estimate", {}, {}, est_colour, 2};
    for (const StampedPose& p : r.est_aligned) {
      est.x.push_back(p.T_world_body.translation().x());
      est.y.push_back(p.T_world_body.translation().y());
    }
    plot.series = {truth, est};
    write_plot_png(dir / "trajectory_xy.png", plot);
  }
  const TimeNs t0 = r.gt_matched.front().t_ns;
  std::vector<double> t_s;
  for (const StampedPose& p : r.gt_matched) t_s.push_back(seconds_since(p.t_ns, t0));
  {
    LinePlot plot;
    plot.title = "Translation error (ATE RMSE ";
    plot.title += g4(r.ate.translation_m.rmse);
    plot.title += " m)";
    plot.x_label = "time since the first matched pose [s]";
    plot.y_label = "translation error [m]";
    plot.series = {PlotSeries{"|p_true - p_est|", t_s, r.ate.translation_error_m, est_colour, 2}};
    write_plot_png(dir / "translation_error.png", plot);
  }
  if (r.has_nees) {
    std::vector<LinePlot> panels;
    const std::tuple<const char*, const NeesStats*, double NeesSample::*> kinds[] = {
        {"orientation", &r.nees.orientation, &NeesSample::orientation},
        {"position", &r.nees.position, &NeesSample::position},
        {"pose", &r.nees.pose, &NeesSample::pose}};
    for (const auto& [name, stats, field] : kinds) {
      std::vector<double> v;
      for (const NeesSample& n : r.nees.per_pose) v.push_back(n.*field);
      LinePlot plot;
      plot.title = std::string(name) + " NEES (" + std::to_string(stats->dof);
      plot.title += " DoF): mean ";
  plot.title += g4(stats->mean);
      plot.title += ", ";
  plot.title += g4(100.0 * stats->fraction_inside);
      plot.title += " % inside the 95 % bounds";
      plot.x_label = "time since the first matched pose [s]";
      plot.y_label = "NEES";
      plot.height_px = 400;
      plot.y_range = PlotRange{0.0, nees_y_max(v, stats->per_pose_95.upper)};
      const double t_end = t_s.back();
      plot.series = {
          PlotSeries{"NEES", t_s, v, est_colour, 1},
          PlotSeries{"chi2 95 % bounds", {0.0, t_end}, {stats->per_pose_95.upper, stats->per_pose_95.upper},
                     bound_colour, 1},
          PlotSeries{"", {0.0, t_end}, {stats->per_pose_95.lower, stats->per_pose_95.lower}, bound_colour, 1},
          PlotSeries{"DoF", {0.0, t_end}, {static_cast<double>(stats->dof), static_cast<double>(stats->dof)},
                     dof_colour, 1}};
      panels.push_back(std::move(plot));
    }
    write_plots_png(dir / "nees.png", panels);
  }
}

void write_eval_outputs(const std::filesystem::path& dir, const EvalInputs& inputs,
                        const std::vector<StampedPose>& gt, const EvalResult& result) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  write_eval_yaml(dir / "eval.yaml", inputs, result);
  write_errors_csv(dir / "errors.csv", result);
  write_tum_trajectory(dir / "aligned_trajectory.tum", result.est_aligned);
  write_eval_plots(dir, gt, result);
}

std::string format_eval_summary(const EvalInputs& inputs, const EvalResult& r) {
  std::string s = "eval: ";
  s += std::to_string(r.est_poses);
  s += " estimate poses, ";
  s += std::to_string(r.gt_poses);
  s += " ground-truth poses, ";
  s += std::to_string(r.pairs.size());
  s += " matched within ";
  s += g4(inputs.options.max_dt_s);
  s += " s; trajectory length ";
  s += g4(r.gt_length_m);
  s += " m\nalignment ";
  s += to_string(r.alignment.mode);
  s += ": yaw ";
  s += g4(yaw_deg(r.alignment.R));
  s += " deg, rotation ";
  s += g4(angle_deg(r.alignment.R));
  s += " deg, t (";
  s += g4(r.alignment.t.x());
  s += ", ";
  s += g4(r.alignment.t.y());
  s += ", ";
  s += g4(r.alignment.t.z());
  s += ") m, scale ";
  s += g4(r.alignment.scale);
  s += "\n";
  char line[256];
  const ErrorStats& at = r.ate.translation_m;
  const ErrorStats& ar = r.ate.rotation_deg;
  std::snprintf(line, sizeof(line), "ATE translation [m]   rmse %-10.4g mean %-10.4g median %-10.4g max %.4g\n",
                at.rmse, at.mean, at.median, at.max);
  s += line;
  std::snprintf(line, sizeof(line), "ATE rotation [deg]    rmse %-10.4g mean %-10.4g median %-10.4g max %.4g\n",
                ar.rmse, ar.mean, ar.median, ar.max);
  s += line;
  if (!r.rpe.empty()) {
    s += "RPE  length [m]  segments  trans rmse [m]  mean [m]  median [m]  rot rmse [deg]  mean [deg]  median [deg]\n";
    for (const RpeSegment& seg : r.rpe) {
      std::snprintf(line, sizeof(line), "     %10.4g  %8zu  %14.4g  %8.4g  %10.4g  %14.4g  %10.4g  %12.4g\n", seg.length_m,
                    seg.translation_m.count, seg.translation_m.rmse, seg.translation_m.mean, seg.translation_m.median,
                    seg.rotation_deg.rmse, seg.rotation_deg.mean, seg.rotation_deg.median);
      s += line;
    }
  }
  if (r.has_nees) {
    const std::pair<const char*, const NeesStats*> kinds[] = {
        {"orientation", &r.nees.orientation}, {"position", &r.nees.position}, {"pose", &r.nees.pose}};
    for (const auto& [name, st] : kinds) {
      std::snprintf(line, sizeof(line),
                    "NEES %-11s mean %.4g (expected %d; per-pose 95 %% bounds [%.3g, %.3g]: %.1f %% of %zu poses inside)\n",
                    name, st->mean, st->dof, st->per_pose_95.lower, st->per_pose_95.upper, 100.0 * st->fraction_inside,
                    st->count);
      s += line;
    }
  }
  return s;
}

}  // namespace sb::eval
