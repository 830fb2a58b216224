// The estimator from images in a large scene: the default rig (seeker_omni4, 5 cm between
// neighbouring cameras) in the 30 × 20 × 8 m hall (studies/hall.yaml, 1 s at rest then 8 s of its
// 1.7 m/s ellipse; real MuJoCo + OSMesa), where most points lie 5–15 m away: the cross-camera
// matches of far points are refused by the matcher's 1° parallax gate, and HOFA seeds them from
// the same rays triangulated without the gate (inverse range with its honest σ) instead of the
// depth interval, whose middle lies at 0.6 m. Against the filter on the same sequence's truth
// tracks with 1 px noise.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "spherebench/vio/pipeline/vio_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

fs::path hall_sequence() {
  static const fs::path dir = test::generated_sequence(
      "hall_seeker", test::edited_scenario("studies/hall.yaml", {{"rig", "seeker_omni4"},
                                                                 {"seed", "1"},
                                                                 {"static_start_s", "1.0"},
                                                                 {"duration_s", "8.0"}}));
  return dir;
}

TEST(VioHall, FarPointsSeededFromLowParallaxMatchesKeepTrackingWithinThreeTimesTheTruthTracks) {
  ImageVioOptions o;
  o.dataset_dir = hall_sequence();
  o.output_dir = test::temp_path("images");
  std::ostringstream summary, warnings;
  const ImageVioResult images = run_image_vio(o, {}, summary, warnings);
  TruthVioOptions t;
  t.sequence_dir = hall_sequence();
  t.output_dir = test::temp_path("truth_tracks");
  t.pixel_sigma_px = 1.0;
  std::ostringstream tsummary, twarnings;
  const TruthVioResult truth = run_truth_vio(t, {}, tsummary, twarnings);
  const frontend::FrontendCounters& c = images.frontend;
  std::printf("[ figures ] hall, seeker_omni4, 9 s: ATE %.4f m from images (%ld keyframes, %ld of %ld seeds from a "
              "triangulation, %ld converged, %.0f observations per frame, %zu tracking-loss events), %.4f m on the "
              "truth tracks with 1 px noise\n",
              images.figures.ate_rmse_m, c.keyframes, c.seeds_from_triangulation, c.seeds_created, c.seeds_converged,
              images.figures.mean_observations, images.tracking_loss.size(), truth.figures.ate_rmse_m);
  // A healthy run of the hall never loses tracking.
  EXPECT_TRUE(images.tracking_loss.empty());
  // Most seeds start from the rays (measured 754 of 801, in 12 keyframes; seeded from the
  // interval instead, 54 of 4006 came from a triangulation, in 114 keyframes: a far point seeded at
  // 0.6 m fails its first alignments and is dropped, so a keyframe comes every few frames).
  EXPECT_GT(c.seeds_from_triangulation, 3 * c.seeds_from_interval);
  EXPECT_LT(c.keyframes, 40);
  // The images within 3× the truth tracks' accuracy (the hall's target; measured 2.2×). Over these
  // 9 s the interval seeding reaches it too (measured 2.95 cm); over the whole 27 s run it does not
  // (`spherebench vio`: 24.4 cm against 10.3 cm, truth tracks 6.3 cm).
  EXPECT_LT(images.figures.ate_rmse_m, 3.0 * truth.figures.ate_rmse_m);
}

}  // namespace
}  // namespace sb::vio
