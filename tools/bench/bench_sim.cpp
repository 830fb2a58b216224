// Simulator throughput, measured in one run (prints figures; writes bench_sim.yaml beside them):
//  - raw face rendering: the same faces the scenario's cameras need, rendered by MuJoCo + OSMesa
//    (render + read-back, nothing else) at poses along the trajectory → faces/s and the frame rate
//    that face rendering alone would allow;
//  - generation: the whole scenario through generate_sequence (IMU, landmarks, rendering, remap,
//    depth, tracks, PNG/PFM/CSV output) → frames/s and × real time;
//  - their ratio (goal ≥ 85 %) and the real-time factor (goal ≥ 0.5× for seeker_omni4).
//
//   build/tools/bench_sim [SCENARIO.yaml] [--frames N] [--supersample K] [-o OUTDIR]
#include <chrono>
#include <sys/resource.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "spherebench/render/camera_renderer.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "spherebench/motion/trajectory.h"

namespace fs = std::filesystem;
using namespace sb;
using namespace sb::sim;

int main(int argc, char** argv) {
  fs::path scenario_file = fs::path(SPHEREBENCH_SOURCE_DIR) / "scenarios/seeker_omni4_room.yaml";
  int raw_frames = 100, supersample = -1;
  fs::path out = fs::temp_directory_path() / "spherebench_bench_sim";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: bench_sim [SCENARIO.yaml] [--frames N] [--supersample K] [-o OUTDIR]\n");
      return 0;
    } else if (a == "--frames" && i + 1 < argc) {
      raw_frames = std::stoi(argv[++i]);
    } else if (a == "--supersample" && i + 1 < argc) {
      supersample = std::stoi(argv[++i]);
    } else if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else {
      scenario_file = a;
    }
  }
  ScenarioDirs dirs;
  dirs.rigs_dir = fs::path(SPHEREBENCH_SOURCE_DIR) / "rigs";
  dirs.models_dir = fs::path(SPHEREBENCH_SOURCE_DIR) / "models";
  Scenario sc = load_scenario(scenario_file, dirs);
  if (supersample > 0) sc.render.supersample = supersample;

  // Raw face rendering of the same faces.
  const Trajectory trajectory(sc.trajectory);
  const MjScene scene = MjScene::from_file(sc.scene_file.string());
  std::vector<std::unique_ptr<CameraRenderer>> renderers;
  int w = 0, h = 0, faces_per_frame = 0;
  for (const RigCamera& rc : sc.rig.cameras) {
    renderers.push_back(std::make_unique<CameraRenderer>(rc.camera, sc.render.supersample));
    w = std::max(w, renderers.back()->max_face_width());
    h = std::max(h, renderers.back()->max_face_height());
    faces_per_frame += static_cast<int>(renderers.back()->faces().size());
  }
  FaceRenderer gl(scene, w, h);
  // The same read-back as generation: depth only when the scenario writes depth or masks.
  const bool with_depth = sc.output.depth || sc.output.masks;
  cv::Mat gray(h, w, CV_8UC1), z(h, w, CV_32FC1);
  auto cpu_seconds = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  // Frames/s of face rendering alone (the first frame, which warms up, is not timed) and the
  // cores it kept busy. Measured before and after the generation run: this machine's speed
  // drifts by several per cent over a minute, so the ratio uses their mean.
  auto raw_rate = [&](double* cores) {
    double raw_s = 0.0;
    const double cpu0 = cpu_seconds();
    const auto wall0 = std::chrono::steady_clock::now();
    for (int f = 0; f < raw_frames; ++f) {
      const TimeNs t = trajectory.duration_ns() * f / std::max(1, raw_frames);
      const Transform T_world_body = trajectory.at(t).T_world_body;
      for (std::size_t k = 0; k < renderers.size(); ++k) {
        const Transform T_world_cam = T_world_body * sc.rig.cameras[k].T_body_cam();
        for (const FaceSpec& face : renderers[k]->faces()) {
          const auto t0 = std::chrono::steady_clock::now();
          gl.render(T_world_cam, face, gray(cv::Rect(0, 0, face.width_px, face.height_px)),
                    with_depth ? z(cv::Rect(0, 0, face.width_px, face.height_px)) : cv::Mat());
          if (f > 0) raw_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
      }
    }
    *cores = (cpu_seconds() - cpu0) / std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return (raw_frames - 1) / raw_s;
  };
  double raw_cores_before = 0.0, raw_cores_after = 0.0;
  const double raw_fps_before = raw_rate(&raw_cores_before);
  const double gen_cpu0 = cpu_seconds();

  // The whole generation.
  fs::remove_all(out);
  std::printf("generating %s (%.1f s, %zu cameras, supersample %d) into %s ...\n", sc.name.c_str(),
              sc.trajectory.static_start_s + sc.trajectory.duration_s, sc.rig.cameras.size(), sc.render.supersample,
              out.c_str());
  const GenerationStats s = generate_sequence(sc, out, "bench_sim");
  const double gen_fps = s.frames / s.seconds_total;
  const double gen_cores = (cpu_seconds() - gen_cpu0) / s.seconds_total;
  const double raw_fps_after = raw_rate(&raw_cores_after);
  const double raw_fps = 0.5 * (raw_fps_before + raw_fps_after);
  const double raw_cores = 0.5 * (raw_cores_before + raw_cores_after);
  const double rt = s.sequence_seconds / s.seconds_total;
  std::printf("raw face rendering:  %d faces per frame, %.1f faces/s, %.2f frames/s (%.2f before, %.2f after)\n",
              faces_per_frame, raw_fps * faces_per_frame, raw_fps, raw_fps_before, raw_fps_after);
  std::printf("cores busy:          raw rendering %.2f, generation %.2f\n", raw_cores, gen_cores);
  std::printf("generation:          %d frames in %.1f s = %.2f frames/s, %.2fx real time (goal 0.5x)\n", s.frames,
              s.seconds_total, gen_fps, rt);
  std::printf("generation / raw:    %.1f %% of the raw face-render rate (goal 85 %%); %.1f %% of the run in faces\n",
              100.0 * gen_fps / raw_fps, 100.0 * s.seconds_faces / s.seconds_total);
  std::printf("render thread:       setup %.2f s, faces %.2f s, waiting for the worker %.2f s\n", s.seconds_setup,
              s.seconds_faces, s.seconds_wait_slot);
  std::printf("worker thread:       resampling %.2f s, encoding + writing %.2f s, tracks %.2f s\n", s.seconds_remap,
              s.seconds_worker_write, s.seconds_worker_tracks);
  std::ofstream yaml(out / "bench_sim.yaml");
  yaml << "scenario: " << sc.name << "\nsupersample: " << sc.render.supersample << "\nfaces_per_frame: "
       << faces_per_frame << "\nraw_frames_per_s: " << raw_fps << "\ngeneration_frames_per_s: " << gen_fps
       << "\nreal_time_factor: " << rt << "\nratio_to_raw: " << gen_fps / raw_fps << "\n";
  return 0;
}
