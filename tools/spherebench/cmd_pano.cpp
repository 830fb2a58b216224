// spherebench pano: the panorama and cross-camera triangulation of one frame of a dataset.
#include <memory>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "option_values.h"
#include "spherebench/vio/pipeline/pano_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Builds the USPM panorama of one frame of an EuRoC/ASL dataset, detects FAST features on it,\n"
    "matches each across the cameras that see it and triangulates it.\n";

constexpr const char* kOutputs =
    "Writes to OUTDIR:\n"
    "  panorama.png        the panorama (8-bit gray)\n"
    "  mask.png            255 where a camera sees the panorama pixel\n"
    "  source_camera.png   the camera each panorama pixel comes from (index, 255 = none)\n"
    "  features.png        the panorama with triangulated features coloured by depth and labelled\n"
    "                      (near red → far blue; grey crosses: not triangulated)\n"
    "  features.csv        one row per feature: panorama u, v; reference camera and pixel; unit\n"
    "                      bearing in the panorama frame; matched cameras; depth, σ; inverse depth,\n"
    "                      σ; point in the body frame; triangulation status\n"
    "  pano.yaml           the resolved configuration, the frame, counts and timings\n";

}  // namespace

Command add_pano_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<vio::PanoRunOptions>();
  CLI::App* cmd = add_command(parent, "pano", "panorama, features and cross-camera triangulation of one dataset frame",
                              {.arguments = "DATASET -o OUTDIR [--frame N | --t-ns T_NS] [--rig RIG]\n"
                                            "[--config FILE] [--set section.key=value]...",
                               .about = kAbout,
                               .footer = kOutputs});
  cmd->add_option("DATASET", options->dataset_dir, "folder holding mav0/ (EuRoC/ASL layout)")->required();
  cmd->add_option("-o,--output", options->output_dir, "output folder (created)")->type_name("OUTDIR")->required();
  CLI::Option* frame = add_parsed_option(
      *cmd, "--frame", options->frame_index,
      [](const std::string& text) { return static_cast<std::size_t>(parse_non_negative_integer(text)); },
      "frame index among the timestamps all cameras share (default 0)", "N");
  CLI::Option* t_ns = add_parsed_option(
      *cmd, "--t-ns", options->t_ns, [](const std::string& text) { return parse_integer(text, "timestamp in ns"); },
      "the frame with this exact timestamp instead", "T_NS");
  frame->excludes(t_ns);
  cmd->add_option("--rig", options->rig,
                  "Kalibr camchain file or preset; default DATASET/camchain-imucam.yaml if it\n"
                  "exists, else the EuRoC mav0/camK/sensor.yaml files")
      ->type_name("RIG");
  cmd->add_option("--config", options->config_file,
                  "estimator configuration YAML (default: built-in defaults, as listed in\n"
                  "scenarios/estimator_default.yaml)")
      ->type_name("FILE");
  cmd->add_option("--set", options->overrides,
                  "override one configuration key, e.g. --set panorama.width_px=1024;\n"
                  "repeat for more")
      ->type_name("K=V")
      ->allow_extra_args(false);
  auto run = [=] {
    const auto warn = [io](const std::string& w) { io.err << "spherebench pano: warning: " << w << "\n"; };
    vio::run_pano(*options, warn, io.out);
  };
  return {cmd, run};
}

}  // namespace sb::cli
