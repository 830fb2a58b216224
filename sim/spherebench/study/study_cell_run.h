// Running one study cell (study_cells.h) in its folder, and reading back what a run left there.
// A cell's folder holds inputs.yaml (study_cells.h), cell.yaml (status: ok, or failed with the
// error), metrics.yaml (the cell's deterministic figures, `key: value` with shortest round-trip
// numbers; results.csv is built from these texts, so a cell read back gives the same bytes as one
// just run), timing.yaml (wall seconds and time per frame: machine-dependent, kept apart) and the
// computation's own files:
//   coverage   coverage.yaml, coverage.csv, coverage.png, summary.txt (vio/pipeline/coverage_outputs.h)
//   sequence   rig-camchain.yaml (the rig flown), seq/ (a spherebench sim output, without depth,
//              mask and RGB images), summary.txt
//   estimator  vio/ (a spherebench vio output: trajectory, NEES, timing, eval/ plots), summary.txt,
//              warnings.txt
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "spherebench/study/study_cells.h"
#include "spherebench/study/study_config.h"

namespace sb::study {

struct CellTiming {
  double seconds = 0.0;            // wall time of the cell's run
  double frame_median_ms = -1.0;   // estimator: front-end + filter per frame, median (< 0: none)
  double frontend_median_ms = -1.0;
  double filter_median_ms = -1.0;
};

struct CellResult {
  std::string id;
  StudyCell cell;
  bool ok = false;
  bool skipped = false;  // finished before with the same inputs
  bool missing = false;  // never ran (or ran with other inputs): collect only
  std::string error;
  std::vector<std::pair<std::string, std::string>> metrics;  // metrics.yaml, in order
  CellTiming timing;

  // The metric's value; NaN when absent.
  double metric(const std::string& key) const;
  // Its text as in metrics.yaml; empty when absent.
  const std::string& metric_text(const std::string& key) const;
};

struct CellRunContext {
  const StudyConfig* study = nullptr;
  const std::vector<StudyCell>* cells = nullptr;
  std::filesystem::path output_dir;
  std::string program;  // "spherebench <version>": recorded in the sequences' sim.yaml
  bool force = false;
};

// Runs cells[index] unless it finished before with the same inputs (then it is read back and
// marked skipped). Never throws for the cell's own failure: that is recorded in cell.yaml and in
// the result. An estimator cell whose sequence cell has not finished fails saying so.
CellResult run_cell(const CellRunContext& context, std::size_t index);

// What cells[index]'s folder holds: ok with its metrics when cell.yaml says ok and inputs.yaml
// matches; failed with the recorded error; else missing.
CellResult read_cell(const std::filesystem::path& output_dir, const StudyCell& cell);

}  // namespace sb::study
