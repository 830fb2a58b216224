// libFuzzer target: the evaluation's trajectory reader, sb::eval::read_trajectory
// (eval/trajectory.h), on the input written as a trajectory file (format detected by content:
// EuRoC ground truth, TUM-VI mocap or TUM text), under both RepeatedStamps policies. Seeds: the TUM
// trajectories of tests/eval/data/, and heads of ../shared's EuRoC ground truth, its TUM export and
// the TUM-VI mocap table.
//
// Oracles (trajectory.h): kept timestamps strictly increase, poses are finite rigid transforms, and
// write_tum_trajectory then read_trajectory gives back the timestamps and positions bit for bit
// and the rotations to rounding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/eval/trajectory.h"

namespace {

constexpr const char* kTarget = "trajectory";

std::optional<sb::eval::TrajectoryRead> read(const std::filesystem::path& file, sb::RepeatedStamps repeats) {
  try {
    return sb::eval::read_trajectory(file, repeats);
  } catch (const sb::InputError&) {
    return std::nullopt;
  }
}

void check_poses(const sb::eval::TrajectoryRead& r) {
  sb::fuzz::check(!r.poses.empty(), kTarget, "accepted a file without poses");
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const sb::eval::StampedPose& p = r.poses[i];
    sb::fuzz::check(p.t_ns >= 0, kTarget, "negative timestamp kept");
    sb::fuzz::check(i == 0 || p.t_ns > r.poses[i - 1].t_ns, kTarget, "kept timestamps do not increase");
    sb::fuzz::check(p.T_world_body.matrix().allFinite(), kTarget, "non-finite pose kept");
    const sb::Mat3 R = p.T_world_body.linear();
    const double err = (R.transpose() * R - sb::Mat3::Identity()).cwiseAbs().maxCoeff();
    sb::fuzz::check(err < 1e-9 && R.determinant() > 0.0, kTarget, "rotation is not a rotation");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = sb::fuzz::scratch() / "trajectory.txt";
  static const std::filesystem::path written = sb::fuzz::scratch() / "written.tum";
  sb::fuzz::write_file(file, data, size);
  const auto skip = read(file, sb::RepeatedStamps::skip);
  const auto refuse = read(file, sb::RepeatedStamps::refuse);
  if (refuse) {
    check_poses(*refuse);
    sb::fuzz::check(skip.has_value() && skip->poses.size() == refuse->poses.size(), kTarget,
                    "skip and refuse disagree on a file without repeats");
  }
  if (!skip) return 0;
  check_poses(*skip);
  sb::eval::write_tum_trajectory(written, skip->poses);
  std::optional<sb::eval::TrajectoryRead> again;
  try {
    again = sb::eval::read_trajectory(written, sb::RepeatedStamps::refuse);
  } catch (const sb::InputError& e) {
    sb::fuzz::broken(kTarget, std::string("the written TUM trajectory does not read back: ") + e.what());
  }
  sb::fuzz::check(again->format == sb::eval::TrajectoryFormat::tum, kTarget, "written file not detected as TUM");
  sb::fuzz::check(again->poses.size() == skip->poses.size(), kTarget, "pose count changes on write -> read");
  for (std::size_t i = 0; i < skip->poses.size(); ++i) {
    const sb::eval::StampedPose& a = skip->poses[i];
    const sb::eval::StampedPose& b = again->poses[i];
    sb::fuzz::check(a.t_ns == b.t_ns, kTarget,
                    "timestamp changes on write -> read: " + std::to_string(a.t_ns) + " -> " + std::to_string(b.t_ns));
    sb::fuzz::check(a.T_world_body.translation() == b.T_world_body.translation(), kTarget,
                    "position changes on write -> read");
    const double dr = (a.T_world_body.linear() - b.T_world_body.linear()).cwiseAbs().maxCoeff();
    sb::fuzz::check(dr < 1e-12, kTarget, "rotation changes by " + std::to_string(dr) + " on write -> read");
  }
  return 0;
}
