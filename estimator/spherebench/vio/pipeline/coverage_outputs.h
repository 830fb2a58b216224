// The files of a coverage computation (triangulation/coverage.h), for `spherebench camera
// coverage` and the rig studies: coverage.yaml (the options, the fractions, the camera overlaps),
// coverage.csv (one row per sphere cell: azimuth, elevation, cameras seeing, predicted depth σ)
// and coverage.png (the equirectangular map: triangulated cells coloured by depth σ on a log
// scale from 1 % to 100 % of the depth, cells one camera sees grey, unseen black, the horizon
// dashed, the horizon fraction in the title), and the one-paragraph summary.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/triangulation/coverage.h"

namespace sb::vio {

struct CoverageRun {
  std::string rig_name;      // as given (preset or file)
  std::string cameras;       // the labels used, comma-separated
  CoverageOptions options;
  CoverageMap map;
};

// The whole command: the coverage of `rig` (only the cameras in `cameras` when not empty,
// select_cameras' checks), its three files in output_dir (created), the summary on `summary`.
CoverageRun run_coverage(const Rig& rig, const std::string& rig_name, const std::vector<int>& cameras,
                         const CoverageOptions& options, const std::filesystem::path& output_dir,
                         std::ostream& summary);

void write_coverage_yaml(const std::filesystem::path& file, const CoverageRun& run, const Rig& rig);
void write_coverage_csv(const std::filesystem::path& file, const CoverageRun& run);
void write_coverage_png(const std::filesystem::path& file, const CoverageRun& run);
void write_coverage_summary(std::ostream& out, const CoverageRun& run, const Rig& rig);

}  // namespace sb::vio
