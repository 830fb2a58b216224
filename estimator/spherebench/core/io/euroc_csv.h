// Reading the CSV files of an EuRoC/ASL dataset and of the SphereBench simulator's extras:
//   mav0/state_groundtruth_estimate0/data.csv  17 columns: t_ns, p xyz, q wxyz (Hamilton, body →
//                                              world), v xyz, gyro bias xyz, accel bias xyz
//   mav0/imu0/data.csv (and imu0/truth.csv)    7 columns: t_ns, gyro xyz [rad/s], accel xyz [m/s²]
//   mav0/camK/tracks.csv                       4 columns: t_ns, landmark id, u, v [px]
//   landmarks.csv                              4 columns: landmark id, x, y, z [m] (world)
//
// Common rules (read through TextTableReader, text_table.h): lines starting with '#' are
// headers/comments, blank lines are ignored, CRLF line ends and spaces around fields are tolerated.
// Every other line must have exactly the stated number of comma-separated fields; timestamps are
// non-negative integers (int64 ns), ids integers, every other field a finite number (NaN and inf
// are rejected) — except in the IMU file, where a row with a NaN or inf reading is skipped and
// counted in the ReadReport: the stream then has a gap there. Numbers
// are parsed exactly (number_text.h), so a value printed shortest or with %.17g reads back bit
// for bit. Any violation is an InputError "<file>: line N: <what was expected>".
//
// Order: ground-truth and IMU timestamps increase; a row repeating the previous kept timestamp is
// skipped and counted in the returned ReadReport (the first row of each timestamp is kept; its
// repeats are still validated), or an error under RepeatedStamps::refuse (read_report.h). An IMU
// row stamped before the last kept one (two samples logged out of order) is skipped and counted
// too (an error under refuse); in the ground truth it is an error. Track rows are
// grouped by frame, timestamps non-decreasing, and an id appears at most once per frame and camera;
// landmark ids are unique. The quaternion is stored as read (not renormalised), but its norm must
// be within 1e-3 of 1 (EuRoC prints 6 digits: |‖q‖ − 1| < 1e-6 there).
//
// The records are those of spherebench/core/common/measurements.h, which the simulator writes too.
#pragma once

#include <filesystem>
#include <vector>

#include "spherebench/core/common/measurements.h"
#include "spherebench/core/io/read_report.h"

namespace sb {

ReadRows<GroundTruthState> read_ground_truth_csv(const std::filesystem::path& file,
                                                 RepeatedStamps repeats = RepeatedStamps::skip);
ReadRows<ImuSample> read_imu_csv(const std::filesystem::path& file, RepeatedStamps repeats = RepeatedStamps::skip);
std::vector<TrackObservation> read_tracks_csv(const std::filesystem::path& file);
std::vector<Landmark> read_landmarks_csv(const std::filesystem::path& file);

}  // namespace sb
