// spherebench vio: the estimator on a dataset. This mode is --truth-features: the filter
// on a simulated sequence's ground-truth landmark tracks with pixel noise (the back-end test path;
// the image front-end is later work).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "spherebench/core/common/error.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/eval/eval_report.h"
#include "spherebench/eval/evaluation.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/core/io/text_table.h"
#include "spherebench/eval/trajectory.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"

namespace sb::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: spherebench vio SEQUENCE_DIR --truth-features -o OUTDIR [--pixel-sigma PX] [--seed N]\n"
    "                       [--init truth|static] [--rig FILE] [--config FILE] [--set eskf.key=value]...\n"
    "                       [--quiet]\n"
    "\n"
    "Runs the Sphere-VIO filter (estimator/eskf) on a simulated sequence (spherebench sim output).\n"
    "--truth-features drives it with the simulator's ground-truth landmark tracks\n"
    "(mav0/camK/tracks.csv) plus Gaussian pixel noise, instead of an image front-end, and\n"
    "evaluates it against the sequence's ground truth. Writes to OUTDIR:\n"
    "  trajectory.tum         the estimate at every frame (TUM: t x y z qx qy qz qw)\n"
    "  pose_covariance.csv    the 6x6 [dtheta_body, dp_world] covariance per frame (spherebench eval)\n"
    "  covariance_diag.csv    the 15 diagonal entries of the IMU-state covariance per frame\n"
    "  nees.csv               per frame: orientation, position and full 15-dof NEES, errors\n"
    "  vio.yaml               the resolved configuration, run statistics (frames, updates, rejected\n"
    "                         outliers, time per frame), mean NEES and their 95% bounds, ATE\n"
    "  eval/                  spherebench eval of the trajectory: eval.yaml, errors.csv, PNG plots\n"
    "\n"
    "  SEQUENCE_DIR      a spherebench sim output folder (mav0/, camchain-imucam.yaml, imu.yaml)\n"
    "  --truth-features  required: use the truth tracks (the only mode so far)\n"
    "  -o OUTDIR         output folder (created)\n"
    "  --pixel-sigma PX  pixel noise added to the tracks, and the filter's eskf.pixel_sigma_px\n"
    "                    unless --set gives one (default 1)\n"
    "  --seed N          seed of the pixel noise (default 1)\n"
    "  --init MODE       truth (default: the ground truth at the first frame) or static (gravity\n"
    "                    and gyro bias from the first second at rest)\n"
    "  --rig FILE        Kalibr camchain (default SEQUENCE_DIR/camchain-imucam.yaml)\n"
    "  --config FILE     estimator configuration YAML (default: built-in defaults,\n"
    "                    scenarios/estimator_default.yaml)\n"
    "  --set K=V         override one configuration key, e.g. --set eskf.policy=window\n"
    "  --quiet           no progress line\n";

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

std::string shortest(double v) { return format_shortest(v); }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                                  q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

std::ofstream open_out(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot write");
  return out;
}

}  // namespace

int run_vio(const std::vector<std::string>& args, Streams io) {
  std::string sequence, out_dir, rig_file, config_file, init = "truth";
  std::vector<std::string> overrides;
  bool truth_features = false, quiet = false, sigma_given = false;
  double pixel_sigma = 1.0;
  std::uint64_t seed = 1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= args.size()) throw InputError(std::string(flag) + ": expected a value after it");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      io.out << kUsage;
      return 0;
    } else if (a == "--truth-features") {
      truth_features = true;
    } else if (a == "-o") {
      out_dir = value("-o");
    } else if (a == "--pixel-sigma") {
      const std::string v = value("--pixel-sigma");
      try {
        std::size_t used = 0;
        pixel_sigma = std::stod(v, &used);
        if (used != v.size() || !(pixel_sigma >= 0.0) || !std::isfinite(pixel_sigma)) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw InputError("--pixel-sigma: expected a number of pixels >= 0, got '" + v + "'");
      }
      sigma_given = true;
    } else if (a == "--seed") {
      const std::string v = value("--seed");
      try {
        std::size_t used = 0;
        seed = std::stoull(v, &used);
        if (used != v.size() || v.front() == '-') throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw InputError("--seed: expected a non-negative integer, got '" + v + "'");
      }
    } else if (a == "--init") {
      init = value("--init");
      if (init != "truth" && init != "static") throw InputError("--init: expected truth or static, got '" + init + "'");
    } else if (a == "--rig") {
      rig_file = value("--rig");
    } else if (a == "--config") {
      config_file = value("--config");
    } else if (a == "--set") {
      overrides.push_back(value("--set"));
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a.front() == '-') {
      throw InputError("unknown option '" + a + "' (see spherebench vio --help)");
    } else if (sequence.empty()) {
      sequence = a;
    } else {
      throw InputError("unexpected argument '" + a + "': one SEQUENCE_DIR only");
    }
  }
  if (sequence.empty()) throw InputError("missing SEQUENCE_DIR (see spherebench vio --help)");
  if (out_dir.empty()) throw InputError("missing -o OUTDIR");
  if (!truth_features) {
    throw InputError("only --truth-features is implemented: the image front-end (semi-direct tracking on the "
                     "panorama) is later work. Run: spherebench vio " + sequence + " --truth-features -o " + out_dir);
  }
  EstimatorConfig config = config_file.empty() ? EstimatorConfig{} : load_estimator_config(config_file);
  bool sigma_set_by_config = false;
  for (const std::string& o : overrides) {
    apply_override(config, o);
    sigma_set_by_config = sigma_set_by_config || o.rfind("eskf.pixel_sigma_px", 0) == 0;
  }
  if (sigma_given && !sigma_set_by_config) config.eskf.pixel_sigma_px = std::max(pixel_sigma, 1e-3);

  const vio::TruthFeatureSequence seq = vio::load_truth_feature_sequence(sequence, rig_file);
  for (const ReadReport* r : {&seq.imu_report, &seq.ground_truth_report}) {
    for (const std::string& w : read_warnings(*r)) io.err << "spherebench vio: warning: " << w << "\n";
  }
  long dropped = 0;
  const std::vector<vio::TruthFeatureFrame> frames = vio::add_pixel_noise(seq, pixel_sigma, seed, &dropped);
  vio::VioRunOptions run_options;
  run_options.init = init == "truth" ? vio::InitMode::truth : vio::InitMode::static_start;
  vio::VioProgress progress;
  if (!quiet) {
    progress = [&](std::size_t done, std::size_t total) {
      if (done % 20 == 0 || done == total) {
        io.err << "\rvio: frame " << done << "/" << total << std::flush;
        if (done == total) io.err << "\n";
      }
    };
  }
  const vio::VioRunResult run = vio::run_truth_features(seq, frames, config.eskf, run_options, progress);
  if (run.frames.empty()) throw InputError(sequence + ": no frame could be processed");

  fs::create_directories(out_dir);
  const fs::path out(out_dir);
  std::vector<eval::StampedPose> est, gt;
  std::vector<eval::PoseCovariance> covariances;
  {
    std::ofstream diag = open_out(out / "covariance_diag.csv");
    std::ofstream nees = open_out(out / "nees.csv");
    diag << "# t_ns, diagonal of the 15x15 IMU error-state covariance [dtheta_body(3) rad^2, dp(3) m^2, dv(3) "
            "m^2/s^2, dba(3) m^2/s^4, dbg(3) rad^2/s^2]\n";
    nees << "# t_ns, nees_orientation (3 dof), nees_position (3 dof), nees_full (15 dof), position_error_m, "
            "orientation_error_deg\n";
    for (const vio::VioFrameRecord& r : run.frames) {
      Transform T = Transform::Identity();
      T.linear() = r.state.R_world_body;
      T.translation() = r.state.p_world;
      est.push_back({r.t_ns, T});
      Transform G = Transform::Identity();
      G.linear() = r.truth.R_world_body;
      G.translation() = r.truth.p_world;
      gt.push_back({r.t_ns, G});
      eval::PoseCovariance pc;
      pc.t_ns = r.t_ns;
      pc.P_dtheta_dp = r.P.topLeftCorner<6, 6>();
      pc.P_dtheta_dp = 0.5 * (pc.P_dtheta_dp + pc.P_dtheta_dp.transpose()).eval();
      covariances.push_back(pc);
      std::string line = std::to_string(r.t_ns);
      for (int i = 0; i < 15; ++i) {
        line += ',';
        append_shortest(line, r.P(i, i));
      }
      diag << line << '\n';
      line = std::to_string(r.t_ns);
      for (const double v : {r.nees_theta, r.nees_pos, r.nees_full, r.err_pos_m, r.err_theta_rad * 180.0 / std::numbers::pi}) {
        line += ',';
        append_shortest(line, v);
      }
      nees << line << '\n';
    }
  }
  eval::write_tum_trajectory(out / "trajectory.tum", est);
  eval::write_pose_covariance_csv(out / "pose_covariance.csv", covariances);
  // The evaluation, in the filter's world (the truth was brought there): no alignment, so the
  // NEES is the filter's own.
  eval::EvalOptions eo;
  eo.align = eval::AlignMode::none;
  const eval::EvalResult ev = eval::evaluate(est, gt, &covariances, eo);
  eval::EvalInputs inputs;
  inputs.gt_path = (fs::path(sequence) / "mav0" / "state_groundtruth_estimate0" / "data.csv").string();
  inputs.est_path = (out / "trajectory.tum").string();
  inputs.covariance_path = (out / "pose_covariance.csv").string();
  inputs.options = eo;
  eval::write_eval_outputs(out / "eval", inputs, gt, ev);

  // Run statistics.
  std::vector<double> ms;
  double nt = 0.0, np = 0.0, nf = 0.0;
  for (const vio::VioFrameRecord& r : run.frames) {
    ms.push_back(1e3 * r.seconds);
    nt += r.nees_theta;
    np += r.nees_pos;
    nf += r.nees_full;
  }
  const double n = static_cast<double>(run.frames.size());
  nt /= n;
  np /= n;
  nf /= n;
  double mean_ms = 0.0;
  for (const double m : ms) mean_ms += m / n;
  const eskf::EskfStats& st = run.stats;
  const vio::VioFrameRecord& last = run.frames.back();
  {
    std::ofstream y = open_out(out / "vio.yaml");
    y << "# spherebench vio --truth-features\n"
      << "sequence: " << sequence << "\n"
      << "pixel_sigma_px: " << shortest(pixel_sigma) << "\nseed: " << seed << "\ninit: " << init << "\n"
      << "frames: " << run.frames.size() << "\nobservations_in_tracks: " << seq.observations
      << "\nobservations_dropped_outside_image: " << dropped << "\n"
      << "stats:\n  updates: " << st.updates << "\n  landmarks_used: " << st.landmarks_used
      << "\n  observations_used: " << st.observations_used << "\n  landmarks_rejected_chi2: "
      << st.landmarks_rejected_chi2 << "\n  observations_rejected: " << st.observations_rejected
      << "\n  pixels_not_lifted: " << st.pixels_not_lifted << "\n  imu_steps: " << st.propagation.steps
      << "\n  imu_duplicates_skipped: " << st.propagation.duplicates_skipped
      << "\n  imu_nonfinite_rows_skipped: " << seq.imu_report.nonfinite_rows_skipped
      << "\n  imu_gaps_substepped: " << st.propagation.gaps_substepped << "\n"
      << "time_per_frame_ms:\n  median: " << shortest(percentile(ms, 0.5)) << "\n  mean: " << shortest(mean_ms)
      << "\n  p95: " << shortest(percentile(ms, 0.95)) << "\n  max: " << shortest(percentile(ms, 1.0)) << "\n"
      << "mean_nees:\n  orientation: " << shortest(nt) << "   # 3 dof: 3 when consistent\n  position: "
      << shortest(np) << "   # 3 dof\n  full: " << shortest(nf) << "   # 15 dof\n"
      << "final_error:\n  position_m: " << shortest(last.err_pos_m)
      << "\n  orientation_deg: " << shortest(last.err_theta_rad * 180.0 / std::numbers::pi) << "\n"
      << "ate_rmse_m: " << shortest(ev.ate.translation_m.rmse) << "\n"
      << "config:\n";
    std::istringstream cfg(format_estimator_config(config));
    for (std::string line; std::getline(cfg, line);) y << "  " << line << "\n";
  }
  io.out << "vio: " << run.frames.size() << " frames, " << st.updates << " updates, " << st.landmarks_used
         << " landmark updates, " << st.observations_rejected << " outlier observations rejected; "
         << fmt(percentile(ms, 0.5), "%.2f") << " ms/frame median\n"
         << "vio: errors against truth: ATE RMSE " << fmt(ev.ate.translation_m.rmse, "%.4f") << " m, final position "
         << fmt(last.err_pos_m, "%.4f") << " m, final orientation "
         << fmt(last.err_theta_rad * 180.0 / std::numbers::pi, "%.3f") << " deg\n"
         << "vio: mean NEES orientation " << fmt(nt, "%.2f") << " (3 dof), position " << fmt(np, "%.2f")
         << " (3 dof), full " << fmt(nf, "%.2f") << " (15 dof)\n"
         << "vio: wrote " << out.string() << "/{trajectory.tum, pose_covariance.csv, covariance_diag.csv, nees.csv, "
            "vio.yaml, eval/}\n";
  return 0;
}

}  // namespace sb::cli
