// The fault matrix: each fault a scenario can inject, on the default rig (seeker_omni4 in the
// room, 6 s of motion after 2 s at rest, tracks only), run through the estimator's back-end on the
// simulator's truth tracks (1 px of pixel noise, fixed seed), against the clean run of the same
// scenario: the ATE ratio stays within a bound set for that fault, and the run reports what it
// skipped. The back-end sees the faults as a consumer of the dataset does: IMU rows through the
// IMU reader's policy, camera faults as frames without observations, the undeclared delay as
// observations at the wrong time. (Image-mode screening of black and saturated frames is checked
// on rendered images in vio_faults_images_test.)
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "spherebench/vio/pipeline/vio_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

std::string scenario(const std::string& faults) {
  return test::edited_scenario("seeker_omni4_room.yaml",
                               {{"duration_s", "6.0"}, {"count", "1200"}, {"images", "false"}}) +
         faults;
}

struct FaultRun {
  double ate_m = 0.0;
  TruthVioResult result;
  std::string warnings;
};

FaultRun run(const std::string& name, const std::string& faults, const std::vector<std::string>& overrides = {}) {
  const fs::path seq = test::generated_sequence("faults_" + name, scenario(faults));
  TruthVioOptions o;
  o.sequence_dir = seq;
  o.output_dir = test::temp_path("fault_matrix_" + name + (overrides.empty() ? "" : "_set"));
  fs::remove_all(o.output_dir);
  o.overrides = overrides;
  std::ostringstream summary, warnings;
  FaultRun r;
  r.result = run_truth_vio(o, {}, summary, warnings);
  r.ate_m = r.result.figures.ate_rmse_m;
  r.warnings = warnings.str();
  // Never a NaN pose.
  for (const VioFrameRecord& f : r.result.run.frames) {
    EXPECT_TRUE(f.state.p_world.allFinite() && f.state.R_world_body.allFinite()) << name << " at t_ns " << f.t_ns;
  }
  return r;
}

const FaultRun& clean() {
  static const FaultRun r = run("clean", "");
  return r;
}

double ratio(const FaultRun& r) {
  const double a = r.ate_m / clean().ate_m;
  std::printf("[ figures  ] ATE %.4f m against clean %.4f m: ratio %.2f\n", r.ate_m, clean().ate_m, a);
  return a;
}

// Seven faults a second apart, inside the motion (2 s to 8 s).
constexpr const char* kTimes = "[2.5, 3.5, 4.5, 5.5, 6.5, 7.0, 7.5]";

TEST(FaultMatrix, TheCleanRunIsAccurate) {
  // The reference the ratios are taken against: centimetre-level on 6 s of motion with four cameras.
  EXPECT_LT(clean().ate_m, 0.02);
  EXPECT_GT(clean().ate_m, 0.001);
}

// One IMU sample in 1600 lost: the ratios stay within 5 % of 1, which a policy that misreads the
// row (integrating the duplicate twice, the late row backwards in time, the NaN) would break.
TEST(FaultMatrix, DuplicateImuStampsAreSkippedAndCounted) {
  const FaultRun r = run("imu_duplicate", std::string("faults:\n  imu:\n    duplicate_at_s: ") + kTimes + "\n");
  EXPECT_NEAR(ratio(r), 1.0, 0.05);
  EXPECT_NE(r.warnings.find("7 rows with a repeated timestamp skipped"), std::string::npos) << r.warnings;
}

TEST(FaultMatrix, OutOfOrderImuRowsAreSkippedAndCounted) {
  const FaultRun r = run("imu_out_of_order", std::string("faults:\n  imu:\n    out_of_order_at_s: ") + kTimes + "\n");
  EXPECT_NEAR(ratio(r), 1.0, 0.05);
  EXPECT_NE(r.warnings.find("7 rows stamped before an earlier row skipped"), std::string::npos) << r.warnings;
}

TEST(FaultMatrix, NanImuRowsAreSkippedAndCounted) {
  const FaultRun r = run("imu_nan", std::string("faults:\n  imu:\n    nan_at_s: ") + kTimes + "\n");
  EXPECT_NEAR(ratio(r), 1.0, 0.05);
  EXPECT_NE(r.warnings.find("7 rows with a non-finite reading skipped"), std::string::npos) << r.warnings;
}

TEST(FaultMatrix, AnImuGapIsBridgedWithItsCovarianceGrown) {
  const FaultRun r = run("imu_gap", "faults:\n  imu:\n    gaps: [{at_s: 5.0, duration_s: 0.1}]\n");
  // 100 ms without IMU while the images go on: the vision keeps the error down (measured 1.02).
  EXPECT_LT(ratio(r), 1.25);
  ASSERT_EQ(r.result.run.stats.propagation.gaps.size(), 1u);
  EXPECT_NEAR(r.result.run.stats.propagation.gaps[0].length_s(), 0.105, 1e-9);  // the samples either side
}

// Gyro readings clipped at 0.6 rad/s (the circle turns at up to ~0.7 rad/s, so several seconds are
// clipped): used as logged they turn the estimate by the missing rate; with the range known, the
// screening removes them and the filter bridges them as gaps.
TEST(FaultMatrix, SaturatedImuReadingsAreRemovedWhenTheRangeIsKnown) {
  const std::string faults = "faults:\n  imu:\n    saturation: {gyro_radps: 0.6}\n";
  const FaultRun unknown = run("imu_saturation", faults);
  const FaultRun known = run("imu_saturation", faults, {"inputs.gyro_range_radps=0.6"});
  const double a = ratio(unknown), b = ratio(known);
  // Measured 20.6 and 2.8: the clipped rates wreck the estimate (> 10×); removed, it stays within 5×.
  EXPECT_GT(a, 10.0);
  EXPECT_LT(b, 5.0);
  EXPECT_GT(known.result.config.inputs.gyro_range_radps, 0.0);
  EXPECT_NE(known.warnings.find("saturated, removed and bridged as IMU gaps"), std::string::npos) << known.warnings;
}

// A camera frame without observations (dropped, black or dead: in the tracks all the same) costs
// a quarter of one frame's observations: within 10 % (measured 0.94; below 1 is the pixel noise's
// luck, the estimate's own spread at this ATE).
TEST(FaultMatrix, DroppedFramesOfOneCameraCostLittle) {
  const FaultRun r = run("cam_dropped", std::string("faults:\n  cameras:\n    - {camera: 1, dropped_at_s: ") + kTimes + "}\n");
  EXPECT_LT(ratio(r), 1.1);
  EXPECT_LT(r.result.run.stats.observations_used, clean().result.run.stats.observations_used);
}

TEST(FaultMatrix, ACameraDeadForTwoSecondsIsCarriedByTheOthers) {
  const FaultRun r = run("cam_dead", "faults:\n  cameras:\n    - {camera: 2, dead: [{from_s: 4.0, to_s: 6.0}]}\n");
  EXPECT_LT(ratio(r), 1.25);  // three cameras of four for 2 s (measured 0.85)
}

TEST(FaultMatrix, BlackAndSaturatedFramesLeaveNoTracks) {
  const FaultRun r = run("cam_black", std::string("faults:\n  cameras:\n    - {camera: 0, black_at_s: ") + kTimes +
                                     ", saturated_at_s: [3.0, 4.0, 5.0]}\n");
  EXPECT_LT(ratio(r), 1.1);  // as dropped frames (measured 0.90)
}

// 10 ms of undeclared delay on one camera: its observations are 10 ms late, up to ~5 px at the
// rig's turn rate, so the estimate degrades measurably (measured 1.59; 5 ms gives 1.01, 20 ms 4.4)
// but boundedly, the other three cameras being on time.
TEST(FaultMatrix, AnUndeclaredCameraDelayDegradesTheEstimate) {
  const FaultRun r = run("cam_delay", "faults:\n  cameras:\n    - {camera: 1, delay_s: 0.01}\n");
  const double a = ratio(r);
  EXPECT_GT(a, 1.2);
  EXPECT_LT(a, 3.0);
}

}  // namespace
}  // namespace sb::vio
