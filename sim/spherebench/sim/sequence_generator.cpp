#include "spherebench/sim/sequence_generator.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include <sys/resource.h>
#include <unistd.h>

#include "spherebench/motion/imu_synth.h"
#include "spherebench/motion/trajectory.h"
#include "spherebench/core/common/error.h"
#include "spherebench/render/camera_renderer.h"
#include "spherebench/render/clearance.h"
#include "spherebench/render/landmarks.h"
#include "spherebench/sim/dataset_writer.h"
#include "spherebench/sim/slot_pipeline.h"

namespace sb::sim {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

void refuse_collisions(const Scenario& sc, const MjScene& scene, const Trajectory& trajectory) {
  const std::optional<ClearanceViolation> v =
      find_clearance_violation(scene, trajectory, sc.rig, sc.clearance_m, sc.imu_period_ns);
  if (!v) return;
  char at[64];
  std::snprintf(at, sizeof(at), "%.3f", static_cast<double>(v->t_ns) * 1e-9);
  const std::string cam = sc.rig.cameras[v->camera].label;
  std::string what;
  if (v->outside) {
    what = "at t = " + std::string(at) + " s the centre of " + cam + " is outside the " + sc.scene +
           " scene (a ray from it escapes; every ray hits the scene at the start)";
  } else {
    char d[32];
    std::snprintf(d, sizeof(d), "%.3f", v->distance_m);
    char c[32];
    std::snprintf(c, sizeof(c), "%g", sc.clearance_m);
    what = "at t = " + std::string(at) + " s the centre of " + cam + " is " + d + " m from geom '" + v->geom +
           "' of the " + sc.scene + " scene, within clearance_m " + c + " m";
  }
  throw InputError(sc.source + ": trajectory: " + what +
                   " (expected a trajectory that keeps the rig inside the scene and clear of its geometry; "
                   "lower clearance_m, or pass --allow-collisions to render it anyway)");
}

// IMU (measured and truth) and ground truth at the IMU rate.
long write_imu_and_truth(const Scenario& sc, const Trajectory& trajectory, DatasetWriter* writer) {
  ImuSynthOptions imu_options;
  imu_options.seed = sc.seed;
  const ImuSynthesizer imu(trajectory, sc.imu, imu_options);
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
  writer->write_imu(measured, truth);
  writer->write_ground_truth(gt);
  return static_cast<long>(records.size());
}

// Landmarks on the scene's surfaces, written to landmarks.csv.
std::vector<Landmark> write_landmarks(const Scenario& sc, const MjScene& scene, const Trajectory& trajectory,
                                      DatasetWriter* writer) {
  std::vector<Landmark> landmarks = sample_landmarks(scene, trajectory, sc.landmarks.count,
                                                     sc.landmarks.min_depth_m, sc.landmarks.max_depth_m, sc.seed);
  std::vector<int> ids;
  std::vector<Vec3> points;
  for (const Landmark& l : landmarks) {
    ids.push_back(l.id);
    points.push_back(l.p_world);
  }
  writer->write_landmarks(ids, points);
  return landmarks;
}

// One camera image in flight: posed and rendered into its face mosaic on the GL thread, then
// resampled, encoded, written and ray-cast for landmark visibility on the worker.
struct ImageJob {
  int cam = 0;
  TimeNs t_ns = 0;
  Transform T_world_cam = Transform::Identity();
  double gain = 1.0;
  FaceMosaic* mosaic = nullptr;
  CameraImages images;
};

// What the worker measures; read after the pipeline has finished.
struct WorkerTimes {
  long observations = 0;
  double remap_s = 0.0, write_s = 0.0, tracks_s = 0.0;
};

}  // namespace

GenerationStats generate_sequence(const Scenario& sc, const std::filesystem::path& out_dir,
                                  const std::string& software_versions, const ProgressFn& progress,
                                  bool check_clearance) {
  const auto t0 = Clock::now();
  GenerationStats stats;
  const Trajectory trajectory(sc.trajectory);
  stats.sequence_seconds = static_cast<double>(trajectory.duration_ns()) * 1e-9;
  MjScene scene = MjScene::from_file(sc.scene_file.string());
  if (check_clearance) refuse_collisions(sc, scene, trajectory);
  DatasetWriter writer(out_dir, sc.rig, sc.imu, sc.camera_rate_hz);
  stats.imu_samples = write_imu_and_truth(sc, trajectory, &writer);
  const std::vector<Landmark> landmarks = write_landmarks(sc, scene, trajectory, &writer);
  stats.landmarks = static_cast<int>(landmarks.size());

  // Cameras: a renderer and the frame times of each.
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
  stats.seconds_setup = seconds_since(t0);

  // Rendering (OpenGL) stays on this thread and only fills face mosaics; everything else runs on
  // the pipeline's worker, in order, so the files have exactly the bytes of a serial run. Each
  // camera has a ring of kRing mosaics and the pipeline kRing slots per camera: when a ring entry
  // comes round again, the job that used it has been processed.
  constexpr int kRing = 4;
  std::vector<std::vector<FaceMosaic>> mosaics(static_cast<std::size_t>(n_cams));
  for (int k = 0; k < n_cams; ++k) {
    for (int j = 0; j < kRing; ++j) mosaics[k].push_back(renderers[k]->make_mosaic());
  }
  std::vector<long> images_of_camera(static_cast<std::size_t>(n_cams), 0);
  const bool with_depth = sc.output.depth || sc.output.masks;
  // The worker casts its rays in its own copy of the scene state: the render thread moves the rig.
  const auto ray_data = scene.copy_data();
  WorkerTimes worker;
  std::vector<Observation> observations;
  ResampleScratch scratch;
  auto process = [&](ImageJob& job) {
    const auto ta = Clock::now();
    renderers[job.cam]->resample(*job.mosaic, job.gain, with_depth, &scratch, &job.images);
    const auto tw = Clock::now();
    writer.write_camera_frame(job.cam, job.t_ns, job.images.gray, sc.output.depth ? &job.images.range_m : nullptr,
                              sc.output.masks ? &job.images.valid : nullptr,
                              sc.output.rgb ? &job.images.bgr : nullptr);
    const auto tr = Clock::now();
    observe_landmarks(scene, sc.rig.cameras[job.cam].camera, job.T_world_cam, landmarks, sc.landmarks.min_depth_m,
                      sc.landmarks.max_depth_m, &observations, ray_data.get());
    for (const Observation& o : observations) writer.write_track(job.cam, job.t_ns, o.id, o.uv_px);
    worker.observations += static_cast<long>(observations.size());
    worker.remap_s += std::chrono::duration<double>(tw - ta).count();
    worker.write_s += std::chrono::duration<double>(tr - tw).count();
    worker.tracks_s += seconds_since(tr);
  };
  // A lower scheduling priority for the worker: llvmpipe's rasteriser threads keep the cores they
  // need, and the worker fills the time they leave idle (the slots absorb the lag).
  auto lower_priority = [] { setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19); };
  SlotPipeline<ImageJob> pipeline(static_cast<std::size_t>(kRing * n_cams), process, lower_priority);
  for (std::size_t f = 0; f < n_frames; ++f) {
    for (int k = 0; k < n_cams; ++k) {
      if (f >= frames[k].size()) continue;
      const CameraFrameTime& ft = frames[k][f];
      const auto tw = Clock::now();
      const std::size_t slot = pipeline.acquire();
      stats.seconds_wait_slot += seconds_since(tw);
      ImageJob& job = pipeline.job(slot);
      job.cam = k;
      job.t_ns = ft.t_cam_ns;
      // The rig moves as MuJoCo's mocap body; its cameras are posed from the body's pose.
      scene.set_rig_pose(trajectory.at(ft.t_scene_ns).T_world_body);
      job.T_world_cam = scene.rig_pose() * sc.rig.cameras[k].T_body_cam();
      job.gain = brightness_at(sc.render, static_cast<double>(ft.t_scene_ns) * 1e-9) *
                 camera_gain(sc.render, static_cast<std::size_t>(k));
      job.mosaic = &mosaics[k][static_cast<std::size_t>(images_of_camera[k]++ % kRing)];
      renderers[k]->render_faces(gl, job.T_world_cam, with_depth, job.mosaic);
      stats.seconds_faces += renderers[k]->last_face_seconds();
      stats.faces_rendered += static_cast<int>(renderers[k]->faces().size());
      pipeline.submit(slot);
      ++stats.images;
    }
    ++stats.frames;
    stats.seconds_total = seconds_since(t0);
    if (progress) progress(stats.frames, static_cast<int>(n_frames), stats);
  }
  pipeline.finish();
  stats.observations = worker.observations;
  stats.seconds_remap = worker.remap_s;
  stats.seconds_worker_write = worker.write_s;
  stats.seconds_worker_tracks = worker.tracks_s;
  writer.finish(format_scenario_echo(sc, software_versions));
  stats.seconds_total = seconds_since(t0);
  return stats;
}

}  // namespace sb::sim
