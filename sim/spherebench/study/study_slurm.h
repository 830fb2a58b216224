// Submitting a study's cells to Slurm as job arrays, one array task per cell: OUT/slurm/ gets the
// cell lists and batch scripts, and `sbatch` submits them — the sequence and coverage cells first,
// then the estimator cells as a second array that starts after the first has ended
// (--dependency=afterany). Each task runs `spherebench study STUDY -o OUT --cell ID`; the cells'
// folders then hold what `collect_study` (study_run.h) merges. Cells that finished before with the
// same inputs are not submitted (force: all, and the tasks redo them). Logs: OUT/slurm/logs/.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "spherebench/study/study_cells.h"
#include "spherebench/study/study_config.h"
#include "spherebench/study/study_run.h"

namespace sb::study {

struct SlurmOptions {
  std::filesystem::path program;         // the spherebench executable the tasks run
  std::vector<std::string> sbatch_args;  // more sbatch options, e.g. --partition=debug
  int cpus_per_task = 1;
  bool wait = false;  // block until the arrays have ended (sbatch --wait)
};

struct SlurmArray {
  std::filesystem::path script, cell_list;
  std::size_t cells = 0;
  std::string job_id;
};

struct SlurmSubmission {
  std::vector<SlurmArray> arrays;  // the submitted ones (none when every cell had finished)
  bool all_succeeded = true;       // with wait: whether the last array's tasks all exited 0
};

// The batch script of one array over the cells listed (one id per line) in `cell_list`.
std::string format_batch_script(const StudyConfig& study, const StudyRunOptions& run, const SlurmOptions& slurm,
                                const std::filesystem::path& cell_list, std::size_t cells, const std::string& job_name);

// Writes the scripts and submits them; what sbatch printed and the job ids go to `log`. An
// InputError when sbatch is missing or refuses a submission (with its message).
SlurmSubmission submit_study_to_slurm(const StudyConfig& study, const StudyRunOptions& run, const SlurmOptions& slurm,
                                      std::ostream& log);

}  // namespace sb::study
