// The seeded random rig of the truth matrices: a pure function of its seed, covering every camera
// model, camera count and attitude it promises, with baselines and widths in range and lenses
// whose images lift one-to-one. The checks use the rig only through its public geometry (poses,
// projection, lifting), never the generator's own draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/random_rig.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kSeeds = 100;  // enough for every model (1/8 per camera) and count (1/6 per rig)

TEST(RandomRig, TheSameSeedGivesTheSameRigAndAnotherSeedAnother) {
  RandomRigSpec a;
  a.seed = 7;
  const std::string once = format_kalibr_camchain(make_random_rig(a));
  EXPECT_EQ(format_kalibr_camchain(make_random_rig(a)), once);
  RandomRigSpec b = a;
  b.seed = 8;
  EXPECT_NE(format_kalibr_camchain(make_random_rig(b)), once);
}

TEST(RandomRig, AHundredSeedsCoverEveryModelCountAndTheStraightUpAndDownAttitudes) {
  std::set<std::string> models;
  std::set<std::size_t> counts;
  int up = 0, down = 0, oblique = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    RandomRigSpec s;
    s.seed = static_cast<std::uint64_t>(seed);
    const Rig rig = make_random_rig(s);
    counts.insert(rig.cameras.size());
    for (const RigCamera& c : rig.cameras) {
      models.insert(std::string(c.camera.model_name()));
      const double axis_z = c.T_body_cam().linear().col(2).z();
      // Straight up or down to rounding: the axis is built from cos(±90°), about 6e-17.
      if (axis_z > 1.0 - 1e-12) ++up;
      else if (axis_z < -1.0 + 1e-12) ++down;
      else ++oblique;
    }
  }
  EXPECT_EQ(models.size(), kRandomRigModels.size());
  for (const std::string_view m : kRandomRigModels) EXPECT_TRUE(models.count(std::string(m))) << m;
  EXPECT_EQ(counts, (std::set<std::size_t>{1, 2, 3, 4, 5, 6}));
  // 1/6 each of about 350 cameras: ~58 ± 7; the bounds are loose only against the seed choice.
  EXPECT_GT(up, 30);
  EXPECT_GT(down, 30);
  EXPECT_GT(oblique, 5 * (up + down) / 4);
}

TEST(RandomRig, EveryBaselineAndWidthLiesInTheAskedRange) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    RandomRigSpec s;
    s.seed = static_cast<std::uint64_t>(seed);
    const Rig rig = make_random_rig(s);
    for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
      const RigCamera& c = rig.cameras[i];
      EXPECT_GE(c.camera.width_px(), 320) << seed;
      EXPECT_LE(c.camera.width_px(), 1280) << seed;
      const Mat3 R = c.T_body_cam().linear();
      EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0.0, 1e-12) << seed;
      EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << seed;
      for (std::size_t j = 0; j < i; ++j) {
        const double b = (c.T_body_cam().translation() - rig.cameras[j].T_body_cam().translation()).norm();
        EXPECT_GE(b, 0.03 - 1e-12) << seed << " cams " << i << "," << j;
        EXPECT_LE(b, 0.5 + 1e-12) << seed << " cams " << i << "," << j;
      }
    }
  }
}

TEST(RandomRig, EveryLensLiftsItsImageOneToOneWithinItsModelsFieldOfView) {
  for (int seed = 1; seed <= 60; ++seed) {
    RandomRigSpec s;
    s.seed = static_cast<std::uint64_t>(seed);
    const Rig rig = make_random_rig(s);
    for (const RigCamera& rc : rig.cameras) {
      const Camera& c = rc.camera;
      const bool pinhole = c.model_name() == "pinhole-none" || c.model_name() == "pinhole-radtan";
      const double hfov_deg = c.fov().horizontal_rad / kDeg;
      // The drawn ranges (random_rig.h): 60–110° for the pinholes, 90–250° for the others.
      EXPECT_GE(hfov_deg, 59.0) << seed << " " << c.model_name();
      EXPECT_LE(hfov_deg, pinhole ? 110.5 : 250.5) << seed << " " << c.model_name();
      // Outwards from the principal point towards each corner and each edge's middle: the
      // off-axis angle of the lifted ray grows (no fold), and each lifted ray projects back onto
      // its pixel (1e-6 px: the iterative undistortion converges far below that).
      const Vec2 centre(c.focal_center().cx(), c.focal_center().cy());
      const double w = c.width_px() - 1.0, h = c.height_px() - 1.0;
      for (const Vec2& target : {Vec2(0, 0), Vec2(w, 0), Vec2(0, h), Vec2(w, h), Vec2(0, centre.y()),
                                 Vec2(w, centre.y()), Vec2(centre.x(), 0), Vec2(centre.x(), h)}) {
        const double length = (target - centre).norm();
        double last = -1.0;
        for (double step = 0.0; step <= length; step += 2.0) {
          const Vec2 uv_in = centre + (target - centre) * (step / length);
          Vec3 b;
          if (!c.unproject(uv_in, &b)) {
            EXPECT_FALSE(pinhole) << seed << " " << c.model_name() << ": a pinhole's pixel " << uv_in.transpose()
                                  << " does not lift";
            break;  // past a fisheye model's domain: no pixel beyond lifts either
          }
          const double angle = std::acos(std::clamp(b.z(), -1.0, 1.0));
          EXPECT_GT(angle, last - 1e-12) << seed << " " << c.model_name() << " at " << uv_in.transpose();
          last = angle;
          Vec2 uv;
          ASSERT_TRUE(c.project(b, &uv)) << seed << " " << c.model_name();
          EXPECT_LT((uv - uv_in).norm(), 1e-6) << seed << " " << c.model_name() << " at " << uv_in.transpose();
        }
      }
    }
  }
}

TEST(RandomRig, AFoldingDistortionIsToldApartFromAOneToOneLens) {
  // EuRoC's pinhole-radtan at 752 x 480 is one-to-one; with k1 = -0.6 the radius
  // r(1 + k1 r²) peaks at r = 1/sqrt(3 * 0.6) = 0.75 (image radius 0.5 · f = 230 px), inside
  // the image's corners (430 px from the centre): the image folds there, and the model's domain
  // ends at the fold, leaving the corners unliftable.
  const std::vector<double> pinhole{458.654, 457.296, 367.215, 248.375};
  const std::vector<double> euroc{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  EXPECT_TRUE(lens_is_one_to_one(Camera::from_kalibr("pinhole", pinhole, "radtan", euroc, 752, 480), true));
  const std::vector<double> folding{-0.6, 0.0, 0.0, 0.0};
  EXPECT_FALSE(lens_is_one_to_one(Camera::from_kalibr("pinhole", pinhole, "radtan", folding, 752, 480), true));
}

TEST(RandomRig, ItsCamchainReadsBackAsTheSameRig) {
  RandomRigSpec s;
  s.seed = 3;
  s.min_cameras = 6;
  const Rig rig = make_random_rig(s);
  const std::string text = format_kalibr_camchain(rig);
  EXPECT_EQ(format_kalibr_camchain(parse_kalibr_camchain(text, "random")), text);
}

TEST(RandomRig, ASpecOutOfRangeIsRefusedNamingTheField) {
  RandomRigSpec s;
  s.max_cameras = 17;
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { make_random_rig(s); }, {"random rig: max_cameras: expected an integer in [min_cameras, 16], got 17"}));
  s = {};
  s.max_baseline_m = 0.05;
  EXPECT_TRUE(test::throws_input_error_containing([&] { make_random_rig(s); },
                                                  {"random rig: max_baseline_m: expected a distance >= 2 x"}));
  s = {};
  s.min_width_px = 32;
  EXPECT_TRUE(test::throws_input_error_containing([&] { make_random_rig(s); }, {"random rig: min_width_px"}));
}

}  // namespace
}  // namespace sb
