// spherebench vio: the estimator on a dataset. The mode so far is --truth-features: the filter on
// a simulated sequence's ground-truth landmark tracks with pixel noise (the back-end test path;
// the image front-end is later work).
#include <memory>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "option_values.h"
#include "spherebench/core/common/error.h"
#include "spherebench/vio/pipeline/vio_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Runs the Sphere-VIO filter (estimator/eskf) on a simulated sequence (spherebench sim output).\n"
    "--truth-features drives it with the simulator's ground-truth landmark tracks\n"
    "(mav0/camK/tracks.csv) plus Gaussian pixel noise, instead of an image front-end, and\n"
    "evaluates it against the sequence's ground truth.\n";

constexpr const char* kOutputs =
    "Writes to OUTDIR:\n"
    "  trajectory.tum         the estimate at every frame (TUM: t x y z qx qy qz qw)\n"
    "  pose_covariance.csv    the 6x6 [dtheta_body, dp_world] covariance per frame (spherebench eval)\n"
    "  covariance_diag.csv    the 15 diagonal entries of the IMU-state covariance per frame\n"
    "  nees.csv               per frame: orientation, position and full 15-dof NEES, errors\n"
    "  vio.yaml               the resolved configuration, run statistics (frames, updates, rejected\n"
    "                         outliers, time per frame), mean NEES and their 95% bounds, ATE\n"
    "  eval/                  spherebench eval of the trajectory: eval.yaml, errors.csv, PNG plots\n";

struct VioCommandOptions {
  vio::TruthVioOptions run;
  bool truth_features = false;
  bool quiet = false;
};

// "\rvio: frame N/M" every 20 frames and at the last.
vio::VioProgress progress_line(std::ostream& out) {
  return [&out](std::size_t done, std::size_t total) {
    if (done % 20 != 0 && done != total) return;
    out << "\rvio: frame " << done << "/" << total << std::flush;
    if (done == total) out << "\n";
  };
}

}  // namespace

Command add_vio_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<VioCommandOptions>();
  vio::TruthVioOptions& run_options = options->run;
  CLI::App* cmd = add_command(
      parent, "vio", "run the estimator on a sequence (--truth-features: the simulator's truth tracks)",
      {.arguments = "SEQUENCE_DIR --truth-features -o OUTDIR [--pixel-sigma PX] [--seed N]\n"
                    "[--init truth|static] [--rig FILE] [--config FILE] [--set eskf.key=value]...\n"
                    "[--strict] [--quiet]",
       .about = kAbout,
       .footer = kOutputs});
  cmd->add_option("SEQUENCE_DIR", run_options.sequence_dir,
                  "a spherebench sim output folder (mav0/, camchain-imucam.yaml, imu.yaml)")
      ->required();
  cmd->add_flag("--truth-features", options->truth_features, "required: use the truth tracks (the only mode so far)");
  cmd->add_option("-o", run_options.output_dir, "output folder (created)")->type_name("OUTDIR")->required();
  add_parsed_option(
      *cmd, "--pixel-sigma", run_options.pixel_sigma_px,
      [](const std::string& text) { return parse_non_negative_number(text, "pixels"); },
      "pixel noise added to the tracks, and the filter's eskf.pixel_sigma_px\n"
      "unless --set gives one (default 1)",
      "PX");
  add_parsed_option(
      *cmd, "--seed", run_options.seed, [](const std::string& text) { return parse_non_negative_integer(text); },
      "seed of the pixel noise (default 1)", "N");
  add_parsed_option(
      *cmd, "--init", run_options.init, [](const std::string& text) { return vio::parse_init_mode(text); },
      "truth (default: the ground truth at the first frame) or static (gravity\n"
      "and gyro bias from the first second at rest)",
      "MODE");
  cmd->add_option("--rig", run_options.rig_file, "Kalibr camchain (default SEQUENCE_DIR/camchain-imucam.yaml)")
      ->type_name("FILE");
  cmd->add_option("--config", run_options.config_file,
                  "estimator configuration YAML (default: built-in defaults,\n"
                  "scenarios/estimator_default.yaml)")
      ->type_name("FILE");
  cmd->add_option("--set", run_options.overrides,
                  "override one configuration key, e.g. --set eskf.policy=window;\n"
                  "repeat for more")
      ->type_name("K=V")
      ->allow_extra_args(false);
  cmd->add_flag_callback(
      "--strict", [options] { options->run.repeats = RepeatedStamps::refuse; },
      "refuse an IMU or ground-truth file with a repeated timestamp (default:\n"
      "keep the first row of each timestamp, count and report the others)");
  cmd->add_flag("--quiet", options->quiet, "no progress line");
  auto run = [=] {
    if (!options->truth_features) {
      throw InputError("only --truth-features is implemented: the image front-end (semi-direct tracking on the "
                       "panorama) is later work. Run: spherebench vio " + options->run.sequence_dir.string() +
                       " --truth-features -o " + options->run.output_dir.string());
    }
    vio::run_truth_vio(options->run, options->quiet ? vio::VioProgress{} : progress_line(io.err), io.out, io.err);
  };
  return {cmd, run};
}

}  // namespace sb::cli
