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
//     - name: random7             # or a seeded random rig (core/rig/random_rig.h):
//       random: {seed: 7, min_cameras: 1, max_cameras: 6, min_baseline_m: 0.03, max_baseline_m: 0.5,
//                min_width_px: 320, max_width_px: 1280}  # seed required; the rest RandomRigSpec's
//   scenarios:                    # optional: sequence cells, each rig flying each scenario per seed
//     - name: room                # [A-Za-z0-9_-]+, unique
//       file: ../seeker_omni4_room.yaml   # a scenario file (relative: to the study file): its scene,
//                                 # trajectory, rates, IMU, render and landmark settings; its rig is
//                                 # replaced by the study rig's full camera set (a subset rig shares
//                                 # the sequence of its full rig), its seed by the study's; no depth,
//                                 # mask or RGB images are written (the estimator reads none)
//   seeds: [1, 2, 3]              # with scenarios: distinct uint64 seeds (default [1])
//   variants:                     # with scenarios, at least one: the estimator on every sequence
//     - name: hofa                # [A-Za-z0-9_-]+, unique
//       mode: images              # images (spherebench vio: the front-end on the images),
//                                 # truth_features (vio --truth-features: the back-end alone) or
//                                 # track (spherebench track --poses truth: the front-end alone,
//                                 # against the rendered depth, which the sequences then write)
//       set: [frontend.kind=hofa] # optional: configuration overrides (vio --set), in order
//       pixel_sigma_px: 1         # optional, truth_features only: the tracks' pixel noise
//   ratios:                       # optional, with scenarios: the ATE of one rig over another's
//     - {name: seeker, rig: seeker_omni4, baseline: seeker_stereo}   # per scenario, variant, seed
// A rig with a camera subset runs the estimator on those cameras of the full rig's sequence
// (vio --cameras).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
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
  Rig full;                               // every camera of the rig file or ring (what a sequence renders)
  Rig loaded;                             // the rig, with the subset applied
};

struct StudyScenario {
  std::string name;
  std::filesystem::path file;  // resolved
  std::string text;            // the file's bytes
};

enum class VariantMode { images, truth_features, track };

struct StudyVariant {
  std::string name;
  VariantMode mode = VariantMode::images;
  std::vector<std::string> overrides;      // `section.key=value`
  std::optional<double> pixel_sigma_px;    // truth_features only
};

const char* variant_mode_name(VariantMode mode);

struct StudyRatio {
  std::string name;
  std::size_t rig = 0, baseline = 0;  // indices into StudyConfig::rigs
};

struct StudyConfig {
  std::filesystem::path file;
  std::string name;
  bool coverage = false;                  // the coverage section is present
  CoverageOptions coverage_options;
  std::vector<StudyRig> rigs;
  std::vector<StudyScenario> scenarios;   // empty: no sequence or estimator cells
  std::vector<std::uint64_t> seeds;       // with scenarios: at least one
  std::vector<StudyVariant> variants;     // with scenarios: at least one
  std::vector<StudyRatio> ratios;

  // A track variant needs the rendered depth of its sequences.
  bool needs_depth() const;
};

// `rigs_dir`: where preset names resolve (DataDirs::rigs).
StudyConfig load_study(const std::filesystem::path& file, const std::filesystem::path& rigs_dir);

}  // namespace sb::study
