// Property suite run for every camera model over a dense grid of bearings across its field of view
// (beyond 90° off-axis where the model allows it). Adding a model means adding one type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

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
  // 1e-9 rad: the contract. Iterative inverses converge to 1e-13 rad and closed forms are
  // exact up to rounding, so the observed error is ~1e-15; 1e-9 leaves room only for real bugs.
  constexpr double kTol = 1e-9;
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
      EXPECT_NEAR(back.norm(), 1.0, 1e-12) << nc.name;
      ++tested;
    });
    EXPECT_GT(tested, 4000) << nc.name;
    std::printf("[ figures  ] %-22s round trip: %d rays up to %.1f deg, worst |Δbearing| %.2e rad\n",
                nc.name.c_str(), tested, grid_max_angle(nc.camera) * 180.0 / std::numbers::pi, worst);
  }
}

TYPED_TEST(CameraProperties, ProjectJacobianMatchesCentralDifferences) {
  // Relative 1e-6: with h = 1e-6 m on points 2.5 m away, the central-difference error is
  // ~1e-9 relative (truncation h²·f''' and round-off ε·|uv|/h), far below the tolerance.
  constexpr double kRelTol = 1e-6, kStep = 1e-6;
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
  // (still well beyond 90° off-axis). 1e-6 relative is the contract.
  constexpr double kRelTol = 1e-6, kStep = 1e-2, kJacobianMargin = 2e-3;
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
      EXPECT_LT((uv1 - uv2).norm(), 1e-9) << nc.name;  // same ray, same pixel, to rounding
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
        EXPECT_LT((back - ray(limit - kInside, psi)).norm(), 1e-9) << nc.name;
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
