// spherebench camera: inspect a rig, project and unproject points (for checking calibrations and
// for scripts).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "help_format.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/core/rig/camera_queries.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/random_rig.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/core/rig/rig_summary.h"
#include "spherebench/vio/pipeline/coverage_outputs.h"

namespace sb::cli {
namespace {

constexpr const char* kRigArgument = "Kalibr camchain(-imucam) YAML file or preset name (see 'camera list')";

constexpr const char* kAbout =
    "RIG is a Kalibr camchain(-imucam) YAML file or a preset name (see 'camera list').\n"
    "\n"
    "CAM is a camera index (0, 1, …) or label (cam0, …). VALID is 1 when the model's domain holds\n"
    "and the pixel lies in the image, [0, w-1] x [0, h-1] with pixel centres at integers; when it\n"
    "is 0 the numbers are nan. Numbers are printed with %.17g. Empty lines and lines starting\n"
    "with '#' are skipped. A malformed line stops the command with an error naming its number.\n";

struct CameraOptions {
  std::string rig;
  bool yaml = false;
  std::string cameras;
  std::string output_dir;
  CoverageOptions coverage;
  RandomRigSpec random;
};

// The subcommands that read lines from stdin: project and unproject.
CLI::App* add_query_command(CLI::App& camera, CameraOptions& options, const char* name, const char* summary) {
  CLI::App* cmd = add_command(camera, name, summary,
                              {.arguments = "RIG < lines", .about = std::string(summary) + "\n\n" + kAbout,
                               .list_with_arguments = true});
  cmd->add_option("RIG", options.rig, kRigArgument)->required();
  return cmd;
}

}  // namespace

Command add_camera_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<CameraOptions>();
  CLI::App* camera = add_command(parent, "camera", "inspect rigs, project and unproject points through camera models",
                                 {.arguments = "<info|project|unproject|coverage|random|list> [RIG] [options]", .about = kAbout});
  // A missing or unknown subcommand is reported by the run below, naming the four.
  camera->allow_extras(true);

  constexpr const char* kInfo =
      "each camera's model, resolution, intrinsics, field of view and pose\n"
      "in the body (IMU) frame; --yaml prints the same as YAML";
  CLI::App* info = add_command(*camera, "info", kInfo,
                               {.arguments = "RIG [--yaml]", .about = kInfo, .list_with_arguments = true});
  info->add_option("RIG", options->rig, kRigArgument)->required();
  info->add_flag("--yaml", options->yaml, "YAML with exact numbers (%.17g) instead of text");
  CLI::App* project = add_query_command(*camera, *options, "project",
                                        "reads lines 'CAM X Y Z' (point in camera CAM's frame, metres) from\n"
                                        "stdin and prints 'U V VALID' per line");
  CLI::App* unproject = add_query_command(*camera, *options, "unproject",
                                          "reads lines 'CAM U V' (pixel) from stdin and prints 'BX BY BZ VALID'\n"
                                          "(unit bearing in the camera frame)");
  CLI::App* list = add_command(*camera, "list", "the rig presets shipped in rigs/", {.list_with_arguments = true});
  constexpr const char* kCoverage =
      "static triangulation coverage: for directions on the sphere around the body\n"
      "origin, whether a point DEPTH away is seen by two or more cameras and the\n"
      "triangulator accepts their exact pixels, and the depth sigma it predicts;\n"
      "writes OUTDIR/{coverage.yaml, coverage.csv, coverage.png}";
  CLI::App* coverage =
      add_command(*camera, "coverage", kCoverage,
                  {.arguments = "RIG -o OUTDIR [--cameras LIST] [--depth M] [--pixel-sigma PX] [--min-parallax-deg D]",
                   .about = std::string(kCoverage) +
                            "\n\nThe rig frame is level (up: opposite the mean of the cameras' image-down axes)\n"
                            "with azimuth 0 along cam0's optical axis; the horizon is sampled every 0.1 deg,\n"
                            "the sphere in 1 deg cells.\n",
                   .list_with_arguments = true});
  coverage->add_option("RIG", options->rig, kRigArgument)->required();
  coverage->add_option("-o,--output", options->output_dir, "output folder (created)")->required()->type_name("OUTDIR");
  coverage->add_option("--cameras", options->cameras, "only these rig cameras, e.g. 0,1 (default: all)")
      ->type_name("LIST");
  coverage->add_option("--depth", options->coverage.depth_m, "depth of the points from the body origin, m (default 3)")
      ->type_name("M");
  coverage->add_option("--pixel-sigma", options->coverage.pixel_sigma_px, "feature noise, px (default 1)")
      ->type_name("PX");
  coverage->add_option("--min-parallax-deg", options->coverage.min_parallax_deg,
                       "the triangulator's parallax gate, deg (default 0.1; the filter uses 1)")
      ->type_name("D");

  constexpr const char* kRandom =
      "a seeded random rig (the truth matrix's generator): 1-6 cameras of the eight\n"
      "models at any attitude, straight up and down included, baselines 3-50 cm,\n"
      "320-1280 px wide; writes OUTDIR/camchain-imucam.yaml and OUTDIR/imu.yaml\n"
      "(euroc_stereo's IMU) and prints the rig";
  CLI::App* random =
      add_command(*camera, "random", kRandom,
                  {.arguments = "--seed N -o OUTDIR [--min-cameras N] [--max-cameras N]",
                   .about = std::string(kRandom) +
                            "\n\nThe same seed gives the same rig on every machine (see README, 'Random rigs').\n",
                   .list_with_arguments = true});
  random->add_option("--seed", options->random.seed, "uint64 seed of the rig")->required()->type_name("N");
  random->add_option("-o,--output", options->output_dir, "output folder (created)")->required()->type_name("OUTDIR");
  random->add_option("--min-cameras", options->random.min_cameras, "fewest cameras (default 1)")->type_name("N");
  random->add_option("--max-cameras", options->random.max_cameras, "most cameras (default 6)")->type_name("N");

  auto run = [=] {
    const std::vector<std::string> rest = camera->remaining();
    if (!rest.empty()) {
      throw InputError("unknown subcommand 'camera " + rest.front() +
                       "', expected info, project, unproject, coverage, random or list");
    }
    if (list->parsed()) {
      write_rig_preset_list(find_data_dirs().rigs, io.out);
      return;
    }
    if (random->parsed()) {
      const Rig rig = make_random_rig(options->random);
      const std::filesystem::path dir = options->output_dir;
      std::filesystem::create_directories(dir);
      save_kalibr_camchain(rig, dir / "camchain-imucam.yaml");
      save_kalibr_imu(load_kalibr_imu(rig_preset_imu(find_data_dirs().rigs, "euroc_stereo")), dir / "imu.yaml");
      write_rig_summary(rig, (dir / "camchain-imucam.yaml").string(), RigSummaryFormat::text, io.out);
      return;
    }
    if (!info->parsed() && !project->parsed() && !unproject->parsed() && !coverage->parsed()) {
      throw InputError("'camera' needs a subcommand: info, project, unproject, coverage, random or list");
    }
    const std::filesystem::path file = resolve_rig_argument(find_data_dirs().rigs, options->rig);
    const Rig rig = load_kalibr_camchain(file);
    if (coverage->parsed()) {
      const std::vector<int> cameras =
          options->cameras.empty() ? std::vector<int>{} : parse_camera_list(options->cameras, "--cameras");
      vio::run_coverage(rig, options->rig, cameras, options->coverage, options->output_dir, io.out);
    } else if (info->parsed()) {
      write_rig_summary(rig, file.string(), options->yaml ? RigSummaryFormat::yaml : RigSummaryFormat::text, io.out);
    } else if (project->parsed()) {
      project_point_lines(rig, io.in, "stdin", io.out);
    } else {
      unproject_pixel_lines(rig, io.in, "stdin", io.out);
    }
  };
  return {camera, run};
}

}  // namespace sb::cli
