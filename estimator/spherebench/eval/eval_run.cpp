#include "spherebench/eval/eval_run.h"

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "spherebench/eval/eval_report.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"

namespace sb::eval {

EvalResult run_eval(const EvalRunOptions& options, std::ostream& summary, std::ostream& warnings) {
  EvalInputs inputs;
  inputs.gt_path = options.gt_path.string();
  inputs.est_path = options.est_path.string();
  inputs.covariance_path = options.covariance_path.string();
  inputs.options = options.evaluation;
  inputs.repeats = options.repeats;
  const TrajectoryRead gt_read = read_trajectory(options.gt_path, options.repeats);
  const TrajectoryRead est_read = read_trajectory(options.est_path, options.repeats);
  inputs.gt_format = gt_read.format;
  inputs.est_format = est_read.format;
  inputs.gt_read = gt_read.report;
  inputs.est_read = est_read.report;
  for (const ReadReport* r : {&gt_read.report, &est_read.report}) {
    for (const std::string& w : read_warnings(*r)) {
      warnings << "spherebench eval: warning: " << w << " (--strict refuses such files)\n";
    }
  }
  const std::vector<StampedPose>& gt = gt_read.poses;
  const std::vector<StampedPose>& est = est_read.poses;
  std::optional<std::vector<PoseCovariance>> covariances;
  if (!options.covariance_path.empty()) covariances = read_pose_covariance_csv(options.covariance_path);
  const EvalResult result = evaluate(est, gt, covariances ? &*covariances : nullptr, options.evaluation);
  write_eval_outputs(options.output_dir, inputs, gt, result);
  summary << format_eval_summary(inputs, result) << "-> " << options.output_dir.string() << "\n";
  return result;
}

}  // namespace sb::eval
