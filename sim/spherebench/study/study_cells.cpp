#include "spherebench/study/study_cells.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

#include "spherebench/core/io/yaml_writer.h"

namespace sb::study {
namespace {

std::string cameras_text(const std::vector<int>& cameras) {
  std::string s = "[";
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(cameras[i]);
  }
  return s + "]";
}

std::string coverage_inputs(const StudyRig& rig, const CoverageOptions& o) {
  std::ostringstream y;
  y << "kind: coverage\nrig: " << yaml_quoted(rig.name) << "\nrig_source: " << yaml_quoted(rig.rig)
    << "\nrig_definition_fnv1a: \"" << fnv1a_hex(rig.definition) << "\"\ncameras: " << cameras_text(rig.cameras)
    << "\ndepth_m: " << yaml_number(o.depth_m) << "\npixel_sigma_px: " << yaml_number(o.pixel_sigma_px)
    << "\nmin_parallax_deg: " << yaml_number(o.min_parallax_deg) << "\ncell_deg: " << yaml_number(o.cell_deg)
    << "\nhorizon_step_deg: " << yaml_number(o.horizon_step_deg) << "\n";
  return y.str();
}

std::string sequence_inputs(const StudyRig& rig, const StudyScenario& scenario, std::uint64_t seed, bool depth) {
  std::ostringstream y;
  y << "kind: sequence\nscenario: " << yaml_quoted(scenario.name) << "\nscenario_file: "
    << yaml_quoted(scenario.file.filename().string()) << "\nscenario_fnv1a: \"" << fnv1a_hex(scenario.text)
    << "\"\nrig_source: " << yaml_quoted(rig.rig) << "\nrig_definition_fnv1a: \"" << fnv1a_hex(rig.definition)
    << "\"\nseed: " << seed << "\n";
  if (depth) y << "depth: true\n";
  return y.str();
}

std::string estimator_inputs(const StudyRig& rig, const StudyVariant& v, const StudyCell& sequence) {
  std::ostringstream y;
  y << "kind: estimator\nvariant: " << yaml_quoted(v.name) << "\nmode: " << variant_mode_name(v.mode) << "\nset: [";
  for (std::size_t i = 0; i < v.overrides.size(); ++i) y << (i ? ", " : "") << yaml_quoted(v.overrides[i]);
  y << "]\n";
  if (v.pixel_sigma_px) y << "pixel_sigma_px: " << yaml_number(*v.pixel_sigma_px) << "\n";
  y << "rig: " << yaml_quoted(rig.name) << "\ncameras: " << cameras_text(rig.cameras)
    << "\nsequence: " << yaml_quoted(sequence.id) << "\nsequence_inputs_fnv1a: \"" << fnv1a_hex(sequence.inputs)
    << "\"\nseed: " << sequence.seed << "\n";
  return y.str();
}

}  // namespace

const char* cell_kind_name(CellKind kind) {
  switch (kind) {
    case CellKind::coverage: return "coverage";
    case CellKind::sequence: return "sequence";
    case CellKind::estimator: return "estimator";
  }
  return "?";
}

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char hex[32];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::vector<StudyCell> plan_cells(const StudyConfig& study) {
  std::vector<StudyCell> cells;
  if (study.coverage) {
    for (std::size_t r = 0; r < study.rigs.size(); ++r) {
      StudyCell c;
      c.id = "coverage/" + study.rigs[r].name;
      c.kind = CellKind::coverage;
      c.rig = r;
      c.inputs = coverage_inputs(study.rigs[r], study.coverage_options);
      cells.push_back(std::move(c));
    }
  }
  // One sequence per scenario, seed and distinct full rig, named after its first study rig.
  std::vector<std::size_t> owner(study.rigs.size());
  std::map<std::string, std::size_t> first_with_definition;
  for (std::size_t r = 0; r < study.rigs.size(); ++r) {
    owner[r] = first_with_definition.emplace(study.rigs[r].definition, r).first->second;
  }
  std::map<std::tuple<std::size_t, std::size_t, std::uint64_t>, std::size_t> sequence_of;
  for (std::size_t s = 0; s < study.scenarios.size(); ++s) {
    for (std::size_t r = 0; r < study.rigs.size(); ++r) {
      if (owner[r] != r) continue;
      for (const std::uint64_t seed : study.seeds) {
        StudyCell c;
        c.id = "sequence/" + study.scenarios[s].name + "/" + study.rigs[r].name + "/seed" + std::to_string(seed);
        c.kind = CellKind::sequence;
        c.rig = r;
        c.scenario = s;
        c.seed = seed;
        c.inputs = sequence_inputs(study.rigs[r], study.scenarios[s], seed, study.needs_depth());
        sequence_of[{s, r, seed}] = cells.size();
        cells.push_back(std::move(c));
      }
    }
  }
  for (std::size_t s = 0; s < study.scenarios.size(); ++s) {
    for (std::size_t r = 0; r < study.rigs.size(); ++r) {
      for (std::size_t v = 0; v < study.variants.size(); ++v) {
        for (const std::uint64_t seed : study.seeds) {
          StudyCell c;
          c.id = "vio/" + study.variants[v].name + "/" + study.rigs[r].name + "/" + study.scenarios[s].name + "/seed" +
                 std::to_string(seed);
          c.kind = CellKind::estimator;
          c.rig = r;
          c.scenario = s;
          c.variant = v;
          c.seed = seed;
          c.sequence = sequence_of.at({s, owner[r], seed});
          c.inputs = estimator_inputs(study.rigs[r], study.variants[v], cells[c.sequence]);
          cells.push_back(std::move(c));
        }
      }
    }
  }
  return cells;
}

std::filesystem::path cell_dir(const std::filesystem::path& output_dir, const StudyCell& cell) {
  return output_dir / "cells" / cell.id;
}

}  // namespace sb::study
