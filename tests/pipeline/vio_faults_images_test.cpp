// The estimator on rendered images with every fault at once (the default rig, 1.5 s at rest then
// 2.5 s of motion): IMU rows duplicated, out of order and NaN; one camera's frames dropped, black,
// saturated and dead for a span. The run must finish with finite, moving poses close to the truth,
// and report each fault by the documented policy: the readers' counted skips, black and saturated
// images screened out, frames going on without the camera that is missing there.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "spherebench/vio/pipeline/track_run.h"
#include "spherebench/vio/pipeline/vio_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFaults = R"(faults:
  imu:
    duplicate_at_s: [1.8]
    out_of_order_at_s: [2.1]
    nan_at_s: [2.4]
  cameras:
    - camera: 1
      black_at_s: [2.0]
      saturated_at_s: [2.2]
      dropped_at_s: [2.4]
      dead: [{from_s: 2.6, to_s: 2.8}]
)";

struct FaultyImageRun {
  ImageVioResult result;
  std::string summary, warnings, vio_yaml;
};

fs::path faulty_sequence() {
  const std::string text = test::edited_scenario(
      "seeker_omni4_room.yaml", {{"static_start_s", "1.5"}, {"duration_s", "2.5"}, {"count", "1500"}});
  return test::generated_sequence("vio_faults_images", text + kFaults);
}

const FaultyImageRun& faulty_run() {
  static const FaultyImageRun r = [] {
    ImageVioOptions o;
    o.dataset_dir = faulty_sequence();
    o.output_dir = test::temp_path("vio_faults_images");
    fs::remove_all(o.output_dir);
    std::ostringstream summary, warnings;
    FaultyImageRun out;
    out.result = run_image_vio(o, {}, summary, warnings);
    out.summary = summary.str();
    out.warnings = warnings.str();
    out.vio_yaml = test::read_text(o.output_dir / "vio.yaml");
    return out;
  }();
  return r;
}

TEST(VioFaultsImages, TheRunFinishesWithFiniteMovingPosesNearTheTruth) {
  const FaultyImageRun& r = faulty_run();
  const std::vector<VioFrameRecord>& f = r.result.run.frames;
  ASSERT_GE(f.size(), 75u);  // 4 s at 20 Hz: no frame refused
  int moved = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    ASSERT_TRUE(f[i].state.p_world.allFinite() && f[i].state.R_world_body.allFinite()) << "frame " << i;
    // Never silently frozen: while the rig moves (after 1.5 s), the estimate moves with it.
    if (i > 0 && f[i].t_ns > 1'600'000'000) {
      const double truth_step = (f[i].truth.p_world - f[i - 1].truth.p_world).norm();
      const double step = (f[i].state.p_world - f[i - 1].state.p_world).norm();
      moved += step > 0.5 * truth_step;
    }
  }
  EXPECT_GE(moved, 40);
  // 2.5 s of motion with one camera faulty for a fifth of it: the error stays at centimetres (the
  // clean default sequence's HOFA ATE is ~2 cm over 18 s).
  EXPECT_LT(r.result.figures.ate_rmse_m, 0.1);
  std::printf("[ figures  ] faulty images: ATE %.4f m over %zu frames\n", r.result.figures.ate_rmse_m, f.size());
}

TEST(VioFaultsImages, EveryFaultIsCountedInTheSummaryAndVioYaml) {
  const FaultyImageRun& r = faulty_run();
  // IMU: the readers' skips.
  EXPECT_NE(r.summary.find("1 IMU rows with a repeated stamp; 1 IMU rows out of order; 1 IMU rows with non-finite "
                           "readings"),
            std::string::npos)
      << r.summary;
  // cam1: the dropped file, 1 + 5 frames without its image (dropped, dead 2.60–2.80 s), the black
  // and the saturated frame screened out.
  EXPECT_NE(r.summary.find("cam1: 1 missing files, 6 frames absent, 1 black, 1 saturated"), std::string::npos)
      << r.summary;
  EXPECT_NE(r.vio_yaml.find("{label: cam1, rows_listed: "), std::string::npos);
  EXPECT_NE(r.vio_yaml.find("missing_files: 1, absent_frames: 6, black_frames: 1, saturated_frames: 1}"),
            std::string::npos)
      << r.vio_yaml;
  EXPECT_NE(r.vio_yaml.find("imu_out_of_order_rows_skipped: 1"), std::string::npos);
  // Each screened image is named in a warning.
  EXPECT_NE(r.warnings.find("2000000000.png: black image"), std::string::npos) << r.warnings;
  EXPECT_NE(r.warnings.find("2200000000.png: saturated image"), std::string::npos) << r.warnings;
}

// The front-end alone (spherebench track) on the same recording follows the same camera policy:
// every frame is tracked, the frames without cam1 with the other three cameras, and cam1's faults
// are counted as vio counts them.
TEST(TrackFaultsImages, TheFrontEndAloneGoesOnWithTheOtherCamerasAndCountsEachFault) {
  TrackRunOptions o;
  o.dataset_dir = faulty_sequence();
  o.output_dir = test::temp_path("track_faults_images");
  fs::remove_all(o.output_dir);
  o.overlay_every = 0;
  std::ostringstream summary, warnings;
  const TrackRunResult r = run_track(o, {}, summary, warnings);
  EXPECT_EQ(r.frames, faulty_run().result.run.frames.size());  // no frame lost to cam1's faults
  ASSERT_EQ(r.camera_inputs.size(), 4u);
  const CameraInputCounts& cam1 = r.camera_inputs[1];
  EXPECT_EQ(cam1.missing_files, 1);
  EXPECT_EQ(cam1.absent_frames, 6);
  EXPECT_EQ(cam1.black_frames, 1);
  EXPECT_EQ(cam1.saturated_frames, 1);
  EXPECT_EQ(r.camera_inputs[0].absent_frames + r.camera_inputs[0].black_frames, 0);
  EXPECT_NE(summary.str().find("track: inputs skipped or screened out: cam1: 1 missing files, 6 frames absent, 1 "
                               "black, 1 saturated"),
            std::string::npos)
      << summary.str();
  EXPECT_NE(warnings.str().find("2000000000.png: black image"), std::string::npos) << warnings.str();
  // While cam1 is dead (2.60–2.80 s) the other cameras go on being tracked and cam1 has nothing.
  std::istringstream obs(test::read_text(o.output_dir / "observations.csv"));
  long dead_others = 0, dead_cam1 = 0;
  for (std::string line; std::getline(obs, line);) {
    if (line.empty() || line[0] == '#') continue;
    const long long t_ns = std::stoll(line.substr(0, line.find(',')));
    const int cam = std::stoi(line.substr(line.find(',') + 1));
    if (t_ns > 2'600'000'000LL && t_ns < 2'800'000'000LL) ++(cam == 1 ? dead_cam1 : dead_others);
  }
  std::printf("[ figures  ] track on the faulty images: %zu frames, %ld observations by the other cameras while "
              "cam1 is dead\n",
              r.frames, dead_others);
  EXPECT_EQ(dead_cam1, 0);
  EXPECT_GT(dead_others, 100);  // three cameras' tracks over three frames
}

}  // namespace
}  // namespace sb::vio
