// Triangulation throughput (Sphere-VIO Parallel Unit 3), in features per second:
//  - triangulate/2-view: the bearing solver alone (midpoint + Gauss-Newton + covariance);
//  - match+triangulate/<rig>: the whole cross-camera step for one frame of the analytic sphere
//    scene (epipolar ZMSSD search over every other camera that sees each feature, then
//    triangulation), on 1 and 2 threads; items = panorama features with ≥ 2 views.
//
//   build/tools/bench_triangulation --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <array>
#include <random>

#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/sphere_scene.h"
#include "spherebench/vio/triangulation/cross_camera_matcher.h"

namespace {

void BM_Triangulate2View(benchmark::State& state) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(0.5, 20.0);
  const sb::Camera cam = sb::Camera::from_kalibr("pinhole", std::vector<double>{500, 500, 319.5, 239.5}, "none",
                                                 std::vector<double>{}, 640, 480);
  sb::Transform T1 = sb::Transform::Identity();
  T1.translation() = sb::Vec3(0.1, 0.0, 0.0);
  std::vector<std::array<sb::TriangulationObservation, 2>> problems;
  for (int i = 0; i < 1000; ++i) {
    const sb::Vec3 X = depth(rng) * sb::Vec3(0.4 * u(rng), 0.3 * u(rng), 1.0).normalized();
    sb::Vec2 uv0, uv1;
    cam.project(X, &uv0);
    cam.project(X - T1.translation(), &uv1);
    problems.push_back({*sb::observation_from_pixel(cam, sb::Transform::Identity(), uv0 + sb::Vec2(0.2, -0.1), 0.5),
                        *sb::observation_from_pixel(cam, T1, uv1 + sb::Vec2(-0.1, 0.3), 0.5)});
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = sb::triangulate(problems[i++ % problems.size()]);
    benchmark::DoNotOptimize(r.depth_m);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Triangulate2View);

struct Frame {
  sb::Rig rig;
  std::unique_ptr<sb::Uspm> uspm;
  std::vector<cv::Mat> images;
  sb::PanoFeatureSet features;
  std::unique_ptr<sb::CrossCameraMatcher> matcher;
  int multi_view = 0;
};

Frame* make_frame(const std::string& preset) {
  auto* f = new Frame;
  constexpr double kRadius = 1.5;
  f->rig = sb::load_kalibr_camchain(sb::rig_preset_camchain(SPHEREBENCH_RIGS_DIR, preset));
  sb::PanoramaSpec spec;
  spec.radius_m = kRadius;
  spec.width_px = 2048;
  spec.height_px = 1024;
  f->uspm = std::make_unique<sb::Uspm>(f->rig, spec);
  for (int k = 0; k < f->uspm->num_cameras(); ++k) {
    f->images.push_back(sb::test::render_sphere(f->rig.cameras[k].camera, f->uspm->T_pano_cam(k), kRadius,
                                                sb::test::corner_texture, CV_8UC1));
  }
  sb::PanoramaStitcher stitcher(f->rig, *f->uspm, CV_8UC1);
  cv::Mat pano;
  stitcher.stitch(f->images, pano);
  sb::FeatureOptions opt;
  opt.cell_px = 24;
  sb::detect_pano_features(pano, stitcher.mask(), stitcher.source_camera(), *f->uspm, f->rig, opt, &f->features);
  for (const auto& p : f->features.features) f->multi_view += p.num_views >= 2;
  f->matcher = std::make_unique<sb::CrossCameraMatcher>(f->rig, *f->uspm);
  f->matcher->set_images(f->images);
  return f;
}

void register_frame(const std::string& preset) {
  Frame* f = make_frame(preset);
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark(("match+triangulate/" + preset + "/threads:" + std::to_string(threads)).c_str(),
                                 [=](benchmark::State& st) {
                                   cv::setNumThreads(threads);
                                   std::vector<sb::TriangulatedFeature> tri;
                                   std::vector<sb::FeatureMatch> matches;
                                   for (auto _ : st) f->matcher->match(f->features, &tri, &matches);
                                   st.counters["features"] = f->multi_view;
                                   st.counters["triangulated"] = static_cast<double>(tri.size());
                                   st.SetItemsProcessed(st.iterations() * f->multi_view);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark(("rectify/" + preset).c_str(), [=](benchmark::State& st) {
    cv::setNumThreads(2);
    for (auto _ : st) f->matcher->set_images(f->images);
  })->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_frame("seeker_omni4");
  register_frame("hilti2022_alphasense");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
