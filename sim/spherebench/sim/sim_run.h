// `spherebench sim` as one call: load a scenario (scenario.h, rigs and scenes from the program's
// data folders), generate its whole sequence (sequence_generator.h) into the output folder in the
// EuRoC/ASL layout with the Kalibr files beside it, and print a one-line summary.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

#include "spherebench/sim/sequence_generator.h"

namespace sb::sim {

struct SimRunOptions {
  std::filesystem::path scenario_file;
  std::filesystem::path output_dir;  // created; existing files are overwritten
  std::string program;               // "spherebench <version>", recorded in sim.yaml
  bool allow_collisions = false;     // skip the clearance check (sequence_generator.h)
};

// After each frame instant: frames done and in total, wall seconds so far and the scenario's
// camera rate, from which a display derives frames/s and the speed relative to real time.
struct SimProgress {
  int done = 0, total = 0;
  double seconds = 0.0;
  double camera_rate_hz = 0.0;
};
using SimProgressFn = std::function<void(const SimProgress& progress)>;

// "<program>; MuJoCo <version>; OpenCV <version>": the software that generated a sequence.
std::string software_versions(const std::string& program);

// The summary line goes to `summary`.
GenerationStats run_sim(const SimRunOptions& options, const SimProgressFn& progress, std::ostream& summary);

}  // namespace sb::sim
