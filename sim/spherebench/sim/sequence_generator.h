// Generates a whole synthetic sequence from a scenario: the IMU stream and ground truth first
// (cheap, at the IMU rate), then the landmarks, then every camera frame rendered at its true
// scene time (t_cam + timeshift) with its truth observations, all written in the EuRoC/ASL layout
// with the Kalibr calibration beside it. Deterministic: the same scenario and seed give the same
// bytes (counter-based noise streams; rendering and remaps are integer-exact on one machine).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "spherebench/sim/scenario.h"

namespace sb::sim {

struct GenerationStats {
  int frames = 0;            // camera frame instants
  int images = 0;            // images written (frames × cameras, minus clipped ones)
  long imu_samples = 0;
  int landmarks = 0;
  long observations = 0;
  double seconds_total = 0.0;
  double seconds_faces = 0.0;  // inside FaceRenderer::render (MuJoCo + OSMesa + read-back)
  int faces_rendered = 0;
  double seconds_setup = 0.0;        // IMU, ground truth, scene, landmarks, lookup tables
  double seconds_wait_slot = 0.0;      // render thread: waiting for the worker to free a slot
  double seconds_remap = 0.0;          // worker: resampling the faces into images (and depth)
  double seconds_worker_write = 0.0;   // worker: image encoding and file output
  double seconds_worker_tracks = 0.0;  // worker: landmark visibility rays and tracks.csv
  double sequence_seconds = 0.0;  // simulated duration
};

// Called after each frame instant: (frames done, frames in total, stats so far).
using ProgressFn = std::function<void(int done, int total, const GenerationStats& stats)>;

// check_clearance: first refuse (an InputError naming the scenario, the time, the camera and the
// geom, before anything is written) a trajectory on which a camera centre comes closer than the
// scenario's clearance_m to the scene or leaves a closed scene (render/clearance.h).
GenerationStats generate_sequence(const Scenario& scenario, const std::filesystem::path& out_dir,
                                  const std::string& software_versions, const ProgressFn& progress = {},
                                  bool check_clearance = true);

}  // namespace sb::sim
