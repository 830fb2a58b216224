#include "spherebench/vio/pipeline/truth_feature_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <Eigen/Cholesky>

#include "spherebench/core/common/counter_rng.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

}  // namespace

TruthFeatureSequence load_truth_feature_sequence(const fs::path& dir, const fs::path& rig_file,
                                                 RepeatedStamps repeats, const std::vector<int>& cameras) {
  TruthFeatureSequence s;
  s.dir = dir;
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": no such sequence folder");
  const fs::path mav0 = resolve_mav0(dir);
  const fs::path camchain = rig_file.empty() ? dir / "camchain-imucam.yaml" : rig_file;
  if (!fs::is_regular_file(camchain)) {
    throw InputError(camchain.string() +
                     ": missing (--truth-features reads the rig from the sequence's Kalibr camchain; pass --rig)");
  }
  s.rig = load_kalibr_camchain(camchain);
  if (!cameras.empty()) s.rig = select_cameras(s.rig, cameras, "--cameras (of " + camchain.string() + ")");
  s.imu_noise = load_dataset_imu(dir);
  ReadRows<ImuSample> imu = read_imu_csv(mav0 / "imu0" / "data.csv", repeats);
  s.imu = std::move(imu.rows);
  s.imu_report = std::move(imu.report);
  ReadRows<GroundTruthState> gt = read_ground_truth_csv(mav0 / "state_groundtruth_estimate0" / "data.csv", repeats);
  s.ground_truth = std::move(gt.rows);
  s.ground_truth_report = std::move(gt.report);
  std::map<TimeNs, TruthFeatureFrame> frames;
  for (std::size_t k = 0; k < s.rig.cameras.size(); ++k) {
    const RigCamera& c = s.rig.cameras[k];
    const fs::path tracks = mav0 / c.label / "tracks.csv";
    if (!fs::is_regular_file(tracks)) {
      throw InputError(tracks.string() + ": missing (--truth-features needs the simulator's truth tracks of every "
                       "rig camera; '" + c.label + "' has none)");
    }
    // A frame is a stamp, at its time on the IMU clock by cam0's shift; the filter times each
    // camera by its own shift beyond that (eskf.h).
    const TimeNs shift_ns = static_cast<TimeNs>(std::llround(s.rig.cameras[0].timeshift_cam_imu_s * 1e9));
    for (const TrackObservation& o : read_tracks_csv(tracks)) {
      TruthFeatureFrame& f = frames[o.t_ns + shift_ns];
      f.t_ns = o.t_ns + shift_ns;
      f.observations.push_back({static_cast<int>(k), o.id, o.uv_px});
      ++s.observations;
    }
  }
  for (auto& [t, f] : frames) s.frames.push_back(std::move(f));
  if (s.frames.empty()) throw InputError(mav0.string() + ": the tracks.csv files hold no observations");
  return s;
}

std::vector<TruthFeatureFrame> add_pixel_noise(const TruthFeatureSequence& seq, double sigma_px, std::uint64_t seed,
                                               long* dropped) {
  std::vector<TruthFeatureFrame> out;
  out.reserve(seq.frames.size());
  long lost = 0;
  for (std::size_t f = 0; f < seq.frames.size(); ++f) {
    TruthFeatureFrame noisy;
    noisy.t_ns = seq.frames[f].t_ns;
    for (const eskf::PixelObservation& o : seq.frames[f].observations) {
      const std::uint64_t stream = 100 + static_cast<std::uint64_t>(o.cam), axis = 2 * static_cast<std::uint64_t>(o.id);
      eskf::PixelObservation n = o;
      n.uv_px += sigma_px * Vec2(standard_normal(seed, stream, f, axis), standard_normal(seed, stream, f, axis + 1));
      if (!seq.rig.cameras[static_cast<std::size_t>(o.cam)].camera.in_image(n.uv_px)) {
        ++lost;
        continue;
      }
      noisy.observations.push_back(n);
    }
    out.push_back(std::move(noisy));
  }
  if (dropped) *dropped = lost;
  return out;
}

VioRunResult run_truth_features(const TruthFeatureSequence& seq, const std::vector<TruthFeatureFrame>& frames,
                                const eskf::EskfOptions& filter_options, const VioRunOptions& run_options,
                                const VioProgress& progress) {
  const FilterInputs inputs{seq.rig, seq.imu_noise, seq.imu, seq.ground_truth,
                            (resolve_mav0(seq.dir) / "imu0" / "data.csv").string(),
                            (resolve_mav0(seq.dir) / "state_groundtruth_estimate0" / "data.csv").string()};
  std::vector<TimeNs> t_ns;
  t_ns.reserve(frames.size());
  for (const TruthFeatureFrame& f : frames) t_ns.push_back(f.t_ns);
  const ObservationSource tracks = [&frames](std::size_t i, TimeNs, const eskf::ImuState&,
                                             std::vector<PixelObservation>* observations) {
    *observations = frames[i].observations;
  };
  return run_filter(inputs, t_ns, tracks, filter_options, run_options, progress);
}

}  // namespace sb::vio
