// One evaluation of an estimated trajectory against ground truth, as `spherebench eval` runs it:
// associate by time, align (alignment.h), then ATE, RPE and — when per-pose covariances are given
// — NEES (metrics.h). Covariances are matched to estimate poses by exact timestamp.
#pragma once

#include <vector>

#include "spherebench/eval/alignment.h"
#include "spherebench/eval/metrics.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"

namespace sb::eval {

struct EvalOptions {
  AlignMode align = AlignMode::posyaw;
  double max_dt_s = 0.02;
  std::vector<double> rpe_lengths_m;  // empty: default_rpe_lengths of the matched truth's length
};

struct EvalResult {
  std::size_t est_poses = 0, gt_poses = 0;
  std::vector<PosePair> pairs;
  Alignment alignment;
  std::vector<StampedPose> est_aligned;  // every estimate pose, aligned
  std::vector<StampedPose> est_matched;  // aligned, one per pair
  std::vector<StampedPose> gt_matched;   // one per pair
  double gt_length_m = 0.0;              // travelled distance of gt_matched
  AteResult ate;
  std::vector<RpeSegment> rpe;
  bool has_nees = false;
  std::size_t covariances = 0;  // rows in the covariance file
  NeesResult nees;              // when has_nees
};

// No association at all is an InputError (it names max_dt and both time ranges); so is a
// covariance file none of whose timestamps is an estimate's. `covariances` may be null.
EvalResult evaluate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                    const std::vector<PoseCovariance>* covariances, const EvalOptions& options);

}  // namespace sb::eval
