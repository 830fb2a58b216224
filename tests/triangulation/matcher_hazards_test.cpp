// Cross-camera matching on rendered frames made hard the way real wide-baseline rigs are: the
// `tiles` scene repeats its texture (a checkerboard floor, walls that repeat one tile every
// 0.4 m, so a patch has look-alikes along its epipolar curve) and each of the four seeker
// cameras has its own exposure (render.camera_gains). Truth is the rendered range at the
// reference pixel, independent of the matcher; a wrong match is one whose inverse depth lies
// more than 3σ from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/io/pfm.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/pano_features.h"
#include "spherebench/vio/panorama/pano_stitcher.h"
#include "spherebench/vio/pipeline/track_run.h"
#include "spherebench/vio/triangulation/cross_camera_matcher.h"
#include "support/generated_sequence.h"

namespace sb {
namespace {

namespace fs = std::filesystem;

// Frame 0 of a 0.1 s static sequence in `scene`, with `gains` per camera ("[]": all 1).
fs::path sequence(const std::string& scene, const std::string& gains) {
  return test::generated_sequence(
      "matcher_" + scene, test::edited_scenario("seeker_omni4_room.yaml", {{"scene", scene},
                                                                            {"static_start_s", "0.1"},
                                                                            {"duration_s", "0.1"},
                                                                            {"camera_gains", gains},
                                                                            {"depth", "true"}}));
}

struct Verdicts {
  int triangulated = 0;  // with a rendered range at the reference pixel
  int wrong = 0;         // inverse depth more than 3σ from the rendered range's
};

Verdicts triangulate_frame0(const fs::path& seq, const MatcherOptions& options) {
  const Rig rig = load_kalibr_camchain(seq / "camchain-imucam.yaml");
  EurocFrames frames(seq, rig);
  std::vector<cv::Mat> images;
  frames.load(0, images);
  const EstimatorConfig config = resolve_estimator_config({}, {});
  const Uspm uspm(rig, config.panorama.to_spec());
  PanoramaStitcher stitcher(rig, uspm, CV_8UC1);
  cv::Mat pano;
  stitcher.stitch(images, pano);
  PanoFeatureSet features;
  detect_pano_features(pano, stitcher.mask(), stitcher.source_camera(), uspm, rig, config.features, &features);
  CrossCameraMatcher matcher(rig, uspm, options);
  matcher.set_images(images);
  std::vector<TriangulatedFeature> tri;
  std::vector<FeatureMatch> matches;
  matcher.match(features, &tri, &matches);
  std::vector<cv::Mat> range(rig.cameras.size());
  for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
    range[k] = read_pfm(seq / "mav0" / ("cam" + std::to_string(k)) / "depth" /
                        (std::to_string(frames.t_ns(0)) + ".pfm"));
  }
  Verdicts v;
  for (const TriangulatedFeature& t : tri) {
    if (!t.result.ok()) continue;
    const std::optional<double> r = vio::rendered_range_at(range[static_cast<std::size_t>(t.ref_cam)], t.ref_uv_px);
    if (!r) continue;  // on a depth edge: no single truth
    ++v.triangulated;
    // Inverse depth is the calibrated quantity (the triangulation tests): a right match is inside
    // 3σ of it (σ(1/d) is 0.07–0.09 /m here, the seeker's short baselines), a look-alike one tile
    // (≥ 6° at these ranges) along the curve lands many σ away.
    v.wrong += std::abs(t.result.inverse_depth - 1.0 / *r) > 3.0 * t.result.inverse_depth_sigma ? 1 : 0;
  }
  return v;
}

MatcherOptions unverified() {
  MatcherOptions o;
  o.max_score_ratio = 1.0;
  o.forward_backward_px = 0.0;
  return o;
}

TEST(MatcherHazards, RepeatedTextureAndPerCameraExposureGiveFewWrongDepthsWithVerification) {
  const fs::path seq = sequence("tiles", "[0.6, 1.0, 1.5, 0.8]");
  const Verdicts on = triangulate_frame0(seq, MatcherOptions{});
  const Verdicts off = triangulate_frame0(seq, unverified());
  std::printf("[ figures ] tiles + gains 0.6/1.0/1.5/0.8: verified %d triangulated, %d wrong (%.1f %%); "
              "unverified %d, %d wrong (%.1f %%)\n",
              on.triangulated, on.wrong, 100.0 * on.wrong / std::max(on.triangulated, 1), off.triangulated,
              off.wrong, 100.0 * off.wrong / std::max(off.triangulated, 1));
  ASSERT_GT(on.triangulated, 300);           // measured 528
  EXPECT_LE(on.wrong, 0.01 * on.triangulated);  // measured 0
  EXPECT_GT(off.wrong, on.wrong);  // the control: the verification is what removes them (measured 1)
}

TEST(MatcherHazards, GainCompensationKeepsTheMatchesOfCamerasWithDifferentExposure) {
  const Verdicts same = triangulate_frame0(sequence("room", "[]"), MatcherOptions{});
  const fs::path seq = sequence("room", "[0.6, 1.0, 1.5, 0.8]");
  const Verdicts gains = triangulate_frame0(seq, MatcherOptions{});
  MatcherOptions plain;
  plain.max_gain = 1.0;
  const Verdicts gains_plain = triangulate_frame0(seq, plain);
  std::printf("[ figures ] room: equal exposure %d triangulated, %d wrong; gains 0.6/1.0/1.5/0.8 %d, %d wrong; "
              "the same with plain ZMSSD %d, %d wrong\n",
              same.triangulated, same.wrong, gains.triangulated, gains.wrong, gains_plain.triangulated,
              gains_plain.wrong);
  ASSERT_GT(same.triangulated, 300);                   // measured 605
  EXPECT_LE(gains.wrong, 0.01 * gains.triangulated);    // measured 0
  EXPECT_GE(gains.triangulated, 0.85 * same.triangulated);  // measured 551 of 605 (91 %)
  EXPECT_GT(gains.triangulated, gains_plain.triangulated);  // the control: plain ZMSSD loses them
}

}  // namespace
}  // namespace sb
