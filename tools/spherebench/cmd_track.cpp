// spherebench track: the image front-end alone over a dataset, with ground-truth or IMU-only poses.
#include <memory>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "option_values.h"
#include "spherebench/core/common/error.h"
#include "spherebench/vio/pipeline/track_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Runs the image front-end over an EuRoC/ASL dataset, simulated or real, with the body poses\n"
    "taken from the dataset's ground truth (--poses truth), so that the front-end is measured apart\n"
    "from the filter, or from the IMU alone integrated from the ground truth at the first frame\n"
    "(--poses imu): HOFA (semi-direct tracking on the USPM panorama with a depth filter, the\n"
    "default) or, with --set frontend.kind=klt, KLT (frame-to-frame Lucas-Kanade per camera, as\n"
    "OpenVINS). With the simulator's depth maps (mav0/camK/depth/*.pfm) it also measures every\n"
    "observation against the true projection of its point.\n";

constexpr const char* kOutputs =
    "Writes to OUTDIR:\n"
    "  observations.csv     t_ns, cam, id, u, v of every observation\n"
    "  points.csv           per point: first observation, initial and converged inverse range\n"
    "                       (HOFA), the true one (with depth maps)\n"
    "  tracks.yaml          the front-end, counts, lifetimes, seeds, drops and rejections by cause, median time\n"
    "                       per stage, the truth errors (with depth maps), the configuration\n"
    "  timing.csv           per frame: milliseconds per stage, observations\n"
    "  truth_errors.csv     (with depth maps) t_ns, id, cam, age, error_px per observation\n"
    "  overlays/<t_ns>.png  every --overlay-every frames: the images with the tracks by age\n";

struct TrackCommandOptions {
  vio::TrackRunOptions run;
  std::string poses = "truth";
  bool quiet = false;
};

}  // namespace

Command add_track_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<TrackCommandOptions>();
  vio::TrackRunOptions& r = options->run;
  CLI::App* cmd = add_command(parent, "track", "the image front-end alone over a dataset (ground-truth or IMU-only poses)",
                              {.arguments = "DATASET -o OUTDIR [--poses truth|imu] [--max-frames N]\n"
                                            "[--overlay-every N] [--rig RIG] [--config FILE]\n"
                                            "[--set section.key=value]... [--strict] [--quiet]",
                               .about = kAbout,
                               .footer = kOutputs});
  cmd->add_option("DATASET", r.dataset_dir, "folder holding mav0/ (EuRoC/ASL layout)")->required();
  cmd->add_option("-o,--output", r.output_dir, "output folder (created)")->type_name("OUTDIR")->required();
  cmd->add_option("--poses", options->poses,
                  "where the body poses come from: truth (the dataset's ground truth, default)\n"
                  "or imu (the measured IMU integrated from the ground truth at the first frame)")
      ->type_name("SOURCE");
  add_parsed_option(
      *cmd, "--max-frames", r.max_frames,
      [](const std::string& text) { return static_cast<std::size_t>(parse_non_negative_integer(text)); },
      "track at most this many frames (default: all)", "N");
  add_parsed_option(
      *cmd, "--overlay-every", r.overlay_every,
      [](const std::string& text) { return static_cast<int>(parse_non_negative_integer(text)); },
      "an overlay image every N frames (default 50; 0: none)", "N");
  cmd->add_option("--rig", r.rig,
                  "Kalibr camchain file or preset; default DATASET/camchain-imucam.yaml if it\n"
                  "exists, else the EuRoC mav0/camK/sensor.yaml files")
      ->type_name("RIG");
  cmd->add_option("--config", r.config_file,
                  "estimator configuration YAML (default: built-in defaults, as listed in\n"
                  "scenarios/estimator_default.yaml; the frontend and features sections)")
      ->type_name("FILE");
  cmd->add_option("--set", r.overrides, "override one configuration key, e.g. --set frontend.cell_px=48")
      ->type_name("K=V")
      ->allow_extra_args(false);
  cmd->add_flag_callback(
      "--strict", [options] { options->run.repeats = RepeatedStamps::refuse; },
      "refuse a repeated timestamp in the image lists or the ground truth");
  cmd->add_flag("--quiet", options->quiet, "no progress line");
  auto run = [=] {
    if (options->poses == "imu") {
      options->run.poses = vio::PoseSource::imu;
    } else if (options->poses != "truth") {
      throw InputError("--poses: expected truth or imu, got '" + options->poses + "'");
    }
    vio::TrackProgress progress;
    if (!options->quiet) {
      progress = [&out = io.err](std::size_t done, std::size_t total) {
        if (done % 20 != 0 && done != total) return;
        out << "\rtrack: frame " << done << "/" << total << std::flush;
        if (done == total) out << "\n";
      };
    }
    vio::run_track(options->run, progress, io.out, io.err);
  };
  return {cmd, run};
}

}  // namespace sb::cli
