// One evaluation run from files, as `spherebench eval` performs it: read the ground truth and the
// estimate (trajectory.h, any of its formats, file or dataset folder) and optionally the per-pose
// covariances (pose_covariance.h), evaluate (evaluation.h), write every output of eval_report.h
// into the output folder and print the human summary. Bad input is an InputError naming the file.
#pragma once

#include <filesystem>
#include <iosfwd>

#include "spherebench/core/io/read_report.h"
#include "spherebench/eval/evaluation.h"

namespace sb::eval {

struct EvalRunOptions {
  std::filesystem::path gt_path;          // file or dataset folder
  std::filesystem::path est_path;         // file or dataset folder
  std::filesystem::path covariance_path;  // empty: no covariances, no NEES
  std::filesystem::path output_dir;       // created
  EvalOptions evaluation;
  // Repeated timestamps: skip (keep the first, count the rest, one warning per file) or refuse.
  RepeatedStamps repeats = RepeatedStamps::skip;
};

// Writes the summary, ending with "-> <output_dir>", to `summary`, and one line per input file
// with skipped rows to `warnings`.
EvalResult run_eval(const EvalRunOptions& options, std::ostream& summary, std::ostream& warnings);

}  // namespace sb::eval
