// The back-end test path `spherebench vio --truth-features`: the filter driven by a
// simulated sequence's ground-truth landmark tracks (mav0/camK/tracks.csv, exact pixels) with
// Gaussian pixel noise of a chosen σ and seed, instead of an image front-end.
//
// Loading: the rig from DIR/camchain-imucam.yaml (or an explicit file), the IMU noise from
// DIR/imu.yaml (else mav0/imu0/sensor.yaml), mav0/imu0/data.csv and
// mav0/state_groundtruth_estimate0/data.csv (rows repeating a timestamp skipped, the first kept,
// and counted in imu_report / ground_truth_report; IMU rows with a NaN or inf reading skipped and
// counted in imu_report, a gap in the IMU stream) and every camera's tracks.csv. The cameras'
// observations with the same stamp t_cam form one filter frame at the IMU-clock instant
// t_cam + cam0's timeshift_cam_imu; the filter times each camera by its own shift beyond that
// (eskf.h), as vio on images does. Noise: u += σ·n(seed, 100 + k, frame, 2·id), v += σ·n(…, 2·id + 1)
// (estimator/common/counter_rng.h), so the same seed gives the same measurements on every machine;
// a noisy pixel that leaves the image is dropped.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/eskf/eskf.h"
#include "spherebench/vio/pipeline/filter_run.h"

namespace sb::vio {

struct TruthFeatureFrame {
  TimeNs t_ns = 0;  // IMU clock
  std::vector<eskf::PixelObservation> observations;
};

struct TruthFeatureSequence {
  std::filesystem::path dir;
  Rig rig;
  ImuNoise imu_noise;
  std::vector<ImuSample> imu;
  ReadReport imu_report;  // rows skipped in mav0/imu0/data.csv
  std::vector<GroundTruthState> ground_truth;
  ReadReport ground_truth_report;
  std::vector<TruthFeatureFrame> frames;  // exact pixels, time order
  long observations = 0;
};

// `rig_file` empty: DIR/camchain-imucam.yaml. `cameras`: a subset of the rig's cameras (their
// indices; empty: all), whose tracks alone are read (each camera keeps its label, which names its
// folder). InputErrors name the missing or bad file; a repeated IMU or ground-truth timestamp is
// skipped and counted, or an error under RepeatedStamps::refuse.
TruthFeatureSequence load_truth_feature_sequence(const std::filesystem::path& dir,
                                                 const std::filesystem::path& rig_file = {},
                                                 RepeatedStamps repeats = RepeatedStamps::skip,
                                                 const std::vector<int>& cameras = {});

// The frames with pixel noise added (see above); `dropped` counts pixels pushed out of the image.
std::vector<TruthFeatureFrame> add_pixel_noise(const TruthFeatureSequence& seq, double sigma_px,
                                               std::uint64_t seed, long* dropped);

// The filter (filter_run.h) on the given frames of the sequence.
VioRunResult run_truth_features(const TruthFeatureSequence& seq, const std::vector<TruthFeatureFrame>& frames,
                                const eskf::EskfOptions& filter_options, const VioRunOptions& run_options,
                                const VioProgress& progress = {});

}  // namespace sb::vio
