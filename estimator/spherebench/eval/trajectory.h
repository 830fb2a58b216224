// Stamped pose trajectories for evaluation: reading ground truth and estimates in the common
// formats, detected by content, and writing TUM trajectory text losslessly.
//
// Formats (see README "Conventions"; quaternions are Hamilton, body → world):
//   EuRoC ground truth   mav0/state_groundtruth_estimate0/data.csv, 17 comma-separated columns
//                        t_ns, p xyz, q wxyz, v, biases (read by sb::read_ground_truth_csv)
//   TUM-VI mocap         mav0/mocap0/data.csv, 8 comma-separated columns t_ns, p xyz, q wxyz
//   TUM trajectory text  8 space-separated columns t[s] x y z qx qy qz qw, '#' comments
// read_trajectory takes a file or a dataset folder (DIR/mav0 or mav0 itself: the ground truth if
// present, else the mocap file) and tells the format apart by the first data row: commas and 17
// or 8 fields, or whitespace and 8 fields. Timestamps increase, quaternions have a norm within
// 1e-3 of 1 (normalised on reading), positions are finite; anything else, and a file without
// poses, is an InputError "<file>: line N: <what was expected>". A row repeating the previous kept
// timestamp (TUM RGB-D ground truth has such rows, with another pose; so has an estimate exported
// in rounded float seconds) is skipped and counted in the returned report — the FIRST row of each
// timestamp is kept, which is also the pose evo associates with that timestamp — or, under
// RepeatedStamps::refuse, is an error naming both lines (read_report.h). A decreasing timestamp
// is always an error.
//
// write_tum_trajectory prints the timestamp as exact decimal seconds from the integer nanoseconds
// and every other number shortest-round-trip, so times and positions read back bit for bit and
// rotations to the rounding of the matrix ↔ quaternion conversion (~1e-16).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/io/read_report.h"

namespace sb::eval {

struct StampedPose {
  TimeNs t_ns = 0;
  Transform T_world_body = Transform::Identity();
};

enum class TrajectoryFormat { euroc_ground_truth, tumvi_mocap, tum };
std::string_view to_string(TrajectoryFormat format);

struct TrajectoryRead {
  std::vector<StampedPose> poses;
  TrajectoryFormat format = TrajectoryFormat::tum;  // as detected
  ReadReport report;                                // report.file: the file read (a folder resolved)
};

TrajectoryRead read_trajectory(const std::filesystem::path& path, RepeatedStamps repeats = RepeatedStamps::skip);

void write_tum_trajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses);

}  // namespace sb::eval
