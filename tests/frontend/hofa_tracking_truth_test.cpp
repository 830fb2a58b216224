// The HOFA front-end over a rendered sequence (real MuJoCo + OSMesa: the default scenario cut to
// 4 s of motion, depth maps on) with ground-truth poses, measured against the rendered truth:
// every observation against the true projection of its point (from the rendered range at its
// first observation, independent of the simulator's landmark list), the depth filter against the
// true inverse range; determinism; and frames that real logs have: a camera missing for a span,
// all-black and saturated frames, a frame without any image.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <opencv2/core/utility.hpp>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/vio/frontend/hofa_tracker.h"
#include "spherebench/vio/pipeline/track_run.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"
#include "support/frontend_frames.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::frontend {
namespace {

namespace fs = std::filesystem;

// 4 s of the default ellipse from its moving start (81 frames × 4 fisheyes), with depth maps.
fs::path sequence() { return test::default_moving_cut(); }

vio::TrackRunResult track(const fs::path& out, vio::PoseSource poses = vio::PoseSource::truth) {
  vio::TrackRunOptions o;
  o.dataset_dir = sequence();
  o.output_dir = out;
  o.poses = poses;
  o.overlay_every = 40;
  std::ostringstream summary, warnings;
  return vio::run_track(o, {}, summary, warnings);
}

TEST(HofaTrackingTruth, ObservationsMatchTheTrueProjectionsAtEveryTrackAge) {
  const vio::TrackRunResult r = track(test::temp_path("out"));
  ASSERT_TRUE(r.truth.has_value());
  const vio::TrackTruthFigures& t = *r.truth;
  std::printf("[ figures ] %zu frames, %ld points with truth, %ld observations: error median %.3f p95 %.3f max %.2f px; "
              "median at age 5 %.3f (%ld), at age 50 %.3f (%ld); %.2f ms/frame median\n",
              r.frames, t.points, t.observations, t.median_px, t.p95_px, t.max_px, t.median_age5_px,
              t.observations_age5, t.median_age50_px, t.observations_age50, r.stage_ms_median.back());
  EXPECT_EQ(r.frames, 81u);
  EXPECT_GT(t.points, 200);
  EXPECT_GT(t.observations, 8000);
  // The front-end's targets against rendered truth: sub-pixel median and 95th percentile.
  EXPECT_LT(t.median_px, 0.3);
  EXPECT_LT(t.p95_px, 1.0);
  // Aligned against the keyframe patch, not the previous frame: tracks 50 frames (2.5 s, about
  // 2 m of travel) old stay inside the median target (measured 0.082 px at age 5, 0.230 px at age 50:
  // the error grows with the viewpoint change from the keyframe, not frame by frame).
  ASSERT_GT(t.observations_age50, 50);
  EXPECT_LT(t.median_age50_px, 0.3);
}

TEST(HofaTrackingTruth, ConvergedSeedsHoldTheRenderedInverseRange) {
  const vio::TrackRunResult r = track(test::temp_path("out"));
  ASSERT_TRUE(r.truth.has_value());
  const vio::TrackTruthFigures& t = *r.truth;
  std::printf("[ figures ] %ld seeds with truth, initial range holds it for %.4f; %ld converged, within 3 sigma %.4f, "
              "median relative error %.4f\n",
              t.seeds_initialised, t.initial_range_holds_truth, t.seeds_converged, t.converged_within_3_sigma,
              t.converged_median_relative_error);
  ASSERT_GT(t.seeds_converged, 150);
  EXPECT_GE(t.converged_within_3_sigma, 0.97);
  EXPECT_LT(t.converged_median_relative_error, 0.02);
  EXPECT_GE(t.initial_range_holds_truth, 0.99);
}

TEST(HofaTrackingTruth, ImuOnlyPosesTrackAsWellWhileTheirDriftIsSmall) {
  const vio::TrackRunResult r = track(test::temp_path("out"), vio::PoseSource::imu);
  ASSERT_TRUE(r.truth.has_value());
  std::printf("[ figures ] IMU-only poses: drift %.3f m / %.3f deg after 4 s; error median %.3f p95 %.3f px\n",
              r.imu_final_position_error_m, r.imu_final_orientation_error_deg, r.truth->median_px, r.truth->p95_px);
  // The simulated IMU's noise and bias walk drift it by centimetres in 4 s (measured 6.5 cm,
  // 0.04°); beyond 0.2 m the prediction would be broken.
  EXPECT_LT(r.imu_final_position_error_m, 0.2);
  EXPECT_GT(r.imu_final_position_error_m, 0.0);  // the IMU, not the truth, drove it
  // Alignment absorbs the prediction error: the same targets as with truth poses.
  EXPECT_LT(r.truth->median_px, 0.3);
  EXPECT_LT(r.truth->p95_px, 1.0);
}

TEST(HofaTrackingTruth, TheSameFramesGiveTheSameBytes) {
  const fs::path a = test::temp_path("a"), b = test::temp_path("b");
  track(a);
  track(b);
  for (const char* f : {"observations.csv", "points.csv", "truth_errors.csv"}) {
    EXPECT_NO_FATAL_FAILURE(test::expect_same_text(a / f, b / f)) << f;
  }
}

TEST(HofaTrackingTruth, OneAndTwoThreadsGiveTheSameBytes) {
  const fs::path one = test::temp_path("one"), two = test::temp_path("two");
  cv::setNumThreads(1);
  track(one);
  cv::setNumThreads(2);
  track(two);
  cv::setNumThreads(-1);
  for (const char* f : {"observations.csv", "points.csv", "truth_errors.csv"}) {
    EXPECT_NO_FATAL_FAILURE(test::expect_same_text(one / f, two / f)) << f;
  }
}

// Runs the tracker over the sequence's frames with `edit(frame, images)` applied first; returns
// the observations per frame.
std::vector<FrontendOutput> run_with(const test::FrameEdit& edit, FrontendCounters* counters) {
  static const test::TruthFrames truth = test::load_truth_frames(sequence());
  HofaTracker tracker(truth.rig, PanoramaSpec{}, HofaOptions{});
  std::vector<FrontendOutput> outs = test::run_frontend(tracker, sequence(), truth, edit);
  *counters = tracker.counters();
  return outs;
}

int observations_in(const FrontendOutput& o, int cam) {
  int n = 0;
  for (const PixelObservation& p : o.observations) n += p.cam == cam ? 1 : 0;
  return n;
}

TEST(HofaTrackingFaults, ACameraMissingForASpanHidesItsPointsAndTrackingResumes) {
  FrontendCounters clean_counters, counters;
  const std::vector<FrontendOutput> clean = run_with([](std::size_t, std::vector<cv::Mat>&) {}, &clean_counters);
  const std::vector<FrontendOutput> out = run_with(
      [](std::size_t f, std::vector<cv::Mat>& images) {
        if (f >= 20 && f < 30) images[2] = cv::Mat();
      },
      &counters);
  for (std::size_t f = 20; f < 30; ++f) EXPECT_EQ(observations_in(out[f], 2), 0) << f;
  // A missing image is not the points' failure: cam2's points are back right after the span.
  EXPECT_GT(observations_in(out[31], 2), observations_in(clean[31], 2) / 2);
  EXPECT_GT(out.back().tracked, clean.back().tracked / 2);
}

TEST(HofaTrackingFaults, BlackAndSaturatedFramesAreSurvivedAndTrackingResumes) {
  FrontendCounters clean_counters, counters;
  const std::vector<FrontendOutput> clean = run_with([](std::size_t, std::vector<cv::Mat>&) {}, &clean_counters);
  const std::vector<FrontendOutput> out = run_with(
      [](std::size_t f, std::vector<cv::Mat>& images) {
        for (cv::Mat& m : images) {
          if (f == 30 || f == 31) m.setTo(0);
          if (f == 45) m.setTo(255);
        }
      },
      &counters);
  // Nothing to align on: no observations in those frames, rejections counted instead.
  for (const std::size_t f : {30u, 31u, 45u}) EXPECT_LT(out[f].tracked, clean[f].tracked / 4) << f;
  EXPECT_GT(counters.rejected[static_cast<int>(Rejection::degenerate)] +
                counters.rejected[static_cast<int>(Rejection::not_converged)],
            clean_counters.rejected[static_cast<int>(Rejection::degenerate)] +
                clean_counters.rejected[static_cast<int>(Rejection::not_converged)]);
  EXPECT_GT(out[48].tracked, clean[48].tracked / 2);
  EXPECT_GT(out.back().tracked, clean.back().tracked / 2);
}

TEST(HofaTrackingFaults, AFrameWithoutImagesIsCountedAndSkipped) {
  FrontendCounters counters;
  const std::vector<FrontendOutput> out = run_with(
      [](std::size_t f, std::vector<cv::Mat>& images) {
        if (f == 10) {
          for (cv::Mat& m : images) m = cv::Mat();
        }
      },
      &counters);
  EXPECT_EQ(counters.frames_without_images, 1);
  EXPECT_EQ(out[10].tracked, 0);
  EXPECT_GT(out[11].tracked, 100);
}

}  // namespace
}  // namespace sb::frontend
