// The rig of a dataset folder, as the commands that read datasets find it: the file or preset
// named by --rig, else DATASET/camchain-imucam.yaml (a spherebench sim sequence, or any Kalibr
// calibration placed there), else the EuRoC sensor files mav0/camK/sensor.yaml.
#pragma once

#include <filesystem>
#include <string>

#include "spherebench/core/rig/rig.h"

namespace sb {

struct DatasetRig {
  Rig rig;
  std::filesystem::path source;  // the camchain file read, or DATASET/mav0 for the EuRoC sensor files
};

// `rig_argument`: a camchain path or a preset name (rig_presets.h); empty for the dataset's own.
DatasetRig load_dataset_rig(const std::filesystem::path& dataset_dir, const std::string& rig_argument);

}  // namespace sb
