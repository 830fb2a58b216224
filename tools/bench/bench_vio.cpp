// The whole pipeline's time per frame (image decoding, panorama, HOFA, filter) on rendered frames:
// three preset scenarios cut to 1 s at rest (the static initialisation) and 2 s of motion,
// rendered once at start-up with the real simulator into a temporary folder, then run through
// `spherebench vio`'s library call on 1 and 2 OpenCV threads, with HOFA's multi-camera
// observations (the default) and without (frontend.multi_camera=false: one observation per point,
// on the panorama). Counters are the per-frame figures
// of the run: median and 95th percentile of the whole frame, and the medians of the front-end
// (image decoding included) and of the filter, in milliseconds.
//
//   build/tools/bench_vio --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <map>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "spherebench/vio/pipeline/vio_run.h"

namespace {

namespace fs = std::filesystem;

fs::path temp_root() { return fs::temp_directory_path() / ("sb_bench_vio_" + std::to_string(getpid())); }

// Renders `scenario` cut to 1 s at rest and 2 s of motion, without depth; the folder.
fs::path clip(const std::string& scenario) {
  static std::map<std::string, fs::path> clips;
  fs::path& dir = clips[scenario];
  if (!dir.empty()) return dir;
  const fs::path root = SPHEREBENCH_SOURCE_DIR;
  dir = temp_root() / scenario;
  sb::sim::ScenarioDirs dirs{.rigs_dir = root / "rigs", .models_dir = root / "models"};
  sb::sim::Scenario sc = sb::sim::load_scenario(root / "scenarios" / scenario, dirs);
  sc.trajectory.static_start_s = 1.0;
  sc.trajectory.duration_s = 2.0;
  sc.output.depth = false;
  sc.output.masks = false;
  sc.output.rgb = false;
  fs::remove_all(dir);
  sb::sim::generate_sequence(sc, dir, "bench");
  return dir;
}

void run_clip(benchmark::State& state, const std::string& scenario) {
  const fs::path dir = clip(scenario);
  cv::setNumThreads(static_cast<int>(state.range(0)));
  sb::vio::ImageVioOptions o;
  o.dataset_dir = dir;
  o.output_dir = temp_root() / "out";
  if (state.range(1) == 0) o.overrides = {"frontend.multi_camera=false"};
  double median = 0, p95 = 0, frontend = 0, filter = 0;
  long runs = 0;
  for (auto _ : state) {
    std::ostringstream summary, warnings;
    const sb::vio::ImageVioResult r = sb::vio::run_image_vio(o, {}, summary, warnings);
    median += r.figures.total_median_ms;
    p95 += r.figures.total_p95_ms;
    frontend += r.figures.source_median_ms;
    filter += r.figures.time_median_ms;
    ++runs;
  }
  const double n = static_cast<double>(runs);
  state.counters["frame_median_ms"] = median / n;
  state.counters["frame_p95_ms"] = p95 / n;
  state.counters["frontend_median_ms"] = frontend / n;
  state.counters["filter_median_ms"] = filter / n;
  cv::setNumThreads(-1);
}

void BM_SeekerOmni4(benchmark::State& s) { run_clip(s, "seeker_omni4_room.yaml"); }
void BM_EurocStereo(benchmark::State& s) { run_clip(s, "euroc_stereo_room.yaml"); }
void BM_Hilti2022Alphasense(benchmark::State& s) { run_clip(s, "hilti2022_alphasense_hall.yaml"); }

}  // namespace

BENCHMARK(BM_SeekerOmni4)->ArgsProduct({{1, 2}, {1, 0}})->ArgNames({"threads", "multi_camera"})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EurocStereo)->ArgsProduct({{1, 2}, {1, 0}})->ArgNames({"threads", "multi_camera"})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hilti2022Alphasense)->ArgsProduct({{1, 2}, {1, 0}})->ArgNames({"threads", "multi_camera"})->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(temp_root());
  return 0;
}
