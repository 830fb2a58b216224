// The estimator on rendered images with every fault at once (the default rig, 1.5 s at rest then
// 2.5 s of motion): IMU rows duplicated, out of order and NaN; one camera's frames dropped, black,
// saturated and dead for a span. The run must finish with finite, moving poses close to the truth,
// and report each fault by the documented policy: the readers' counted skips, black and saturated
// images screened out, frames going on without the camera that is missing there.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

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

const FaultyImageRun& faulty_run() {
  static const FaultyImageRun r = [] {
    const std::string text = test::edited_scenario(
        "seeker_omni4_room.yaml", {{"static_start_s", "1.5"}, {"duration_s", "2.5"}, {"count", "1500"}});
    ImageVioOptions o;
    o.dataset_dir = test::generated_sequence("vio_faults_images", text + kFaults);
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

}  // namespace
}  // namespace sb::vio
