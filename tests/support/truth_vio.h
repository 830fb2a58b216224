// Filter test data straight from simulation truth, without rendering: the simulator's exact
// trajectory and Kalibr-model IMU (sim/trajectory.h, sim/imu_synth.h), landmarks drawn uniformly on
// the inner walls of a 6 × 5 × 3 m room (convex from inside, so nothing is occluded), and per frame
// and camera the true landmarks projected with Gaussian pixel noise (counter-based streams, fixed
// seeds). Optionally a fraction of observations is replaced by a uniformly random pixel of the
// image (an outlier) and flagged.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "spherebench/core/common/counter_rng.h"
#include "spherebench/vio/eskf/eskf.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/motion/imu_synth.h"
#include "spherebench/motion/trajectory.h"
#include "support/test_paths.h"

namespace sb::test {

struct TruthVioConfig {
  std::string preset = "seeker_omni4";
  double duration_s = 10.0;
  double camera_rate_hz = 20.0;
  double imu_rate_hz = 200.0;
  int landmarks = 300;
  double pixel_sigma_px = 1.0;
  bool imu_noise = true;
  std::uint64_t seed = 1;
  double outlier_fraction = 0.0;
  Vec3 initial_gyro_bias = Vec3(2e-3, -1e-3, 1.5e-3);
  Vec3 initial_accel_bias = Vec3(0.02, -0.03, 0.01);
};

struct TruthVioFrame {
  TimeNs t_ns = 0;
  std::vector<eskf::PixelObservation> observations;
  std::vector<bool> outlier;  // per observation
};

struct TruthVio {
  Rig rig;
  ImuNoise imu_noise;
  std::unique_ptr<sim::ImuSynthesizer> synth;
  std::vector<ImuSample> imu;  // measured (or truth when imu_noise is false)
  std::vector<Vec3> landmarks;
  std::vector<TruthVioFrame> frames;

  eskf::ImuState truth_at(TimeNs t_ns) const {
    eskf::ImuState x = eskf::imu_state_from(synth->ground_truth_at(t_ns));
    x.t_ns = t_ns;
    return x;
  }
};

// The default test motion: an ellipse around the room centre at 1.2 m, facing the direction of
// travel with a roll/pitch/yaw wobble (the default scenario's motion, without the static start).
inline sim::TrajectorySpec test_trajectory(double duration_s) {
  sim::TrajectorySpec spec;
  spec.kind = sim::TrajectorySpec::Kind::kCircle;
  spec.duration_s = duration_s;
  spec.static_start_s = 0.0;
  spec.centre_m = Vec3(0.0, 0.0, 1.2);
  spec.amplitude_m = Vec3(1.5, 1.2, 0.2);
  spec.frequency_hz = Vec3(0.1, 0.1, 0.2);
  spec.attitude_amplitude_rad = Vec3(0.087, 0.087, 0.175);
  spec.attitude_frequency_hz = Vec3(0.3, 0.25, 0.2);
  return spec;
}

inline TruthVio make_truth_vio(const TruthVioConfig& c) {
  TruthVio out;
  out.rig = load_kalibr_camchain(rig_preset_camchain(rigs_dir(), c.preset));
  out.imu_noise = load_kalibr_imu(rig_preset_imu(rigs_dir(), c.preset));
  out.imu_noise.rate_hz = c.imu_rate_hz;
  const sim::Trajectory trajectory(test_trajectory(c.duration_s));
  sim::ImuSynthOptions options;
  options.seed = c.seed;
  // The noise-free IMU is the truth reading itself: no bias either, so the synthesiser's biases
  // (the truth the filter's bias estimates are compared with) must not random-walk. The filter
  // still assumes the preset's noise densities.
  options.initial_gyro_bias_radps = c.imu_noise ? c.initial_gyro_bias : Vec3::Zero();
  options.initial_accel_bias_mps2 = c.imu_noise ? c.initial_accel_bias : Vec3::Zero();
  ImuNoise synth_noise = out.imu_noise;
  if (!c.imu_noise) {
    synth_noise.accel_white_mps2_per_rthz = synth_noise.accel_walk_mps3_per_rthz = 0.0;
    synth_noise.gyro_white_radps_per_rthz = synth_noise.gyro_walk_radps2_per_rthz = 0.0;
  }
  out.synth = std::make_unique<sim::ImuSynthesizer>(trajectory, synth_noise, options);
  for (const sim::ImuRecord& r : out.synth->generate_all()) out.imu.push_back(c.imu_noise ? r.measured : r.truth);

  // Landmarks on the walls, by area: x = ±3 (5 × 3 m each), y = ±2.5 (6 × 3), floor and ceiling (6 × 5).
  const double areas[6] = {15, 15, 18, 18, 30, 30};
  const double total = 126.0;
  for (int i = 0; i < c.landmarks; ++i) {
    const auto u = [&](std::uint64_t lane) {
      return uniform_open01(counter_hash(c.seed, 20, static_cast<std::uint64_t>(i), lane));
    };
    double pick = u(0) * total;
    int wall = 0;
    while (wall < 5 && pick > areas[wall]) pick -= areas[wall++];
    const double a = u(1), b = u(2);
    Vec3 p;
    switch (wall) {
      case 0: p = Vec3(3.0, -2.5 + 5.0 * a, 3.0 * b); break;
      case 1: p = Vec3(-3.0, -2.5 + 5.0 * a, 3.0 * b); break;
      case 2: p = Vec3(-3.0 + 6.0 * a, 2.5, 3.0 * b); break;
      case 3: p = Vec3(-3.0 + 6.0 * a, -2.5, 3.0 * b); break;
      case 4: p = Vec3(-3.0 + 6.0 * a, -2.5 + 5.0 * b, 0.0); break;
      default: p = Vec3(-3.0 + 6.0 * a, -2.5 + 5.0 * b, 3.0); break;
    }
    out.landmarks.push_back(p);
  }

  const TimeNs period = static_cast<TimeNs>(std::llround(1e9 / c.camera_rate_hz));
  for (TimeNs t = 0; t <= trajectory.duration_ns(); t += period) {
    TruthVioFrame f;
    f.t_ns = t;
    const std::uint64_t frame = static_cast<std::uint64_t>(t / period);
    const Transform T_world_body = trajectory.at(t).T_world_body;
    for (std::size_t k = 0; k < out.rig.cameras.size(); ++k) {
      const Camera& cam = out.rig.cameras[k].camera;
      const Transform T_cam_world = (T_world_body * out.rig.cameras[k].T_body_cam()).inverse(Eigen::Isometry);
      for (std::size_t j = 0; j < out.landmarks.size(); ++j) {
        const Vec3 p_cam = T_cam_world * out.landmarks[j];
        if (p_cam.norm() < 0.2) continue;
        Vec2 uv;
        if (!cam.project_to_image(p_cam, &uv)) continue;
        const std::uint64_t stream = 100 + k, axis = 2 * j;
        uv += c.pixel_sigma_px * Vec2(standard_normal(c.seed, stream, frame, axis),
                                      standard_normal(c.seed, stream, frame, axis + 1));
        bool outlier = false;
        if (c.outlier_fraction > 0.0 &&
            uniform_open01(counter_hash(c.seed, 200 + k, frame, j)) < c.outlier_fraction) {
          // A random pixel of the image that lifts.
          for (std::uint64_t attempt = 0; attempt < 64; ++attempt) {
            const Vec2 r(uniform_open01(counter_hash(c.seed, 300 + k, frame, 4 * j + 2 * attempt)) * (cam.width_px() - 1),
                         uniform_open01(counter_hash(c.seed, 300 + k, frame, 4 * j + 2 * attempt + 1)) * (cam.height_px() - 1));
            Vec3 b;
            if (cam.unproject(r, &b)) {
              uv = r;
              outlier = true;
              break;
            }
          }
        }
        if (!cam.in_image(uv)) continue;
        f.observations.push_back({static_cast<int>(k), static_cast<int>(j), uv});
        f.outlier.push_back(outlier);
      }
    }
    out.frames.push_back(std::move(f));
  }
  return out;
}

// The test trajectory with a noise-free IMU and no landmarks, for propagation tests.
inline TruthVio make_noise_free_imu_run(double duration_s) {
  TruthVioConfig c;
  c.duration_s = duration_s;
  c.imu_noise = false;
  c.landmarks = 0;
  return make_truth_vio(c);
}

// Feeds the IMU up to two samples past t_ns (the cubic interpolation looks two samples ahead).
inline void feed_imu_until(const TruthVio& data, TimeNs t_ns, std::size_t* next, eskf::Eskf* filter) {
  const TimeNs lookahead = 2 * data.synth->period_ns();
  while (*next < data.imu.size() && data.imu[*next].t_ns <= t_ns + lookahead) filter->add_imu(data.imu[(*next)++]);
}

// Per-frame errors and NEES of one filter run (imu_state.h convention, error = truth ⊟ estimate).
struct FilterRun {
  std::vector<TimeNs> t_ns;
  std::vector<double> nees_theta, nees_pos, nees_full;
  std::vector<double> err_pos_m, err_theta_rad;
  eskf::EskfStats stats;
  std::vector<eskf::FrameResult> results;
  std::vector<eskf::ImuState> estimates;
};

// P0 and the initial estimate truth ⊞ n, n ~ N(0, P0) from `init_seed` (0: start exactly at truth).
inline eskf::Mat15 default_P0() {
  eskf::Vec15 sd;
  sd << 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 2e-2, 2e-2, 2e-2, 2e-2, 2e-2, 2e-2, 1e-3, 1e-3, 1e-3;
  return sd.array().square().matrix().asDiagonal();
}

inline eskf::ImuState initial_estimate(const TruthVio& data, const eskf::Mat15& P0, std::uint64_t init_seed) {
  eskf::ImuState x0 = data.truth_at(0);
  if (init_seed == 0) return x0;
  const Eigen::LLT<eskf::Mat15> llt(P0);
  eskf::Vec15 n;
  for (int i = 0; i < 15; ++i) n(i) = standard_normal(init_seed, 400, 0, static_cast<std::uint64_t>(i));
  return eskf::boxplus(x0, llt.matrixL() * n);
}

// Runs the filter from x0 and scores it frame by frame against truth(t_ns).
template <class Truth>
FilterRun run_filter_from(const TruthVio& data, const eskf::EskfOptions& options, const eskf::Mat15& P0,
                          const eskf::ImuState& x0, bool vision, const Truth& truth) {
  FilterRun run;
  eskf::Eskf filter(data.rig, data.imu_noise, options);
  filter.initialize(x0, P0);
  std::size_t next = 0;
  const std::vector<eskf::PixelObservation> none;
  for (const TruthVioFrame& f : data.frames) {
    feed_imu_until(data, f.t_ns, &next, &filter);
    run.results.push_back(filter.process_frame(f.t_ns, vision ? f.observations : none));
    const eskf::Vec15 e = eskf::boxminus(truth(f.t_ns), filter.state());
    const eskf::Mat15 P = filter.imu_covariance();
    run.t_ns.push_back(f.t_ns);
    run.nees_theta.push_back(eskf::block_nees(e, P, eskf::kTheta, 3));
    run.nees_pos.push_back(eskf::block_nees(e, P, eskf::kPos, 3));
    run.nees_full.push_back(eskf::block_nees(e, P, 0, eskf::kImuDim));
    run.err_pos_m.push_back(e.segment<3>(eskf::kPos).norm());
    run.err_theta_rad.push_back(e.segment<3>(eskf::kTheta).norm());
    run.estimates.push_back(filter.state());
  }
  run.stats = filter.stats();
  return run;
}

inline FilterRun run_filter(const TruthVio& data, const eskf::EskfOptions& options, const eskf::Mat15& P0,
                            std::uint64_t init_seed, bool vision = true) {
  return run_filter_from(data, options, P0, initial_estimate(data, P0, init_seed), vision,
                         [&](TimeNs t_ns) { return data.truth_at(t_ns); });
}

}  // namespace sb::test
