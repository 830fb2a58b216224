// Reading the calibration of an EuRoC/ASL dataset folder: mav0/camK/sensor.yaml (T_BS = T_imu_cam,
// intrinsics [fu fv cu cv], distortion_model radial-tangential or equidistant) and
// mav0/imu0/sensor.yaml (Kalibr-style noise densities and rate_hz).
#pragma once

#include <filesystem>

#include "spherebench/core/rig/rig.h"

namespace sb {

// The mav0/ folder of a dataset given as the folder holding mav0/ or as mav0/ itself (a trailing
// separator is fine); InputError otherwise.
std::filesystem::path resolve_mav0(const std::filesystem::path& dataset);

// One camera from a sensor.yaml; `label` becomes RigCamera::label.
RigCamera load_euroc_camera(const std::filesystem::path& sensor_yaml, const std::string& label);
// All mav0/camK folders, K = 0, 1, … until the first missing one. `dataset` may be the folder
// holding mav0/ or mav0/ itself.
Rig load_euroc_rig(const std::filesystem::path& dataset);
ImuNoise load_euroc_imu(const std::filesystem::path& dataset);

}  // namespace sb
