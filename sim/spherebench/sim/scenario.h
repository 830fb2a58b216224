// A simulator scenario: which scene, rig, rates, motion, rendering, noise, landmarks and outputs,
// read strictly from YAML (scenarios/*.yaml; seeker_omni4_room.yaml is the default and documents
// every key).
//
// Keys (required: name, scene, rig, trajectory.kind; everything else has the default shown):
//   name: string of [A-Za-z0-9_.-]          seed: uint64 (0)
//   scene: room | corridor | hall | tiles | plain →  models/<scene>.xml under ScenarioDirs::models_dir
//                                              (the file is not required to exist here)
//   rig: a preset name (rigs/<name>/camchain-imucam.yaml) or a Kalibr camchain path, relative to
//        the scenario file's folder
//   imu: Kalibr imu.yaml path relative to the scenario file (default: the preset's imu.yaml, or
//        imu.yaml beside a camchain file)
//   camera_rate_hz (20), imu_rate_hz (the imu.yaml update_rate): each must give an integer period
//        in ns (1e9 / rate exactly: 20, 200, 400 Hz yes, 30 Hz no)
//   clearance_m (≥ 0, 0.1): every camera centre stays this far from the scene's geometry, and
//        inside a closed scene, along the whole trajectory (render/clearance.h; checked before
//        anything is written, unless spherebench sim --allow-collisions)
//   trajectory: kind circle | figure8 | lissajous | waypoints;
//        parametric kinds: duration_s (> 0), static_start_s (≥ 0), centre_m, amplitude_m (≥ 0),
//        frequency_hz (≥ 0), phase_rad, attitude_amplitude_deg (≥ 0), attitude_frequency_hz (≥ 0),
//        each vector [x, y, z] (attitude: [roll, pitch, yaw]); degrees become radians
//        (attitude_amplitude_rad may be given instead, as the echo does, for a lossless reload);
//        waypoints: static_start_s and waypoints: ≥ 4 of {t_s, p_m: [x, y, z], rpy_deg: [r, p, y]}
//        (or rpy_rad),
//        t_s from the start of the motion, the first 0, strictly increasing; duration_s is the
//        last t_s (giving it is an error, as are the parametric keys)
//   render: supersample (int 1–4, 2), brightness (> 0, 1.0), brightness_schedule: [{t_s, gain > 0}]
//        with strictly increasing t_s ≥ 0 (seconds from the start of the sequence, i.e. of the
//        static phase); see brightness_at(); camera_gains: [gain > 0 per camera] (empty: all 1),
//        one per rig camera, a fixed exposure factor of each camera on top of brightness_at()
//   noise: pixel_sigma_px (≥ 0, 0.0: tracks are exact truth), imu (bool, true: add Kalibr noise)
//   landmarks: count (int ≥ 0, 2000), min_depth_m (> 0, 0.1), max_depth_m (> min, 50)
//   output: images (bool, true; false: tracks only, nothing rendered), depth (bool, true), masks
//        (bool, true), rgb (bool, false)
//   software: string (ignored; the echo in sim.yaml records the versions here)
//   cameras: sensor effects, each one value or one per camera (camera_effects.h): timeshift_cam_imu_s
//        (the rig's), frame_jitter_s (0), exposure_s (0), blur_samples (5), line_delay_s (the rig's,
//        or 0), shutter_bands (16), vignetting (0), auto_exposure: {target_mean, time_constant_s,
//        min_gain, max_gain} (off)
//   faults: imu: {duplicate_at_s, out_of_order_at_s, nan_at_s, gaps, saturation}, cameras: [{camera,
//        dropped_at_s, dead, black_at_s, saturated_at_s, delay_s}] (none; faults.h)
// Unknown or repeated keys are errors. Every problem is an InputError "<file>: <section.key>: <what
// was expected>"; a bad rig or imu file reports that file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/core/rig/rig.h"
#include "spherebench/motion/motion_types.h"
#include "spherebench/sim/camera_effects.h"
#include "spherebench/sim/faults.h"

namespace sb::sim {

// The shipped scenes, in a fixed order: room (6 × 5 × 3 m, centred at the origin, floor z = 0),
// corridor (20 m along x, 2 m wide, 2.5 m high), hall (30 × 20 × 8 m), tiles (the room's geometry
// with repeated texture: a checkerboard floor and walls that repeat one tile every 0.4 m), plain
// (the room's geometry with plain walls and ceiling: texture only on the floor and furniture).
const std::vector<std::string>& scene_names();
bool is_scene_name(const std::string& name);
// models_dir/<name>.xml; InputError for an unknown name (listing the known ones).
std::filesystem::path scene_model_file(const std::filesystem::path& models_dir, const std::string& name);

// Where preset names and scene names resolve.
struct ScenarioDirs {
  std::filesystem::path rigs_dir;    // rigs/<preset>/{camchain-imucam.yaml, imu.yaml}
  std::filesystem::path models_dir;  // models/<scene>.xml
};

using BrightnessKey = GainKey;  // camera_effects.h

struct RenderSettings {
  int supersample = 2;    // k × k samples per output pixel
  double brightness = 1.0;
  std::vector<BrightnessKey> brightness_schedule;  // empty: constant gain 1
  std::vector<double> camera_gains;  // per rig camera, multiplies brightness_at(); empty: all 1
};

struct NoiseSettings {
  double pixel_sigma_px = 0.0;  // for consumers of tracks.csv; the truth tracks are exact
  bool imu = true;              // add Kalibr white noise and bias random walk to imu0/data.csv
};

struct LandmarkSettings {
  int count = 2000;
  double min_depth_m = 0.1;   // a landmark is observed only at ranges in [min, max]
  double max_depth_m = 50.0;
};

struct OutputSettings {
  bool images = true;  // false: tracks only (no images rendered or listed; for back-end studies)
  bool depth = true;  // camK/depth/<t_ns>.pfm
  bool masks = true;  // camK/mask/<t_ns>.png
  bool rgb = false;   // camK/rgb/<t_ns>.png (8-bit BGR) beside the gray data/ images
};

struct Scenario {
  std::string source;  // the file (or source name) it was read from
  std::string name;
  std::uint64_t seed = 0;
  std::string scene;
  std::filesystem::path scene_file;  // models_dir/<scene>.xml
  std::string rig_preset;            // the preset name; empty when `rig` named a file
  std::filesystem::path rig_file;    // the camchain actually read
  bool imu_explicit = false;         // `imu` was given
  std::filesystem::path imu_file;    // the imu.yaml actually read
  Rig rig;
  ImuNoise imu;  // from imu_file, with rate_hz = imu_rate_hz (the rate the data is written at)
  double camera_rate_hz = 20.0;
  TimeNs camera_period_ns = 50'000'000;
  double imu_rate_hz = 200.0;
  TimeNs imu_period_ns = 5'000'000;
  double clearance_m = 0.1;
  TrajectorySpec trajectory;
  RenderSettings render;
  NoiseSettings noise;
  LandmarkSettings landmarks;
  OutputSettings output;
  bool effects_explicit = false;  // the scenario has a `cameras:` section
  CameraEffects effects;  // one entry per rig camera (camera_effects.h)
  Faults faults;          // faults.h
};

Scenario load_scenario(const std::filesystem::path& file, const ScenarioDirs& dirs);
// `source` names the text in messages; relative rig/imu paths resolve against `base_dir`.
Scenario parse_scenario(const std::string& text, const std::string& source,
                        const std::filesystem::path& base_dir, const ScenarioDirs& dirs);

// Flies another rig on the scenario (a study rig): the rig, and each camera's effects as the
// rig's camchain gives them (its clock offset and line delay). Per-camera settings written for
// the scenario's own cameras (a `cameras:` section, render.camera_gains, camera faults) cannot
// carry over to a rig of another camera count: an InputError naming the scenario and the key.
void use_rig(Scenario& scenario, const Rig& rig);

// The resolved scenario as YAML that parse_scenario accepts again (rig and imu files as absolute
// paths, presets by name; every number shortest round-trip; attitude angles in radians, so that reloading it
// gives the same values bit for bit), with `software: <software_versions>` and comments giving the
// source, the resolved files and the periods.
std::string format_scenario_echo(const Scenario& scenario, const std::string& software_versions);

// Render brightness at time t_s from the start of the sequence: brightness × gain(t), the gain
// interpolated linearly between schedule keys and held before the first and after the last.
double brightness_at(const RenderSettings& render, double t_s);
// The fixed exposure factor of rig camera `cam` (1 when camera_gains is empty).
double camera_gain(const RenderSettings& render, std::size_t cam);

// 1e9 / rate_hz as an exact integer number of ns; false when it is not one (or rate_hz ≤ 0).
bool exact_period_ns(double rate_hz, TimeNs* period_ns);

}  // namespace sb::sim
