// A rig what-if study file (scenarios/studies/*.yaml): the rigs to compare and what to compute for
// each. Loaded and validated once (every failure an InputError naming the file and the field);
// unknown keys are errors.
//
//   name: paper_coverage          # [A-Za-z0-9_-]+: names the study in its outputs
//   coverage:                     # static triangulation coverage (vio/triangulation/coverage.h)
//     depth_m: 3                  # > 0
//     pixel_sigma_px: 1           # > 0
//     min_parallax_deg: 0.1       # [0, 90)
//   rigs:                         # at least one
//     - name: seeker_stereo       # [A-Za-z0-9_-]+, unique: the rig's label and folder name
//       rig: seeker_omni4         # preset name, or a Kalibr camchain path (relative: to the study file)
//       cameras: [0, 1]           # optional: a subset of the rig's cameras
//     - name: ring3               # or a parametric rig (core/rig/ring_rig.h) instead of `rig`:
//       ring: {cameras: 3, yaw_spacing_deg: 120, tilt_deg: 0, fov_deg: 200, radius_m: 0.05,
//              width_px: 640, height_px: 480}   # each key optional: RingRigSpec's defaults,
//                                               # yaw_spacing_deg defaulting to 360 / cameras
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/triangulation/coverage.h"

namespace sb::study {

struct StudyRig {
  std::string name;
  std::string rig;                        // as written, or the ring's spec as text
  std::filesystem::path camchain;         // resolved (empty for a parametric rig)
  std::string definition;                 // the camchain's bytes, or the ring's spec as text
  std::vector<int> cameras;               // empty: all
  Rig loaded;                             // the rig, with the subset applied
};

struct StudyConfig {
  std::filesystem::path file;
  std::string name;
  bool coverage = false;                  // the coverage section is present
  CoverageOptions coverage_options;
  std::vector<StudyRig> rigs;
};

// `rigs_dir`: where preset names resolve (DataDirs::rigs).
StudyConfig load_study(const std::filesystem::path& file, const std::filesystem::path& rigs_dir);

}  // namespace sb::study
