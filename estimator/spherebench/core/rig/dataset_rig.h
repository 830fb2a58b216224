// The rig of a dataset folder, as the commands that read datasets find it: the file or preset
// named by --rig, else DATASET/camchain-imucam.yaml (a spherebench sim sequence, or any Kalibr
// calibration placed there), else the EuRoC sensor files mav0/camK/sensor.yaml. The rig must have
// as many cameras as the dataset has camera folders (mav0/cam0, cam1, … without a gap); a subset
// of them is chosen afterwards with select_cameras. Each camera keeps its label, which names its
// folder (mav0/<label>).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/core/rig/rig.h"

namespace sb {

struct DatasetRig {
  Rig rig;
  std::filesystem::path source;  // the camchain file read, or DATASET/mav0 for the EuRoC sensor files
};

// `rig_argument`: a camchain path or a preset name (rig_presets.h); empty for the dataset's own.
// InputError naming the rig's source and the folders when the counts differ.
DatasetRig load_dataset_rig(const std::filesystem::path& dataset_dir, const std::string& rig_argument);

// The IMU noise model of a dataset folder: `imu_file` (a Kalibr imu.yaml) when given, else
// DATASET/imu.yaml (a spherebench sim sequence), else the EuRoC mav0/imu0/sensor.yaml.
ImuNoise load_dataset_imu(const std::filesystem::path& dataset_dir, const std::filesystem::path& imu_file = {});

// The cameras `indices` of `rig`, in that order (labels, extrinsics and intrinsics kept; overlaps
// renumbered, those to dropped cameras removed). Empty `indices`: the rig unchanged. InputError
// "<what>: …" for an index outside the rig or a repeated one.
Rig select_cameras(const Rig& rig, const std::vector<int>& indices, const std::string& what);

// "0,1,3" → {0, 1, 3}; InputError "<what>: expected camera indices separated by commas, got '…'".
std::vector<int> parse_camera_list(const std::string& text, const std::string& what);

}  // namespace sb
