// Static triangulation coverage of the shipped rigs at 3 m (the paper's coverage figure): where two
// or more cameras see a point and the triangulator accepts their exact pixels, against the rigs'
// geometry worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/ring_rig.h"
#include "spherebench/vio/triangulation/coverage.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

CoverageMap coverage_of(const std::string& name, const Rig& rig, const CoverageOptions& o = {}) {
  const CoverageMap m = compute_coverage(rig, o);
  std::printf("[ figures ] %s at %.1f m: horizon %.1f %% triangulated (median depth sigma %.3f m), sphere %.1f %% "
              "triangulated, %.1f %% seen;", name.c_str(), o.depth_m, 100 * m.horizon_fraction,
              m.horizon_median_depth_sigma_m, 100 * m.sphere_fraction, 100 * m.sphere_seen_fraction);
  for (int i = 0; i < m.overlap_horizon_deg.rows(); ++i) {
    for (int j = i + 1; j < m.overlap_horizon_deg.cols(); ++j) std::printf(" %d+%d %.1f deg", i, j, m.overlap_horizon_deg(i, j));
  }
  std::printf("\n");
  return m;
}

// The horizon two neighbouring seeker cameras both see at depth D: each camera, a metres out along
// its axis, sees a horizon point at azimuth φ from its axis under the angle θ with
// sin(θ − φ) = a·sin θ / D (the triangle body origin – camera – point), so its edge θ_e = half its
// horizontal field of view lies at φ_e = θ_e − asin(a·sin θ_e / D); two cameras 90° apart share
// 2·φ_e − 90°.
double seeker_neighbour_overlap_deg(const Rig& rig, double depth_m) {
  const RigCamera& c = rig.cameras[0];
  const double a = c.T_body_cam().translation().norm();
  const double theta_e = 0.5 * c.camera.fov().horizontal_rad;
  const double phi_e = theta_e - std::asin(a * std::sin(theta_e) / depth_m);
  return (2.0 * phi_e) / kDeg - 90.0;
}

TEST(Coverage, TheFourCameraSeekerTriangulatesTheWholeHorizonAtThreeMetres) {
  const CoverageMap m = coverage_of("seeker_omni4", test::load_preset_rig("seeker_omni4"));
  // The paper: all 360°. Measured 100 %; every horizon direction is seen by two neighbours.
  EXPECT_GE(m.horizon_fraction, 0.95);
  // Opposite cameras share the two sides, 2·φ_e − 180° each (64.4° in all measured).
  const double neighbours = seeker_neighbour_overlap_deg(test::load_preset_rig("seeker_omni4"), 3.0);
  EXPECT_NEAR(m.overlap_horizon_deg(0, 2), 2.0 * (neighbours - 90.0), 0.5);  // four edges, 0.1° steps
  EXPECT_NEAR(m.overlap_horizon_deg(0, 1), neighbours, 0.3);
}

TEST(Coverage, AStereoPairTriangulatesNoMoreThanTheHorizonBothCamerasSee) {
  const Rig seeker = test::load_preset_rig("seeker_omni4");
  const CoverageMap pair = coverage_of("seeker 0+1", select_cameras(seeker, {0, 1}, "test"));
  const double expected = seeker_neighbour_overlap_deg(seeker, 3.0);  // 122.3°
  // The horizon is sampled every 0.1°: each of the two edges is found within a step.
  EXPECT_NEAR(pair.overlap_horizon_deg(0, 1), expected, 0.3);
  EXPECT_LE(pair.horizon_fraction * 360.0, pair.overlap_horizon_deg(0, 1) + 0.1);
  // With the 0.1° parallax gate the whole overlap triangulates (measured 122.0° of 122.2°); the
  // filter's 1° gate would keep none of it: 5 cm of baseline give at most 0.95° at 3 m.
  EXPECT_GE(pair.horizon_fraction * 360.0, 0.95 * pair.overlap_horizon_deg(0, 1));
  CoverageOptions strict;
  strict.min_parallax_deg = 1.0;
  EXPECT_EQ(compute_coverage(select_cameras(seeker, {0, 1}, "test"), strict).horizon_fraction, 0.0);

  const CoverageMap tumvi = coverage_of("tumvi_stereo", test::load_preset_rig("tumvi_stereo"));
  // Two forward 190° lenses 11 cm apart: their common horizon is about 150° (measured 149.8°).
  EXPECT_NEAR(tumvi.overlap_horizon_deg(0, 1), 150.0, 2.0);
  EXPECT_LE(tumvi.horizon_fraction * 360.0, tumvi.overlap_horizon_deg(0, 1) + 0.1);
}

TEST(Coverage, PredictedDepthSigmaMatchesTheStereoFormulaStraightAhead) {
  // EuRoC's forward pinhole pair, 11 cm apart, f ≈ 458 px: σ_Z = Z² · √2 σ_px / (f · b), Z along
  // cam0's axis (the pixel noise of both cameras along the baseline adds up as √2 σ).
  const Rig rig = test::load_preset_rig("euroc_stereo");
  CoverageOptions o;
  const Mat3 R_body_rig = coverage_rig_frame(rig, std::nullopt);
  const CoveragePoint p = coverage_at(rig, R_body_rig, Vec3::UnitX(), o);
  ASSERT_TRUE(p.triangulated);
  EXPECT_EQ(p.cameras_seeing, 2);
  const Vec3 p_cam0 = rig.cameras[0].T_body_cam().inverse(Eigen::Isometry) * (R_body_rig * Vec3::UnitX() * o.depth_m);
  const double b =
      (rig.cameras[1].T_body_cam().translation() - rig.cameras[0].T_body_cam().translation()).norm();
  const double f = rig.cameras[0].camera.focal_center().fx();
  const double expected = p_cam0.z() * p_cam0.z() * std::sqrt(2.0) * o.pixel_sigma_px / (f * b);
  std::printf("[ figures ] euroc_stereo straight ahead at 3 m: depth sigma %.4f m, stereo formula %.4f m\n",
              p.depth_sigma_m, expected);
  // 5 %: the formula is for a rectified pair seen on-axis; EuRoC's cameras are 1° from parallel
  // and the point is 6 cm off cam0's axis, and their distortion changes f there by < 1 %.
  EXPECT_NEAR(p.depth_sigma_m, expected, 0.05 * expected);
  // σ grows with the square of the depth.
  o.depth_m = 6.0;
  const CoveragePoint far = coverage_at(rig, R_body_rig, Vec3::UnitX(), o);
  EXPECT_NEAR(far.depth_sigma_m / p.depth_sigma_m, 4.0, 0.2);
}

TEST(Coverage, TheRigFrameIsLevelWithCam0Forward) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  const Mat3 R = coverage_rig_frame(rig, std::nullopt);
  // Seeker's cameras are mounted upright around the body z axis, cam0 along body x.
  EXPECT_NEAR((R.col(2) - Vec3::UnitZ()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((R.col(0) - Vec3::UnitX()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0.0, 1e-12);
}

TEST(Coverage, BadOptionsAreRefusedNamingTheOption) {
  const Rig rig = test::load_preset_rig("seeker_omni4");
  CoverageOptions o;
  o.cell_deg = 0.7;
  EXPECT_TRUE(test::throws_input_error_containing([&] { compute_coverage(rig, o); },
                                                  {"coverage: cell_deg 0.7 deg must divide 180 deg into whole steps"}));
  o = {};
  o.depth_m = 0.0;
  EXPECT_TRUE(test::throws_input_error_containing([&] { compute_coverage(rig, o); }, {"depth_m must be > 0, got 0"}));
  o = {};
  o.up_body = Vec3::UnitX();  // cam0's axis is then vertical
  EXPECT_TRUE(test::throws_input_error_containing([&] { compute_coverage(rig, o); }, {"cam0's optical axis is vertical"}));
}

// Rings of N identical 200° fisheyes 5 cm out, at 3 m: neighbours 360°/N apart share 2·φ_e − 360°/N
// of the horizon (φ_e as above), and where no three overlap the ring triangulates N times that —
// 2 cameras 9.9 %, 3 cameras 64.8 %, 4 or more the whole horizon.
TEST(Coverage, RingsOfFisheyesCoverTheHorizonTheirNeighboursShare) {
  for (int n = 1; n <= 6; ++n) {
    RingRigSpec s;
    s.cameras = n;
    s.yaw_spacing_deg = 360.0 / n;
    s.fov_deg = 200.0;
    s.radius_m = 0.05;
    const Rig rig = make_ring_rig(s);
    CoverageOptions o;
    o.cell_deg = 10.0;  // the sphere grid is not asserted here; the horizon keeps its 0.1° steps
    const CoverageMap m = coverage_of("ring of " + std::to_string(n), rig, o);
    const double theta_e = 0.5 * rig.cameras[0].camera.fov().horizontal_rad;
    const double phi_e_deg = (theta_e - std::asin(0.05 * std::sin(theta_e) / 3.0)) / kDeg;
    const double shared_deg = std::max(0.0, 2.0 * phi_e_deg - 360.0 / n);
    const double expected = n == 1 ? 0.0 : std::min(1.0, n * shared_deg / 360.0);
    // Two edges per shared arc, each found within a 0.1° sample.
    EXPECT_NEAR(m.horizon_fraction, expected, n * 0.2 / 360.0 + 1e-9) << n << " cameras";
  }
}

}  // namespace
}  // namespace sb
