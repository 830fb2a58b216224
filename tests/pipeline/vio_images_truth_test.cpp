// The whole estimator on images against truth: the default scenario (seeker_omni4, 20 s in the
// room, 2 s at rest first) rendered by the real simulator, then `vio` on its images — the front-end
// fed the filter's IMU prediction, static initialisation from the first second — with HOFA and
// with KLT, and on the rig's front stereo pair. Truth is the sequence's ground truth, in the
// filter's world (no alignment: the NEES is the filter's own).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "spherebench/eval/alignment.h"
#include "spherebench/vio/pipeline/vio_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

fs::path default_sequence() {
  static const fs::path dir =
      test::generated_sequence("vio_default", test::edited_scenario("seeker_omni4_room.yaml", {}));
  return dir;
}

struct ImageRun {
  ImageVioResult result;
  bool finite = true;  // every estimated pose
};

ImageRun run_images(const std::string& name, const std::vector<std::string>& overrides, const std::vector<int>& cameras = {},
                    const fs::path& dataset = default_sequence()) {
  ImageVioOptions o;
  o.dataset_dir = dataset;
  o.output_dir = test::temp_path(name);
  o.overrides = overrides;
  o.cameras = cameras;
  std::ostringstream summary, warnings;
  ImageRun r;
  r.result = run_image_vio(o, {}, summary, warnings);
  for (const VioFrameRecord& f : r.result.run.frames) {
    r.finite = r.finite && f.state.p_world.allFinite() && f.state.R_world_body.allFinite();
  }
  std::printf("[ figures ] default 20 s from images, %s: ATE %.4f m, mean NEES orientation %.2f position %.2f, "
              "%.0f observations per frame, front-end %.2f ms/frame median, filter %.2f\n",
              name.c_str(), r.result.figures.ate_rmse_m, r.result.figures.mean_nees_orientation,
              r.result.figures.mean_nees_position, r.result.figures.mean_observations,
              r.result.figures.source_median_ms, r.result.figures.time_median_ms);
  return r;
}

TEST(VioImagesTruth, HofaOnTheDefaultSequenceStaysWithinCentimetresAndConsistentInOrientation) {
  const ImageRun hofa = run_images("hofa", {});
  const ImageRun klt = run_images("klt", {"frontend.kind=klt"});
  ASSERT_EQ(hofa.result.run.frames.size(), 401u);
  EXPECT_TRUE(hofa.finite && klt.finite);
  EXPECT_TRUE(hofa.result.tracking_loss.empty());
  EXPECT_TRUE(klt.result.tracking_loss.empty());
  // HOFA's target is 1.5 cm; measured 1.01 cm with its multi-camera observations (about 390 per
  // frame, each point in every camera that sees it: the rig's baselines in every update; 2.30 cm
  // with one observation per point on the panorama), against 0.7 cm from the truth tracks. KLT:
  // 1.99 cm, bounded by 3 cm. The zero-velocity update covers the 2 s static start.
  EXPECT_LT(hofa.result.figures.ate_rmse_m, 0.015);
  EXPECT_LT(klt.result.figures.ate_rmse_m, 0.03);
  EXPECT_GT(hofa.result.run.stats.zero_velocity_updates, 30);  // measured 42: the 2 s at rest, first 0.25 s undecided
  EXPECT_GT(klt.result.run.stats.zero_velocity_updates, 30);
  // Orientation NEES within a factor 2 of its 3 dof (measured 3.78); position is conservative
  // (measured 0.77: the covariance grows during the static start, with no parallax), and never
  // over-confident beyond a factor 2.
  EXPECT_GT(hofa.result.figures.mean_nees_orientation, 1.5);
  EXPECT_LT(hofa.result.figures.mean_nees_orientation, 6.0);
  EXPECT_LT(hofa.result.figures.mean_nees_position, 6.0);
}

TEST(VioImagesTruth, OnTheDefaultSeedFourCamerasBeatTheirFrontStereoPair) {
  const ImageRun four = run_images("hofa_four", {});
  const ImageRun pair = run_images("hofa_cams01", {}, {0, 1});
  // Measured 1.01 cm against 1.54 cm on the shipped seed (ratio 0.66; HOFA holds 75 points per
  // camera, so the pair holds half the four cameras' points). With one observation per point the
  // pair had no baseline in its updates (2.30 against 3.99 cm, ratio 0.58). The four cameras must
  // beat the pair; only this seed runs here: each seed is a 20 s render.
  EXPECT_LT(four.result.figures.ate_rmse_m, pair.result.figures.ate_rmse_m);
  EXPECT_TRUE(pair.finite);
}

// The default sequence with a gyroscope fault: 1 rad/s added to the z rate for 0.5 s from 8 s (the
// images and the rest linked, the IMU rewritten), written once.
fs::path gyro_fault_sequence() {
  static const fs::path faulty = [] {
    const fs::path seq = default_sequence(), dir = test::temp_path("gyro_fault");
    fs::remove_all(dir);
    fs::create_directories(dir / "mav0" / "imu0");
    for (const auto& e : fs::directory_iterator(seq)) {
      if (e.path().filename() != "mav0") fs::create_symlink(e.path(), dir / e.path().filename());
    }
    for (const auto& e : fs::directory_iterator(seq / "mav0")) {
      if (e.path().filename() != "imu0") fs::create_symlink(e.path(), dir / "mav0" / e.path().filename());
    }
    std::ifstream in(seq / "mav0" / "imu0" / "data.csv");
    std::ofstream out(dir / "mav0" / "imu0" / "data.csv");
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#') {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
        const long long t = std::stoll(f[0]);
        if (t >= 8'000'000'000LL && t < 8'500'000'000LL) {
          char buf[64];
          std::snprintf(buf, sizeof(buf), "%.17g", std::stod(f[3]) + 1.0);  // gyro z
          f[3] = buf;
        }
        line = f[0];
        for (std::size_t k = 1; k < f.size(); ++k) line += "," + f[k];
      }
      out << line << "\n";
    }
    return dir;
  }();
  return faulty;
}

// The run on the faulty sequence, with the configured re-initialisation after a loss, made once.
const ImageRun& gyro_fault_run() {
  static const ImageRun r = run_images("hofa_gyro_fault", {}, {}, gyro_fault_sequence());
  return r;
}

// The se3-aligned position RMSE of the frames from t_begin_s on, aligned on their own: how well
// the filter tracks after an event, whatever the event left in position and yaw (unobservable).
double rmse_from(const VioRunResult& run, double t_begin_s) {
  std::vector<Vec3> est, truth;
  for (const VioFrameRecord& f : run.frames) {
    if (static_cast<double>(f.t_ns) * 1e-9 < t_begin_s) continue;
    est.push_back(f.state.p_world);
    truth.push_back(f.truth.p_world);
  }
  const eval::Alignment a = eval::align_positions(est, truth, eval::AlignMode::se3);
  double sum = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k) sum += (a.apply(est[k]) - truth[k]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(est.size()));
}

// The IMU prediction turns 29° away from the images; the χ² gate then rejects 13–58 % of the
// landmarks per frame, and tracking must be declared lost during the fault.
TEST(VioImagesTruth, AGyroscopeFaultIsATrackingLossEventDuringTheFault) {
  const ImageRun& r = gyro_fault_run();
  ASSERT_FALSE(r.result.tracking_loss.empty());
  const TrackingLossEvent& first = r.result.tracking_loss.front();
  std::printf("[ figures ] gyro fault 1 rad/s at 8.0-8.5 s: %zu tracking-loss events, the first at %.2f s (%s)\n",
              r.result.tracking_loss.size(), static_cast<double>(first.t_ns) * 1e-9, first.reason.c_str());
  // Measured at 8.30 s, the sixth faulty frame (5 pooled frames from the first that disagrees).
  EXPECT_GE(first.t_ns, 8'000'000'000LL);
  EXPECT_LT(first.t_ns, 8'500'000'000LL);
  EXPECT_NE(first.reason.find("the chi-square gate rejected"), std::string::npos);
  EXPECT_TRUE(r.finite);
}

// After the loss the filter re-initialises: the first try, at the next frame (8.35 s), has the
// fault in its window and is refused on the alignment's residual; the second, after that window,
// succeeds. From 9.5 s on the estimate then tracks like the healthy run, aligned on their own;
// without re-initialisation the velocity and biases the fault left take seconds to be pulled back
// by the rig's baselines.
TEST(VioImagesTruth, AfterAGyroscopeFaultTheFilterReinitialisesAndTracksAgain) {
  const ImageRun& r = gyro_fault_run();
  const std::vector<ReinitializationEvent>& tries = r.result.run.reinitializations;
  ASSERT_GE(tries.size(), 2u);
  EXPECT_FALSE(tries[0].succeeded);
  EXPECT_NE(tries[0].how.find("the alignment's RMS residual is"), std::string::npos) << tries[0].how;
  EXPECT_TRUE(tries[1].succeeded) << tries[1].how;
  EXPECT_GE(tries[1].t_ns, 8'500'000'000LL);  // after the fault
  EXPECT_NE(tries[1].how.find("dynamic: not at rest"), std::string::npos) << tries[1].how;
  const ImageRun without = run_images("hofa_gyro_fault_no_reinit", {"health.reinitialize=false"}, {},
                                      gyro_fault_sequence());
  EXPECT_TRUE(without.result.run.reinitializations.empty());
  const double after = rmse_from(r.result.run, 9.5), after_without = rmse_from(without.result.run, 9.5);
  std::printf("[ figures ] gyro fault: from 9.5 s, aligned on their own, RMSE %.4f m re-initialised, %.4f m not\n",
              after, after_without);
  // Measured 0.65 cm against 4.5 cm without re-initialisation (54 cm with one observation per
  // point on the panorama, which carried no baseline to pull the estimate back).
  EXPECT_LT(after, 0.05);
  EXPECT_LT(after, 0.5 * after_without);
  EXPECT_TRUE(r.finite && without.finite);
}

}  // namespace
}  // namespace sb::vio
