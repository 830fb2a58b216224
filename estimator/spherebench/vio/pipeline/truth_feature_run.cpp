#include "spherebench/vio/pipeline/truth_feature_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <Eigen/Cholesky>

#include "spherebench/core/common/counter_rng.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

}  // namespace

TruthFeatureSequence load_truth_feature_sequence(const fs::path& dir, const fs::path& rig_file,
                                                 RepeatedStamps repeats) {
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
  s.imu_noise = fs::is_regular_file(dir / "imu.yaml") ? load_kalibr_imu(dir / "imu.yaml") : load_euroc_imu(dir);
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
    const TimeNs shift_ns = static_cast<TimeNs>(std::llround(c.timeshift_cam_imu_s * 1e9));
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

eskf::ImuState truth_state_at(const std::vector<GroundTruthState>& gt, TimeNs t, const std::string& source) {
  if (gt.empty() || t < gt.front().t_ns || t > gt.back().t_ns) {
    throw InputError(source + ": no ground truth at t_ns " + std::to_string(t) + " (it covers [" +
                     (gt.empty() ? std::string("none") : std::to_string(gt.front().t_ns) + ", " +
                                                         std::to_string(gt.back().t_ns)) +
                     "])");
  }
  auto it = std::lower_bound(gt.begin(), gt.end(), t, [](const GroundTruthState& g, TimeNs v) { return g.t_ns < v; });
  const GroundTruthState& b = *it;
  const GroundTruthState& a = it == gt.begin() ? b : *(it - 1);
  const double w = b.t_ns == a.t_ns ? 1.0 : static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  eskf::ImuState x;
  x.t_ns = t;
  x.R_world_body = a.q_world_body.normalized().slerp(w, b.q_world_body.normalized()).toRotationMatrix();
  x.p_world = (1 - w) * a.p_world + w * b.p_world;
  x.v_world = (1 - w) * a.v_world + w * b.v_world;
  x.accel_bias = (1 - w) * a.accel_bias + w * b.accel_bias;
  x.gyro_bias = (1 - w) * a.gyro_bias + w * b.gyro_bias;
  return x;
}

VioRunResult run_truth_features(const TruthFeatureSequence& seq, const std::vector<TruthFeatureFrame>& frames,
                                const eskf::EskfOptions& filter_options, const VioRunOptions& run_options,
                                const VioProgress& progress) {
  using clock = std::chrono::steady_clock;
  const std::string gt_source = (resolve_mav0(seq.dir) / "state_groundtruth_estimate0" / "data.csv").string();
  const std::string imu_source = (resolve_mav0(seq.dir) / "imu0" / "data.csv").string();
  VioRunResult out;
  eskf::Eskf filter(seq.rig, seq.imu_noise, filter_options);
  const TimeNs t0 = frames.front().t_ns;
  if (run_options.init == InitMode::truth) {
    eskf::Vec15 sd;
    sd << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-3, 1e-3, 1e-3;
    filter.initialize(truth_state_at(seq.ground_truth, t0, gt_source), sd.array().square().matrix().asDiagonal());
  } else {
    eskf::StaticInitOptions o = run_options.static_init;
    o.gravity_mps2 = -filter_options.propagation.gravity_world.z();
    const eskf::StaticInitResult init = eskf::static_initialize(seq.imu, t0, seq.imu_noise, o, imu_source);
    filter.initialize(init.state, init.P0);
    // Truth → filter world: the yaw and translation of the first pose (the gauge).
    const eskf::ImuState g0 = truth_state_at(seq.ground_truth, t0, gt_source);
    const Mat3 R = init.state.R_world_body * g0.R_world_body.transpose();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    out.T_filter_truth.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    out.T_filter_truth.translation() = init.state.p_world - out.T_filter_truth.linear() * g0.p_world;
  }
  // IMU lookahead: the cubic interpolation uses two samples past the frame.
  TimeNs period = 5'000'000;
  if (seq.imu.size() > 2) period = seq.imu[seq.imu.size() / 2 + 1].t_ns - seq.imu[seq.imu.size() / 2].t_ns;
  std::size_t next = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TruthFeatureFrame& f = frames[i];
    // Two samples past the frame time for the cubic interpolation: normally within two periods,
    // after a gap the first two after it (the frame is then propagated across the gap).
    const auto after_frame = std::upper_bound(seq.imu.begin(), seq.imu.end(), f.t_ns,
                                              [](TimeNs t, const ImuSample& s) { return t < s.t_ns; });
    const std::size_t needed = static_cast<std::size_t>(after_frame - seq.imu.begin()) + 2;
    while (next < seq.imu.size() && (seq.imu[next].t_ns <= f.t_ns + 2 * period || next < needed)) {
      filter.add_imu(seq.imu[next++]);
    }
    if (seq.imu.empty() || seq.imu.back().t_ns < f.t_ns) break;  // the IMU ends before this frame
    VioFrameRecord r;
    r.t_ns = f.t_ns;
    const auto a = clock::now();
    r.result = filter.process_frame(f.t_ns, f.observations);
    r.seconds = std::chrono::duration<double>(clock::now() - a).count();
    r.state = filter.state();
    r.P = filter.imu_covariance();
    eskf::ImuState g = truth_state_at(seq.ground_truth, f.t_ns, gt_source);
    g.R_world_body = out.T_filter_truth.linear() * g.R_world_body;
    g.p_world = out.T_filter_truth * g.p_world;
    g.v_world = out.T_filter_truth.linear() * g.v_world;
    r.truth = g;
    const eskf::Vec15 e = eskf::boxminus(g, r.state);
    r.nees_theta = eskf::block_nees(e, r.P, eskf::kTheta, 3);
    r.nees_pos = eskf::block_nees(e, r.P, eskf::kPos, 3);
    r.nees_full = e.dot(r.P.ldlt().solve(e));
    r.err_pos_m = e.segment<3>(eskf::kPos).norm();
    r.err_theta_rad = e.segment<3>(eskf::kTheta).norm();
    out.frames.push_back(std::move(r));
    if (progress) progress(i + 1, frames.size());
  }
  out.stats = filter.stats();
  return out;
}

}  // namespace sb::vio
