// Writing an evaluation (evaluation.h) for people and for scripts:
//   eval.yaml                 every figure, machine-readable (doubles shortest-round-trip, NaN as .nan),
//                             and per input the rows skipped for a repeated timestamp
//   errors.csv                per matched pose: t_ns, translation error [m], rotation error [deg],
//                             and with covariances the orientation, position and pose NEES
//   aligned_trajectory.tum    every estimate pose, aligned into the truth frame (TUM text)
//   trajectory_xy.png         top view (x–y) of the truth and the aligned estimate
//   translation_error.png     translation error over time
//   nees.png                  with covariances: orientation, position and pose NEES over time
//                             against the per-pose 95 % χ² bounds (three stacked panels)
// and a short human summary (matched poses, alignment, ATE, RPE table, NEES vs bounds).
#pragma once

#include <filesystem>
#include <string>

#include "spherebench/eval/evaluation.h"

namespace sb::eval {

// Where the inputs came from and what their readers skipped, echoed in eval.yaml.
struct EvalInputs {
  std::string gt_path, est_path, covariance_path;  // covariance_path empty: none
  TrajectoryFormat gt_format = TrajectoryFormat::tum;
  TrajectoryFormat est_format = TrajectoryFormat::tum;
  RepeatedStamps repeats = RepeatedStamps::skip;  // how the trajectories were read
  ReadReport gt_read, est_read;                   // rows their readers skipped
  EvalOptions options;
};

void write_eval_yaml(const std::filesystem::path& file, const EvalInputs& inputs, const EvalResult& result);
void write_errors_csv(const std::filesystem::path& file, const EvalResult& result);
// The PNG figures above into `dir`; `gt` is the whole ground truth (drawn in the top view).
void write_eval_plots(const std::filesystem::path& dir, const std::vector<StampedPose>& gt, const EvalResult& result);
// Writes all the files above into `dir` (created).
void write_eval_outputs(const std::filesystem::path& dir, const EvalInputs& inputs,
                        const std::vector<StampedPose>& gt, const EvalResult& result);
std::string format_eval_summary(const EvalInputs& inputs, const EvalResult& result);

}  // namespace sb::eval
