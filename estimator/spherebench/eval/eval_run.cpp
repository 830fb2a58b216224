#include "spherebench/eval/eval_run.h"

#include <optional>
#include <ostream>
#include <vector>

#include "spherebench/eval/eval_report.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"

namespace sb::eval {

EvalResult run_eval(const EvalRunOptions& options, std::ostream& summary) {
  EvalInputs inputs;
  inputs.gt_path = options.gt_path.string();
  inputs.est_path = options.est_path.string();
  inputs.covariance_path = options.covariance_path.string();
  inputs.options = options.evaluation;
  const std::vector<StampedPose> gt = read_trajectory(options.gt_path, &inputs.gt_format);
  const std::vector<StampedPose> est = read_trajectory(options.est_path, &inputs.est_format);
  std::optional<std::vector<PoseCovariance>> covariances;
  if (!options.covariance_path.empty()) covariances = read_pose_covariance_csv(options.covariance_path);
  const EvalResult result = evaluate(est, gt, covariances ? &*covariances : nullptr, options.evaluation);
  write_eval_outputs(options.output_dir, inputs, gt, result);
  summary << format_eval_summary(inputs, result) << "-> " << options.output_dir.string() << "\n";
  return result;
}

}  // namespace sb::eval
