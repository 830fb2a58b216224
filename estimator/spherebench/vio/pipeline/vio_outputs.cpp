#include "spherebench/vio/pipeline/vio_outputs.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <numbers>
#include <limits>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_table.h"
#include "spherebench/core/io/yaml_writer.h"

namespace sb::vio {
namespace {

// Degrees as (rad · 180) / π, the order the files have always used, so their bytes stay the same.
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

std::string shortest(double v) { return format_shortest(v); }

std::string fixed(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// The value at quantile q of v (nearest rank, rounding half up).
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                                  q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot write");
  return out;
}

eval::StampedPose stamped(TimeNs t_ns, const eskf::ImuState& state) {
  eval::StampedPose pose;
  pose.t_ns = t_ns;
  pose.T_world_body.linear() = state.R_world_body;
  pose.T_world_body.translation() = state.p_world;
  return pose;
}

}  // namespace

std::string_view to_string(InitMode mode) {
  switch (mode) {
    case InitMode::truth: return "truth";
    case InitMode::static_start: return "static";
    case InitMode::dynamic: return "dynamic";
    case InitMode::auto_select: return "auto";
  }
  return "auto";
}

InitMode parse_init_mode(std::string_view text) {
  if (text == "truth") return InitMode::truth;
  if (text == "static") return InitMode::static_start;
  if (text == "dynamic") return InitMode::dynamic;
  if (text == "auto") return InitMode::auto_select;
  throw InputError("expected truth, static, dynamic or auto, got '" + std::string(text) + "'");
}

std::vector<eval::StampedPose> estimated_poses(const VioRunResult& run) {
  std::vector<eval::StampedPose> poses;
  for (const VioFrameRecord& r : run.frames) poses.push_back(stamped(r.t_ns, r.state));
  return poses;
}

std::vector<eval::StampedPose> truth_poses(const VioRunResult& run) {
  std::vector<eval::StampedPose> poses;
  for (const VioFrameRecord& r : run.frames) poses.push_back(stamped(r.t_ns, r.truth));
  return poses;
}

std::vector<eval::PoseCovariance> pose_covariances(const VioRunResult& run) {
  std::vector<eval::PoseCovariance> rows;
  for (const VioFrameRecord& r : run.frames) {
    eval::PoseCovariance pc;
    pc.t_ns = r.t_ns;
    pc.P_dtheta_dp = r.P.topLeftCorner<6, 6>();
    pc.P_dtheta_dp = 0.5 * (pc.P_dtheta_dp + pc.P_dtheta_dp.transpose()).eval();
    rows.push_back(pc);
  }
  return rows;
}

VioRunFigures vio_run_figures(const VioRunResult& run, const eval::EvalResult* evaluation) {
  VioRunFigures f;
  f.frames = run.frames.size();
  if (!run.frames.empty()) {
    f.time_offset_s = run.frames.back().time_offset_s;
    f.time_offset_sigma_s = run.frames.back().time_offset_sigma_s;
  }
  std::vector<double> ms, source_ms, total_ms;
  for (const VioFrameRecord& r : run.frames) {
    ms.push_back(1e3 * r.seconds);
    source_ms.push_back(1e3 * r.source_seconds);
    total_ms.push_back(1e3 * (r.seconds + r.source_seconds));
    f.mean_observations += r.observations;
    f.mean_nees_orientation += r.nees_theta;
    f.mean_nees_position += r.nees_pos;
    f.mean_nees_full += r.nees_full;
  }
  const double n = static_cast<double>(run.frames.size());
  f.mean_nees_orientation /= n;
  f.mean_nees_position /= n;
  f.mean_nees_full /= n;
  f.mean_observations /= n;
  f.source_median_ms = percentile(source_ms, 0.5);
  f.source_p95_ms = percentile(source_ms, 0.95);
  f.total_median_ms = percentile(total_ms, 0.5);
  f.total_p95_ms = percentile(total_ms, 0.95);
  for (const double m : ms) f.time_mean_ms += m / n;
  f.time_median_ms = percentile(ms, 0.5);
  f.time_p95_ms = percentile(ms, 0.95);
  f.time_max_ms = percentile(ms, 1.0);
  const VioFrameRecord& last = run.frames.back();
  f.final_position_error_m = last.err_pos_m;
  f.final_orientation_error_deg = deg(last.err_theta_rad);
  f.ate_rmse_m = evaluation ? evaluation->ate.translation_m.rmse : std::numeric_limits<double>::quiet_NaN();
  return f;
}

void write_covariance_diag_csv(const std::filesystem::path& file, const VioRunResult& run) {
  std::ofstream out = open_out(file);
  out << "# t_ns, diagonal of the 15x15 IMU error-state covariance [dtheta_body(3) rad^2, dp(3) m^2, dv(3) "
         "m^2/s^2, dba(3) m^2/s^4, dbg(3) rad^2/s^2]\n";
  for (const VioFrameRecord& r : run.frames) {
    std::string line = std::to_string(r.t_ns);
    for (int i = 0; i < 15; ++i) {
      line += ',';
      append_shortest(line, r.P(i, i));
    }
    out << line << '\n';
  }
}

void write_nees_csv(const std::filesystem::path& file, const VioRunResult& run) {
  std::ofstream out = open_out(file);
  out << "# t_ns, nees_orientation (3 dof), nees_position (3 dof), nees_full (15 dof), position_error_m, "
         "orientation_error_deg\n";
  for (const VioFrameRecord& r : run.frames) {
    std::string line = std::to_string(r.t_ns);
    for (const double v : {r.nees_theta, r.nees_pos, r.nees_full, r.err_pos_m, deg(r.err_theta_rad)}) {
      line += ',';
      append_shortest(line, v);
    }
    out << line << '\n';
  }
}

void write_updates_csv(const std::filesystem::path& file, const VioRunResult& run) {
  std::ofstream out = open_out(file);
  out << "# t_ns, observations, landmarks_used, landmarks_rejected_chi2, observations_rejected, common_features, "
         "median_disparity_deg, still, zero_velocity, zero_velocity_chi2 (disparity NaN before zupt.span_s of "
         "history)\n";
  for (const VioFrameRecord& r : run.frames) {
    std::string line = std::to_string(r.t_ns);
    for (const long v : {static_cast<long>(r.observations), static_cast<long>(r.result.landmarks_used),
                         static_cast<long>(r.result.landmarks_rejected_chi2), static_cast<long>(r.result.rejected.size()),
                         static_cast<long>(r.stillness.common_features)}) {
      line += ',' + std::to_string(v);
    }
    line += ',';
    append_shortest(line, r.stillness.median_disparity_deg);
    line += r.stillness.still ? ",1," : ",0,";
    line += r.zero_velocity ? "1," : "0,";
    append_shortest(line, r.zero_velocity_chi2);
    out << line << '\n';
  }
}

namespace {

double longest_gap_s(const eskf::PropagationStats& p) {
  double longest = 0.0;
  for (const eskf::ImuGap& g : p.gaps) longest = std::max(longest, g.length_s());
  return longest;
}

}  // namespace

void write_vio_yaml(const std::filesystem::path& file, const VioRunInputs& inputs, const EstimatorConfig& config,
                    const eskf::EskfStats& st, const VioRunFigures& f, bool has_truth) {
  std::ofstream y = open_out(file);
  if (inputs.frontend) {
    const frontend::FrontendCounters& c = *inputs.frontend;
    y << "# spherebench vio (images)\n"
      << "dataset: " << inputs.sequence << "\nrig: " << inputs.rig_source << "\ncameras: [" << inputs.cameras
      << "]\ninit: " << to_string(inputs.init) << "\ninit_choice: " << yaml_quoted(inputs.init_choice)
      << "\nframes: " << f.frames << "\nimages_missing: " << inputs.images_missing
      << "\nmean_observations_per_frame: " << shortest(f.mean_observations) << "\n"
      << "frontend:\n  kind: " << inputs.frontend_kind << "\n  keyframes: " << c.keyframes
      << "\n  observations: " << c.observations << "\n  seeds_created: " << c.seeds_created
      << "\n  seeds_converged: " << c.seeds_converged << "\n  dropped_failures: " << c.dropped_failures
      << "\n  dropped_diverged: " << c.dropped_diverged << "\n  frames_without_images: " << c.frames_without_images
      << "\n  rejected:\n";
    for (int k = 0; k < frontend::kRejectionCount; ++k) {
      y << "    " << frontend::to_string(static_cast<frontend::Rejection>(k)) << ": " << c.rejected[k] << "\n";
    }
    y << "inputs:   # what the recording held and what was screened out (the inputs section)\n"
      << "  cameras:\n";
    for (const CameraInputCounts& cam : inputs.camera_inputs) {
      y << "    - {label: " << cam.label << ", rows_listed: " << cam.rows_listed << ", missing_files: "
        << cam.missing_files << ", absent_frames: " << cam.absent_frames << ", black_frames: " << cam.black_frames
        << ", saturated_frames: " << cam.saturated_frames << "}\n";
    }
    const std::vector<TrackingLossEvent> none;
    const std::vector<TrackingLossEvent>& events = inputs.tracking_loss ? *inputs.tracking_loss : none;
    y << "tracking_loss:   # the health section's test; the front-end is reset at each event\n"
      << "  count: " << events.size() << "\n  events:" << (events.empty() ? " []\n" : "\n");
    for (const TrackingLossEvent& e : events) {
      y << "    - {t_ns: " << e.t_ns << ", recovered_t_ns: " << e.recovered_t_ns << ", reason: " << yaml_quoted(e.reason)
        << "}\n";
    }
    const std::vector<ReinitializationEvent> no_tries;
    const std::vector<ReinitializationEvent>& tries = inputs.reinitializations ? *inputs.reinitializations : no_tries;
    long succeeded = 0;
    for (const ReinitializationEvent& e : tries) succeeded += e.succeeded ? 1 : 0;
    y << "reinitialization:   # after each loss (health.reinitialize); a failed try is repeated after its window\n"
      << "  tries: " << tries.size() << "\n  succeeded: " << succeeded << "\n  events:" << (tries.empty() ? " []\n" : "\n");
    for (const ReinitializationEvent& e : tries) {
      y << "    - {t_ns: " << e.t_ns << ", lost_t_ns: " << e.requested_t_ns
        << ", succeeded: " << (e.succeeded ? "true" : "false") << ", how: " << yaml_quoted(e.how) << "}\n";
    }
  } else {
    y << "# spherebench vio --truth-features\n"
      << "sequence: " << inputs.sequence << "\ncameras: [" << inputs.cameras << "]\n"
      << "pixel_sigma_px: " << shortest(inputs.pixel_sigma_px) << "\nseed: " << inputs.seed
      << "\ninit: " << to_string(inputs.init) << "\n"
      << "frames: " << f.frames << "\nobservations_in_tracks: " << inputs.observations_in_tracks
      << "\nobservations_dropped_outside_image: " << inputs.observations_dropped_outside_image << "\n";
  }
  y << "stats:\n  updates: " << st.updates << "\n  landmarks_used: " << st.landmarks_used
    << "\n  observations_used: " << st.observations_used << "\n  landmarks_rejected_chi2: "
    << st.landmarks_rejected_chi2 << "\n  observations_rejected: " << st.observations_rejected
    << "\n  pixels_not_lifted: " << st.pixels_not_lifted << "\n  imu_steps: " << st.propagation.steps
    << "\n  imu_repeated_stamps_skipped: " << inputs.imu_read.repeated_stamps_skipped + st.propagation.duplicates_skipped
    << "\n  imu_out_of_order_rows_skipped: " << inputs.imu_read.out_of_order_rows_skipped
    << "\n  imu_saturated_samples_removed: " << inputs.imu_saturated_samples
    << "   # at inputs.gyro_range_radps / accel_range_mps2 (0: not checked)"
    << "\n  imu_nonfinite_rows_skipped: " << inputs.imu_read.nonfinite_rows_skipped + st.propagation.non_finite_skipped
    << "\n  ground_truth_repeated_stamps_skipped: " << inputs.ground_truth_read.repeated_stamps_skipped
    << "\n  imu_gaps_substepped: " << st.propagation.gaps_substepped
    << "\n  zero_velocity_updates: " << st.zero_velocity_updates
    << "   # frames the images showed still (zupt section) and the update was applied"
    << "\n  zero_velocity_rejected: " << st.zero_velocity_rejected << "   # still, but refused by the chi-square gate\n"
    << "imu_gaps:   # sample intervals longer than eskf.max_imu_gap_s (covariance grown over them)\n"
    << "  count: " << st.propagation.gaps.size() << "\n  longest_s: " << shortest(longest_gap_s(st.propagation))
    << "\n  events:" << (st.propagation.gaps.empty() ? " []\n" : "\n");
  for (const eskf::ImuGap& g : st.propagation.gaps) {
    y << "    - {t_begin_ns: " << g.t_begin_ns << ", t_end_ns: " << g.t_end_ns << ", length_s: " << shortest(g.length_s())
      << "}\n";
  }
  y
    << "time_offset:   # eskf.estimate_time_offset: the images' offset beyond the camchain's timeshift\n"
    << "  estimated: " << (config.eskf.estimate_time_offset ? "true" : "false") << "\n  final_s: "
    << shortest(f.time_offset_s) << "\n  sigma_s: " << shortest(f.time_offset_sigma_s) << "\n"
    << "time_per_frame_ms:\n  median: " << shortest(f.time_median_ms) << "\n  mean: " << shortest(f.time_mean_ms)
    << "\n  p95: " << shortest(f.time_p95_ms) << "\n  max: " << shortest(f.time_max_ms)
    << "   # the filter (predict + update)\n"
    << "  frontend_median: " << shortest(f.source_median_ms) << "\n  frontend_p95: " << shortest(f.source_p95_ms)
    << "\n  total_median: " << shortest(f.total_median_ms) << "\n  total_p95: " << shortest(f.total_p95_ms)
    << "\n";
  if (!has_truth) {
    y << "ground_truth: false   # no errors, NEES or eval/\n";
  } else {
    if (!inputs.ground_truth.empty()) y << "ground_truth: \"" << inputs.ground_truth << "\"\n";
    y << "mean_nees:\n  orientation: " << shortest(f.mean_nees_orientation)
    << "   # 3 dof: 3 when consistent\n  position: " << shortest(f.mean_nees_position)
    << "   # 3 dof\n  full: " << shortest(f.mean_nees_full) << "   # 15 dof\n"
    << "final_error:\n  position_m: " << shortest(f.final_position_error_m)
    << "\n  orientation_deg: " << shortest(f.final_orientation_error_deg) << "\n"
      << "ate_rmse_m: " << shortest(f.ate_rmse_m) << "\n";
  }
  y << "config:\n";
  std::istringstream cfg(format_estimator_config(config));
  for (std::string line; std::getline(cfg, line);) y << "  " << line << "\n";
}

std::string format_input_summary(const VioRunInputs& in, const eskf::EskfStats& st) {
  std::vector<std::string> parts;
  auto count = [&](long n, const std::string& what) {
    if (n > 0) parts.push_back(std::to_string(n) + " " + what);
  };
  count(in.imu_read.repeated_stamps_skipped + st.propagation.duplicates_skipped, "IMU rows with a repeated stamp");
  count(in.imu_read.out_of_order_rows_skipped, "IMU rows out of order");
  count(in.imu_read.nonfinite_rows_skipped + st.propagation.non_finite_skipped, "IMU rows with non-finite readings");
  if (!st.propagation.gaps.empty()) {
    parts.push_back(std::to_string(st.propagation.gaps.size()) + " IMU gaps (longest " +
                    fixed(longest_gap_s(st.propagation) * 1e3, "%.0f") + " ms)");
  }
  count(in.imu_saturated_samples, "saturated IMU samples");
  for (std::string& p : format_camera_counts(in.camera_inputs)) parts.push_back(std::move(p));
  if (parts.empty()) return "";
  std::string s = "vio: inputs skipped or screened out:";
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? "; " : " ") + parts[i];
  return s + " (see the warnings and vio.yaml)\n";
}

std::string format_vio_summary(const eskf::EskfStats& st, const VioRunFigures& f, bool has_truth) {
  std::ostringstream s;
  s << "vio: " << f.frames << " frames, " << st.updates << " updates, " << st.landmarks_used
    << " landmark updates, " << st.observations_rejected << " outlier observations rejected; "
    << fixed(f.time_median_ms, "%.2f") << " ms/frame median in the filter, " << fixed(f.total_median_ms, "%.2f")
    << " in all\n";
  if (st.zero_velocity_updates + st.zero_velocity_rejected > 0) {
    s << "vio: " << st.zero_velocity_updates << " zero-velocity updates (the images still), "
      << st.zero_velocity_rejected << " refused by the chi-square gate\n";
  }
  if (f.time_offset_sigma_s > 0.0) {
    s << "vio: camera-IMU time offset estimated: " << fixed(f.time_offset_s * 1e3, "%.3f") << " ms (sigma "
      << fixed(f.time_offset_sigma_s * 1e3, "%.3f") << " ms) beyond the calibration's timeshift\n";
  }
  if (!has_truth) {
    s << "vio: no ground truth in the dataset: no errors or NEES\n";
    return s.str();
  }
  s << "vio: errors against truth: ATE RMSE " << fixed(f.ate_rmse_m, "%.4f") << " m, final position "
    << fixed(f.final_position_error_m, "%.4f") << " m, final orientation "
    << fixed(f.final_orientation_error_deg, "%.3f") << " deg\n"
    << "vio: mean NEES orientation " << fixed(f.mean_nees_orientation, "%.2f") << " (3 dof), position "
    << fixed(f.mean_nees_position, "%.2f") << " (3 dof), full ";
  if (std::isfinite(f.mean_nees_full)) {
    s << fixed(f.mean_nees_full, "%.2f") << " (15 dof)\n";
  } else {
    s << "n/a (the ground truth has no velocities or biases)\n";
  }
  return s.str();
}

}  // namespace sb::vio
