// The HOFA front-end's panorama hazards against rendered truth, on the same 4 s rendered sequence
// as hofa_tracking_truth_test: tracks that pass from one source camera to another and tracks that
// cross the panorama's 360° wrap keep the accuracy of the others (or are rejected and counted,
// never silently wrong); a ±20 % exposure step during the run leaves the errors within 1.2×
// of the constant-exposure run, and so does CLAHE; and the `tiles` scene (repeated texture) with
// a different exposure per camera keeps the default sequence's bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <tuple>
#include <sstream>

#include "spherebench/core/io/number_text.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/vio/panorama/uspm.h"
#include "spherebench/vio/pipeline/track_run.h"
#include "support/generated_sequence.h"
#include "support/csv_rows.h"
#include "support/temp_files.h"

namespace sb::frontend {
namespace {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> base_edits() {
  return {{"static_start_s", "0.0"}, {"duration_s", "4.0"}, {"depth", "true"}};
}

fs::path constant_sequence() {
  static const fs::path dir =
      test::generated_sequence("hofa_truth", test::edited_scenario("seeker_omni4_room.yaml", base_edits()));
  return dir;
}

// +20 % from 1.5 s, −20 % from 2.75 s (50 ms ramps: one frame).
fs::path exposure_step_sequence() {
  std::vector<std::pair<std::string, std::string>> edits = base_edits();
  edits.emplace_back("brightness_schedule",
                     "[{t_s: 1.5, gain: 1.0}, {t_s: 1.55, gain: 1.2}, {t_s: 2.75, gain: 1.2}, {t_s: 2.8, gain: 0.8}]");
  static const fs::path dir =
      test::generated_sequence("hofa_exposure", test::edited_scenario("seeker_omni4_room.yaml", edits));
  return dir;
}

// Repeated texture and four exposures: the tiles scene, camera gains 0.6, 1.0, 1.5, 0.8.
fs::path tiles_sequence() {
  std::vector<std::pair<std::string, std::string>> edits = base_edits();
  edits.emplace_back("scene", "tiles");
  edits.emplace_back("camera_gains", "[0.6, 1.0, 1.5, 0.8]");
  static const fs::path dir =
      test::generated_sequence("hofa_tiles", test::edited_scenario("seeker_omni4_room.yaml", edits));
  return dir;
}

vio::TrackRunResult track(const fs::path& sequence, const fs::path& out,
                          const std::vector<std::string>& overrides = {}) {
  vio::TrackRunOptions o;
  o.dataset_dir = sequence;
  o.output_dir = out;
  o.overrides = overrides;
  o.overlay_every = 0;
  std::ostringstream summary, warnings;
  return vio::run_track(o, {}, summary, warnings);
}

using test::csv_rows;

double number(const std::string& s) { return parse_double(s).value(); }

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e9 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(HofaSeams, TracksAcrossCamerasAndTheWrapKeepTheirAccuracy) {
  const fs::path out = test::temp_path("out");
  const vio::TrackRunResult r = track(constant_sequence(), out);
  const Rig rig = load_kalibr_camchain(constant_sequence() / "camchain-imucam.yaml");
  const Uspm uspm(rig, PanoramaSpec{});
  const double width = PanoramaSpec{}.width_px;
  // Per point, in time order: the camera and panorama column of each observation.
  struct Seen {
    TimeNs t_ns;
    int cam;
    double u_pano;
  };
  std::map<int, std::vector<Seen>> seen;
  for (const auto& f : csv_rows(out / "observations.csv")) {
    const int cam = std::stoi(f[1]);
    Vec3 b;
    ASSERT_TRUE(rig.cameras[cam].camera.unproject(Vec2(number(f[3]), number(f[4])), &b));
    seen[std::stoi(f[2])].push_back({std::stoll(f[0]), cam, uspm.forward(cam, b).x()});
  }
  // An observation is "across a camera" when its camera is not the point's first, "across the
  // wrap" once the track's panorama column has jumped by more than half the width.
  std::map<std::tuple<int, TimeNs, int>, std::pair<bool, bool>> kind;  // (id, t_ns, cam)
  for (const auto& [id, s] : seen) {
    bool wrapped = false;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (k > 0 && std::abs(s[k].u_pano - s[k - 1].u_pano) > 0.5 * width) wrapped = true;
      kind[{id, s[k].t_ns, s[k].cam}] = {s[k].cam != s.front().cam, wrapped};
    }
  }
  std::vector<double> across_cameras, across_wrap, others;
  for (const auto& f : csv_rows(out / "truth_errors.csv")) {
    const auto [cams, wrap] = kind.at({std::stoi(f[1]), std::stoll(f[0]), std::stoi(f[2])});
    const double e = number(f[4]);
    if (cams) across_cameras.push_back(e);
    if (wrap) across_wrap.push_back(e);
    if (!cams && !wrap) others.push_back(e);
  }
  std::printf("[ figures ] across cameras: %zu observations, median %.3f p95 %.3f px; across the wrap: %zu, median "
              "%.3f p95 %.3f px; the others: %zu, median %.3f p95 %.3f px; seam rejections %ld\n",
              across_cameras.size(), quantile(across_cameras, 0.5), quantile(across_cameras, 0.95),
              across_wrap.size(), quantile(across_wrap, 0.5), quantile(across_wrap, 0.95), others.size(),
              quantile(others, 0.5), quantile(others, 0.95),
              r.counters.rejected[static_cast<int>(Rejection::seam)]);
  // Both hazards occur in this run (the heading turns ~150° in 4 s), so the bounds are exercised.
  ASSERT_GT(across_cameras.size(), 50u);
  ASSERT_GT(across_wrap.size(), 50u);
  // The same targets as every other observation: sub-pixel median and 95th percentile.
  EXPECT_LT(quantile(across_cameras, 0.5), 0.3);
  EXPECT_LT(quantile(across_cameras, 0.95), 1.0);
  EXPECT_LT(quantile(across_wrap, 0.5), 0.3);
  EXPECT_LT(quantile(across_wrap, 0.95), 1.0);
  // Where a patch straddles two cameras on the panorama the point is aligned in its cameras' own
  // images instead (multi_camera): no seam rejection.
  EXPECT_EQ(r.counters.rejected[static_cast<int>(Rejection::seam)], 0);
}

TEST(HofaExposure, A20PercentBrightnessStepKeepsTheErrorsWithin1Point2Times) {
  const vio::TrackRunResult constant = track(constant_sequence(), test::temp_path("constant"));
  const vio::TrackRunResult stepped = track(exposure_step_sequence(), test::temp_path("stepped"));
  ASSERT_TRUE(constant.truth && stepped.truth);
  std::printf("[ figures ] constant exposure: median %.3f p95 %.3f px, %ld observations; +/-20 %% steps: median %.3f "
              "p95 %.3f px, %ld observations\n",
              constant.truth->median_px, constant.truth->p95_px, constant.truth->observations, stepped.truth->median_px,
              stepped.truth->p95_px, stepped.truth->observations);
  // Gain and offset are estimated per alignment: the step changes nothing beyond noise.
  EXPECT_LT(stepped.truth->median_px, 1.2 * constant.truth->median_px);
  EXPECT_LT(stepped.truth->p95_px, 1.2 * constant.truth->p95_px);
  // And it loses almost no observations (measured 0.9 % fewer; offset-only alignment loses 5 %).
  EXPECT_GT(static_cast<double>(stepped.truth->observations), 0.97 * static_cast<double>(constant.truth->observations));
}

TEST(HofaExposure, ClaheKeepsTheErrorsWithin1Point2Times) {
  const vio::TrackRunResult plain = track(constant_sequence(), test::temp_path("plain"));
  const vio::TrackRunResult clahe = track(constant_sequence(), test::temp_path("clahe"), {"frontend.clahe=true"});
  ASSERT_TRUE(plain.truth && clahe.truth);
  std::printf("[ figures ] without CLAHE: median %.3f p95 %.3f px; with CLAHE: median %.3f p95 %.3f px, %ld "
              "observations, converged seeds %.1f %% within 3 sigma\n",
              plain.truth->median_px, plain.truth->p95_px, clahe.truth->median_px, clahe.truth->p95_px,
              clahe.truth->observations, 100.0 * clahe.truth->converged_within_3_sigma);
  // Both patches of an alignment come from equalised images; the equalisation changes between
  // frames only as the local histograms do, which the gain/offset absorbs (measured 1.01× median and p95).
  EXPECT_LT(clahe.truth->median_px, 1.2 * plain.truth->median_px);
  EXPECT_LT(clahe.truth->p95_px, 1.2 * plain.truth->p95_px);
  EXPECT_GE(clahe.truth->converged_within_3_sigma, 0.97);
}

TEST(HofaHazards, RepeatedTextureAndPerCameraExposureKeepTheDefaultBounds) {
  const vio::TrackRunResult hofa = track(tiles_sequence(), test::temp_path("tiles_hofa"));
  const vio::TrackRunResult klt = track(tiles_sequence(), test::temp_path("tiles_klt"), {"frontend.kind=klt"});
  ASSERT_TRUE(hofa.truth && klt.truth);
  std::printf("[ figures ] tiles, gains 0.6/1.0/1.5/0.8: HOFA median %.3f p95 %.3f px over %ld observations, "
              "converged seeds %.1f %% within 3 sigma, median relative error %.2f %%; KLT median %.3f p95 %.3f px "
              "over %ld\n",
              hofa.truth->median_px, hofa.truth->p95_px, hofa.truth->observations,
              100.0 * hofa.truth->converged_within_3_sigma, 100.0 * hofa.truth->converged_median_relative_error,
              klt.truth->median_px, klt.truth->p95_px, klt.truth->observations);
  // The default sequence's track bounds (median < 0.3 px, p95 < 1 px; measured 0.139 and 0.720).
  EXPECT_LT(hofa.truth->median_px, 0.3);
  EXPECT_LT(hofa.truth->p95_px, 1.0);
  // Look-alikes along the epipolar curve can cost the depth filter: measured 98.9 % within 3σ
  // here (99.6 % in the room); 95 % is the bound for this harder scene.
  EXPECT_GE(hofa.truth->converged_within_3_sigma, 0.95);
  EXPECT_LT(hofa.truth->converged_median_relative_error, 0.02);
  EXPECT_LE(hofa.truth->median_px, klt.truth->median_px);  // measured 0.139 vs 0.392
}

}  // namespace
}  // namespace sb::frontend
