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

// The online time offset (eskf.estimate_time_offset): every camera 5 ms late and the camchain not
// saying so. The truth is +5 ms (t_imu = t_stamp + 5 ms); the estimate must come within 1 ms of it,
// and the truth must lie within 3σ of the estimate.
constexpr const char* kRigDelay = R"(faults:
  cameras:
    - {camera: 0, delay_s: 0.005}
    - {camera: 1, delay_s: 0.005}
    - {camera: 2, delay_s: 0.005}
    - {camera: 3, delay_s: 0.005}
)";

TEST(TimeOffset, AnUndeclaredRigDelayIsEstimatedOnlineWithinAMillisecond) {
  const FaultRun off = run("rig_delay", kRigDelay);
  const FaultRun on = run("rig_delay", kRigDelay, {"eskf.estimate_time_offset=true"});
  const double td = on.result.figures.time_offset_s, sigma = on.result.figures.time_offset_sigma_s;
  std::printf("[ figures  ] 5 ms undeclared delay: estimated %.3f ms (sigma %.3f ms); ATE %.4f m estimated, %.4f m "
              "not, clean %.4f m\n",
              td * 1e3, sigma * 1e3, on.ate_m, off.ate_m, clean().ate_m);
  EXPECT_NEAR(td, 0.005, 0.001);  // measured 4.90 ms
  EXPECT_LT(std::abs(td - 0.005), 3.0 * sigma);
  EXPECT_GT(sigma, 0.0);
  // With the offset estimated the run is as good as the clean one (measured 0.0098 m against
  // 0.0120 m without, clean 0.0098 m; within 10 %).
  EXPECT_LT(on.ate_m, 1.1 * clean().ate_m);
  EXPECT_LT(on.ate_m, off.ate_m);
  EXPECT_EQ(off.result.figures.time_offset_sigma_s, 0.0);  // not estimated unless asked
}

TEST(TimeOffset, OnACleanRecordingTheEstimatedOffsetStaysAtZero) {
  const FaultRun on = run("clean", "", {"eskf.estimate_time_offset=true"});
  std::printf("[ figures  ] clean: estimated offset %.3f ms (sigma %.3f ms)\n", on.result.figures.time_offset_s * 1e3,
              on.result.figures.time_offset_sigma_s * 1e3);
  EXPECT_LT(std::abs(on.result.figures.time_offset_s), 0.001);
  EXPECT_LT(on.ate_m, 1.1 * clean().ate_m);
}

// Rolling shutter (eskf.rolling_shutter): every camera reads its 480 rows out over 14.4 ms (30 µs
// per row, a typical CMOS readout), the truth tracks at their row times and the line delay in the
// camchain. Timed at their rows the observations give the global-shutter run's accuracy; taken at
// the frame time (the option off) they are up to 14 ms late, a few pixels at the rig's turn rate.
constexpr const char* kRollingShutter = "cameras:\n  line_delay_s: 3.0e-5\n";

TEST(RollingShutter, ObservationsTimedAtTheirRowsAreAsAccurateAsAGlobalShutter) {
  const FaultRun on = run("rolling_shutter", kRollingShutter);
  const FaultRun off = run("rolling_shutter", kRollingShutter, {"eskf.rolling_shutter=false"});
  std::printf("[ figures  ] rolling shutter 30 us/row: ATE %.4f m rows timed, %.4f m at the frame time, global "
              "shutter %.4f m\n",
              on.ate_m, off.ate_m, clean().ate_m);
  EXPECT_TRUE(on.result.config.eskf.rolling_shutter);  // the default
  // Measured 0.0101 m timed at the rows against 0.0098 m global shutter (1.03): within 10 %.
  EXPECT_LT(on.ate_m, 1.1 * clean().ate_m);
  // At the frame time the rows are 7 ms late on average, as the 5 ms rig delay above (1.22× the
  // clean run): measured 0.0124 m, 1.23× the rows-timed run; above 1.15× it.
  EXPECT_GT(off.ate_m, 1.15 * on.ate_m);
}

}  // namespace
}  // namespace sb::vio
