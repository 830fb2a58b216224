// The adaptive inverse-depth range (HOFA, eqs. tan_theta and fov_constraint) against brute-force
// sampling of depths, the paper's tangent comparison where it fails, the two-interval case, the
// degenerate geometries and the true inverse depth of random points.
#include "spherebench/vio/panorama/inverse_depth_range.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace sb {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The inverse-depth domain of the random tests, 1/m: from infinity down to 10 cm.
constexpr double kRhoMin = 0.0;
constexpr double kRhoMax = 10.0;

// Unit vector in P from azimuth θ = atan2(x, z) and elevation φ (y is down, y = sin φ).
Vec3 direction_pano(double azimuth_rad, double elevation_rad) {
  return Vec3(std::sin(azimuth_rad) * std::cos(elevation_rad), std::sin(elevation_rad),
              std::cos(azimuth_rad) * std::cos(elevation_rad));
}

// Brute-force classification, independent of the library: the point X(ρ) itself, its direction
// from camera j's centre, atan2, and the angular difference to the arc centre.
bool brute_force_inside(const Vec3& bearing, const Vec3& p_k, const Vec3& p_j,
                        const AzimuthArc& arc, double rho) {
  const Vec3 X = p_k + bearing / rho;
  const Vec3 v = X - p_j;
  const double psi = std::atan2(v.x(), v.z());
  return std::abs(std::remainder(psi - arc.centre_rad, 2.0 * kPi)) <= arc.half_width_rad;
}

// The paper's eq. fov_constraint: tan ψ between the tangents of the two FOV limits.
bool paper_tangent_inside(const Vec3& w, const AzimuthArc& arc) {
  const double t = w.x() / w.z();
  const double t_lo = std::tan(arc.centre_rad - arc.half_width_rad);
  const double t_hi = std::tan(arc.centre_rad + arc.half_width_rad);
  return t > std::min(t_lo, t_hi) && t < std::max(t_lo, t_hi);
}

bool in_set(const std::vector<InverseDepthInterval>& set, double rho) {
  return std::any_of(set.begin(), set.end(), [&](const auto& iv) { return iv.contains(rho); });
}

double total_length(const std::vector<InverseDepthInterval>& set) {
  double s = 0.0;
  for (const auto& iv : set) s += iv.length();
  return s;
}

double distance_to_boundary(const std::vector<InverseDepthInterval>& set, double rho) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& iv : set) d = std::min({d, std::abs(rho - iv.min), std::abs(rho - iv.max)});
  return d;
}

// ---- Random configurations against brute force. ----

struct RandomCase {
  Vec3 bearing, p_k, p_j;
  AzimuthArc arc;
  std::vector<InverseDepthInterval> analytic;
  // Brute force: the domain cut into kSamples cells of width `step`, each classified at its centre.
  std::vector<char> inside;
};

constexpr int kCases = 2000;
constexpr int kSamples = 20000;
constexpr double kStep = (kRhoMax - kRhoMin) / kSamples;

double sample_rho(int i) { return kRhoMin + (i + 0.5) * kStep; }

const std::vector<RandomCase>& random_cases() {
  static const std::vector<RandomCase> cases = [] {
    std::mt19937_64 rng(20240611);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    auto unit = [&] {
      return Vec3(normal(rng), normal(rng), normal(rng)).normalized();  // uniform on the sphere
    };
    std::vector<RandomCase> out;
    out.reserve(kCases);
    for (int c = 0; c < kCases; ++c) {
      RandomCase rc;
      rc.bearing = unit();
      rc.p_j = 0.1 * Vec3(2 * uni(rng) - 1, 2 * uni(rng) - 1, 2 * uni(rng) - 1);
      rc.p_k = rc.p_j + (0.02 + 0.18 * uni(rng)) * unit();  // 2–20 cm apart
      rc.arc.centre_rad = -kPi + 2.0 * kPi * uni(rng);
      rc.arc.half_width_rad = (10.0 + 169.0 * uni(rng)) * kDeg;
      rc.analytic =
          inverse_depth_ranges_in_arc(rc.bearing, rc.p_k, rc.p_j, rc.arc, kRhoMin, kRhoMax);
      rc.inside.resize(kSamples);
      for (int i = 0; i < kSamples; ++i) {
        rc.inside[i] = brute_force_inside(rc.bearing, rc.p_k, rc.p_j, rc.arc, sample_rho(i));
      }
      out.push_back(std::move(rc));
    }
    return out;
  }();
  return cases;
}

TEST(InverseDepthRangeRandom, ConfigurationsCoverTheWrapPointsBehindAndWideArcs) {
  int straddling = 0, behind = 0, wide = 0, two = 0, empty = 0;
  for (const auto& rc : random_cases()) {
    straddling += std::abs(wrap_angle(kPi - rc.arc.centre_rad)) < rc.arc.half_width_rad;
    behind += std::abs(wrap_angle(azimuth(rc.bearing) - rc.arc.centre_rad)) > kPi / 2;
    wide += rc.arc.half_width_rad > kPi / 2;
    two += rc.analytic.size() == 2;
    empty += rc.analytic.empty();
  }
  std::printf(
      "[ figures  ] %d cases: %d arcs straddle ±180°, %d bearings > 90° off the arc centre, "
      "%d arcs wider than π, %d two-interval and %d empty results\n",
      kCases, straddling, behind, wide, two, empty);
  // Each family must be well represented for the other random tests to mean anything.
  EXPECT_GT(straddling, kCases / 10);
  EXPECT_GT(behind, kCases / 10);
  EXPECT_GT(wide, kCases / 10);
  EXPECT_GT(two, 10);
  EXPECT_GT(empty, 10);
}

TEST(InverseDepthRangeRandom, EverySampleInsideByBruteForceIsInTheAnalyticSet) {
  int violations = 0, checked = 0, near_boundary = 0, near_missed = 0;
  for (const auto& rc : random_cases()) {
    for (int i = 0; i < kSamples; ++i) {
      if (!rc.inside[i]) continue;
      const double rho = sample_rho(i);
      // Within a sample step of an analytic boundary the sampled classification says nothing
      // more than the step resolves; those samples are judged separately, below.
      const double d = distance_to_boundary(rc.analytic, rho);
      if (d <= kStep) {
        ++near_boundary;
        // The analytic boundaries are exact up to rounding: 1e-9 1/m is far above the
        // ~1e-15 rad of atan2 divided by the slowest azimuth rate dψ/dρ of these geometries.
        if (d > 1e-9) near_missed += !in_set(rc.analytic, rho);
        continue;
      }
      ++checked;
      violations += !in_set(rc.analytic, rho);
    }
  }
  std::printf(
      "[ figures  ] inside samples: %d checked, %d within a step of a boundary (%d of them "
      "missed), %d missed\n",
      checked, near_boundary, near_missed, violations);
  EXPECT_GT(checked, kCases * kSamples / 10);
  EXPECT_EQ(violations, 0);
  EXPECT_EQ(near_missed, 0);
}

TEST(InverseDepthRangeRandom, EverySampleOutsideByBruteForceIsOutsideTheAnalyticSet) {
  int violations = 0, checked = 0;
  for (const auto& rc : random_cases()) {
    for (int i = 0; i < kSamples; ++i) {
      if (rc.inside[i]) continue;
      const double rho = sample_rho(i);
      if (distance_to_boundary(rc.analytic, rho) <= kStep) continue;  // as above
      ++checked;
      violations += in_set(rc.analytic, rho);
    }
  }
  EXPECT_GT(checked, kCases * kSamples / 10);
  EXPECT_EQ(violations, 0);
}

TEST(InverseDepthRangeRandom, EveryAnalyticIntervalMidpointIsInsideByBruteForce) {
  int intervals = 0, violations = 0;
  for (const auto& rc : random_cases()) {
    for (const auto& iv : rc.analytic) {
      ++intervals;
      EXPECT_LT(iv.min, iv.max);
      const double mid = 0.5 * (iv.min + iv.max);
      if (mid <= 0.0)
        continue;  // a zero-length interval at infinity: not expected, EXPECT_LT flags it
      violations += !brute_force_inside(rc.bearing, rc.p_k, rc.p_j, rc.arc, mid);
    }
  }
  EXPECT_GT(intervals, kCases / 2);
  EXPECT_EQ(violations, 0);
}

TEST(InverseDepthRangeRandom, AnalyticLengthIsAtMostOnePercentWiderThanBruteForce) {
  double worst_excess_rel = -1.0, worst_diff_steps = 0.0;
  int failures = 0;
  for (const auto& rc : random_cases()) {
    const double analytic = total_length(rc.analytic);
    const double brute =
        kStep * static_cast<double>(std::count(rc.inside.begin(), rc.inside.end(), 1));
    // Cell-centre sampling of a closed interval miscounts its length by less than one step
    // (at most two intervals, and with two each touches a domain end, where the error is < ½ step).
    failures += analytic > 1.01 * brute + kStep;
    worst_diff_steps = std::max(worst_diff_steps, std::abs(analytic - brute) / kStep);
    if (brute > 0.0) worst_excess_rel = std::max(worst_excess_rel, (analytic - brute) / brute);
  }
  std::printf(
      "[ figures  ] width vs brute force: worst relative excess %.2e, worst |difference| "
      "%.2f sample steps (step %.1e 1/m)\n",
      worst_excess_rel, worst_diff_steps, kStep);
  EXPECT_EQ(failures, 0);
  // The analytic set is exact, so it is never narrower either, by the same sampling argument.
  EXPECT_LT(worst_diff_steps, 1.0);
}

TEST(InverseDepthRangeRandom, TwoIntervalsOnlyWhenTheArcIsWiderThanPi) {
  int two = 0, violations = 0;
  for (const auto& rc : random_cases()) {
    EXPECT_LE(rc.analytic.size(), 2u);
    if (rc.analytic.size() == 2) {
      ++two;
      violations += !(rc.arc.half_width_rad > kPi / 2);
      // The azimuth sweep is monotone: the two pieces are the ends of the domain.
      EXPECT_EQ(rc.analytic.front().min, kRhoMin);
      EXPECT_EQ(rc.analytic.back().max, kRhoMax);
    }
  }
  EXPECT_GT(two, 0);
  EXPECT_EQ(violations, 0);
}

// ---- Where the paper's tangent comparison fails. ----

TEST(InverseDepthRangePaper, TangentComparisonAcceptsAPointOutsideAnArcStraddling180) {
  // Camera j looks backwards: arc 140°..220° straddles ±180°. The feature looks forward from
  // camera k; seen from camera j its azimuth runs from 0° to atan(0.1·10) = 45°: never inside.
  const Vec3 bearing(0.0, 0.0, 1.0), p_k(0.05, 0.0, 0.0), p_j(-0.05, 0.0, 0.0);
  const AzimuthArc arc{kPi, 40.0 * kDeg};
  const double rho = 1.0;
  const Vec3 w = direction_from_camj(bearing, p_k, p_j, rho);
  EXPECT_TRUE(paper_tangent_inside(w, arc));  // tan 5.7° lies between tan 220° and tan 140°
  EXPECT_FALSE(brute_force_inside(bearing, p_k, p_j, arc, rho));
  EXPECT_TRUE(inverse_depth_ranges_in_arc(bearing, p_k, p_j, arc, kRhoMin, kRhoMax).empty());
}

TEST(InverseDepthRangePaper, TangentComparisonAcceptsAPointBehindCameraJ) {
  // Camera j looks forward (arc −50°..50°); the point lies behind it, at azimuth ≈ 180° where
  // tan ψ ≈ 0 as for a point dead ahead.
  const Vec3 bearing = direction_pano(175.0 * kDeg, 0.2);
  const Vec3 p_k(0.03, 0.0, 0.0), p_j(-0.03, 0.0, 0.0);
  const AzimuthArc arc{0.0, 50.0 * kDeg};
  const double rho = 2.0;
  const Vec3 w = direction_from_camj(bearing, p_k, p_j, rho);
  EXPECT_GT(std::abs(azimuth(w)), kPi / 2);
  EXPECT_TRUE(paper_tangent_inside(w, arc));
  EXPECT_FALSE(brute_force_inside(bearing, p_k, p_j, arc, rho));
  EXPECT_FALSE(in_set(inverse_depth_ranges_in_arc(bearing, p_k, p_j, arc, kRhoMin, kRhoMax), rho));
}

TEST(InverseDepthRangePaper, AgreesWithThePaperInsideNinetyDegreesWhenCameraJIsAtTheOrigin) {
  // Where tangents are valid (everything within ±90° of +z, camera j at P's origin as in eq.
  // tan_theta) both formulations classify every sampled ρ the same way.
  const Vec3 bearing = direction_pano(20.0 * kDeg, -0.3);
  const Vec3 p_k(0.08, 0.01, 0.02), p_j = Vec3::Zero();
  const AzimuthArc arc{-10.0 * kDeg, 35.0 * kDeg};
  const auto ours = inverse_depth_ranges_in_arc(bearing, p_k, p_j, arc, kRhoMin, kRhoMax);
  int disagreements = 0;
  for (int i = 0; i < 1000; ++i) {
    const double rho = kRhoMax * (i + 0.5) / 1000.0;
    const Vec3 w = bearing + rho * p_k;  // eq. tan_theta: ṽ + t·ĩ
    ASSERT_GT(w.z(), 0.0);
    disagreements += paper_tangent_inside(w, arc) != in_set(ours, rho);
  }
  ASSERT_EQ(ours.size(), 1u);
  EXPECT_LT(ours[0].max, kRhoMax);  // the range is really cut: the comparison is not vacuous
  EXPECT_EQ(disagreements, 0);
}

// ---- Two intervals. ----

// Arc of half-width 150° (wider than π) centred at 0: the gap is 150°..210°. The bearing is at
// 135°, the baseline at 260°: over ρ in [0, 10] the azimuth sweeps 135° → 230° through the gap.
struct TwoIntervalCase {
  Vec3 bearing = direction_pano(135.0 * kDeg, 0.0);
  Vec3 p_j = Vec3(0.01, -0.02, 0.03);
  Vec3 p_k = p_j + 0.2 * direction_pano(260.0 * kDeg, 0.0);
  AzimuthArc arc{0.0, 150.0 * kDeg};
};

TEST(InverseDepthRangeTwoIntervals, ArcWiderThanPiGivesTwoIntervalsAtTheArcEdges) {
  const TwoIntervalCase t;
  const auto set = inverse_depth_ranges_in_arc(t.bearing, t.p_k, t.p_j, t.arc, kRhoMin, kRhoMax);
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set[0].min, kRhoMin);
  EXPECT_EQ(set[1].max, kRhoMax);
  // The inner ends are where the azimuth from camera j meets the arc edges ±150°: rounding of the
  // closed-form root (the azimuth moves ~0.1 rad per 1/m here), measured ≤ 4.4e-16 rad (one ulp
  // of 2.6 rad); 2e-14 rad leaves ~45x.
  EXPECT_NEAR(azimuth(direction_from_camj(t.bearing, t.p_k, t.p_j, set[0].max)), 150.0 * kDeg,
              2e-14);
  EXPECT_NEAR(azimuth(direction_from_camj(t.bearing, t.p_k, t.p_j, set[1].min)), -150.0 * kDeg,
              2e-14);
  // The gap between them is outside; the pieces inside, by direct classification.
  EXPECT_FALSE(brute_force_inside(t.bearing, t.p_k, t.p_j, t.arc, 0.5 * (set[0].max + set[1].min)));
  EXPECT_TRUE(brute_force_inside(t.bearing, t.p_k, t.p_j, t.arc, 0.5 * (set[0].min + set[0].max)));
  EXPECT_TRUE(brute_force_inside(t.bearing, t.p_k, t.p_j, t.arc, 0.5 * (set[1].min + set[1].max)));
}

TEST(InverseDepthRangeTwoIntervals, HullSpansBothIntervals) {
  const TwoIntervalCase t;
  const auto h = inverse_depth_hull_in_arc(t.bearing, t.p_k, t.p_j, t.arc, kRhoMin, kRhoMax);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->min, kRhoMin);
  EXPECT_EQ(h->max, kRhoMax);
  EXPECT_FALSE(hull({}).has_value());
}

// ---- Degenerate geometry. ----

TEST(InverseDepthRangeDegenerate, ZeroBaselineIsAllOrNothing) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const Vec3 p(0.1, 0.2, -0.05);
  // Same centre, and a purely vertical offset (no horizontal baseline): ψ does not depend on ρ.
  for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(0, 0.1, 0)}) {
    int inside = 0, outside = 0;
    for (int i = 0; i < 200; ++i) {
      const Vec3 bearing = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
      const AzimuthArc arc{azimuth(Vec3(normal(rng), 0.0, normal(rng))), 60.0 * kDeg};
      const auto set = inverse_depth_ranges_in_arc(bearing, p + offset, p, arc, 0.5, 4.0);
      if (direction_in_arc(bearing, arc)) {
        ++inside;
        ASSERT_EQ(set.size(), 1u);
        EXPECT_EQ(set[0].min, 0.5);
        EXPECT_EQ(set[0].max, 4.0);
      } else {
        ++outside;
        EXPECT_TRUE(set.empty());
      }
    }
    EXPECT_GT(inside, 0);
    EXPECT_GT(outside, 0);
  }
}

TEST(InverseDepthRangeDegenerate, CameraKAheadOfCameraJAlongTheBearingIsAllOrNothing) {
  // p_k = p_j + 0.2·bearing: w = bearing·(1 + 0.2ρ), one direction for every ρ.
  const Vec3 bearing = direction_pano(-100.0 * kDeg, 0.4), p_j(0.0, 0.0, 0.1);
  const Vec3 p_k = p_j + 0.2 * bearing;
  const auto in =
      inverse_depth_ranges_in_arc(bearing, p_k, p_j, {-80.0 * kDeg, 30.0 * kDeg}, 0, 10);
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(in[0].min, 0.0);
  EXPECT_EQ(in[0].max, 10.0);
  EXPECT_TRUE(inverse_depth_ranges_in_arc(bearing, p_k, p_j, {0.0, 30.0 * kDeg}, 0, 10).empty());
}

TEST(InverseDepthRangeDegenerate, RayThroughCameraJFlipsAzimuthAtCameraJ) {
  // p_k = p_j − 0.2·bearing: the ray passes through camera j's centre at ρ = 5; before it the
  // point is seen along +bearing, after it along −bearing (a jump of π in azimuth).
  const Vec3 bearing = direction_pano(170.0 * kDeg, -0.3), p_j(0.02, 0.0, -0.04);
  const Vec3 p_k = p_j - 0.2 * bearing;
  // The split ρ = −(w0·dw)/|dw|² is exact up to rounding of a few operations (measured 0):
  // 4e-14 is ~45 ulps of 5.
  const auto front =
      inverse_depth_ranges_in_arc(bearing, p_k, p_j, {170.0 * kDeg, 30.0 * kDeg}, 0, 10);
  ASSERT_EQ(front.size(), 1u);
  EXPECT_EQ(front[0].min, 0.0);
  EXPECT_NEAR(front[0].max, 5.0, 4e-14);
  const auto back =
      inverse_depth_ranges_in_arc(bearing, p_k, p_j, {-10.0 * kDeg, 30.0 * kDeg}, 0, 10);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].min, 5.0, 4e-14);
  EXPECT_EQ(back[0].max, 10.0);
  // An arc holding both directions (centre 80°, half-width 100°: 170° and −10° both within 90°)
  // gives the whole domain; the single point at camera j's centre is not reported on its own.
  const auto both =
      inverse_depth_ranges_in_arc(bearing, p_k, p_j, {80.0 * kDeg, 100.0 * kDeg}, 0, 10);
  ASSERT_EQ(both.size(), 1u);
  EXPECT_EQ(both[0].min, 0.0);
  EXPECT_EQ(both[0].max, 10.0);
}

TEST(InverseDepthRangeDegenerate, VerticalBearingWithZeroBaselineIsOutsideUnlessFullCircle) {
  const Vec3 up(0.0, -1.0, 0.0), p(0.1, 0.0, 0.0);  // +y is down in P
  EXPECT_FALSE(direction_in_arc(up, {0.0, 179.0 * kDeg}));
  EXPECT_TRUE(direction_in_arc(up, {0.0, kPi}));
  EXPECT_TRUE(inverse_depth_ranges_in_arc(up, p, p, {0.0, 179.0 * kDeg}, 0, 10).empty());
  const auto full = inverse_depth_ranges_in_arc(up, p, p, {1.0, kPi}, 0, 10);
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(full[0].min, 0.0);
  EXPECT_EQ(full[0].max, 10.0);
}

TEST(InverseDepthRangeDegenerate, VerticalBearingIsSeenAlongTheBaselineFromCameraJ) {
  // w = (0, 1, 0) + ρ·baseline: for every ρ > 0 the azimuth is the baseline's (40° here).
  const Vec3 down(0.0, 1.0, 0.0), p_j(0.0, 0.0, 0.0);
  const Vec3 p_k = 0.1 * direction_pano(40.0 * kDeg, 0.0);
  const auto seen = inverse_depth_ranges_in_arc(down, p_k, p_j, {50.0 * kDeg, 20.0 * kDeg}, 0, 10);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].min, 0.0);
  EXPECT_EQ(seen[0].max, 10.0);
  EXPECT_TRUE(
      inverse_depth_ranges_in_arc(down, p_k, p_j, {-140.0 * kDeg, 20.0 * kDeg}, 0, 10).empty());
}

TEST(InverseDepthRangeDegenerate, SinglePointDomainIsClassifiedDirectly) {
  const Vec3 bearing = direction_pano(0.0, 0.0), p_k(0.1, 0.0, 0.0), p_j(0.0, 0.0, 0.0);
  // At ρ = 2 the point is seen from camera j at atan(0.2) ≈ 11.3°.
  const auto in = inverse_depth_ranges_in_arc(bearing, p_k, p_j, {10.0 * kDeg, 5.0 * kDeg}, 2, 2);
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(in[0].min, 2.0);
  EXPECT_EQ(in[0].max, 2.0);
  EXPECT_TRUE(
      inverse_depth_ranges_in_arc(bearing, p_k, p_j, {-10.0 * kDeg, 5.0 * kDeg}, 2, 2).empty());
}

// ---- True inverse depth. ----

TEST(InverseDepthRangeTruth, RangeContainsTheTrueInverseDepthOfPointsInsideCameraJsArc) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int tested = 0, missed = 0;
  double worst_margin = std::numeric_limits<double>::infinity();
  while (tested < 5000) {
    const Vec3 p_j = 0.1 * Vec3(normal(rng), normal(rng), normal(rng));
    const Vec3 dir_k = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    const Vec3 p_k = p_j + (0.02 + 0.18 * uni(rng)) * dir_k;
    const AzimuthArc arc{-kPi + 2.0 * kPi * uni(rng), (10.0 + 169.0 * uni(rng)) * kDeg};
    // A point strictly inside the arc seen from camera j, 5 cm to 30 m away, elevation ±80°.
    const double psi = arc.centre_rad + (2.0 * uni(rng) - 1.0) * 0.999 * arc.half_width_rad;
    const double elevation = (2.0 * uni(rng) - 1.0) * 80.0 * kDeg;
    const double range = std::exp(std::log(0.05) + std::log(600.0) * uni(rng));
    const Vec3 X = p_j + range * direction_pano(psi, elevation);
    const double depth = (X - p_k).norm();  // along camera k's bearing to X
    const double rho_true = 1.0 / depth;
    if (rho_true > kRhoMax) continue;  // closer than the domain allows
    const Vec3 bearing = (X - p_k) / depth;
    const auto set = inverse_depth_ranges_in_arc(bearing, p_k, p_j, arc, kRhoMin, kRhoMax);
    ++tested;
    double margin =
        -std::numeric_limits<double>::infinity();  // > 0: inside an interval by that much
    for (const auto& iv : set)
      margin = std::max(margin, std::min(rho_true - iv.min, iv.max - rho_true));
    worst_margin = std::min(worst_margin, margin);
    // 1e-9 1/m absorbs rounding of X → bearing → ρ; the azimuth margin of 0.1 % of the half-width
    // keeps the true point well clear of the arc edges.
    missed += !(margin >= -1e-9);
  }
  std::printf("[ figures  ] %d true points: %d missed, worst margin inside the range %.2e 1/m\n",
              tested, missed, worst_margin);
  EXPECT_EQ(missed, 0);
}

// ---- The pieces. ----

TEST(InverseDepthRangePieces, WrapAngleMapsIntoHalfOpenMinusPiToPi) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3.0 * kPi + 0.25), -kPi + 0.25, 1e-14);  // rounding of 3π in doubles
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2.0 * kPi, 1e-15);
  EXPECT_EQ(wrap_angle(0.3), 0.3);
}

TEST(InverseDepthRangePieces, AzimuthInArcIsWrapSafe) {
  const AzimuthArc back{kPi, 20.0 * kDeg};  // 160°..200°
  EXPECT_TRUE(azimuth_in_arc(170.0 * kDeg, back));
  EXPECT_TRUE(azimuth_in_arc(-170.0 * kDeg, back));
  EXPECT_FALSE(azimuth_in_arc(0.0, back));
  EXPECT_FALSE(azimuth_in_arc(150.0 * kDeg, back));
  const AzimuthArc wide{0.0, 170.0 * kDeg};
  EXPECT_TRUE(azimuth_in_arc(-165.0 * kDeg, wide));
  EXPECT_FALSE(azimuth_in_arc(kPi, wide));
  EXPECT_TRUE(azimuth_in_arc(kPi, {0.0, kPi}));
}

TEST(InverseDepthRangePieces, AzimuthIsAtan2OfXOverZ) {
  EXPECT_DOUBLE_EQ(azimuth(Vec3(1, 5, 0)), kPi / 2);
  EXPECT_DOUBLE_EQ(azimuth(Vec3(0, 0, -1)), kPi);
  EXPECT_NEAR(azimuth(direction_pano(-2.5, 0.7)), -2.5, 1e-15);  // round trip, rounding only
  EXPECT_NEAR((azimuth_direction(-2.5) - horizontal_part(direction_pano(-2.5, 0.0))).norm(), 0.0,
              1e-15);
}

TEST(InverseDepthRangePieces, RayCrossingKeepsTheRayNotItsOpposite) {
  const Vec2 e(1.0, 0.0);
  // w(ρ) = (−1, 1) + ρ·(0, −1) meets the line of e at ρ = 1, at (−1, 0): the opposite ray.
  EXPECT_FALSE(ray_crossing(e, Vec2(-1, 1), Vec2(0, -1)).has_value());
  // w(ρ) = (2, 1) + ρ·(0, −0.5) meets it at ρ = 2, at (2, 0): on the ray.
  const auto rho = ray_crossing(e, Vec2(2, 1), Vec2(0, -0.5));
  ASSERT_TRUE(rho.has_value());
  EXPECT_DOUBLE_EQ(*rho, 2.0);
  // Parallel to the ray: no crossing.
  EXPECT_FALSE(ray_crossing(e, Vec2(2, 1), Vec2(1, 0)).has_value());
}

TEST(InverseDepthRangePieces, CameraArcIsTheOpticalAxisAzimuthAndHalfTheFov) {
  const Mat3 R_pano_camj = Eigen::AngleAxisd(-2.0, Vec3::UnitY()).toRotationMatrix();
  const AzimuthArc arc = azimuth_arc_of_camera(R_pano_camj, 200.0 * kDeg);
  EXPECT_NEAR(arc.centre_rad, -2.0, 1e-15);  // a rotation about P's y-axis is a pure yaw
  EXPECT_DOUBLE_EQ(arc.half_width_rad, 100.0 * kDeg);
  const Mat3 backwards = Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();
  EXPECT_NEAR(std::abs(azimuth_arc_of_camera(backwards, 1.0).centre_rad), kPi, 1e-15);
  EXPECT_EQ(azimuth_arc_of_camera(Mat3::Identity(), 7.0).half_width_rad, kPi);  // capped
}

TEST(InverseDepthRangePieces, CameraArcRejectsVerticalAxisAndBadFov) {
  const Mat3 looking_down = Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();
  EXPECT_THROW(azimuth_arc_of_camera(looking_down, 1.0), std::invalid_argument);
  EXPECT_THROW(azimuth_arc_of_camera(Mat3::Identity(), 0.0), std::invalid_argument);
  EXPECT_THROW(azimuth_arc_of_camera(Mat3::Identity(), std::nan("")), std::invalid_argument);
}

TEST(InverseDepthRangePieces, BadInputIsRejected) {
  const Vec3 b(0, 0, 1), p(0, 0, 0), q(0.1, 0, 0);
  const AzimuthArc arc{0.0, 1.0};
  EXPECT_THROW(inverse_depth_ranges_in_arc(b, q, p, arc, -0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(inverse_depth_ranges_in_arc(b, q, p, arc, 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(inverse_depth_ranges_in_arc(b, q, p, arc, 0.0, INFINITY), std::invalid_argument);
  EXPECT_THROW(inverse_depth_ranges_in_arc(2.0 * b, q, p, arc, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(inverse_depth_ranges_in_arc(b, q, p, {0.0, -0.1}, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(inverse_depth_ranges_in_arc(b, q, p, {NAN, 1.0}, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace sb
