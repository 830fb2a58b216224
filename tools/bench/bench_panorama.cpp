// Panorama synthesis throughput (Sphere-VIO Parallel Unit 1), on 1 and 2 threads, beside one plain
// cv::remap that produces the same number of output pixels from one camera image with the same
// fixed-point tables. "stitch" includes copying the camera images into the mosaic; "stitch-slots"
// is the remap alone (images written straight into the mosaic).
//
//   build/tools/bench_panorama --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"

namespace {

struct Setup {
  sb::Rig rig;
  sb::Uspm uspm;
  sb::PanoramaStitcher stitcher;
  std::vector<cv::Mat> images;
  cv::Mat pano;
  // The plain remap: camera 0's image to a W×H output through an equally sized fixed-point table.
  cv::Mat plain_xy, plain_frac, plain_out;
};

sb::Uspm make_uspm(const sb::Rig& rig, int w, int h) {
  sb::PanoramaSpec spec;
  spec.radius_m = 5.0;
  spec.width_px = w;
  spec.height_px = h;
  return sb::Uspm(rig, spec);
}

Setup* make_setup(const std::string& preset, int w, int h) {
  sb::Rig rig = sb::load_kalibr_camchain(sb::rig_preset_camchain(SPHEREBENCH_RIGS_DIR, preset));
  sb::Uspm uspm = make_uspm(rig, w, h);
  sb::PanoramaStitcher stitcher(rig, uspm, CV_8UC1);
  auto* s = new Setup{std::move(rig), std::move(uspm), std::move(stitcher), {}, {}, {}, {}, {}};
  std::mt19937 rng(3);
  for (const sb::RigCamera& rc : s->rig.cameras) {
    cv::Mat img(rc.camera.height_px(), rc.camera.width_px(), CV_8UC1);
    cv::randu(img, 0, 255);
    s->images.push_back(img);
  }
  s->stitcher.stitch(s->images, s->pano);
  // Plain remap table: scatter the W×H output over camera 0's image.
  const cv::Size in = s->images[0].size();
  cv::Mat mx(h, w, CV_32FC1), my(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      mx.at<float>(v, u) = static_cast<float>((u + 0.37) * (in.width - 1) / w);
      my.at<float>(v, u) = static_cast<float>((v + 0.61) * (in.height - 1) / h);
    }
  }
  cv::convertMaps(mx, my, s->plain_xy, s->plain_frac, CV_16SC2);
  cv::remap(s->images[0], s->plain_out, s->plain_xy, s->plain_frac, cv::INTER_LINEAR);
  return s;
}

void register_preset(const std::string& preset, int w, int h) {
  Setup* s = make_setup(preset, w, h);  // lives for the whole program
  const std::string tag = preset + "(" + std::to_string(w) + "x" + std::to_string(h) + ")";
  for (int threads : {1, 2}) {
    const std::string t = "/threads:" + std::to_string(threads);
    auto items = static_cast<int64_t>(w) * h;
    benchmark::RegisterBenchmark(("stitch/" + tag + t).c_str(), [=](benchmark::State& st) {
      cv::setNumThreads(threads);
      for (auto _ : st) s->stitcher.stitch(s->images, s->pano);
      st.SetItemsProcessed(st.iterations() * items);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("stitch-slots/" + tag + t).c_str(), [=](benchmark::State& st) {
      cv::setNumThreads(threads);
      for (auto _ : st) s->stitcher.stitch(s->pano);
      st.SetItemsProcessed(st.iterations() * items);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("plain-remap/" + tag + t).c_str(), [=](benchmark::State& st) {
      cv::setNumThreads(threads);
      for (auto _ : st) {
        cv::remap(s->images[0], s->plain_out, s->plain_xy, s->plain_frac, cv::INTER_LINEAR);
      }
      st.SetItemsProcessed(st.iterations() * items);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  benchmark::RegisterBenchmark(("build-tables/" + tag).c_str(), [=](benchmark::State& st) {
    cv::setNumThreads(2);
    for (auto _ : st) {
      sb::PanoramaStitcher again(s->rig, s->uspm, CV_8UC1);
      benchmark::DoNotOptimize(again.mask().data);
    }
  })->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_preset("seeker_omni4", 2048, 1024);
  register_preset("hilti2022_alphasense", 2048, 1024);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
