// The HOFA front-end's time per frame, by stage, on rendered frames: the first 2 s of motion of
// three preset scenarios (seeker_omni4: 4 × 640×480 fisheyes; euroc_stereo: 2 × 752×480 pinholes;
// hilti2022_alphasense: 5 cameras), rendered once at start-up with the real simulator into a
// temporary folder, then tracked with ground-truth poses on 1 and 2 OpenCV threads. Each
// iteration tracks the whole clip with a fresh tracker (keyframes, seeds and detection included);
// the counters are milliseconds per frame, per stage and in all.
//
//   build/tools/bench_frontend --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/hofa_tracker.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"

namespace {

namespace fs = std::filesystem;

struct Clip {
  sb::Rig rig;
  std::vector<std::vector<cv::Mat>> images;  // per frame, per camera
  std::vector<sb::Transform> T_world_body;
};

// Renders `scenario` cut to a 2 s moving clip without depth, and loads it.
std::unique_ptr<Clip> make_clip(const std::string& scenario) {
  const fs::path root = SPHEREBENCH_SOURCE_DIR;
  const fs::path dir = fs::temp_directory_path() / ("sb_bench_frontend_" + std::to_string(getpid()));
  sb::sim::ScenarioDirs dirs{.rigs_dir = root / "rigs", .models_dir = root / "models"};
  sb::sim::Scenario sc = sb::sim::load_scenario(root / "scenarios" / scenario, dirs);
  sc.trajectory.static_start_s = 0.0;
  sc.trajectory.duration_s = 2.0;
  sc.output.depth = false;
  sc.output.masks = false;
  sc.output.rgb = false;
  fs::remove_all(dir);
  sb::sim::generate_sequence(sc, dir, "bench");
  auto clip = std::make_unique<Clip>();
  clip->rig = sc.rig;
  sb::EurocFrames frames(dir, clip->rig);
  const std::vector<sb::GroundTruthState> gt =
      sb::read_ground_truth_csv(dir / "mav0" / "state_groundtruth_estimate0" / "data.csv").rows;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::vector<cv::Mat> images;
    frames.load(f, images);
    clip->images.push_back(images);
    const sb::eskf::ImuState x = sb::vio::truth_state_at(gt, frames.t_ns(f), "gt");
    sb::Transform T = sb::Transform::Identity();
    T.linear() = x.R_world_body;
    T.translation() = x.p_world;
    clip->T_world_body.push_back(T);
  }
  fs::remove_all(dir);
  return clip;
}

const Clip& clip(const std::string& scenario) {
  static std::map<std::string, std::unique_ptr<Clip>> clips;
  auto& c = clips[scenario];
  if (!c) c = make_clip(scenario);
  return *c;
}

void track_clip(benchmark::State& state, const std::string& scenario) {
  const Clip& c = clip(scenario);
  cv::setNumThreads(static_cast<int>(state.range(0)));
  const sb::EstimatorConfig config;
  double panorama = 0, pyramid = 0, seeds = 0, tracking = 0, detection = 0;
  long frames = 0, observations = 0;
  for (auto _ : state) {
    sb::frontend::HofaTracker tracker(c.rig, config.panorama.to_spec(), config.hofa_options());
    sb::frontend::FrontendOutput out;
    for (std::size_t f = 0; f < c.images.size(); ++f) {
      tracker.process(0, c.images[f], c.T_world_body[f], &out);
      panorama += out.seconds.panorama;
      pyramid += out.seconds.pyramid;
      seeds += out.seconds.seeds;
      tracking += out.seconds.tracking;
      detection += out.seconds.detection;
      observations += out.tracked;
      ++frames;
    }
  }
  const double per_frame_ms = 1e3 / static_cast<double>(frames);
  state.counters["panorama_ms"] = panorama * per_frame_ms;
  state.counters["pyramid_ms"] = pyramid * per_frame_ms;
  state.counters["seeds_ms"] = seeds * per_frame_ms;
  state.counters["tracking_ms"] = tracking * per_frame_ms;
  state.counters["detection_ms"] = detection * per_frame_ms;
  state.counters["total_ms"] = (panorama + pyramid + seeds + tracking + detection) * per_frame_ms;
  state.counters["observations"] = static_cast<double>(observations) / static_cast<double>(frames);
  cv::setNumThreads(-1);
}

void BM_SeekerOmni4(benchmark::State& s) { track_clip(s, "seeker_omni4_room.yaml"); }
void BM_EurocStereo(benchmark::State& s) { track_clip(s, "euroc_stereo_room.yaml"); }
void BM_Hilti2022Alphasense(benchmark::State& s) { track_clip(s, "hilti2022_alphasense_hall.yaml"); }

}  // namespace

BENCHMARK(BM_SeekerOmni4)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EurocStereo)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hilti2022Alphasense)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
