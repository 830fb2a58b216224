// Camera-model throughput: project and unproject 1e6 points per model through the batch API, beside
// OpenCV's cv::projectPoints / cv::undistortPoints (radtan), cv::fisheye (KB4) and cv::omnidir
// (Mei + radtan) on the same points. Items/s in the output is points per second.
//
//   build/tools/bench_camera --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <random>

#include "spherebench/core/camera/camera.h"

namespace {

using sb::Camera;
using sb::Vec2;
using sb::Vec3;
using V = std::vector<double>;
constexpr std::size_t kPoints = 1'000'000;

struct Case {
  const char* name;
  Camera camera;
};

std::vector<Case> cases() {
  return {
      {"pinhole", Camera::from_kalibr("pinhole", V{458.654, 457.296, 367.215, 248.375}, "none", V{}, 752, 480)},
      {"pinhole-radtan(euroc)",
       Camera::from_kalibr("pinhole", V{458.654, 457.296, 367.215, 248.375}, "radtan",
                           V{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480)},
      {"pinhole-equi(tumvi)",
       Camera::from_kalibr("pinhole", V{190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504},
                           "equidistant",
                           V{0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
                             0.00020293673591811182}, 512, 512)},
      {"pinhole-fov", Camera::from_kalibr("pinhole", V{379.045, 379.008, 505.512, 509.969}, "fov",
                                          V{0.9259487501905697}, 1024, 1024)},
      {"omni-none(xi2)", Camera::from_kalibr("omni", V{2.0, 1100, 1100, 640, 360}, "none", V{}, 1280, 720)},
      {"omni-radtan(quad)",
       Camera::from_kalibr("omni", V{2.0049454939611144, 1100.7576209311985, 1100.7553892778865,
                                     633.4406713878041, 385.55567241428605}, "radtan",
                           V{-0.23329725249619607, 0.33143720745911415, 0.0006446556832693709,
                             -0.000943259726244044}, 1280, 720)},
      {"ds(seeker)", Camera::from_kalibr("ds", V{-0.2, 0.6, 150, 150, 319.5, 239.5}, "none", V{}, 640, 480)},
      {"eucm(tumvi)",
       Camera::from_kalibr("eucm", V{0.6291060881178562, 1.0418067381860868, 191.14799836282189,
                                     191.13150963902818, 254.9585771534443, 256.88154645599448},
                           "none", V{}, 512, 512)},
  };
}

// Points seen by the camera: random pixels lifted and scaled to random depths. With
// `front_only`, only rays with z > 0.05 (so OpenCV's pinhole-based fisheye can take them too).
std::vector<Vec3> points_for(const Camera& camera, bool front_only) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, camera.width_px() - 1.0), v(0.0, camera.height_px() - 1.0),
      depth(0.5, 20.0);
  std::vector<Vec3> out;
  out.reserve(kPoints);
  while (out.size() < kPoints) {
    Vec3 b;
    if (!camera.unproject(Vec2(u(rng), v(rng)), &b)) continue;
    if (front_only && b.z() < 0.05) continue;
    out.push_back(depth(rng) * b);
  }
  return out;
}

std::vector<cv::Point3d> to_cv(const std::vector<Vec3>& p) {
  std::vector<cv::Point3d> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = cv::Point3d(p[i].x(), p[i].y(), p[i].z());
  return out;
}

cv::Matx33d K_of(const Camera& c) {
  const auto& k = c.focal_center();
  return cv::Matx33d(k.fx(), 0, k.cx(), 0, k.fy(), k.cy(), 0, 0, 1);
}

void register_all() {
  static std::vector<Case> all = cases();
  for (Case& c : all) {
    const bool front = std::string(c.name).find("equi") != std::string::npos;
    auto points = std::make_shared<std::vector<Vec3>>(points_for(c.camera, front));
    auto pixels = std::make_shared<std::vector<Vec2>>(kPoints);
    auto valid = std::make_shared<std::vector<std::uint8_t>>(kPoints);
    c.camera.project_batch(*points, *pixels, *valid);
    const Camera* cam = &c.camera;
    benchmark::RegisterBenchmark((std::string("project/") + c.name).c_str(), [=](benchmark::State& st) {
      for (auto _ : st) {
        cam->project_batch(*points, *pixels, *valid);
        benchmark::DoNotOptimize(pixels->data());
      }
      st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
    })->Unit(benchmark::kMillisecond);
    auto bearings = std::make_shared<std::vector<Vec3>>(kPoints);
    auto lifted = std::make_shared<std::vector<std::uint8_t>>(kPoints);
    benchmark::RegisterBenchmark((std::string("unproject/") + c.name).c_str(), [=](benchmark::State& st) {
      for (auto _ : st) {
        cam->unproject_batch(*pixels, *bearings, *lifted);
        benchmark::DoNotOptimize(bearings->data());
      }
      st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
    })->Unit(benchmark::kMillisecond);

    const std::string name = c.name;
    auto cv_points = std::make_shared<std::vector<cv::Point3d>>(to_cv(*points));
    auto cv_pixels = std::make_shared<std::vector<cv::Point2d>>();
    auto cv_out = std::make_shared<std::vector<cv::Point2d>>();
    const cv::Matx33d K = K_of(c.camera);
    std::vector<double> d = c.camera.distortion();
    if (name == "pinhole-radtan(euroc)") {
      cv::projectPoints(*cv_points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, d, *cv_pixels);
      benchmark::RegisterBenchmark("project/opencv-projectPoints(radtan)", [=](benchmark::State& st) {
        for (auto _ : st) cv::projectPoints(*cv_points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, d, *cv_pixels);
        st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("unproject/opencv-undistortPoints(radtan,5it)", [=](benchmark::State& st) {
        for (auto _ : st) cv::undistortPoints(*cv_pixels, *cv_out, K, d);
        st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
      })->Unit(benchmark::kMillisecond);
    } else if (name == "pinhole-equi(tumvi)") {
      const cv::Vec4d D(d.data());
      cv::fisheye::projectPoints(*cv_points, *cv_pixels, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, D);
      benchmark::RegisterBenchmark("project/opencv-fisheye(kb4)", [=](benchmark::State& st) {
        for (auto _ : st) cv::fisheye::projectPoints(*cv_points, *cv_pixels, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, D);
        st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("unproject/opencv-fisheye-undistortPoints(kb4)", [=](benchmark::State& st) {
        for (auto _ : st) cv::fisheye::undistortPoints(*cv_pixels, *cv_out, K, D);
        st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
      })->Unit(benchmark::kMillisecond);
    } else if (name == "omni-radtan(quad)") {
      const double xi = c.camera.intrinsics()[0];
      cv::Mat Km(K), Dm(1, 4, CV_64F);
      for (int i = 0; i < 4; ++i) Dm.at<double>(0, i) = d[i];
      cv::omnidir::projectPoints(*cv_points, *cv_pixels, cv::Vec3d::zeros(), cv::Vec3d::zeros(), Km, xi, Dm);
      benchmark::RegisterBenchmark("project/opencv-omnidir(mei-radtan)", [=](benchmark::State& st) {
        for (auto _ : st) cv::omnidir::projectPoints(*cv_points, *cv_pixels, cv::Vec3d::zeros(), cv::Vec3d::zeros(), Km, xi, Dm);
        st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
      })->Unit(benchmark::kMillisecond);
      const cv::Mat Rm = cv::Mat::eye(3, 3, CV_64F);
      benchmark::RegisterBenchmark("unproject/opencv-omnidir-undistortPoints(mei-radtan)", [=](benchmark::State& st) {
        for (auto _ : st) cv::omnidir::undistortPoints(*cv_pixels, *cv_out, Km, Dm, xi, Rm);
        st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(kPoints));
      })->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
