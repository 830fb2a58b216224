// spherebench sim: generate a synthetic multi-camera sequence (EuRoC/ASL layout + Kalibr files +
// truth extras) from a scenario YAML.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <opencv2/core/version.hpp>

#include "commands.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"

namespace sb::cli {
namespace {

constexpr const char* kUsage =
    "usage: spherebench sim SCENARIO.yaml -o OUTDIR [--quiet]\n"
    "\n"
    "Renders the scenario's rig along its trajectory in its MuJoCo scene (off-screen, OSMesa) and\n"
    "synthesises the IMU, writing OUTDIR in the EuRoC/ASL layout:\n"
    "  mav0/camK/data/<t_ns>.png, data.csv, sensor.yaml (T_BS = T_imu_cam)\n"
    "  mav0/camK/depth/<t_ns>.pfm (range along each pixel's ray, m), mask/<t_ns>.png, tracks.csv\n"
    "  mav0/imu0/data.csv (measured, gyro first), truth.csv (noise-free), sensor.yaml\n"
    "  mav0/state_groundtruth_estimate0/data.csv (17 columns, quaternion w first, true biases)\n"
    "  landmarks.csv, camchain-imucam.yaml and imu.yaml (Kalibr), sim.yaml (resolved scenario)\n"
    "The same scenario and seed give byte-identical files. Scenarios ship in scenarios/; the\n"
    "default is scenarios/seeker_omni4_room.yaml.\n"
    "\n"
    "  -o OUTDIR   output folder (created; existing files are overwritten)\n"
    "  --quiet     no progress bar\n";

std::string versions() {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "spherebench %s; MuJoCo %s; OpenCV %s", SPHEREBENCH_VERSION, mj_versionString(),
                CV_VERSION);
  return buf;
}

}  // namespace

int run_sim(const std::vector<std::string>& args, Streams io) {
  std::string scenario_file, out_dir;
  bool quiet = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      io.out << kUsage;
      return 0;
    } else if (a == "-o" || a == "--output") {
      if (i + 1 >= args.size()) throw InputError("option -o needs a value");
      out_dir = args[++i];
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("unknown option '" + a + "' (see spherebench sim --help)");
    } else if (scenario_file.empty()) {
      scenario_file = a;
    } else {
      throw InputError("unexpected argument '" + a + "' (one SCENARIO only)");
    }
  }
  if (scenario_file.empty() || out_dir.empty()) {
    io.err << kUsage;
    throw InputError("sim needs SCENARIO.yaml and -o OUTDIR");
  }
  const DataDirs data = find_data_dirs();
  sim::ScenarioDirs dirs;
  dirs.rigs_dir = data.rigs;
  dirs.models_dir = data.models;
  const sim::Scenario scenario = sim::load_scenario(scenario_file, dirs);
  double last_print_s = -1.0;
  auto progress = [&](int done, int total, const sim::GenerationStats& s) {
    // At most four updates a second, and the last one.
    if (quiet || (s.seconds_total - last_print_s < 0.25 && done < total)) return;
    last_print_s = s.seconds_total;
    const double fps = done / std::max(s.seconds_total, 1e-9);
    const double eta = (total - done) / std::max(fps, 1e-9);
    const int width = 30, filled = total > 0 ? width * done / total : width;
    char line[200];
    std::snprintf(line, sizeof(line), "\r[%-*s] %4d/%d frames  %5.1f frames/s  %4.2fx real time  ETA %5.1f s",
                  width, std::string(static_cast<std::size_t>(filled), '#').c_str(), done, total, fps,
                  fps / scenario.camera_rate_hz, eta);
    io.err << line << std::flush;
  };
  const sim::GenerationStats s = sim::generate_sequence(scenario, out_dir, versions(), progress);
  if (!quiet) io.err << "\n";
  char summary[400];
  std::snprintf(summary, sizeof(summary),
                "sim: %s -> %s: %.1f s simulated, %d frames x %zu cameras (%d images), %ld IMU samples, "
                "%d landmarks, %ld observations; %.1f s (%.2fx real time, %.1f%% in face rendering)\n",
                scenario.name.c_str(), out_dir.c_str(), s.sequence_seconds, s.frames, scenario.rig.cameras.size(),
                s.images, s.imu_samples, s.landmarks, s.observations, s.seconds_total,
                s.sequence_seconds / std::max(s.seconds_total, 1e-9), 100.0 * s.seconds_faces / std::max(s.seconds_total, 1e-9));
  io.out << summary;
  return 0;
}

}  // namespace sb::cli
