#include "spherebench/sim/sequence_generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <sys/resource.h>
#include <unistd.h>

#include "spherebench/motion/imu_synth.h"
#include "spherebench/motion/trajectory.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/motion/sim_random.h"
#include "spherebench/render/camera_renderer.h"
#include "spherebench/render/clearance.h"
#include "spherebench/render/exposure_renderer.h"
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

// IMU (measured and truth) and ground truth at the IMU rate; the IMU faults' events are appended
// to `events`.
long write_imu_and_truth(const Scenario& sc, const Trajectory& trajectory, DatasetWriter* writer,
                         std::vector<FaultEvent>* events) {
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
  if (sc.faults.imu.any()) {
    try {
      writer->write_imu_logged(apply_imu_faults(measured, sc.faults.imu, events), truth);
    } catch (const InputError& e) {
      throw InputError(sc.source + ": " + e.what());
    }
  } else {
    writer->write_imu(measured, truth);
  }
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

// One camera image in flight: posed and rendered on the GL thread (into its face mosaic, or, for
// an image spanning time, fully into `exposed`), then developed, encoded, written and ray-cast for
// landmark visibility on the worker.
struct ImageJob {
  int cam = 0;
  TimeNs t_ns = 0;
  FrameTruth truth;
  bool rendered = false;   // false: a dead or dropped frame (only its rows are written)
  bool exposed = false;    // rendered into `exposure` (rolling shutter or blur)
  Transform T_world_cam = Transform::Identity();  // of mid readout: visibility and first projection
  double schedule_gain = 1.0;  // brightness schedule × camera gain (auto-exposure comes on top)
  FaceMosaic* mosaic = nullptr;
  ExposedImage exposure;
  CameraImages images;
};

// What the worker measures; read after the pipeline has finished.
struct WorkerTimes {
  long observations = 0;
  double remap_s = 0.0, write_s = 0.0, tracks_s = 0.0;
};

// The exposure timing of frame `ft` of camera k, or nothing when its exposure does not lie inside
// the trajectory.
std::optional<ExposureTiming> frame_timing(const Scenario& sc, int k, const CameraFrameTime& ft, TimeNs duration_ns,
                                           int height_px) {
  const CameraEffect& e = sc.effects.cameras[static_cast<std::size_t>(k)];
  ExposureTiming t;
  t.t_capture_ns = ft.t_scene_ns;
  if (e.frame_jitter_s > 0.0) {
    // A seeded Gaussian, truncated at 3σ (a real trigger's jitter is bounded).
    const double z = std::clamp(standard_normal(sc.seed, kStreamFrameJitter, static_cast<std::uint64_t>(ft.index),
                                                static_cast<std::uint64_t>(k)),
                                -3.0, 3.0);
    t.t_capture_ns += static_cast<TimeNs>(std::llround(z * e.frame_jitter_s * 1e9));
  }
  if (const CameraFaults* f = sc.faults.camera(k)) t.t_capture_ns += static_cast<TimeNs>(std::llround(f->delay_s * 1e9));
  t.exposure_ns = static_cast<TimeNs>(std::llround(e.exposure_s * 1e9));
  t.line_delay_ns = e.line_delay_s * 1e9;
  t.bands = e.bands();
  t.samples = e.time_samples();
  if (first_sample_time_ns(t, height_px) < 0 || last_sample_time_ns(t, height_px) > duration_ns) return std::nullopt;
  return t;
}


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
  std::vector<FaultEvent> fault_events;
  stats.imu_samples = write_imu_and_truth(sc, trajectory, &writer, &fault_events);
  const std::vector<Landmark> landmarks = write_landmarks(sc, scene, trajectory, &writer);
  stats.landmarks = static_cast<int>(landmarks.size());
  // Landmark positions by id (ids increase but may skip a landmark that found no surface).
  std::vector<Vec3> p_world_of_id(landmarks.empty() ? 0 : static_cast<std::size_t>(landmarks.back().id) + 1,
                                  Vec3::Zero());
  for (const Landmark& l : landmarks) p_world_of_id[static_cast<std::size_t>(l.id)] = l.p_world;

  // Cameras: a renderer, the frames with their timing and faults, and the effects of each.
  const int n_cams = static_cast<int>(sc.rig.cameras.size());
  const TimeNs duration_ns = trajectory.duration_ns();
  std::vector<std::unique_ptr<CameraRenderer>> renderers;
  std::vector<std::unique_ptr<ExposureRenderer>> exposure_renderers(static_cast<std::size_t>(n_cams));
  struct Frame {
    CameraFrameTime time;
    ExposureTiming timing;
    FrameFault fault = FrameFault::none;
  };
  std::vector<std::vector<Frame>> frames(static_cast<std::size_t>(n_cams));
  std::vector<cv::Mat> vignettes(static_cast<std::size_t>(n_cams));
  std::vector<char> developed(static_cast<std::size_t>(n_cams), 0);  // through develop_image (not resample)
  int max_w = 0, max_h = 0;
  std::size_t n_frames = 0;
  for (int k = 0; k < n_cams; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const CameraEffect& effect = sc.effects.cameras[kk];
    const Camera& camera = sc.rig.cameras[kk].camera;
    if (sc.output.images) {
      renderers.push_back(std::make_unique<CameraRenderer>(camera, sc.render.supersample, sc.output.rgb));
      max_w = std::max(max_w, renderers.back()->max_face_width());
      max_h = std::max(max_h, renderers.back()->max_face_height());
      if (effect.rolling() || effect.blurred()) {
        exposure_renderers[kk] =
            std::make_unique<ExposureRenderer>(*renderers.back(), camera.height_px(), effect.bands());
      }
    }
    vignettes[kk] = vignette_factors(camera, effect.vignetting);
    developed[kk] = exposure_renderers[kk] || !vignettes[kk].empty() || sc.effects.auto_exposure.enabled;
    std::vector<TimeNs> stamps;
    for (const CameraFrameTime& ft : camera_frame_times(duration_ns, sc.camera_rate_hz,
                                                        sc.rig.cameras[kk].timeshift_cam_imu_s, "camera_rate_hz")) {
      if (const std::optional<ExposureTiming> t = frame_timing(sc, k, ft, duration_ns, camera.height_px())) {
        frames[kk].push_back(Frame{ft, *t, FrameFault::none});
        stamps.push_back(ft.t_cam_ns);
      }
    }
    try {
      const std::vector<FrameFault> faults = camera_frame_faults(sc.faults.camera(k), stamps);
      for (std::size_t f = 0; f < faults.size(); ++f) {
        frames[kk][f].fault = faults[f];
        if (faults[f] != FrameFault::none) {
          fault_events.push_back(FaultEvent{sc.rig.cameras[kk].label, to_string(faults[f]), stamps[f], ""});
        }
      }
    } catch (const InputError& e) {
      throw InputError(sc.source + ": " + e.what());
    }
    if (const CameraFaults* f = sc.faults.camera(k); f && f->delay_s != 0.0) {
      fault_events.push_back(FaultEvent{sc.rig.cameras[kk].label, "delay", stamps.empty() ? 0 : stamps.front(),
                                        "every frame captured " + format_shortest(f->delay_s) +
                                            " s after the time its stamp and the camchain give"});
    }
    n_frames = std::max(n_frames, frames[kk].size());
  }
  writer.write_faults(fault_events);
  std::optional<FaceRenderer> gl_context;
  if (sc.output.images) gl_context.emplace(scene, max_w, max_h);
  stats.seconds_setup = seconds_since(t0);

  // Rendering (OpenGL) stays on this thread and only fills face mosaics (or, for images spanning
  // time, whole exposures); everything else runs on the pipeline's worker, in order, so the files
  // have exactly the bytes of a serial run. Each camera has a ring of kRing mosaics and the
  // pipeline kRing slots per camera: when a ring entry comes round again, the job that used it has
  // been processed.
  constexpr int kRing = 4;
  std::vector<std::vector<FaceMosaic>> mosaics(static_cast<std::size_t>(n_cams));
  for (int k = 0; k < n_cams && sc.output.images; ++k) {
    for (int j = 0; j < kRing; ++j) mosaics[k].push_back(renderers[k]->make_mosaic());
  }
  std::vector<long> images_of_camera(static_cast<std::size_t>(n_cams), 0);
  const bool with_depth = sc.output.depth || sc.output.masks;
  // The worker casts its rays in its own copy of the scene state: the render thread moves the rig.
  const auto ray_data = scene.copy_data();
  WorkerTimes worker;
  std::vector<Observation> observations;
  ResampleScratch scratch;
  // Auto-exposure: each camera's gain, updated by the worker from the frames it develops in order.
  std::vector<double> ae_gain(static_cast<std::size_t>(n_cams), 1.0);
  const AutoExposure& ae = sc.effects.auto_exposure;
  const double ae_step = ae.enabled ? 1.0 - std::exp(-1.0 / (sc.camera_rate_hz * ae.time_constant_s)) : 0.0;
  // Poses on any thread: the trajectory is immutable.
  auto pose_of = [&](int cam) {
    const Transform T_body_cam = sc.rig.cameras[static_cast<std::size_t>(cam)].T_body_cam();
    return [&trajectory, T_body_cam](TimeNs t) { return trajectory.at(t).T_world_body * T_body_cam; };
  };
  // The truth observations of a frame the camera saw (a clean, jittered or delayed one).
  auto write_tracks = [&](const ImageJob& job) {
    const auto kk = static_cast<std::size_t>(job.cam);
    {
      const Camera& camera = sc.rig.cameras[kk].camera;
      observe_landmarks(scene, camera, job.T_world_cam, landmarks, sc.landmarks.min_depth_m,
                        sc.landmarks.max_depth_m, &observations, ray_data.get());
      const double line_delay_ns = job.truth.line_delay_ns;
      const auto pose_at = pose_of(job.cam);
      for (const Observation& o : observations) {
        Vec2 uv = o.uv_px;
        // A rolling shutter images each landmark at its own row's time.
        if (line_delay_ns > 0.0 &&
            !project_at_row_time(camera, pose_at, p_world_of_id[static_cast<std::size_t>(o.id)],
                                 job.truth.t_capture_ns, line_delay_ns, &uv)) {
          continue;
        }
        writer.write_track(job.cam, job.t_ns, o.id, uv);
        ++worker.observations;
      }
    }
  };
  auto process = [&](ImageJob& job) {
    const auto kk = static_cast<std::size_t>(job.cam);
    if (!job.rendered) {
      if (job.truth.fault == FrameFault::dropped) writer.write_camera_row_without_file(job.cam, job.t_ns);
      writer.write_frame_truth(job.cam, job.truth);
      return;
    }
    if (!sc.output.images) {
      // Tracks only: no image is rendered or listed.
      job.truth.gain = job.schedule_gain;
      writer.write_frame_truth(job.cam, job.truth);
      const auto tr = Clock::now();
      if (job.truth.fault == FrameFault::none) write_tracks(job);
      worker.tracks_s += seconds_since(tr);
      return;
    }
    const auto ta = Clock::now();
    const CameraRenderer& renderer = *renderers[kk];
    const double gain = job.schedule_gain * ae_gain[kk];
    job.truth.gain = gain;
    if (!developed[kk]) {
      renderer.resample(*job.mosaic, gain, with_depth, &scratch, &job.images);
    } else {
      if (!job.exposed) {
        // One instant: the mosaic's samples summed, then developed like an exposure.
        const int w = renderer.liftable().cols, h = renderer.liftable().rows;
        job.exposure.sum.create(h, w, CV_16UC1);
        job.exposure.sum.setTo(0);
        if (sc.output.rgb) {
          job.exposure.sum_bgr.create(h, w, CV_16UC3);
          job.exposure.sum_bgr.setTo(cv::Scalar::all(0));
        }
        renderer.accumulate(*job.mosaic, 0, h, &scratch, &job.exposure.sum,
                            sc.output.rgb ? &job.exposure.sum_bgr : nullptr);
        job.exposure.samples = renderer.samples_per_pixel();
        if (with_depth) {
          job.exposure.depth.range_m.create(h, w, CV_32FC1);
          job.exposure.depth.valid.create(h, w, CV_8UC1);
          renderer.resample_depth(*job.mosaic, 0, h, &job.exposure.depth);
        }
      }
      CameraRenderer::develop_image(job.exposure.sum, job.exposure.samples, gain, vignettes[kk], &job.images.gray);
      if (sc.output.rgb) {
        CameraRenderer::develop_image(job.exposure.sum_bgr, job.exposure.samples, gain, vignettes[kk],
                                      &job.images.bgr);
      }
      if (with_depth) {
        job.images.range_m = job.exposure.depth.range_m;
        job.images.valid = job.exposure.depth.valid;
      }
    }
    if (ae.enabled) {
      // The gain moves toward target / mean by the fraction ae_step in log space.
      const double mean = std::max(0.5, cv::mean(job.images.gray, renderer.liftable())[0]);
      ae_gain[kk] = std::clamp(ae_gain[kk] * std::pow(ae.target_mean / mean, ae_step), ae.min_gain, ae.max_gain);
    }
    const bool visible = job.truth.fault == FrameFault::none;
    if (!visible) {
      const double level = job.truth.fault == FrameFault::black ? 0.0 : 255.0;
      job.images.gray.setTo(level);
      if (sc.output.rgb) job.images.bgr.setTo(cv::Scalar::all(level));
    }
    const auto tw = Clock::now();
    writer.write_camera_frame(job.cam, job.t_ns, job.images.gray, sc.output.depth ? &job.images.range_m : nullptr,
                              sc.output.masks ? &job.images.valid : nullptr,
                              sc.output.rgb ? &job.images.bgr : nullptr);
    writer.write_frame_truth(job.cam, job.truth);
    const auto tr = Clock::now();
    if (visible) write_tracks(job);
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
      const auto kk = static_cast<std::size_t>(k);
      if (f >= frames[kk].size()) continue;
      const Frame& fr = frames[kk][f];
      const auto tw = Clock::now();
      const std::size_t slot = pipeline.acquire();
      stats.seconds_wait_slot += seconds_since(tw);
      ImageJob& job = pipeline.job(slot);
      job.cam = k;
      job.t_ns = fr.time.t_cam_ns;
      job.truth = FrameTruth{fr.time.t_cam_ns, fr.timing.t_capture_ns, fr.timing.exposure_ns, fr.timing.line_delay_ns,
                             1.0, fr.fault};
      job.rendered = fr.fault != FrameFault::dropped && fr.fault != FrameFault::dead;
      job.exposed = exposure_renderers[kk] != nullptr;
      if (!job.rendered) {
        pipeline.submit(slot);
        continue;
      }
      if (!sc.output.images) {
        // Tracks only: the pose of mid readout for visibility and the first projection.
        const Camera& camera = sc.rig.cameras[kk].camera;
        const TimeNs t_mid = fr.timing.t_capture_ns + static_cast<TimeNs>(std::llround(
                                                          0.5 * (camera.height_px() - 1) * fr.timing.line_delay_ns));
        job.T_world_cam = trajectory.at(t_mid).T_world_body * sc.rig.cameras[kk].T_body_cam();
        job.schedule_gain = brightness_at(sc.render, static_cast<double>(fr.time.t_scene_ns) * 1e-9) *
                            camera_gain(sc.render, kk) *
                          interpolate_gain(sc.effects.cameras[kk].gain_schedule,
                                           static_cast<double>(fr.time.t_scene_ns) * 1e-9);
        pipeline.submit(slot);
        continue;
      }
      const Camera& camera = sc.rig.cameras[kk].camera;
      // Visibility and the first projection of the truth tracks: the pose at mid readout.
      const TimeNs t_mid = fr.timing.t_capture_ns +
                           static_cast<TimeNs>(std::llround(0.5 * (camera.height_px() - 1) * fr.timing.line_delay_ns));
      const Transform T_body_cam = sc.rig.cameras[kk].T_body_cam();
      job.schedule_gain = brightness_at(sc.render, static_cast<double>(fr.time.t_scene_ns) * 1e-9) *
                          camera_gain(sc.render, kk) *
                          interpolate_gain(sc.effects.cameras[kk].gain_schedule,
                                           static_cast<double>(fr.time.t_scene_ns) * 1e-9);
      if (job.exposed) {
        // The rig moves as MuJoCo's mocap body; its cameras are posed from the body's pose.
        auto pose_at = [&](TimeNs t) {
          scene.set_rig_pose(trajectory.at(t).T_world_body);
          return scene.rig_pose() * T_body_cam;
        };
        job.T_world_cam = trajectory.at(t_mid).T_world_body * T_body_cam;
        exposure_renderers[kk]->render(*gl_context, *renderers[kk], fr.timing, pose_at, with_depth, sc.output.rgb,
                                       &job.exposure);
        stats.seconds_faces += exposure_renderers[kk]->last_face_seconds();
        stats.faces_rendered += exposure_renderers[kk]->last_faces_rendered();
      } else {
        scene.set_rig_pose(trajectory.at(fr.timing.t_capture_ns).T_world_body);
        job.T_world_cam = scene.rig_pose() * T_body_cam;
        job.mosaic = &mosaics[kk][static_cast<std::size_t>(images_of_camera[kk]++ % kRing)];
        renderers[kk]->render_faces(*gl_context, job.T_world_cam, with_depth, job.mosaic);
        stats.seconds_faces += renderers[kk]->last_face_seconds();
        stats.faces_rendered += static_cast<int>(renderers[kk]->faces().size());
      }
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
