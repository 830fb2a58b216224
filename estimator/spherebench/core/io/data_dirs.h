// Where an installed or built SphereBench program finds the data it ships: rig presets, MuJoCo
// scenes and scenarios. Nothing is compiled in: the folder is, in order,
//   1. $SPHEREBENCH_DATA_DIR, when set (it must then exist);
//   2. <folder of the running program>/../share/spherebench — the install layout
//      (<prefix>/bin/spherebench → <prefix>/share/spherebench) and the build tree's, which mirrors
//      it with links to the sources.
// Each failure is an InputError naming the folder looked for.
#pragma once

#include <filesystem>

namespace sb {

struct DataDirs {
  std::filesystem::path root;       // share/spherebench
  std::filesystem::path rigs;       // root/rigs: <preset>/camchain-imucam.yaml, imu.yaml
  std::filesystem::path models;     // root/models: MuJoCo scene files
  std::filesystem::path scenarios;  // root/scenarios: scenario and estimator YAML files
};

// The data folders of the running program (Linux: /proc/self/exe).
DataDirs find_data_dirs();
// The data folders under an explicit root.
DataDirs data_dirs_at(const std::filesystem::path& root);

}  // namespace sb
