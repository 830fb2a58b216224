// A study's report, from its cells' results (study_cell_run.h), in OUT:
//   results.csv        one row per cell in plan order: the cell's inputs (rig, cameras, scenario,
//                      seed, variant) and every deterministic metric; byte-identical however the
//                      cells ran (jobs, Slurm), as it is built from the cells' metrics.yaml texts
//   timing.csv         per cell: wall seconds and, for estimator cells, time per frame (front-end,
//                      filter, total medians): machine-dependent, hence apart
//   summary.md         coverage ranked per rig; per scenario and variant the rigs ranked by mean
//                      ATE with the seeds' spread, NEES, tracking-loss events and time per frame;
//                      the study's ATE ratios with their spread; failed and missing cells
//   ate.png            estimator cells: a panel per scenario (its own scale), the mean ATE per
//                      rig grouped by variant, with the seeds' min-max and each seed's value
//   time_per_frame.png estimator cells: median time per frame against camera count, per variant
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/study/study_cell_run.h"
#include "spherebench/study/study_config.h"

namespace sb::study {

std::string format_results_csv(const StudyConfig& study, const std::vector<CellResult>& cells);
std::string format_timing_csv(const StudyConfig& study, const std::vector<CellResult>& cells);
std::string format_summary_md(const StudyConfig& study, const std::vector<CellResult>& cells);

// Writes all of the above into output_dir.
void write_study_report(const StudyConfig& study, const std::vector<CellResult>& cells,
                        const std::filesystem::path& output_dir);

}  // namespace sb::study
