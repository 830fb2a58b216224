// spherebench eval: accuracy (ATE, RPE) and consistency (NEES) of an estimated trajectory against
// ground truth, from files (the ov_eval analogue). The work is estimator/eval/; this file parses
// the command line and prints the summary.
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/eval/eval_report.h"
#include "spherebench/eval/evaluation.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"

namespace sb::cli {
namespace {

constexpr const char* kUsage =
    "usage: spherebench eval --gt PATH --est PATH -o OUTDIR [--align se3|sim3|posyaw|none]\n"
    "                        [--max-dt S] [--rpe-lengths L1,L2,...] [--covariance FILE] [--strict]\n"
    "\n"
    "Compares an estimated trajectory with ground truth: associates poses by time, aligns the\n"
    "estimate to the truth, and reports the absolute trajectory error (ATE), the relative pose\n"
    "error over travelled-distance segments (RPE) and, given per-pose covariances, the NEES.\n"
    "\n"
    "  --gt PATH         ground truth: a file or an EuRoC/ASL dataset folder (its\n"
    "                    mav0/state_groundtruth_estimate0/data.csv, else mav0/mocap0/data.csv)\n"
    "  --est PATH        the estimate, in any of the same formats\n"
    "                    Formats, detected by content: EuRoC ground truth (17 comma-separated\n"
    "                    columns), TUM-VI mocap (8 comma-separated: t_ns, p xyz, q wxyz), TUM text\n"
    "                    (8 space-separated: t[s] x y z qx qy qz qw)\n"
    "  -o OUTDIR         output folder (created)\n"
    "  --align MODE      se3 (rotation + translation), sim3 (+ scale), posyaw (yaw + translation,\n"
    "                    the 4 DoF a VIO cannot observe; the default) or none\n"
    "  --max-dt S        association gate: nearest truth pose within S seconds (default 0.02)\n"
    "  --rpe-lengths L   RPE segment lengths in metres, comma-separated (default 10, 20, 30, 40,\n"
    "                    50 % of the trajectory length, 2 significant digits)\n"
    "  --covariance FILE pose_covariance.csv written with the estimate: t_ns and the 21\n"
    "                    upper-triangle entries of the 6x6 covariance of [dtheta_body, dp_world];\n"
    "                    enables the NEES (orientation 3 DoF, position 3 DoF, pose 6 DoF)\n"
    "  --strict          refuse a trajectory with a repeated timestamp (an error naming the line).\n"
    "                    By default the first row of each timestamp is kept, the others are\n"
    "                    skipped, counted in eval.yaml and reported in one warning per file\n"
    "\n"
    "Errors: dtheta = Log(R_est^T R_true) (body frame), dp = p_true - p_est (world frame).\n"
    "Writes to OUTDIR:\n"
    "  eval.yaml               every figure, machine-readable\n"
    "  errors.csv              per matched pose: t_ns, translation error [m], rotation error [deg]\n"
    "                          (+ NEES orientation, position, pose with --covariance)\n"
    "  aligned_trajectory.tum  the estimate aligned into the truth frame (TUM text)\n"
    "  trajectory_xy.png       top view of the truth and the aligned estimate\n"
    "  translation_error.png   translation error over time\n"
    "  nees.png                with --covariance: NEES over time against its 95 % chi2 bounds\n";

double parse_number(std::string_view text, const char* option) {
  const std::optional<double> v = parse_double(text);
  if (!v || !std::isfinite(*v) || !(*v > 0.0)) {
    std::string msg = option;
    msg += ": expected a positive number, got '";
    msg += text;
    msg += "'";
    throw InputError(msg);
  }
  return *v;
}

std::vector<double> parse_lengths(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = std::string_view(text).substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back(parse_number(item, "--rpe-lengths (comma-separated lengths in metres)"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

int run_eval(const std::vector<std::string>& args, Streams io) {
  eval::EvalInputs inputs;
  std::string out_dir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= args.size()) throw InputError(std::string("option ") + name + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      io.out << kUsage;
      return 0;
    } else if (a == "--gt") {
      inputs.gt_path = value("--gt");
    } else if (a == "--est") {
      inputs.est_path = value("--est");
    } else if (a == "-o" || a == "--output") {
      out_dir = value("-o");
    } else if (a == "--align") {
      inputs.options.align = eval::parse_align_mode(value("--align"));
    } else if (a == "--max-dt") {
      inputs.options.max_dt_s = parse_number(value("--max-dt"), "--max-dt (seconds)");
    } else if (a == "--rpe-lengths") {
      inputs.options.rpe_lengths_m = parse_lengths(value("--rpe-lengths"));
    } else if (a == "--covariance") {
      inputs.covariance_path = value("--covariance");
    } else if (a == "--strict") {
      inputs.repeats = RepeatedStamps::refuse;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("unknown option '" + a + "' (see spherebench eval --help)");
    } else {
      throw InputError("unexpected argument '" + a + "' (inputs are given with --gt and --est)");
    }
  }
  if (inputs.gt_path.empty() || inputs.est_path.empty() || out_dir.empty()) {
    io.err << kUsage;
    throw InputError("eval needs --gt PATH, --est PATH and -o OUTDIR");
  }
  const eval::TrajectoryRead gt_read = eval::read_trajectory(inputs.gt_path, inputs.repeats);
  const eval::TrajectoryRead est_read = eval::read_trajectory(inputs.est_path, inputs.repeats);
  inputs.gt_format = gt_read.format;
  inputs.est_format = est_read.format;
  inputs.gt_read = gt_read.report;
  inputs.est_read = est_read.report;
  for (const ReadReport* r : {&gt_read.report, &est_read.report}) {
    for (const std::string& w : read_warnings(*r)) {
      io.err << "spherebench eval: warning: " << w << " (--strict refuses such files)\n";
    }
  }
  const std::vector<eval::StampedPose>& gt = gt_read.poses;
  const std::vector<eval::StampedPose>& est = est_read.poses;
  std::optional<std::vector<eval::PoseCovariance>> cov;
  if (!inputs.covariance_path.empty()) cov = eval::read_pose_covariance_csv(inputs.covariance_path);
  const eval::EvalResult result = eval::evaluate(est, gt, cov ? &*cov : nullptr, inputs.options);
  eval::write_eval_outputs(out_dir, inputs, gt, result);
  io.out << eval::format_eval_summary(inputs, result) << "-> " << out_dir << "\n";
  return 0;
}

}  // namespace sb::cli
