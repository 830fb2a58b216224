// Filter update time, Google Benchmark:
//  - BM_FilterFrame/<cameras>/<landmarks>: Eskf::process_frame per frame in steady state (IMU
//    propagation, augmentation, lifting every pixel, triangulation, gating, the Schur update,
//    back-substitution, marginalisation), window 4, `once` policy, with exactly <landmarks>
//    landmarks used per frame, each seen over 4 clones; rig: the first <cameras> cameras of
//    hilti2022_alphasense (5 cameras); BM_FilterFrameSeeker/<landmarks>: the default seeker_omni4;
//  - BM_SchurUpdate vs BM_JointUpdate/<cameras>/<landmarks>: the update math alone on one window
//    (eliminate + equivalent measurement + Joseph + back-substitution, against the joint-state EKF
//    with the landmarks in the state).
// One thread throughout (the filter is single-threaded).
//
//   build/tools/bench_eskf --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <memory>
#include <set>

#include "spherebench/vio/eskf/joint_update.h"
#include "spherebench/core/geometry/so3.h"
#include "support/truth_vio.h"

namespace {

using namespace sb;
using namespace sb::eskf;

Rig rig_with(const std::string& preset, int cameras) {
  Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), preset));
  rig.cameras.erase(rig.cameras.begin() + cameras, rig.cameras.end());
  return rig;
}

// Frames in which landmark batch b (L landmarks, created around the pose of frame b) is observed
// in frames b … b+3 only: at frame b+4 its track ends and all of it is used, over 4 clones.
struct Workload {
  std::unique_ptr<test::TruthVio> data;
  std::vector<std::vector<PixelObservation>> frames;
};

Workload make_workload(const std::string& preset, int cameras, int landmarks, int num_frames) {
  Workload w;
  test::TruthVioConfig c;
  c.preset = preset;
  c.duration_s = 0.05 * (num_frames + 1);
  c.landmarks = 0;
  w.data = std::make_unique<test::TruthVio>(test::make_truth_vio(c));
  w.data->rig = rig_with(preset, cameras);
  const auto pose = [&](int f) { return w.data->synth->trajectory().at(50'000'000LL * f).T_world_body; };
  w.frames.resize(static_cast<std::size_t>(num_frames));
  for (int b = 0; b < num_frames; ++b) {
    int made = 0;
    for (std::uint64_t attempt = 0; made < landmarks && attempt < 100000; ++attempt) {
      const auto n = [&](std::uint64_t lane) { return standard_normal(9, static_cast<std::uint64_t>(b), attempt, lane); };
      const Vec3 p = pose(b).translation() + (2.0 + 6.0 * uniform_open01(counter_hash(9, 1000 + b, attempt, 0))) *
                                                 Vec3(n(0), n(1), n(2)).normalized();
      std::vector<std::pair<int, PixelObservation>> obs;
      std::set<int> frames_seen;
      for (int f = b; f < std::min(num_frames, b + 4); ++f) {
        for (int k = 0; k < cameras; ++k) {
          const RigCamera& rc = w.data->rig.cameras[static_cast<std::size_t>(k)];
          const Vec3 p_cam = (pose(f) * rc.T_body_cam()).inverse(Eigen::Isometry) * p;
          Vec2 uv;
          if (!rc.camera.project_to_image(p_cam, &uv)) continue;
          uv += Vec2(n(3 + 2 * (4 * (f - b) + k)), n(4 + 2 * (4 * (f - b) + k)));
          if (!rc.camera.in_image(uv)) continue;
          obs.push_back({f, {k, b * landmarks + made, uv}});
          frames_seen.insert(f);
        }
      }
      if (frames_seen.size() < 4 && b + 4 <= num_frames) continue;  // seen in all four frames
      for (const auto& [f, o] : obs) w.frames[static_cast<std::size_t>(f)].push_back(o);
      ++made;
    }
  }
  return w;
}

void run_frames(benchmark::State& state, const std::string& preset) {
  const int cameras = static_cast<int>(state.range(0)), landmarks = static_cast<int>(state.range(1));
  constexpr int kFrames = 40;
  const Workload w = make_workload(preset, cameras, landmarks, kFrames);
  const EskfOptions options;
  std::unique_ptr<Eskf> filter;
  std::size_t next_imu = 0;
  int f = 0;
  long used = 0, timed = 0;
  auto restart = [&] {
    filter = std::make_unique<Eskf>(w.data->rig, w.data->imu_noise, options);
    filter->initialize(w.data->truth_at(0), test::default_P0());
    next_imu = 0;
    f = 0;
    // Warm-up: the first 5 frames fill the window.
    for (; f < 5; ++f) {
      test::feed_imu_until(*w.data, 50'000'000LL * f, &next_imu, filter.get());
      filter->process_frame(50'000'000LL * f, w.frames[static_cast<std::size_t>(f)]);
    }
  };
  restart();
  for (auto _ : state) {
    if (f >= kFrames - 4) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    test::feed_imu_until(*w.data, 50'000'000LL * f, &next_imu, filter.get());
    const FrameResult r = filter->process_frame(50'000'000LL * f, w.frames[static_cast<std::size_t>(f)]);
    used += r.landmarks_used;
    ++timed;
    ++f;
  }
  state.counters["landmarks_used_per_frame"] = static_cast<double>(used) / static_cast<double>(std::max(1L, timed));
}

void BM_FilterFrame(benchmark::State& state) { run_frames(state, "hilti2022_alphasense"); }
void BM_FilterFrameSeeker(benchmark::State& state) { run_frames(state, "seeker_omni4"); }

// One window's update problem: 4 clones, `landmarks` points seen by the cameras over all clones.
struct UpdateProblem {
  MatX P;
  std::vector<LandmarkSystem> systems;
};

UpdateProblem make_update_problem(int cameras, int landmarks) {
  const Rig rig = rig_with("hilti2022_alphasense", cameras);
  UpdateProblem pr;
  const int n = kImuDim + 4 * kCloneDim;
  MatX L(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) L(r, c) = 1e-2 * standard_normal(3, 1, static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(c));
  pr.P = L * L.transpose() / n + 1e-6 * MatX::Identity(n, n);
  for (std::uint64_t j = 0; static_cast<int>(pr.systems.size()) < landmarks && j < 100000; ++j) {
    const auto g = [&](std::uint64_t lane) { return standard_normal(7, 2, j, lane); };
    const Vec3 p = (2.0 + 6.0 * uniform_open01(counter_hash(7, 3, j, 0))) * Vec3(g(0), g(1), g(2)).normalized();
    LandmarkSystem s;
    s.id = static_cast<int>(j);
    s.p_world = p + 0.02 * Vec3(g(3), g(4), g(5));
    s.prior_information = 1e-2 * Mat3::Identity();
    for (int i = 0; i < 4; ++i) {
      const Mat3 R = so3_exp(Vec3(0.0, 0.0, 0.05 * i));
      const Vec3 t(0.1 * i, 0.0, 0.0);
      for (int k = 0; k < cameras; ++k) {
        const RigCamera& rc = rig.cameras[static_cast<std::size_t>(k)];
        Vec3 p_body, p_cam;
        predict_point_cam(R, t, rc.T_body_cam(), p, &p_body, &p_cam);
        Vec2 uv;
        if (!rc.camera.project_to_image(p_cam, &uv)) continue;
        BearingObservation obs;
        if (!make_bearing_observation(rc.camera, k, uv, 1.0, &obs)) continue;
        WhitenedResidual w;
        if (!whitened_residual(obs, ResidualForm::bearing_3d, R, t, rc.T_body_cam(), s.p_world, &w)) continue;
        s.clone.push_back(i);
        s.rows.push_back(w);
      }
    }
    std::set<int> clones(s.clone.begin(), s.clone.end());
    if (clones.size() >= 2) pr.systems.push_back(s);
  }
  return pr;
}

void BM_SchurUpdate(benchmark::State& state) {
  const UpdateProblem pr = make_update_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const int nx = 4 * kCloneDim;
  std::vector<EliminatedLandmark> e(pr.systems.size());
  for (auto _ : state) {
    MatX A = MatX::Zero(nx, nx);
    VecX b = VecX::Zero(nx);
    for (std::size_t j = 0; j < pr.systems.size(); ++j) {
      eliminate_landmark(pr.systems[j], 4, &e[j]);
      accumulate(e[j], &A, &b);
    }
    MatX P = pr.P;
    const VecX dx = joseph_update(equivalent_measurement(A, b), kImuDim, &P);
    const MatX P_cc = P.bottomRightCorner(nx, nx);
    Vec3 p;
    Mat3 c;
    for (const EliminatedLandmark& l : e) back_substitute(l, dx.tail(nx), P_cc, &p, &c);
    benchmark::DoNotOptimize(p);
  }
}

void BM_JointUpdate(benchmark::State& state) {
  const UpdateProblem pr = make_update_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(joint_state_update(pr.P, kImuDim, pr.systems));
}

}  // namespace

BENCHMARK(BM_FilterFrame)->ArgsProduct({{1, 2, 4, 5}, {50, 100, 200, 400}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterFrameSeeker)->ArgsProduct({{4}, {50, 100, 200, 400}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SchurUpdate)->ArgsProduct({{2, 4}, {50, 100, 200, 400}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JointUpdate)->ArgsProduct({{2, 4}, {50, 100, 200}})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
