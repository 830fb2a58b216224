// spherebench vio: the estimator on a dataset, on its images (the configured front-end feeding the
// filter) or, with --truth-features, on a simulated sequence's truth tracks (the back-end test path).
#include <opencv2/core/utility.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "option_values.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/vio/pipeline/vio_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Runs Sphere-VIO on a dataset in the EuRoC/ASL layout (a spherebench sim sequence or a real\n"
    "recording): the image front-end (frontend.kind: hofa on the panorama, or klt per camera) is\n"
    "given the filter's IMU prediction of each frame, and its pixel observations update the\n"
    "error-state Kalman filter; the estimate is evaluated against the dataset's ground truth.\n"
    "--truth-features replaces the front-end by the simulator's ground-truth landmark tracks\n"
    "(mav0/camK/tracks.csv) plus Gaussian pixel noise, to study the filter alone.\n";

constexpr const char* kOutputs =
    "Writes to OUTDIR:\n"
    "  trajectory.tum         the estimate at every frame (TUM: t x y z qx qy qz qw)\n"
    "  pose_covariance.csv    the 6x6 [dtheta_body, dp_world] covariance per frame (spherebench eval)\n"
    "  covariance_diag.csv    the 15 diagonal entries of the IMU-state covariance per frame\n"
    "  nees.csv               per frame: orientation, position and full 15-dof NEES, errors\n"
    "  timing.csv             images: per frame the front-end's stages, the filter and the total (ms)\n"
    "  updates.csv            per frame: landmarks used and rejected by the filter, the images'\n"
    "                         stillness test (median bearing change of the features seen zupt.span_s\n"
    "                         earlier) and whether the zero-velocity update was applied\n"
    "  vio.yaml               the resolved configuration, run statistics (frames, updates, rejected\n"
    "                         outliers, front-end counters, time per frame), mean NEES, ATE\n"
    "  eval/                  spherebench eval of the trajectory: eval.yaml, errors.csv, PNG plots\n";

struct VioCommandOptions {
  std::string dataset;
  std::string output;
  bool truth_features = false;
  std::optional<double> pixel_sigma_px;
  std::optional<std::uint64_t> seed;
  std::optional<vio::InitMode> init;
  std::string rig;
  std::string cameras;
  std::string imu;
  std::string config;
  std::vector<std::string> overrides;
  std::optional<std::size_t> max_frames;
  std::optional<int> threads;
  RepeatedStamps repeats = RepeatedStamps::skip;
  bool quiet = false;
};

// "\rvio: frame N/M, F frames/s, ETA S s" every 20 frames and at the last.
vio::VioProgress progress_line(std::ostream& out) {
  const auto start = std::chrono::steady_clock::now();
  return [&out, start](std::size_t done, std::size_t total) {
    if (done % 20 != 0 && done != total) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = s > 0.0 ? static_cast<double>(done) / s : 0.0;
    char line[128];
    std::snprintf(line, sizeof line, "\rvio: frame %zu/%zu, %.1f frames/s, ETA %.0f s  ", done, total, rate,
                  rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0);
    out << line << std::flush;
    if (done == total) out << "\n";
  };
}

void run_truth_features(const VioCommandOptions& o, Streams io) {
  if (o.max_frames) throw InputError("--max-frames: only with images (not --truth-features)");
  if (!o.imu.empty()) throw InputError("--imu: only with images (--truth-features reads the sequence's imu.yaml)");
  vio::TruthVioOptions r;
  r.sequence_dir = o.dataset;
  r.output_dir = o.output;
  r.rig_file = o.rig;
  if (!o.cameras.empty()) r.cameras = parse_camera_list(o.cameras, "--cameras");
  r.config_file = o.config;
  r.overrides = o.overrides;
  r.pixel_sigma_px = o.pixel_sigma_px;
  if (o.seed) r.seed = *o.seed;
  r.init = o.init.value_or(vio::InitMode::truth);
  r.repeats = o.repeats;
  vio::run_truth_vio(r, o.quiet ? vio::VioProgress{} : progress_line(io.err), io.out, io.err);
}

void run_images(const VioCommandOptions& o, Streams io) {
  if (o.pixel_sigma_px) throw InputError("--pixel-sigma: only with --truth-features (the noise added to truth tracks)");
  if (o.seed) throw InputError("--seed: only with --truth-features (the seed of the pixel noise)");
  if (o.threads) cv::setNumThreads(*o.threads);
  vio::ImageVioOptions r;
  r.dataset_dir = o.dataset;
  r.output_dir = o.output;
  r.rig = o.rig;
  if (!o.cameras.empty()) r.cameras = parse_camera_list(o.cameras, "--cameras");
  r.imu_file = o.imu;
  r.config_file = o.config;
  r.overrides = o.overrides;
  r.init = o.init.value_or(vio::InitMode::static_start);
  r.max_frames = o.max_frames;
  r.repeats = o.repeats;
  vio::run_image_vio(r, o.quiet ? vio::VioProgress{} : progress_line(io.err), io.out, io.err);
}

}  // namespace

Command add_vio_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<VioCommandOptions>();
  VioCommandOptions& o = *options;
  CLI::App* cmd = add_command(
      parent, "vio", "run the estimator on a dataset's images (or --truth-features: the simulator's truth tracks)",
      {.arguments = "DATASET -o OUTDIR [--init static|truth|dynamic|auto] [--rig RIG] [--cameras LIST] [--imu FILE]\n"
                    "[--max-frames N] [--threads N] [--config FILE] [--set section.key=value]... [--strict] [--quiet]\n"
                    "spherebench vio SEQUENCE_DIR --truth-features -o OUTDIR [--pixel-sigma PX] [--seed N] ...",
       .about = kAbout,
       .footer = kOutputs});
  cmd->add_option("DATASET", o.dataset,
                  "folder holding mav0/ (EuRoC/ASL layout; a spherebench sim output for\n"
                  "--truth-features)")
      ->required();
  cmd->add_flag("--truth-features", o.truth_features,
                "drive the filter with the simulator's truth tracks instead of the images");
  cmd->add_option("-o,--output", o.output, "output folder (created)")->type_name("OUTDIR")->required();
  add_parsed_option(
      *cmd, "--pixel-sigma", o.pixel_sigma_px,
      [](const std::string& text) { return parse_non_negative_number(text, "pixels"); },
      "--truth-features: pixel noise added to the tracks, and the filter's\n"
      "eskf.pixel_sigma_px unless --set gives one (default 1)",
      "PX");
  add_parsed_option(
      *cmd, "--seed", o.seed, [](const std::string& text) { return parse_non_negative_integer(text); },
      "--truth-features: seed of the pixel noise (default 1)", "N");
  add_parsed_option(
      *cmd, "--init", o.init, [](const std::string& text) { return vio::parse_init_mode(text); },
      "static (gravity and gyro bias from the first second at rest; the default on\n"
      "images), truth (the ground truth at the first frame; the default with\n"
      "--truth-features), dynamic (velocity and gravity from aligning the IMU with\n"
      "the first second's tracks, for a start in motion) or auto (static when the\n"
      "IMU's stillness test passes, else dynamic)",
      "MODE");
  cmd->add_option("--rig", o.rig,
                  "Kalibr camchain file or preset; default DATASET/camchain-imucam.yaml if it\n"
                  "exists, else the EuRoC mav0/camK/sensor.yaml files")
      ->type_name("RIG");
  cmd->add_option("--cameras", o.cameras,
                  "run on these rig cameras only, e.g. 0,1 (a stereo pair of a\n"
                  "multi-camera dataset; default: all)")
      ->type_name("LIST");
  cmd->add_option("--imu", o.imu,
                  "Kalibr imu.yaml of the IMU noise (images; default DATASET/imu.yaml, else\n"
                  "mav0/imu0/sensor.yaml)")
      ->type_name("FILE");
  add_parsed_option(
      *cmd, "--max-frames", o.max_frames,
      [](const std::string& text) { return static_cast<std::size_t>(parse_non_negative_integer(text)); },
      "images: process at most this many frames (default: all)", "N");
  add_parsed_option(
      *cmd, "--threads", o.threads,
      [](const std::string& text) { return static_cast<int>(parse_non_negative_integer(text)); },
      "images: OpenCV worker threads of the front-end (default: OpenCV's choice,\n"
      "one per core); the output does not depend on it",
      "N");
  cmd->add_option("--config", o.config,
                  "estimator configuration YAML (default: built-in defaults,\n"
                  "scenarios/estimator_default.yaml)")
      ->type_name("FILE");
  cmd->add_option("--set", o.overrides,
                  "override one configuration key, e.g. --set frontend.kind=klt;\n"
                  "repeat for more")
      ->type_name("K=V")
      ->allow_extra_args(false);
  cmd->add_flag_callback(
      "--strict", [options] { options->repeats = RepeatedStamps::refuse; },
      "refuse a repeated timestamp in the IMU, ground-truth or image lists (default:\n"
      "keep the first row of each timestamp, count and report the others)");
  cmd->add_flag("--quiet", o.quiet, "no progress line");
  auto run = [=] {
    if (options->truth_features) {
      run_truth_features(*options, io);
    } else {
      run_images(*options, io);
    }
  };
  return {cmd, run};
}

}  // namespace sb::cli
