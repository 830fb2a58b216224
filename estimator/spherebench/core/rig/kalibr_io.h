// Reading and writing Kalibr calibration files: camchain(-imucam).yaml and imu.yaml.
//
// The reader follows Kalibr's own ConfigReader: keys cam0…camN-1 with camera_model, intrinsics,
// distortion_model, distortion_coeffs, resolution, and optionally T_cam_imu, T_cn_cnm1,
// timeshift_cam_imu, cam_overlaps, rostopic, line_delay. An OpenCV `%YAML:1.0` first line is
// tolerated. Without T_cam_imu (a camera-only camchain) the body frame is cam0 and the chain
// T_cn_cnm1 gives the others. Every problem is an InputError naming file, camera and field.
// The writer prints every double shortest round-trip (number_text.h), so write→read is exact.
#pragma once

#include <filesystem>
#include <string>

#include "spherebench/core/rig/rig.h"

namespace sb {
class YamlNode;
}

namespace sb {

Rig load_kalibr_camchain(const std::filesystem::path& file);
// Parses camchain text; `source` names it in error messages.
Rig parse_kalibr_camchain(const std::string& text, const std::string& source);
void save_kalibr_camchain(const Rig& rig, const std::filesystem::path& file);
std::string format_kalibr_camchain(const Rig& rig);

// Kalibr imu.yaml: the keys at top level or under `imu0` (as in Kalibr's imu-camchain output).
ImuNoise load_kalibr_imu(const std::filesystem::path& file);
ImuNoise parse_kalibr_imu(const std::string& text, const std::string& source);
// The four Kalibr noise densities of a mapping (shared by Kalibr imu.yaml and EuRoC imu0/sensor.yaml,
// which differ only in the rate key: update_rate vs rate_hz).
ImuNoise parse_imu_noise_fields(const YamlNode& node, const char* rate_key);
void save_kalibr_imu(const ImuNoise& imu, const std::filesystem::path& file);
std::string format_kalibr_imu(const ImuNoise& imu);

}  // namespace sb
