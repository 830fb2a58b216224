#include "spherebench/sim/sim_run.h"

#include <algorithm>
#include <cstdio>
#include <ostream>

#include <mujoco/mujoco.h>
#include <opencv2/core/version.hpp>

#include "spherebench/core/io/data_dirs.h"
#include "spherebench/sim/scenario.h"

namespace sb::sim {
namespace {

std::string format_summary(const Scenario& scenario, const SimRunOptions& options, const GenerationStats& s) {
  const double wall_s = std::max(s.seconds_total, 1e-9);
  char line[400];
  std::snprintf(line, sizeof(line),
                "sim: %s -> %s: %.1f s simulated, %d frames x %zu cameras (%d images), %ld IMU samples, "
                "%d landmarks, %ld observations; %.1f s (%.2fx real time, %.1f%% in face rendering)\n",
                scenario.name.c_str(), options.output_dir.string().c_str(), s.sequence_seconds, s.frames,
                scenario.rig.cameras.size(), s.images, s.imu_samples, s.landmarks, s.observations, s.seconds_total,
                s.sequence_seconds / wall_s, 100.0 * s.seconds_faces / wall_s);
  return line;
}

}  // namespace

std::string software_versions(const std::string& program) {
  return program + "; MuJoCo " + mj_versionString() + "; OpenCV " + CV_VERSION;
}

GenerationStats run_sim(const SimRunOptions& options, const SimProgressFn& progress, std::ostream& summary) {
  const DataDirs data = find_data_dirs();
  ScenarioDirs dirs;
  dirs.rigs_dir = data.rigs;
  dirs.models_dir = data.models;
  const Scenario scenario = load_scenario(options.scenario_file, dirs);
  ProgressFn on_frame;
  if (progress) {
    on_frame = [&](int done, int total, const GenerationStats& s) {
      progress(SimProgress{done, total, s.seconds_total, scenario.camera_rate_hz});
    };
  }
  const GenerationStats stats =
      generate_sequence(scenario, options.output_dir, software_versions(options.program), on_frame,
                        !options.allow_collisions);
  summary << format_summary(scenario, options, stats);
  return stats;
}

}  // namespace sb::sim
