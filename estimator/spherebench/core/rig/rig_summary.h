// Summaries of a rig for people and for scripts (`spherebench camera info`, `camera list`): each
// camera's model, resolution, intrinsics and distortion, field of view and pose in the body (IMU)
// frame, and the list of shipped presets.
//
// The text form rounds for reading; the YAML form prints every double with %.17g, so scripts get
// the library's exact values. YAML keys per camera: label, model, resolution, intrinsics,
// distortion_coeffs, fov_{max,min}_half_angle_deg, fov_{horizontal,vertical}_deg,
// model_max_angle_deg, p_imu_cam_m, q_imu_cam_wxyz, optical_axis_imu, timeshift_cam_imu_s.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>

#include "spherebench/core/rig/rig.h"

namespace sb {

enum class RigSummaryFormat { text, yaml };

// `source` names where the rig was read from (printed in the first line).
void write_rig_summary(const Rig& rig, const std::string& source, RigSummaryFormat format, std::ostream& out);

// One line per preset under `rigs_dir`: its name and its camchain file.
void write_rig_preset_list(const std::filesystem::path& rigs_dir, std::ostream& out);

}  // namespace sb
