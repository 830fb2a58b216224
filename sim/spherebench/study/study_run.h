// Running a study (study_config.h): its cells — one per rig and computation, each an independent,
// deterministic job with its own folder OUT/cells/<kind>/<rig>/ holding inputs.yaml (the record of
// everything the cell depends on: the options, the rig file's name and its bytes' FNV-1a hash, the
// camera subset), cell.yaml (status: ok or failed, with the error) and the computation's own files
// (coverage: coverage.yaml, coverage.csv, coverage.png).
//
// A rerun skips a cell whose cell.yaml says ok and whose inputs.yaml equals the one it would write
// (force: redo every cell); a failed cell is recorded with its error and the others go on. Cells
// run on `jobs` threads (each cell single-threaded); the outputs do not depend on the count.
// Then OUT/results.csv (one row per cell, in the study's order: the cell's inputs and every metric)
// and OUT/summary.md (the rigs ranked per metric, with links to their coverage maps).
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "spherebench/study/study_config.h"
#include "spherebench/vio/triangulation/coverage.h"

namespace sb::study {

struct StudyRunOptions {
  std::filesystem::path output_dir;
  int jobs = 1;
  bool force = false;
};

struct CellResult {
  std::string id;          // "coverage/<rig>"
  std::string kind;        // "coverage"
  const StudyRig* rig = nullptr;
  bool ok = false;
  bool skipped = false;    // finished before with the same inputs
  std::string error;
  // coverage
  double horizon_fraction = 0.0, horizon_median_depth_sigma_m = 0.0;
  double sphere_fraction = 0.0, sphere_seen_fraction = 0.0;
  double seconds = 0.0;    // wall time of the run (0 when skipped)
};

struct StudyResult {
  std::vector<CellResult> cells;
  int failed = 0, skipped = 0;
};

using StudyProgress = std::function<void(std::size_t done, std::size_t total, const CellResult& cell)>;

StudyResult run_study(const StudyConfig& study, const StudyRunOptions& options, const StudyProgress& progress = {});

// The text of results.csv and summary.md (written by run_study).
std::string format_results_csv(const StudyConfig& study, const StudyResult& result);
std::string format_summary_md(const StudyConfig& study, const StudyResult& result);

}  // namespace sb::study
