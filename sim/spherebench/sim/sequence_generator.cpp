#include "spherebench/sim/sequence_generator.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include "spherebench/render/camera_renderer.h"
#include "spherebench/sim/dataset_writer.h"
#include "spherebench/motion/imu_synth.h"
#include "spherebench/render/landmarks.h"
#include "spherebench/motion/trajectory.h"

namespace sb::sim {

GenerationStats generate_sequence(const Scenario& sc, const std::filesystem::path& out_dir,
                                  const std::string& software_versions, const ProgressFn& progress) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  GenerationStats stats;
  const Trajectory trajectory(sc.trajectory);
  stats.sequence_seconds = static_cast<double>(trajectory.duration_ns()) * 1e-9;
  DatasetWriter writer(out_dir, sc.rig, sc.imu, sc.camera_rate_hz);

  // 1. IMU and ground truth at the IMU rate.
  ImuSynthOptions imu_options;
  imu_options.seed = sc.seed;
  const ImuSynthesizer imu(trajectory, sc.imu, imu_options);
  {
    const std::vector<ImuRecord> records = imu.generate_all();
    std::vector<ImuSample> measured, truth;
    std::vector<GroundTruthState> gt;
    measured.reserve(records.size());
    truth.reserve(records.size());
    gt.reserve(records.size());
    for (const ImuRecord& r : records) {
      measured.push_back(sc.noise.imu ? r.measured : r.truth);
      truth.push_back(r.truth);
      gt.push_back(imu.ground_truth(r));
    }
    writer.write_imu(measured, truth);
    writer.write_ground_truth(gt);
    stats.imu_samples = static_cast<long>(records.size());
  }

  // 2. Scene and landmarks.
  MjScene scene = MjScene::from_file(sc.scene_file.string());
  const std::vector<Landmark> landmarks = sample_landmarks(scene, trajectory, sc.landmarks.count,
                                                           sc.landmarks.min_depth_m, sc.landmarks.max_depth_m, sc.seed);
  {
    std::vector<int> ids;
    std::vector<Vec3> points;
    for (const Landmark& l : landmarks) {
      ids.push_back(l.id);
      points.push_back(l.p_world);
    }
    writer.write_landmarks(ids, points);
    stats.landmarks = static_cast<int>(landmarks.size());
  }

  // 3. Cameras.
  const int n_cams = static_cast<int>(sc.rig.cameras.size());
  std::vector<std::unique_ptr<CameraRenderer>> renderers;
  std::vector<std::vector<CameraFrameTime>> frames(n_cams);
  int max_w = 0, max_h = 0;
  std::size_t n_frames = 0;
  for (int k = 0; k < n_cams; ++k) {
    renderers.push_back(std::make_unique<CameraRenderer>(sc.rig.cameras[k].camera, sc.render.supersample,
                                                         sc.output.rgb));
    max_w = std::max(max_w, renderers.back()->max_face_width());
    max_h = std::max(max_h, renderers.back()->max_face_height());
    frames[k] = camera_frame_times(trajectory.duration_ns(), sc.camera_rate_hz,
                                   sc.rig.cameras[k].timeshift_cam_imu_s, "camera_rate_hz");
    n_frames = std::max(n_frames, frames[k].size());
  }
  FaceRenderer gl(scene, max_w, max_h);
  auto seconds_since = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  stats.seconds_setup = seconds_since(t0);
  // Rendering (OpenGL) stays on this thread and only fills face mosaics; resampling them into the
  // camera images, encoding, casting the landmark visibility rays and writing run on one worker,
  // fed in order through a bounded queue of reusable slots, so the files are written in exactly
  // the order (and with exactly the bytes) of a serial run. Each camera has a ring of two mosaics;
  // with at most 2 × cameras jobs in flight, the job that last used a ring entry has finished.
  struct Job {
    int cam = 0;
    TimeNs t_ns = 0;
    Transform T_world_cam = Transform::Identity();
    double gain = 1.0;
    FaceMosaic* mosaic = nullptr;
    CameraImages images;
  };
  constexpr int kRing = 4;
  std::vector<std::vector<FaceMosaic>> mosaics(static_cast<std::size_t>(n_cams));
  for (int k = 0; k < n_cams; ++k) {
    for (int j = 0; j < kRing; ++j) mosaics[k].push_back(renderers[k]->make_mosaic());
  }
  std::vector<long> images_of_camera(static_cast<std::size_t>(n_cams), 0);
  const std::size_t kSlots = static_cast<std::size_t>(kRing * n_cams);
  std::vector<Job> slots(kSlots);
  std::deque<std::size_t> free_slots, ready;
  for (std::size_t i = 0; i < kSlots; ++i) free_slots.push_back(i);
  const bool with_depth = sc.output.depth || sc.output.masks;
  std::mutex mutex;
  std::condition_variable cv_free, cv_ready;
  bool done_rendering = false;
  std::exception_ptr worker_error;
  long observations_total = 0;
  double worker_remap_s = 0.0, worker_write_s = 0.0, worker_tracks_s = 0.0;  // copied into stats after the join
  // The worker casts its rays in its own copy of the scene state: the render thread moves the rig.
  const auto ray_data = scene.copy_data();
  std::thread worker([&] {
    // A lower scheduling priority for the worker: llvmpipe's rasteriser threads keep the cores
    // they need, and the worker fills the time they leave idle (the slots absorb the lag).
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
    std::vector<Observation> observations;
    ResampleScratch scratch;
    for (;;) {
      std::size_t slot;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv_ready.wait(lock, [&] { return !ready.empty() || done_rendering; });
        if (ready.empty()) return;
        slot = ready.front();
        ready.pop_front();
      }
      Job& job = slots[slot];
      try {
        if (!worker_error) {
          const auto ta = clock::now();
          renderers[job.cam]->resample(*job.mosaic, job.gain, with_depth, &scratch, &job.images);
          const auto tw = clock::now();
          writer.write_camera_frame(job.cam, job.t_ns, job.images.gray,
                                    sc.output.depth ? &job.images.range_m : nullptr,
                                    sc.output.masks ? &job.images.valid : nullptr,
                                    sc.output.rgb ? &job.images.bgr : nullptr);
          const auto tr = clock::now();
          observe_landmarks(scene, sc.rig.cameras[job.cam].camera, job.T_world_cam, landmarks,
                            sc.landmarks.min_depth_m, sc.landmarks.max_depth_m, &observations, ray_data.get());
          for (const Observation& o : observations) writer.write_track(job.cam, job.t_ns, o.id, o.uv_px);
          observations_total += static_cast<long>(observations.size());
          worker_remap_s += std::chrono::duration<double>(tw - ta).count();
          worker_write_s += std::chrono::duration<double>(tr - tw).count();
          worker_tracks_s += seconds_since(tr);
        }
      } catch (...) {
        worker_error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        free_slots.push_back(slot);
      }
      cv_free.notify_one();
    }
  });
  auto stop_worker = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      done_rendering = true;
    }
    cv_ready.notify_one();
    worker.join();
  };
  try {
    for (std::size_t f = 0; f < n_frames; ++f) {
      for (int k = 0; k < n_cams; ++k) {
        if (f >= frames[k].size()) continue;
        const CameraFrameTime& ft = frames[k][f];
        std::size_t slot;
        const auto tw = clock::now();
        {
          std::unique_lock<std::mutex> lock(mutex);
          cv_free.wait(lock, [&] { return !free_slots.empty(); });
          slot = free_slots.front();
          free_slots.pop_front();
        }
        stats.seconds_wait_slot += seconds_since(tw);
        Job& job = slots[slot];
        job.cam = k;
        job.t_ns = ft.t_cam_ns;
        // The rig moves as MuJoCo's mocap body; its cameras are posed from the body's pose.
        scene.set_rig_pose(trajectory.at(ft.t_scene_ns).T_world_body);
        job.T_world_cam = scene.rig_pose() * sc.rig.cameras[k].T_body_cam();
        job.gain = brightness_at(sc.render, static_cast<double>(ft.t_scene_ns) * 1e-9);
        job.mosaic = &mosaics[k][static_cast<std::size_t>(images_of_camera[k]++ % kRing)];
        renderers[k]->render_faces(gl, job.T_world_cam, with_depth, job.mosaic);
        stats.seconds_faces += renderers[k]->last_face_seconds();
        stats.faces_rendered += static_cast<int>(renderers[k]->faces().size());
        {
          std::lock_guard<std::mutex> lock(mutex);
          ready.push_back(slot);
        }
        cv_ready.notify_one();
        ++stats.images;
      }
      ++stats.frames;
      stats.seconds_total = std::chrono::duration<double>(clock::now() - t0).count();
      if (progress) progress(stats.frames, static_cast<int>(n_frames), stats);
    }
  } catch (...) {
    stop_worker();
    throw;
  }
  stop_worker();
  if (worker_error) std::rethrow_exception(worker_error);
  stats.observations = observations_total;
  stats.seconds_remap = worker_remap_s;
  stats.seconds_worker_write = worker_write_s;
  stats.seconds_worker_tracks = worker_tracks_s;
  writer.finish(format_scenario_echo(sc, software_versions));
  stats.seconds_total = std::chrono::duration<double>(clock::now() - t0).count();
  return stats;
}

}  // namespace sb::sim
