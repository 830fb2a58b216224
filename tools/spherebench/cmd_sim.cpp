// spherebench sim: generate a synthetic multi-camera sequence (EuRoC/ASL layout + Kalibr files +
// truth extras) from a scenario YAML.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "spherebench/sim/sim_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Renders the scenario's rig along its trajectory in its MuJoCo scene (off-screen, OSMesa) and\n"
    "synthesises the IMU, writing OUTDIR in the EuRoC/ASL layout. The same scenario and seed give\n"
    "byte-identical files. Scenarios ship in scenarios/; the default is\n"
    "scenarios/seeker_omni4_room.yaml.\n";

constexpr const char* kOutputs =
    "Writes to OUTDIR:\n"
    "  mav0/camK/data/<t_ns>.png, data.csv, sensor.yaml (T_BS = T_imu_cam)\n"
    "  mav0/camK/depth/<t_ns>.pfm (range along each pixel's ray, m), mask/<t_ns>.png, tracks.csv\n"
    "  mav0/imu0/data.csv (measured, gyro first), truth.csv (noise-free), sensor.yaml\n"
    "  mav0/state_groundtruth_estimate0/data.csv (17 columns, quaternion w first, true biases)\n"
    "  landmarks.csv, camchain-imucam.yaml and imu.yaml (Kalibr), sim.yaml (resolved scenario)\n";

struct SimCommandOptions {
  sim::SimRunOptions run;
  bool quiet = false;
};

// A progress bar on one line, at most four updates a second, and the last one.
class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& out) : out_(out) {}
  void operator()(const sim::SimProgress& p) {
    if (p.seconds - last_print_s_ < 0.25 && p.done < p.total) return;
    last_print_s_ = p.seconds;
    const double fps = p.done / std::max(p.seconds, 1e-9);
    const double eta_s = (p.total - p.done) / std::max(fps, 1e-9);
    const int width = 30, filled = p.total > 0 ? width * p.done / p.total : width;
    char line[200];
    std::snprintf(line, sizeof(line), "\r[%-*s] %4d/%d frames  %5.1f frames/s  %4.2fx real time  ETA %5.1f s", width,
                  std::string(static_cast<std::size_t>(filled), '#').c_str(), p.done, p.total, fps,
                  fps / p.camera_rate_hz, eta_s);
    out_ << line << std::flush;
    if (p.done == p.total) out_ << "\n";
  }

 private:
  std::ostream& out_;
  double last_print_s_ = -1.0;
};

}  // namespace

Command add_sim_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<SimCommandOptions>();
  options->run.program = "spherebench " SPHEREBENCH_VERSION;
  CLI::App* cmd = add_command(parent, "sim",
                              "generate a synthetic multi-camera sequence (EuRoC/ASL + Kalibr + truth)",
                              {.arguments = "SCENARIO.yaml -o OUTDIR [--allow-collisions] [--quiet]", .about = kAbout, .footer = kOutputs});
  cmd->add_option("SCENARIO.yaml", options->run.scenario_file, "the scenario file (see scenarios/)")->required();
  cmd->add_option("-o,--output", options->run.output_dir, "output folder (created; existing files are overwritten)")
      ->type_name("OUTDIR")
      ->required();
  cmd->add_flag("--allow-collisions", options->run.allow_collisions,
                "render a trajectory that passes within the scenario's clearance_m of the\n"
                "scene's geometry or leaves the scene (refused by default)");
  cmd->add_flag("--quiet", options->quiet, "no progress bar");
  auto run = [=] {
    sim::SimProgressFn progress;
    if (!options->quiet) progress = ProgressBar(io.err);
    sim::run_sim(options->run, progress, io.out);
  };
  return {cmd, run};
}

}  // namespace sb::cli
