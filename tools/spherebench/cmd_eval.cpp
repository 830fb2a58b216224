// spherebench eval: accuracy (ATE, RPE) and consistency (NEES) of an estimated trajectory against
// ground truth, from files (the ov_eval analogue).
#include <memory>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "option_values.h"
#include "spherebench/eval/alignment.h"
#include "spherebench/eval/eval_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Compares an estimated trajectory with ground truth: associates poses by time, aligns the\n"
    "estimate to the truth, and reports the absolute trajectory error (ATE), the relative pose\n"
    "error over travelled-distance segments (RPE) and, given per-pose covariances, the NEES.\n"
    "\n"
    "Formats of --gt and --est, detected by content: EuRoC ground truth (17 comma-separated\n"
    "columns), TUM-VI mocap (8 comma-separated: t_ns, p xyz, q wxyz), TUM text (8 space-separated:\n"
    "t[s] x y z qx qy qz qw). A dataset folder stands for its\n"
    "mav0/state_groundtruth_estimate0/data.csv, else mav0/mocap0/data.csv.\n";

constexpr const char* kOutputs =
    "Errors: dtheta = Log(R_est^T R_true) (body frame), dp = p_true - p_est (world frame).\n"
    "Writes to OUTDIR:\n"
    "  eval.yaml               every figure, machine-readable\n"
    "  errors.csv              per matched pose: t_ns, translation error [m], rotation error [deg]\n"
    "                          (+ NEES orientation, position, pose with --covariance)\n"
    "  aligned_trajectory.tum  the estimate aligned into the truth frame (TUM text)\n"
    "  trajectory_xy.png       top view of the truth and the aligned estimate\n"
    "  translation_error.png   translation error over time\n"
    "  nees.png                with --covariance: NEES over time against its 95 % chi2 bounds\n";

}  // namespace

Command add_eval_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<eval::EvalRunOptions>();
  CLI::App* cmd = add_command(parent, "eval", "ATE, RPE and NEES of an estimated trajectory against ground truth",
                              {.arguments = "--gt PATH --est PATH -o OUTDIR [--align se3|sim3|posyaw|none]\n"
                                            "[--max-dt SECONDS] [--rpe-lengths L1,L2,...] [--covariance FILE] [--strict]",
                               .about = kAbout,
                               .footer = kOutputs});
  cmd->add_option("--gt", options->gt_path, "ground truth: a file or an EuRoC/ASL dataset folder")
      ->type_name("PATH")
      ->required();
  cmd->add_option("--est", options->est_path, "the estimate, in any of the same formats")->type_name("PATH")->required();
  cmd->add_option("-o,--output", options->output_dir, "output folder (created)")->type_name("OUTDIR")->required();
  add_parsed_option(
      *cmd, "--align", options->evaluation.align, [](const std::string& text) { return eval::parse_align_mode(text); },
      "se3 (rotation + translation), sim3 (+ scale), posyaw (yaw + translation,\n"
      "the 4 DoF a VIO cannot observe; the default) or none",
      "MODE");
  add_parsed_option(
      *cmd, "--max-dt", options->evaluation.max_dt_s,
      [](const std::string& text) { return parse_positive_number(text, "seconds"); },
      "association gate: the nearest truth pose within this many seconds\n(default 0.02)", "SECONDS");
  add_parsed_option(
      *cmd, "--rpe-lengths", options->evaluation.rpe_lengths_m,
      [](const std::string& text) { return parse_positive_list(text, "lengths in metres"); },
      "RPE segment lengths in metres, comma-separated (default 10, 20, 30, 40,\n"
      "50 % of the trajectory length, 2 significant digits)",
      "L1,L2,...");
  cmd->add_option("--covariance", options->covariance_path,
                  "pose_covariance.csv written with the estimate: t_ns and the 21\n"
                  "upper-triangle entries of the 6x6 covariance of [dtheta_body,\n"
                  "dp_world]; enables the NEES (orientation 3 DoF, position 3 DoF,\n"
                  "pose 6 DoF)")
      ->type_name("FILE");
  cmd->add_flag_callback(
      "--strict", [options] { options->repeats = RepeatedStamps::refuse; },
      "refuse a trajectory with a repeated timestamp (an error naming the line).\n"
      "By default the first row of each timestamp is kept, the others are\n"
      "skipped, counted in eval.yaml and reported in one warning per file");
  auto run = [=] { eval::run_eval(*options, io.out, io.err); };
  return {cmd, run};
}

}  // namespace sb::cli
