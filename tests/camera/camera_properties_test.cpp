// Property suite run for every camera model over a dense grid of bearings across its field of view
// (beyond 90° off-axis where the model allows it). Adding a model means adding one type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <type_traits>

#include "camera/test_cameras.h"
#include "support/numeric_jacobian.h"

namespace sb {
namespace {

using test::NamedCamera;

Vec3 ray(double theta, double psi) {
  return Vec3(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
}

// Off-axis angles of the grid: up to 5° beyond what the image shows, but never closer than
// kDomainMargin to the model's domain limit, where the projection becomes singular.
constexpr double kDomainMargin = 1e-3;  // rad
double grid_max_angle(const Camera& c) {
  const FieldOfView& f = c.fov();
  return std::min(f.max_half_angle_rad + 5.0 * std::numbers::pi / 180.0,
                  f.model_max_angle_rad - kDomainMargin);
}

template <typename Fn>
void for_each_grid_ray(const Camera& c, Fn fn, double margin = kDomainMargin) {
  constexpr int kRings = 60, kAzimuths = 72;
  const double theta_max = std::min(grid_max_angle(c), c.fov().model_max_angle_rad - margin);
  for (int i = 0; i <= kRings; ++i) {
    const double theta = theta_max * i / kRings;
    for (int j = 0; j < (i == 0 ? 1 : kAzimuths); ++j) {
      const double psi = 2.0 * std::numbers::pi * (j + 0.5 * (i % 2)) / kAzimuths;
      fn(ray(theta, psi), theta);
    }
  }
}

// Tolerances per model family, set at ~100x the worst figure measured over the family's cameras
// (figures printed by the tests below). Closed-form lifts of mild lenses (pinhole, FOV) round to a
// few ulps; radtan's Newton inverse and EUCM's lift to ~1e-15; the lifts that become steep near
// their domain edge (KB4 near the peak of δ(θ), Mei with ξ > 1, double sphere) lose ~1e-13.
template <typename Model>
constexpr bool kSteepLift = std::is_same_v<Model, KannalaBrandt4> || std::is_same_v<Model, Mei> ||
                            std::is_same_v<Model, MeiRadtan> || std::is_same_v<Model, DoubleSphere>;
template <typename Model>
constexpr bool kExactLift = std::is_same_v<Model, Pinhole> || std::is_same_v<Model, PinholeFov>;

// |Δbearing| of unproject(project(p)): measured ≤ 8.4e-16 (pinhole, FOV), ≤ 3.5e-15 (radtan,
// EUCM), ≤ 2.7e-13 rad (KB4, Mei, double sphere).
template <typename Model>
constexpr double kRoundTripTolRad = kExactLift<Model> ? 5e-14 : kSteepLift<Model> ? 1e-11 : 2e-13;
// Relative d(bearing)/d(uv) against Ridders: measured ≤ 1.0e-10 on the mild lifts, ≤ 8.0e-9
// where the lift is steep (Ridders' own error grows there).
template <typename Model>
constexpr double kUnprojectJacobianRelTol = kSteepLift<Model> ? 3e-7 : 1e-8;

template <typename Model>
class CameraProperties : public ::testing::Test {
 protected:
  std::vector<NamedCamera> cameras_ = test::cameras_of<Model>();
};

using Models = ::testing::Types<Pinhole, PinholeRadtan, KannalaBrandt4, PinholeFov, Mei, MeiRadtan,
                                DoubleSphere, Eucm>;
TYPED_TEST_SUITE(CameraProperties, Models);

TYPED_TEST(CameraProperties, GridReachesBeyondNinetyDegreesWhereTheModelAllows) {
  for (const NamedCamera& nc : this->cameras_) {
    if (nc.camera.fov().max_half_angle_rad > 0.5 * std::numbers::pi + 0.1) {
      EXPECT_GT(grid_max_angle(nc.camera), 0.5 * std::numbers::pi) << nc.name;
    }
    EXPECT_GT(grid_max_angle(nc.camera), nc.camera.fov().min_half_angle_rad) << nc.name;
  }
}

TYPED_TEST(CameraProperties, UnprojectInvertsProjectOverTheWholeFieldOfView) {
  // Iterative inverses converge to 1e-13 rad and are polished to rounding; closed forms are exact
  // up to rounding. Bounds per family: kRoundTripTolRad.
  constexpr double kTol = kRoundTripTolRad<TypeParam>;
  for (const NamedCamera& nc : this->cameras_) {
    int tested = 0;
    double worst = 0.0;
    for_each_grid_ray(nc.camera, [&](const Vec3& b, double theta) {
      const Vec3 p = 2.5 * b;
      Vec2 uv;
      ASSERT_TRUE(nc.camera.project(p, &uv)) << nc.name << " theta " << theta;
      Vec3 back;
      ASSERT_TRUE(nc.camera.unproject(uv, &back)) << nc.name << " uv " << uv.transpose();
      worst = std::max(worst, (back - b).norm());
      EXPECT_NEAR((back - b).norm(), 0.0, kTol) << nc.name << " theta " << theta;
      EXPECT_NEAR(back.norm(), 1.0, 2e-14) << nc.name;  // a normalised vector: measured ≤ 5.6e-16
      ++tested;
    });
    EXPECT_GT(tested, 4000) << nc.name;
    std::printf("[ figures  ] %-22s round trip: %d rays up to %.1f deg, worst |Δbearing| %.2e rad\n",
                nc.name.c_str(), tested, grid_max_angle(nc.camera) * 180.0 / std::numbers::pi, worst);
  }
}

TYPED_TEST(CameraProperties, ProjectJacobianMatchesCentralDifferences) {
  // With h = 1e-6 m on points 2.5 m away, the central-difference error is ~1e-9 relative
  // (truncation h²·f''' and round-off ε·|uv|/h): measured ≤ 1.5e-9 over all models; 5e-8 leaves
  // ~35x (~100x for the pinhole's 4.7e-10).
  constexpr double kRelTol = 5e-8, kStep = 1e-6;
  for (const NamedCamera& nc : this->cameras_) {
    double worst = 0.0;
    for_each_grid_ray(nc.camera, [&](const Vec3& b, double theta) {
      const Vec3 p = 2.5 * b;
      Vec2 uv;
      Mat23 J;
      ASSERT_TRUE(nc.camera.project(p, &uv, &J));
      bool ok = false;
      const Mat23 Jn = test::numeric_jacobian<2, 3>(
          [&](const Vec3& x, Vec2* out) { return nc.camera.project(x, out); }, p, kStep, &ok);
      ASSERT_TRUE(ok) << nc.name << " theta " << theta;
      worst = std::max(worst, test::relative_error(J, Jn));
      EXPECT_LT(test::relative_error(J, Jn), kRelTol) << nc.name << " theta " << theta << "\n"
                                                      << J << "\n" << Jn;
    });
    std::printf("[ figures  ] %-22s d(uv)/d(p): worst relative error %.2e\n", nc.name.c_str(), worst);
  }
}

TYPED_TEST(CameraProperties, UnprojectJacobianMatchesCentralDifferences) {
  // Ridders' extrapolation from a 1e-2 px step: its error estimate is ~1e-10 relative in the
  // interior. Where the image of the domain is bounded, d(bearing)/d(uv) diverges like
  // 1/√(distance) at its edge, so this grid stops kJacobianMargin short of the domain limit
  // (still well beyond 90° off-axis). Bounds per family: kUnprojectJacobianRelTol.
  constexpr double kRelTol = kUnprojectJacobianRelTol<TypeParam>, kStep = 1e-2, kJacobianMargin = 2e-3;
  for (const NamedCamera& nc : this->cameras_) {
    double worst = 0.0;
    for_each_grid_ray(nc.camera, [&](const Vec3& b, double theta) {
      Vec2 uv;
      ASSERT_TRUE(nc.camera.project(b, &uv));
      Vec3 bearing;
      Mat32 J;
      ASSERT_TRUE(nc.camera.unproject(uv, &bearing, &J));
      bool ok = false;
      const Mat32 Jn = test::ridders_jacobian<3, 2>(
          [&](const Vec2& x, Vec3* out) { return nc.camera.unproject(x, out); }, uv, kStep, &ok);
      ASSERT_TRUE(ok) << nc.name << " theta " << theta;
      worst = std::max(worst, test::relative_error(J, Jn));
      EXPECT_LT(test::relative_error(J, Jn), kRelTol) << nc.name << " theta " << theta;
    }, kJacobianMargin);
    std::printf("[ figures  ] %-22s d(bearing)/d(uv): worst relative error %.2e\n", nc.name.c_str(), worst);
  }
}

TYPED_TEST(CameraProperties, ProjectionIsInvariantToDepth) {
  for (const NamedCamera& nc : this->cameras_) {
    for_each_grid_ray(nc.camera, [&](const Vec3& b, double) {
      Vec2 uv1, uv2;
      ASSERT_TRUE(nc.camera.project(0.3 * b, &uv1));
      ASSERT_TRUE(nc.camera.project(40.0 * b, &uv2));
      // Same ray, same pixel, to rounding of pixels up to ~1e4 px (measured ≤ 5.1e-13 px).
      EXPECT_LT((uv1 - uv2).norm(), 5e-11) << nc.name;
    });
  }
}

TYPED_TEST(CameraProperties, ValidityAgreesWithTheRoundTripAtTheDomainBoundary) {
  // Just inside the model's domain limit the round trip holds; just outside, project refuses.
  constexpr double kInside = 2e-3, kOutside = 1e-6;  // rad from the limit
  for (const NamedCamera& nc : this->cameras_) {
    const double limit = nc.camera.fov().model_max_angle_rad;
    if (!(limit < std::numbers::pi)) continue;  // valid up to the back pole: no boundary
    for (int j = 0; j < 16; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / 16;
      Vec2 uv;
      ASSERT_TRUE(nc.camera.project(ray(limit - kInside, psi), &uv)) << nc.name;
      Vec3 back;
      if (std::isfinite(uv.norm()) && uv.norm() < 1e12) {
        ASSERT_TRUE(nc.camera.unproject(uv, &back)) << nc.name;
        // Rounding amplified by the steep lift at the edge: measured ≤ 1.6e-13 rad.
        EXPECT_LT((back - ray(limit - kInside, psi)).norm(), 1e-11) << nc.name;
      }
      EXPECT_FALSE(nc.camera.project(ray(limit + kOutside, psi), &uv)) << nc.name;
    }
  }
}

TYPED_TEST(CameraProperties, PixelsBeyondTheImageOfTheDomainAreNotLiftable) {
  // Where the domain's image is a bounded disc, a pixel 0.1 % farther out than the image of a ray
  // 1e-9 rad inside the limit lies outside it and must be refused, not lifted to garbage.
  for (const NamedCamera& nc : this->cameras_) {
    if (!nc.bounded_image) continue;
    const double limit = nc.camera.fov().model_max_angle_rad;
    const Vec2 c(nc.camera.focal_center().cx(), nc.camera.focal_center().cy());
    for (int j = 0; j < 16; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / 16;
      Vec2 uv;
      ASSERT_TRUE(nc.camera.project(ray(limit - 1e-6, psi), &uv)) << nc.name;
      const Vec2 beyond = c + 1.001 * (uv - c);
      Vec3 b;
      EXPECT_FALSE(nc.camera.unproject(beyond, &b)) << nc.name << " psi " << psi;
    }
  }
}

TYPED_TEST(CameraProperties, ImageCentreLiftsToTheOpticalAxis) {
  for (const NamedCamera& nc : this->cameras_) {
    const FocalCenter& k = nc.camera.focal_center();
    Vec3 b;
    ASSERT_TRUE(nc.camera.unproject(Vec2(k.cx(), k.cy()), &b));
    EXPECT_LT((b - Vec3::UnitZ()).norm(), 1e-15) << nc.name;
  }
}

TYPED_TEST(CameraProperties, BatchCallsMatchSingleCalls) {
  for (const NamedCamera& nc : this->cameras_) {
    std::vector<Vec3> points;
    for_each_grid_ray(nc.camera, [&](const Vec3& b, double) { points.push_back(b); });
    points.push_back(-Vec3::UnitZ());  // back pole: invalid for most models
    std::vector<Vec2> uv(points.size());
    std::vector<std::uint8_t> valid(points.size());
    nc.camera.project_batch(points, uv, valid);
    std::vector<Vec3> bearings(points.size());
    std::vector<std::uint8_t> lifted(points.size());
    nc.camera.unproject_batch(uv, bearings, lifted);
    for (std::size_t i = 0; i < points.size(); ++i) {
      Vec2 uv1;
      const bool v1 = nc.camera.project(points[i], &uv1);
      ASSERT_EQ(v1, valid[i] == 1) << nc.name;
      if (!v1) continue;
      EXPECT_EQ(uv1, uv[i]);
      Vec3 b1;
      ASSERT_EQ(nc.camera.unproject(uv1, &b1), lifted[i] == 1);
      EXPECT_EQ(b1, bearings[i]);
    }
  }
}

}  // namespace
}  // namespace sb
