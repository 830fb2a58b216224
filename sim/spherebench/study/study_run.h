// Running a study (study_config.h) locally, or collecting what its cells left in OUT after they
// ran elsewhere (a Slurm job array: study_slurm.h). The cells (study_cells.h) run on `jobs`
// threads, sequences and coverage first, then the estimator cells on the finished sequences; a
// cell that finished before with the same inputs is skipped (force: redo every cell), a failed
// cell is recorded with its error and the others go on. The outputs do not depend on the job
// count. Then the report (study_report.h) in OUT: results.csv, timing.csv, summary.md and plots,
// and OUT/study.yaml recording the study file's absolute path (what `--collect OUT` reads).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "spherebench/study/study_cell_run.h"
#include "spherebench/study/study_cells.h"
#include "spherebench/study/study_config.h"

namespace sb::study {

struct StudyRunOptions {
  std::filesystem::path output_dir;
  int jobs = 1;
  bool force = false;
  std::string program;  // "spherebench <version>", recorded in the sequences
};

struct StudyResult {
  std::vector<CellResult> cells;  // in plan order (study_cells.h)
  int failed = 0, skipped = 0, missing = 0;

  // The cell with this id; throws std::out_of_range if there is none.
  const CellResult& cell(const std::string& id) const;
};

using StudyProgress = std::function<void(std::size_t done, std::size_t total, const CellResult& cell)>;

StudyResult run_study(const StudyConfig& study, const StudyRunOptions& options, const StudyProgress& progress = {});

// Runs one cell by id (what a Slurm array task does); the report is not written. Throws an
// InputError for an unknown id; the cell's own failure is in the result.
CellResult run_study_cell(const StudyConfig& study, const StudyRunOptions& options, const std::string& id);

// Reads every cell's folder and writes the report; cells that never ran count as missing.
StudyResult collect_study(const StudyConfig& study, const std::filesystem::path& output_dir);

// OUT/study.yaml: the study file a folder belongs to (written by run_study and the Slurm
// submission), for `--collect OUT`. An InputError naming the file when absent or malformed.
void write_study_record(const StudyConfig& study, const std::filesystem::path& output_dir);
std::filesystem::path recorded_study_file(const std::filesystem::path& output_dir);

}  // namespace sb::study
