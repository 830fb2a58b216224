// Accuracy and consistency metrics of an estimated trajectory against ground truth: ATE, RPE over
// travelled-distance segments, and NEES from per-pose covariances.
//
// Inputs are "matched" trajectories: est[i] and gt[i] belong to the same instant (see
// alignment.h's associate), est already aligned into the truth's world frame.
//
// ERROR CONVENTION (the filter's error state; stated here once, the covariance file follows it):
//   attitude  δθ = Log(R_estᵀ·R_true)   body frame, right perturbation R_true = R_est·Exp(δθ)
//   position  δp = p_true − p_est       world frame
//   covariance order [δθ, δp] (6×6).
// ATE: per pose ‖p_true − p_est‖ (m) and ‖δθ‖ (deg); RMSE, mean, median and max over the poses.
// RPE (rpg_trajectory_evaluation / ov_eval style): for each start pose i, the first pose j with
// travelled truth distance d(j) − d(i) ≥ L; the relative-pose error E = (T_gt,i⁻¹T_gt,j)⁻¹ ·
// (T_est,i⁻¹T_est,j) gives the translation error ‖t_E‖ (m) and rotation error ∠R_E (deg).
// NEES: e = [δθ, δp]; orientation eθᵀP_θθ⁻¹eθ (3 DoF), position e_pᵀP_pp⁻¹e_p (3 DoF) and the full
// pose eᵀP⁻¹e (6 DoF). A consistent filter gives mean NEES ≈ DoF (bounds: chi2.h).
#pragma once

#include <vector>

#include "spherebench/eval/alignment.h"
#include "spherebench/eval/chi2.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"

namespace sb::eval {

// [δθ, δp] of the convention above.
Vec6 pose_error(const Transform& T_world_est, const Transform& T_world_true);

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, max = 0.0;  // NaN when count is 0
};
ErrorStats error_stats(const std::vector<double>& values);

struct AteResult {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<double> translation_error_m;  // per matched pose
  std::vector<double> rotation_error_deg;   // per matched pose
};
AteResult compute_ate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt);

struct RpeSegment {
  double length_m = 0.0;
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<std::size_t> start;                // index of each segment's first pose
  std::vector<double> translation_error_m;       // per segment
  std::vector<double> rotation_error_deg;        // per segment
};
// Cumulative travelled distance of the truth positions, d[0] = 0.
std::vector<double> travelled_distance(const std::vector<StampedPose>& gt);
// 10, 20, 30, 40 and 50 % of `length_m`, each rounded to 2 significant digits; empty when the
// length is 0.
std::vector<double> default_rpe_lengths(double length_m);
std::vector<RpeSegment> compute_rpe(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                    const std::vector<double>& lengths_m);

struct NeesSample {
  double orientation = 0.0;  // 3 DoF
  double position = 0.0;     // 3 DoF
  double pose = 0.0;         // 6 DoF
};
NeesSample pose_nees(const Transform& T_world_est, const Transform& T_world_true, const Mat6& P_dtheta_dp);

// The covariance of the error of an estimate mapped by `a`: δθ (body frame) is unchanged and
// δp_world becomes scale·R·δp.
Mat6 align_covariance(const Alignment& a, const Mat6& P_dtheta_dp);

struct NeesStats {
  int dof = 0;
  std::size_t count = 0;
  double mean = 0.0;
  Chi2Interval per_pose_95;      // the 95 % interval of one χ²(dof) sample
  double fraction_inside = 0.0;  // of the poses, inside per_pose_95
};
struct NeesResult {
  std::vector<NeesSample> per_pose;  // per matched pose; NaN where no covariance was given
  NeesStats orientation, position, pose;
};
// cov[i] is the covariance of est[i] (nullptr: none). est is aligned by `a` (the covariances are
// mapped with it).
NeesResult compute_nees(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                        const std::vector<const Mat6*>& cov, const Alignment& a);

}  // namespace sb::eval
