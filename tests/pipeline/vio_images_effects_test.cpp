// Per-camera timing on images: the default rig rendered (real MuJoCo + OSMesa) with a clock offset
// of its own per camera (0, 1.5, 3 and −1 ms, declared in the camchain), a rolling shutter (30 µs
// per row, 14.4 ms readout, declared as line_delay) and motion blur (4 ms exposures), against the
// same motion rendered without them. `spherebench track` times each camera's truth by its own
// clock and rows, and `vio` each camera's observations (eskf.h): both must hold their effect-free
// figures; the same images with the offsets and the line delay left out of the camchain must not.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "spherebench/vio/pipeline/track_run.h"
#include "spherebench/vio/pipeline/vio_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

// 1 s at rest (the static initialisation), then 3 s of the default ellipse, depth maps on.
std::string base_scenario() {
  return test::edited_scenario("seeker_omni4_room.yaml",
                               {{"static_start_s", "1.0"}, {"duration_s", "3.0"}, {"depth", "true"}});
}

fs::path clean_sequence() {
  static const fs::path dir = test::generated_sequence("effects_clean", base_scenario());
  return dir;
}

fs::path effects_sequence() {
  static const fs::path dir = test::generated_sequence(
      "effects", base_scenario() +
                     "\ncameras:\n"
                     "  timeshift_cam_imu_s: [0.0, 0.0015, 0.003, -0.001]\n"
                     "  line_delay_s: 30.0e-6\n"
                     "  shutter_bands: 8\n"
                     "  exposure_s: 0.004\n"
                     "  blur_samples: 3\n");
  return dir;
}

// The effects sequence's camchain with every timeshift 0 and no line delay: the effects undeclared.
fs::path undeclared_camchain() {
  std::ifstream in(effects_sequence() / "camchain-imucam.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = std::regex_replace(text.str(), std::regex("timeshift_cam_imu: [^\\n]*"), "timeshift_cam_imu: 0.0");
  s = std::regex_replace(s, std::regex("\\n *line_delay: [^\\n]*"), "");
  const fs::path file = test::temp_path("undeclared") / "camchain-imucam.yaml";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << s;
  return file;
}

TrackRunResult track(const fs::path& sequence, const std::string& name) {
  TrackRunOptions o;
  o.dataset_dir = sequence;
  o.output_dir = test::temp_path(name);
  o.overlay_every = 0;
  std::ostringstream summary, warnings;
  return run_track(o, {}, summary, warnings);
}

ImageVioResult vio(const fs::path& sequence, const std::string& name, const std::string& rig = "") {
  ImageVioOptions o;
  o.dataset_dir = sequence;
  o.output_dir = test::temp_path(name);
  o.rig = rig;
  std::ostringstream summary, warnings;
  return run_image_vio(o, {}, summary, warnings);
}

TEST(VioImagesEffects, TrackErrorsTimedByEachCamerasClockAndRowHoldTheEffectFreeFigures) {
  const TrackRunResult clean = track(clean_sequence(), "clean");
  const TrackRunResult effects = track(effects_sequence(), "effects");
  ASSERT_TRUE(clean.truth && effects.truth);
  std::printf("[ figures ] track --poses truth: effect-free median %.3f p95 %.3f px (%ld); clock offsets + rolling "
              "shutter + blur median %.3f p95 %.3f px (%ld)\n",
              clean.truth->median_px, clean.truth->p95_px, clean.truth->observations, effects.truth->median_px,
              effects.truth->p95_px, effects.truth->observations);
  // The front-end's targets (median 0.3 px, p95 1 px) on both, and the effects cost at most half
  // as much again: blur softens the corners, and HOFA is given one body pose per frame (cam0's
  // time) while cam2 exposes 3 ms later and the last row 14.4 ms after the first, which its
  // alignment absorbs.
  EXPECT_LT(effects.truth->median_px, 0.3);
  EXPECT_LT(effects.truth->p95_px, 1.0);
  EXPECT_LT(effects.truth->median_px, 1.5 * clean.truth->median_px);
  EXPECT_GT(effects.truth->observations, clean.truth->observations / 2);
}

TEST(VioImagesEffects, VioTimesEachCameraByItsOwnClockAndRowsAndHoldsTheEffectFreeAccuracy) {
  const ImageVioResult clean = vio(clean_sequence(), "vio_clean");
  const ImageVioResult effects = vio(effects_sequence(), "vio_effects");
  const ImageVioResult undeclared = vio(effects_sequence(), "vio_undeclared", undeclared_camchain().string());
  std::printf("[ figures ] vio on images, 4 s: effect-free ATE %.4f m; clock offsets + rolling shutter + blur %.4f m "
              "declared, %.4f m with the offsets and line delay left out of the camchain\n",
              clean.figures.ate_rmse_m, effects.figures.ate_rmse_m, undeclared.figures.ate_rmse_m);
  EXPECT_TRUE(clean.tracking_loss.empty());
  EXPECT_TRUE(effects.tracking_loss.empty());
  // Declared, the effects leave the accuracy within 2× of the effect-free run's (measured 1.4×:
  // at the millimetre level of 4 s the blurred corners' higher pixel error, a third more at the
  // median in the test above, goes nearly straight into the ATE) …
  EXPECT_LT(effects.figures.ate_rmse_m, 2.0 * clean.figures.ate_rmse_m);
  // … and left out, the same images do several times worse (measured 7.6×).
  EXPECT_GT(undeclared.figures.ate_rmse_m, 3.0 * effects.figures.ate_rmse_m);
}

}  // namespace
}  // namespace sb::vio
