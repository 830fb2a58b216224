// The cells of a study (study_config.h): independent, deterministic jobs, each with its own folder
// OUT/cells/<id>/ and the text of everything its result depends on (its inputs.yaml).
//   coverage/<rig>                          static triangulation coverage of a rig
//   sequence/<scenario>/<rig>/seed<k>       the scenario flown with the rig's full camera set
//                                           (shared by the study rigs differing only in their
//                                           camera subset; named after the first of them)
//   vio/<variant>/<rig>/<scenario>/seed<k>  an estimator variant on that sequence (the rig's
//                                           cameras), evaluated against its truth
// Cells are listed coverage first, then sequences (scenario, rig, seed), then estimator cells
// (scenario, rig, variant, seed): the order of results.csv. An estimator cell depends on its
// sequence cell, whose inputs are part of its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/study/study_config.h"

namespace sb::study {

enum class CellKind { coverage, sequence, estimator };

const char* cell_kind_name(CellKind kind);

struct StudyCell {
  std::string id;
  CellKind kind = CellKind::coverage;
  std::size_t rig = 0;       // index into StudyConfig::rigs
  std::size_t scenario = 0;  // sequence, estimator: index into StudyConfig::scenarios
  std::size_t variant = 0;   // estimator: index into StudyConfig::variants
  std::uint64_t seed = 0;    // sequence, estimator
  std::size_t sequence = 0;  // estimator: index of its sequence cell in the plan
  std::string inputs;        // the text of inputs.yaml
};

std::vector<StudyCell> plan_cells(const StudyConfig& study);

// OUT/cells/<id>
std::filesystem::path cell_dir(const std::filesystem::path& output_dir, const StudyCell& cell);

// The FNV-1a hash of `bytes` as 16 hex digits: how inputs.yaml records files' contents.
std::string fnv1a_hex(const std::string& bytes);

}  // namespace sb::study
