// Trajectories: exact derivatives, smoothness at the static → moving transition and at spline
// knots, the static segment, waypoint interpolation, heading and validation.
#include "spherebench/motion/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "spherebench/core/common/error.h"
#include "spherebench/motion/sim_random.h"

namespace sb::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr TimeNs kNsPerS = 1'000'000'000;

TrajectorySpec circle_spec() {
  TrajectorySpec s;
  s.kind = TrajectorySpec::Kind::kCircle;
  s.duration_s = 14.0;
  s.static_start_s = 1.0;
  s.amplitude_m = Vec3(2.0, 1.5, 0.2);
  s.frequency_hz = Vec3(0.1, 0.0, 0.2);
  s.phase_rad = Vec3(0.3, 0.0, 0.1);
  return s;  // default attitude wobble (0.1, 0.1, 0.2) rad at (0.3, 0.25, 0.2) Hz
}

TrajectorySpec figure8_spec() {
  TrajectorySpec s = circle_spec();
  s.kind = TrajectorySpec::Kind::kFigure8;
  s.amplitude_m = Vec3(2.5, 1.5, 0.3);
  s.frequency_hz = Vec3(0.08, 0.0, 0.15);
  return s;
}

TrajectorySpec lissajous_spec() {
  TrajectorySpec s = circle_spec();
  s.kind = TrajectorySpec::Kind::kLissajous;
  s.amplitude_m = Vec3(2.0, 1.5, 0.3);
  s.frequency_hz = Vec3(0.1, 0.15, 0.2);
  s.phase_rad = Vec3(0.0, 0.0, 0.0);  // min horizontal speed 0.55 m/s, peak yaw rate 2.7 rad/s
  return s;
}

TrajectorySpec waypoint_spec() {
  TrajectorySpec s;
  s.kind = TrajectorySpec::Kind::kWaypoints;
  s.duration_s = 12.0;
  s.static_start_s = 1.0;
  // Non-uniform times; yaw crosses ±π between waypoints 3 and 4 (a 0.38 rad turn, not 6 rad).
  s.waypoints = {
      {0.0, Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.0, 0.0)},
      {1.5, Vec3(1.0, 0.3, 1.1), Vec3(0.1, -0.05, 0.8)},
      {3.5, Vec3(2.0, 1.5, 1.3), Vec3(-0.1, 0.1, 2.0)},
      {5.0, Vec3(1.2, 2.5, 1.2), Vec3(0.05, 0.2, 3.0)},
      {7.5, Vec3(-0.5, 2.0, 0.9), Vec3(0.2, 0.0, -2.9)},
      {9.0, Vec3(-1.0, 0.8, 1.0), Vec3(0.0, -0.1, -2.0)},
      {12.0, Vec3(0.0, 0.0, 1.2), Vec3(-0.1, 0.05, -1.0)},
  };
  return s;
}

struct Case {
  std::string name;
  std::function<TrajectorySpec()> spec;
};

std::string case_name(const testing::TestParamInfo<Case>& info) { return info.param.name; }

const std::vector<Case>& all_kinds() {
  static const std::vector<Case> cases = {{"Circle", circle_spec},
                                          {"Figure8", figure8_spec},
                                          {"Lissajous", lissajous_spec},
                                          {"Waypoints", waypoint_spec}};
  return cases;
}
const std::vector<Case>& parametric_kinds() {
  static const std::vector<Case> cases = {
      {"Circle", circle_spec}, {"Figure8", figure8_spec}, {"Lissajous", lissajous_spec}};
  return cases;
}

Vec3 vee_of_skew(const Mat3& W) {
  const Mat3 S = 0.5 * (W - W.transpose());
  return Vec3(S(2, 1), S(0, 2), S(1, 0));
}

double angle_between(const Mat3& A, const Mat3& B) {
  return Eigen::AngleAxisd(Mat3(A.transpose() * B)).angle();
}

Mat3 rot(const MotionState& m) { return m.T_world_body.linear(); }
Vec3 pos(const MotionState& m) { return m.T_world_body.translation(); }

// Sample times for the derivative checks: a uniform grid over the whole trajectory plus a dense
// cluster straddling the static → moving transition and the end of the ramp.
std::vector<TimeNs> derivative_times(const Trajectory& tr, TimeNs h) {
  std::vector<TimeNs> t;
  const TimeNs T = tr.duration_ns();
  for (int i = 0; i <= 400; ++i) t.push_back(h + (T - 2 * h) * i / 400);
  const TimeNs t0 = tr.static_duration_ns();
  const TimeNs ramp_end = t0 + static_cast<TimeNs>(tr.ramp_s() * 1e9);
  for (int i = -20; i <= 40; ++i) {
    t.push_back(t0 + i * 7'000'000);
    t.push_back(ramp_end + i * 7'000'000);
  }
  t.erase(std::remove_if(t.begin(), t.end(), [&](TimeNs x) { return x - h < 0 || x + h > T; }),
          t.end());
  // The waypoint spline is only C² where it leaves the static pose (its jerk jumps there), so a
  // central difference straddling that instant has error O(h·Δjerk): keep 2h away from it.
  if (tr.spec().kind == TrajectorySpec::Kind::kWaypoints) {
    t.erase(std::remove_if(t.begin(), t.end(), [&](TimeNs x) { return std::abs(x - t0) < 2 * h; }),
            t.end());
  }
  return t;
}

// Checks |numeric − analytic| ≤ 1e-6·max(|analytic|, 1e-3·peak) at every sample and prints the
// worst ratio. The numeric derivative is a Richardson-extrapolated central difference,
// (4·D(h/2) − D(h))/3 with h = 1e-4 s (simulator.md §7.1): its truncation error O(h⁴·f⁽⁵⁾) stays
// relative even where a quantity grows from zero like a power of time (the start of the ramp,
// where a plain central difference has relative error h²/s²), and its rounding ~ε·|f|/h is
// ~1e-11 relative. The floor of 1e-3 of the peak covers quantities passing through zero.
void expect_derivative(const Trajectory& tr, const char* what,
                       const std::function<Vec3(const MotionState&)>& analytic,
                       const std::function<Vec3(const MotionState&, const MotionState&,
                                                const MotionState&, double)>& numeric) {
  const TimeNs h = 100'000;  // 1e-4 s
  const std::vector<TimeNs> times = derivative_times(tr, h);
  double peak = 0.0;
  for (TimeNs t : times) peak = std::max(peak, analytic(tr.at(t)).norm());
  ASSERT_GT(peak, 0.0) << what;
  double worst = 0.0;
  for (TimeNs t : times) {
    const MotionState m = tr.at(t);
    const Vec3 d_h = numeric(tr.at(t - h), m, tr.at(t + h), 1e-4);
    const Vec3 d_h2 = numeric(tr.at(t - h / 2), m, tr.at(t + h / 2), 0.5e-4);
    const Vec3 a = analytic(m), n = (4.0 * d_h2 - d_h) / 3.0;
    const double ratio = (n - a).norm() / std::max(a.norm(), 1e-3 * peak);
    worst = std::max(worst, ratio);
    EXPECT_LT(ratio, 1e-6) << what << " at t = " << t << " ns: analytic " << a.transpose()
                           << ", numeric " << n.transpose();
  }
  std::printf("  %-8s worst relative error %.2e over %zu samples (peak %.3g)\n", what, worst,
              times.size(), peak);
}

class TrajectoryKinds : public testing::TestWithParam<Case> {};

TEST_P(TrajectoryKinds, VelocityIsTheDerivativeOfPosition) {
  const Trajectory tr(GetParam().spec());
  EXPECT_NO_FATAL_FAILURE(expect_derivative(
      tr, "v", [](const MotionState& m) { return m.v_world; },
      [](const MotionState& mm, const MotionState&, const MotionState& mp, double h) {
        return Vec3((pos(mp) - pos(mm)) / (2 * h));
      }));
}

TEST_P(TrajectoryKinds, AccelerationIsTheDerivativeOfVelocity) {
  const Trajectory tr(GetParam().spec());
  EXPECT_NO_FATAL_FAILURE(expect_derivative(
      tr, "a", [](const MotionState& m) { return m.a_world; },
      [](const MotionState& mm, const MotionState&, const MotionState& mp, double h) {
        return Vec3((mp.v_world - mm.v_world) / (2 * h));
      }));
}

TEST_P(TrajectoryKinds, BodyRateIsVeeOfRTransposeRDot) {
  const Trajectory tr(GetParam().spec());
  EXPECT_NO_FATAL_FAILURE(expect_derivative(
      tr, "omega", [](const MotionState& m) { return m.omega_body; },
      [](const MotionState& mm, const MotionState& m, const MotionState& mp, double h) {
        const Mat3 R_dot = (rot(mp) - rot(mm)) / (2 * h);
        return vee_of_skew(rot(m).transpose() * R_dot);
      }));
}

TEST_P(TrajectoryKinds, AngularAccelerationIsTheDerivativeOfBodyRate) {
  const Trajectory tr(GetParam().spec());
  EXPECT_NO_FATAL_FAILURE(expect_derivative(
      tr, "alpha", [](const MotionState& m) { return m.alpha_body; },
      [](const MotionState& mm, const MotionState&, const MotionState& mp, double h) {
        return Vec3((mp.omega_body - mm.omega_body) / (2 * h));
      }));
}

TEST_P(TrajectoryKinds, StaticSegmentHoldsTheStartPoseExactlyAtRest) {
  const Trajectory tr(GetParam().spec());
  const TimeNs t0 = tr.static_duration_ns();
  ASSERT_EQ(t0, kNsPerS);
  const MotionState start = tr.at(t0);  // first instant of the moving part
  // Exact: τ̇ = τ̈ = 0 at the ramp start and the spline's end derivatives are 0, with no rounding.
  EXPECT_EQ(start.v_world, Vec3::Zero());
  EXPECT_EQ(start.a_world, Vec3::Zero());
  EXPECT_EQ(start.omega_body, Vec3::Zero());
  EXPECT_EQ(start.alpha_body, Vec3::Zero());
  for (TimeNs t = 0; t < t0; t += 50'000'000) {
    const MotionState m = tr.at(t);
    EXPECT_EQ(m.t_ns, t);
    EXPECT_TRUE(m.T_world_body.matrix() == start.T_world_body.matrix()) << t;  // bit-identical
    EXPECT_EQ(m.v_world, Vec3::Zero());
    EXPECT_EQ(m.a_world, Vec3::Zero());
    EXPECT_EQ(m.omega_body, Vec3::Zero());
    EXPECT_EQ(m.alpha_body, Vec3::Zero());
  }
}

TEST_P(TrajectoryKinds, PoseIsARigidTransform) {
  const Trajectory tr(GetParam().spec());
  double worst = 0.0;
  for (TimeNs t = 0; t <= tr.duration_ns(); t += 10'000'000) {
    const Mat3 R = rot(tr.at(t));
    worst = std::max(worst, (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff());
    EXPECT_GT(R.determinant(), 0.0);
  }
  // Products of up to n exact rotations: ~n·ε drift; 1e-13 leaves two orders of margin.
  EXPECT_LT(worst, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, TrajectoryKinds, testing::ValuesIn(all_kinds()), case_name);

// Values and first two derivatives agree from both sides of t: every quantity q ∈ {p, R, v, a, ω,
// α} jumps across [t − δ, t + δ] by at most 2δ·(its one-sided slope near t) — a discontinuity would
// show as a jump independent of δ. Slopes are one-sided 1 ms differences, taken with a factor 3
// for the variation of the slope within the window, plus 1e-12 for rounding.
void expect_c2_at(const Trajectory& tr, TimeNs t, const std::string& where) {
  const TimeNs d = 1'000, w = 1'000'000;  // δ = 1 µs, slope window 1 ms
  const MotionState l = tr.at(t - d), r = tr.at(t + d);
  const MotionState ll = tr.at(t - d - w), rr = tr.at(t + d + w);
  using Get = std::function<Vec3(const MotionState&, const MotionState&)>;  // q(x) − q(y)
  const std::vector<std::pair<const char*, Get>> quantities = {
      {"p", [](const MotionState& x, const MotionState& y) { return Vec3(pos(x) - pos(y)); }},
      {"R",
       [](const MotionState& x, const MotionState& y) {
         const Eigen::AngleAxisd aa(Mat3(rot(y).transpose() * rot(x)));
         return Vec3(aa.angle() * aa.axis());
       }},
      {"v", [](const MotionState& x, const MotionState& y) { return Vec3(x.v_world - y.v_world); }},
      {"a", [](const MotionState& x, const MotionState& y) { return Vec3(x.a_world - y.a_world); }},
      {"omega", [](const MotionState& x,
                   const MotionState& y) { return Vec3(x.omega_body - y.omega_body); }},
      {"alpha", [](const MotionState& x,
                   const MotionState& y) { return Vec3(x.alpha_body - y.alpha_body); }},
  };
  for (const auto& [name, diff] : quantities) {
    const double jump = diff(r, l).norm();
    const double slope =
        std::max(diff(l, ll).norm(), diff(rr, r).norm()) / (static_cast<double>(w) * 1e-9);
    const double bound = 3.0 * 2.0 * static_cast<double>(d) * 1e-9 * slope + 1e-12;
    EXPECT_LE(jump, bound) << name << " at " << where << " (t = " << t << " ns)";
  }
}

class ParametricKinds : public testing::TestWithParam<Case> {};

TEST_P(ParametricKinds, MotionIsC2AcrossTheStaticToMovingTransitionAndTheRampEnd) {
  const Trajectory tr(GetParam().spec());
  ASSERT_GT(tr.ramp_s(), 0.0);
  expect_c2_at(tr, tr.static_duration_ns(), "static -> moving");
  expect_c2_at(tr, tr.static_duration_ns() + static_cast<TimeNs>(tr.ramp_s() * 1e9), "ramp end");
}

TEST_P(ParametricKinds, BodyFacesItsHorizontalVelocityAndStaysUprightWithoutWobble) {
  TrajectorySpec spec = GetParam().spec();
  spec.attitude_amplitude_rad.setZero();
  const Trajectory tr(spec);
  ASSERT_TRUE(tr.heading_follows_velocity());
  // From the first instant of motion (τ̇ > 0), through the ramp, to the end.
  for (TimeNs t = tr.static_duration_ns() + 1'000'000; t <= tr.duration_ns(); t += 49'000'000) {
    const MotionState m = tr.at(t);
    const Vec3 x_body = rot(m).col(0), z_body = rot(m).col(2);
    const Vec3 v_h(m.v_world.x(), m.v_world.y(), 0.0);
    ASSERT_GT(v_h.norm(), 0.0) << t;
    // Rounding only (the heading is atan2 of the velocity itself): measured ≤ 4.6e-16 and 0 (the
    // body z is exactly vertical); 4e-14 is ~90x, 1e-14 ~45 ulps of a unit vector.
    EXPECT_LT((x_body - v_h.normalized()).norm(), 4e-14) << t;
    EXPECT_LT((z_body - Vec3::UnitZ()).norm(), 1e-14) << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Parametric, ParametricKinds, testing::ValuesIn(parametric_kinds()),
                         case_name);

TEST(CircleTrajectory, HasTheSpecifiedRadiusSpeedAndTurnRate) {
  TrajectorySpec spec = circle_spec();
  spec.static_start_s = 0.0;  // no ramp: full speed from t = 0
  spec.amplitude_m = Vec3(1.5, 1.5, 0.0);
  spec.attitude_amplitude_rad.setZero();
  const Trajectory tr(spec);
  EXPECT_EQ(tr.ramp_s(), 0.0);
  const double w = 2 * kPi * spec.frequency_hz.x();
  EXPECT_NEAR(tr.peak_heading_rate_radps(), w, 4e-14);  // a circle turns at its revolution rate
  for (TimeNs t = 0; t <= tr.duration_ns(); t += 250'000'000) {
    const MotionState m = tr.at(t);
    // Closed forms evaluated in double: the rounding of sin/cos and products (measured ≤ 6.7e-16
    // for every quantity, the heading rate 4.4e-16); the bounds leave ~70–90x.
    EXPECT_NEAR((pos(m) - spec.centre_m).norm(), 1.5, 5e-14);
    EXPECT_NEAR(m.v_world.norm(), 1.5 * w, 4e-14);
    EXPECT_NEAR(m.a_world.norm(), 1.5 * w * w, 2e-14);  // centripetal
    EXPECT_LT((m.omega_body - Vec3(0, 0, w)).norm(), 5e-14);
    EXPECT_LT(m.alpha_body.norm(), 5e-14);
  }
}

TEST(ParametricHeading, IsHeldConstantWhenTheHorizontalSpeedVanishes) {
  TrajectorySpec spec = lissajous_spec();  // x and y in phase: a straight back-and-forth line
  spec.frequency_hz = Vec3(0.1, 0.1, 0.2);
  spec.phase_rad = Vec3(0.0, 0.0, 0.0);
  spec.attitude_amplitude_rad.setZero();
  const Trajectory tr(spec);
  EXPECT_FALSE(tr.heading_follows_velocity());
  EXPECT_EQ(tr.peak_heading_rate_radps(), 0.0);
  const Mat3 R0 = rot(tr.at(0));
  for (TimeNs t = 0; t <= tr.duration_ns(); t += 100'000'000) {
    const MotionState m = tr.at(t);
    EXPECT_TRUE(m.omega_body.allFinite());
    // No wobble, fixed heading: constant (measured 0; 1e-14 rad is a few tens of ulps).
    EXPECT_LT(angle_between(R0, rot(m)), 1e-14) << t;
  }
}

TEST(WaypointSpline, PassesThroughEveryWaypoint) {
  const TrajectorySpec spec = waypoint_spec();
  const Trajectory tr(spec);
  double worst_p = 0.0, worst_r = 0.0;
  for (const TrajectorySpec::Waypoint& w : spec.waypoints) {
    // t_s are whole ns here, so at() evaluates the spline exactly at the knot.
    const TimeNs t = tr.static_duration_ns() + std::llround(w.t_s * 1e9);
    const MotionState m = tr.at(t);
    const Mat3 R = (Eigen::AngleAxisd(w.rpy_rad.z(), Vec3::UnitZ()) *
                    Eigen::AngleAxisd(w.rpy_rad.y(), Vec3::UnitY()) *
                    Eigen::AngleAxisd(w.rpy_rad.x(), Vec3::UnitX()))
                       .toRotationMatrix();
    worst_p = std::max(worst_p, (pos(m) - w.p_world_m).norm());
    worst_r = std::max(worst_r, angle_between(R, rot(m)));
  }
  std::printf("  waypoint error: %.2e m, %.2e rad\n", worst_p, worst_r);
  // Interpolating: at a knot β_j is exactly 0 or 1; what remains is the rounding of n sums and
  // n rotation products (n = 7): measured 1.4e-15 m and 2.7e-15 rad; 1e-13 leaves ~70x and ~40x.
  EXPECT_LT(worst_p, 1e-13);
  EXPECT_LT(worst_r, 1e-13);
}

TEST(WaypointSpline, PassesThroughManyIrregularlySpacedWaypointsAndStaysC2) {
  // 80 waypoints, spacing 0.1 s … 3 s (a 30:1 ratio), yaw wrapping many times; times are whole ns.
  TrajectorySpec spec;
  spec.kind = TrajectorySpec::Kind::kWaypoints;
  spec.static_start_s = 0.5;
  auto u = [](std::uint64_t i, std::uint64_t lane) {
    return uniform_open01(counter_hash(1, 99, i, lane));
  };
  double t = 0.0;
  for (std::uint64_t i = 0; i < 80; ++i) {
    spec.waypoints.push_back(
        {t, Vec3(4 * u(i, 0), 4 * u(i, 1), 1 + u(i, 2)),
         Vec3(0.3 * (u(i, 3) - 0.5), 0.3 * (u(i, 4) - 0.5),
              std::remainder(1.5 * static_cast<double>(i) + 2 * u(i, 5), 2 * kPi))});
    t += i % 7 == 0 ? 0.1 : 0.5 + 2.5 * u(i, 6);
    t = std::round(t * 1e9) / 1e9;
  }
  spec.duration_s = spec.waypoints.back().t_s;
  const Trajectory tr(spec);
  double worst_p = 0.0, worst_r = 0.0;
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
    const TrajectorySpec::Waypoint& w = spec.waypoints[i];
    const TimeNs tk = tr.static_duration_ns() + std::llround(w.t_s * 1e9);
    const MotionState m = tr.at(tk);
    const Mat3 R = (Eigen::AngleAxisd(w.rpy_rad.z(), Vec3::UnitZ()) *
                    Eigen::AngleAxisd(w.rpy_rad.y(), Vec3::UnitY()) *
                    Eigen::AngleAxisd(w.rpy_rad.x(), Vec3::UnitX()))
                       .toRotationMatrix();
    worst_p = std::max(worst_p, (pos(m) - w.p_world_m).norm());
    worst_r = std::max(worst_r, angle_between(R, rot(m)));
    if (i + 1 < spec.waypoints.size()) expect_c2_at(tr, tk, "waypoint " + std::to_string(i));
  }
  std::printf("  80 waypoints: error %.2e m, %.2e rad\n", worst_p, worst_r);
  // Rounding of 80-term sums and products: measured 5.4e-15 m and 4.1e-15 rad; 4e-13 leaves
  // ~75x and ~100x.
  EXPECT_LT(worst_p, 4e-13);
  EXPECT_LT(worst_r, 4e-13);
}

TEST(WaypointSpline, IsC2AtEveryKnotAndWhereItLeavesTheStaticPose) {
  const TrajectorySpec spec = waypoint_spec();
  const Trajectory tr(spec);
  for (std::size_t i = 0; i + 1 < spec.waypoints.size(); ++i) {
    EXPECT_NO_FATAL_FAILURE(expect_c2_at(tr, tr.static_duration_ns() + std::llround(spec.waypoints[i].t_s * 1e9),
                 "waypoint " + std::to_string(i)));
  }
}

TEST(WaypointSpline, JerkIsContinuousAtInteriorKnotsButJumpsWhereItLeavesRest) {
  // C⁴ at interior knots (the quintic spline's jerk and snap are continuous); only C² at the start.
  const TrajectorySpec spec = waypoint_spec();
  const Trajectory tr(spec);
  const TimeNs H = 100'000;  // 1e-4 s one-sided differences of a
  auto jerk_jump = [&](TimeNs t) {
    const Vec3 a = tr.at(t).a_world;
    const Vec3 jl = (a - tr.at(t - H).a_world) / 1e-4, jr = (tr.at(t + H).a_world - a) / 1e-4;
    return std::pair((jr - jl).norm(), std::max(jl.norm(), jr.norm()));
  };
  for (std::size_t i = 1; i + 1 < spec.waypoints.size(); ++i) {
    const auto [jump, jerk] =
        jerk_jump(tr.static_duration_ns() + std::llround(spec.waypoints[i].t_s * 1e9));
    // Continuous jerk: one-sided differences differ by ~H·|snap| ≈ 1e-4 of the jerk; 1e-2 of
    // the jerk is the bound (a jerk jump would be of order the jerk itself).
    EXPECT_LT(jump, 1e-2 * jerk + 1e-9) << "waypoint " << i;
  }
  const auto [jump0, jerk0] = jerk_jump(tr.static_duration_ns());
  EXPECT_GT(jump0, 0.5 * jerk0);  // static side has zero jerk, moving side does not
}

TEST(WaypointSpline, EndsAtRestOnItsLastWaypoint) {
  const Trajectory tr(waypoint_spec());  // last waypoint at t_s = duration_s
  const MotionState m = tr.at(tr.duration_ns());
  // Complete spline: end derivatives are 0 up to the rounding of the quintic at u = 1 (~1e-15
  // per basis function times the increments): measured ≤ 1.5e-15; 1e-13 leaves ~65–130x.
  EXPECT_LT(m.v_world.norm(), 1e-13);
  EXPECT_LT(m.a_world.norm(), 1e-13);
  EXPECT_LT(m.omega_body.norm(), 1e-13);
  EXPECT_LT(m.alpha_body.norm(), 1e-13);
}

TEST(Trajectory, DurationIsStaticPlusMovingAndOutsideIsRejected) {
  const Trajectory tr(circle_spec());
  EXPECT_EQ(tr.static_duration_ns(), kNsPerS);
  EXPECT_EQ(tr.duration_ns(), 15 * kNsPerS);
  EXPECT_THROW(tr.at(-1), std::out_of_range);
  EXPECT_THROW(tr.at(tr.duration_ns() + 1), std::out_of_range);
  EXPECT_NO_THROW(tr.at(tr.duration_ns()));
}

void expect_input_error(const TrajectorySpec& spec, const std::string& field) {
  try {
    const Trajectory tr(spec);
    ADD_FAILURE() << "expected InputError naming " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(TrajectoryValidation, RejectsANonPositiveDurationNamingTheField) {
  TrajectorySpec spec = circle_spec();
  spec.duration_s = 0.0;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.duration_s must be > 0"));
  spec.duration_s = std::nan("");
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.duration_s"));
}

TEST(TrajectoryValidation, RejectsANegativeStaticSegmentNamingTheField) {
  TrajectorySpec spec = circle_spec();
  spec.static_start_s = -1.0;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.static_start_s"));
}

TEST(TrajectoryValidation, RejectsBadParametricFieldsNamingThem) {
  TrajectorySpec spec = figure8_spec();
  spec.frequency_hz.x() = -0.1;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.frequency_hz"));
  spec = figure8_spec();
  spec.attitude_amplitude_rad.y() = 2.0;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.attitude_amplitude_rad.y"));
}

TEST(TrajectoryValidation, RejectsBadWaypointsNamingTheField) {
  TrajectorySpec spec = waypoint_spec();
  spec.waypoints.resize(1);
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.waypoints must have at least 2"));
  spec = waypoint_spec();
  spec.waypoints[3].t_s = spec.waypoints[2].t_s;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.waypoints[3].t_s"));
  spec = waypoint_spec();
  spec.waypoints[0].t_s = 0.5;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.waypoints[0].t_s must be 0"));
  spec = waypoint_spec();
  spec.duration_s = 13.0;
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.waypoints[6].t_s must be >= trajectory.duration_s"));
  spec = waypoint_spec();
  spec.waypoints[2].rpy_rad = spec.waypoints[1].rpy_rad + Vec3(0.0, 0.0, kPi);
  EXPECT_NO_FATAL_FAILURE(expect_input_error(spec, "trajectory.waypoints[2].rpy_rad"));
}

}  // namespace
}  // namespace sb::sim
