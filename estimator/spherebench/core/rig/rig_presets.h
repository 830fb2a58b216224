// Named rig presets shipped in rigs/<name>/{camchain-imucam.yaml, imu.yaml}.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/core/rig/rig.h"

namespace sb {

// The preset names, in a fixed order.
const std::vector<std::string>& rig_preset_names();
// rigs/<name>/camchain-imucam.yaml under `rigs_dir`; InputError for an unknown name.
std::filesystem::path rig_preset_camchain(const std::filesystem::path& rigs_dir,
                                          const std::string& name);
std::filesystem::path rig_preset_imu(const std::filesystem::path& rigs_dir, const std::string& name);

// Resolves a command-line rig argument: an existing file is used as is; otherwise a preset name.
std::filesystem::path resolve_rig_argument(const std::filesystem::path& rigs_dir,
                                           const std::string& argument);

}  // namespace sb
