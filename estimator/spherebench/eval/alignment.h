// Associating an estimated trajectory with ground truth by timestamp, and aligning the estimate's
// frame to the ground truth's (OpenVINS ov_eval's modes).
//
// associate: for each estimate pose, the ground-truth pose nearest in time, kept when it is within
// max_dt_s (ties go to the earlier truth pose; a truth pose may serve several estimates).
//
// An Alignment maps estimate-world coordinates into truth-world coordinates:
//   p_gt ≈ scale·R·p_est + t,   R_world_body_gt ≈ R·R_world_body_est.
// It is fitted to the associated positions only, by least squares:
//   se3     rotation + translation (Umeyama without scale), needs ≥ 3 poses
//   sim3    rotation + translation + scale (Umeyama), needs ≥ 3 poses
//   posyaw  rotation about world z + translation (closed form), the 4 DoF a VIO cannot observe;
//           roll and pitch errors stay in the estimate. Needs ≥ 2 poses
//   none    identity
#pragma once

#include <string_view>
#include <vector>

#include "spherebench/eval/trajectory.h"

namespace sb::eval {

enum class AlignMode { se3, sim3, posyaw, none };
std::string_view to_string(AlignMode mode);
// "se3", "sim3", "posyaw" or "none"; anything else is an InputError.
AlignMode parse_align_mode(std::string_view text);

struct PosePair {
  std::size_t est = 0;  // index into the estimate
  std::size_t gt = 0;   // index into the ground truth
};

// Both trajectories must be sorted by time (the readers guarantee it).
std::vector<PosePair> associate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                double max_dt_s = 0.02);

struct Alignment {
  AlignMode mode = AlignMode::none;
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double scale = 1.0;

  Vec3 apply(const Vec3& p_est) const { return scale * (R * p_est) + t; }
  StampedPose apply(const StampedPose& pose) const;
  std::vector<StampedPose> apply(const std::vector<StampedPose>& poses) const;
};

// Fits `mode` so that apply(p_est[i]) ≈ p_gt[i]. Too few poses, or a degenerate (all-equal) set
// for sim3, is an InputError.
Alignment align_positions(const std::vector<Vec3>& p_est, const std::vector<Vec3>& p_gt, AlignMode mode);
// The same on the associated poses of two trajectories.
Alignment align_trajectory(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                           const std::vector<PosePair>& pairs, AlignMode mode);

}  // namespace sb::eval
