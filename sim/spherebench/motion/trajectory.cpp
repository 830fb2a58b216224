// Exact trajectories: parametric paths with a smooth time warp, and the waypoint spline. The
// formulas are in trajectory.h.
#include "spherebench/motion/trajectory.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "spherebench/core/common/error.h"

namespace sb::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Consecutive waypoint attitudes must differ by less than this, so that Log is unambiguous.
constexpr double kMaxWaypointTurnRad = 179.0 * kPi / 180.0;

std::string num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

void require_finite(const Vec3& v, const std::string& field) {
  require(v.allFinite(), "trajectory." + field + " must be finite");
}

// A value with its first two time derivatives.
struct Jet {
  double v = 0.0, d = 0.0, dd = 0.0;
};

// c + A sin(w τ + φ) and its first three τ-derivatives.
struct Wave {
  double c = 0.0, A = 0.0, w = 0.0, phi = 0.0;
  std::array<double, 4> eval(double tau) const {
    const double x = w * tau + phi, s = std::sin(x), co = std::cos(x);
    return {c + A * s, A * w * co, -A * w * w * s, -A * w * w * w * co};
  }
};

std::array<Wave, 3> path_waves(const TrajectorySpec& sp) {
  const Vec3& c = sp.centre_m;
  const Vec3& A = sp.amplitude_m;
  const Vec3 w = kTwoPi * sp.frequency_hz;
  const Vec3& ph = sp.phase_rad;
  const Wave z{c.z(), A.z(), w.z(), ph.z()};
  switch (sp.kind) {
    case TrajectorySpec::Kind::kCircle:
      return {Wave{c.x(), A.x(), w.x(), ph.x() + 0.5 * kPi}, Wave{c.y(), A.y(), w.x(), ph.x()}, z};
    case TrajectorySpec::Kind::kFigure8:
      return {Wave{c.x(), A.x(), w.x(), ph.x()}, Wave{c.y(), A.y(), 2.0 * w.x(), 2.0 * ph.x()}, z};
    default:  // Lissajous
      return {Wave{c.x(), A.x(), w.x(), ph.x()}, Wave{c.y(), A.y(), w.y(), ph.y()}, z};
  }
}

// Path position and its first three τ-derivatives.
std::array<Vec3, 4> path_at(const std::array<Wave, 3>& waves, double tau) {
  std::array<Vec3, 4> d;
  for (int axis = 0; axis < 3; ++axis) {
    const std::array<double, 4> e = waves[axis].eval(tau);
    for (int k = 0; k < 4; ++k) d[k][axis] = e[k];
  }
  return d;
}

// The static → moving time warp τ(s) with τ̇ and τ̈ (trajectory.h).
Jet time_warp(double s, double ramp_s) {
  if (ramp_s <= 0.0) return {s, 1.0, 0.0};
  if (s >= ramp_s) return {s - 0.5 * ramp_s, 1.0, 0.0};
  const double u = s / ramp_s, u2 = u * u, u3 = u2 * u, u4 = u2 * u2;
  const double tau = ramp_s * u4 * u * (7.0 + u * (-14.0 + u * (10.0 - 2.5 * u)));
  const double tau_d = u4 * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u)));
  const double one_minus = 1.0 - u;
  const double tau_dd = 140.0 * u3 * one_minus * one_minus * one_minus / ramp_s;
  return {tau, tau_d, tau_dd};
}

// g(τ(s)) from g, g', g'' and the warp.
Jet chain(double g, double g1, double g2, const Jet& tau) {
  return {g, g1 * tau.d, g2 * tau.d * tau.d + g1 * tau.dd};
}

Mat3 rot_zyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

// R = Rz(ψ)Ry(θ)Rx(φ) with its body rate ω = vee(RᵀṘ) and α = ω̇ from the Euler angle jets.
void zyx_motion(const Jet& r, const Jet& p, const Jet& y, Mat3* R, Vec3* omega, Vec3* alpha) {
  *R = rot_zyx(r.v, p.v, y.v);
  const double sr = std::sin(r.v), cr = std::cos(r.v), sp = std::sin(p.v), cp = std::cos(p.v);
  *omega = Vec3(r.d - y.d * sp, p.d * cr + y.d * cp * sr, -p.d * sr + y.d * cp * cr);
  *alpha = Vec3(
      r.dd - y.dd * sp - y.d * cp * p.d,
      p.dd * cr - p.d * sr * r.d + y.dd * cp * sr - y.d * sp * p.d * sr + y.d * cp * cr * r.d,
      -p.dd * sr - p.d * cr * r.d + y.dd * cp * cr - y.d * sp * p.d * cr - y.d * cp * sr * r.d);
}

// Quintic Hermite on u ∈ [0, 1] with end values, scaled first (V = h·v) and second (A = h²·a)
// derivatives; returns q, dq/du, d²q/du².
std::array<double, 3> quintic_hermite(double p0, double V0, double A0, double p1, double V1,
                                      double A1, double u) {
  const double d = p1 - p0;
  const double c0 = p0, c1 = V0, c2 = 0.5 * A0;
  const double c3 = 10.0 * d - 6.0 * V0 - 4.0 * V1 - 0.5 * (3.0 * A0 - A1);
  const double c4 = -15.0 * d + 8.0 * V0 + 7.0 * V1 + 0.5 * (3.0 * A0 - 2.0 * A1);
  const double c5 = 6.0 * d - 3.0 * V0 - 3.0 * V1 - 0.5 * (A0 - A1);
  const double q = c0 + u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * c5))));
  const double dq = c1 + u * (2.0 * c2 + u * (3.0 * c3 + u * (4.0 * c4 + u * 5.0 * c5)));
  const double ddq = 2.0 * c2 + u * (6.0 * c3 + u * (12.0 * c4 + u * 20.0 * c5));
  return {q, dq, ddq};
}

TimeNs seconds_to_ns(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

}  // namespace

Trajectory::Trajectory(const TrajectorySpec& spec) : spec_(spec) {
  require(std::isfinite(spec.duration_s) && spec.duration_s > 0.0,
          "trajectory.duration_s must be > 0 (got " + num(spec.duration_s) + ")");
  require(std::isfinite(spec.static_start_s) && spec.static_start_s >= 0.0,
          "trajectory.static_start_s must be >= 0 (got " + num(spec.static_start_s) + ")");
  require(spec.duration_s + spec.static_start_s < 9.0e9,
          "trajectory.duration_s + static_start_s must fit int64 nanoseconds");
  static_ns_ = seconds_to_ns(spec.static_start_s);
  moving_ns_ = seconds_to_ns(spec.duration_s);
  require(moving_ns_ > 0, "trajectory.duration_s must be at least 1 ns");
  if (spec.kind == TrajectorySpec::Kind::kWaypoints) {
    init_waypoints();
  } else {
    init_parametric();
  }
  start_ = moving_at(0.0);
  start_.v_world.setZero();
  start_.a_world.setZero();
  start_.omega_body.setZero();
  start_.alpha_body.setZero();
}

void Trajectory::init_parametric() {
  const TrajectorySpec& sp = spec_;
  require_finite(sp.centre_m, "centre_m");
  require_finite(sp.amplitude_m, "amplitude_m");
  require_finite(sp.phase_rad, "phase_rad");
  require_finite(sp.attitude_amplitude_rad, "attitude_amplitude_rad");
  require(sp.frequency_hz.allFinite() && (sp.frequency_hz.array() >= 0.0).all(),
          "trajectory.frequency_hz must be finite and >= 0");
  require(sp.attitude_frequency_hz.allFinite() && (sp.attitude_frequency_hz.array() >= 0.0).all(),
          "trajectory.attitude_frequency_hz must be finite and >= 0");
  require(std::abs(sp.attitude_amplitude_rad.y()) < 0.5 * kPi,
          "trajectory.attitude_amplitude_rad.y (pitch) must be < pi/2 in magnitude (got " +
              num(sp.attitude_amplitude_rad.y()) + ")");
  ramp_s_ = static_ns_ > 0 ? std::min(kMaxRampS, 0.5 * sp.duration_s) : 0.0;

  // Heading guard: the minimum horizontal path speed over the moving part.
  const std::array<Wave, 3> waves = path_waves(sp);
  const double tau_end = time_warp(sp.duration_s, ramp_s_).v;
  const double f_max = std::max(std::abs(waves[0].w), std::abs(waves[1].w)) / kTwoPi;
  const double n_real = std::clamp(std::ceil(tau_end * f_max * 256.0) + 1.0, 257.0, 4.0e6);
  const int n = static_cast<int>(n_real);
  double min_speed = 1e300, peak_rate = 0.0;
  for (int i = 0; i < n; ++i) {
    const double tau = tau_end * static_cast<double>(i) / static_cast<double>(n - 1);
    const std::array<Vec3, 4> d = path_at(waves, tau);
    const double speed = std::hypot(d[1].x(), d[1].y());
    min_speed = std::min(min_speed, speed);
    if (speed > 0.0) {
      peak_rate = std::max(peak_rate,
                           std::abs(d[1].x() * d[2].y() - d[1].y() * d[2].x()) / (speed * speed));
    }
  }
  heading_from_velocity_ = min_speed >= kMinHeadingSpeedMps;
  peak_heading_rate_radps_ = heading_from_velocity_ ? peak_rate : 0.0;
  const Vec3 d1_start = path_at(waves, 0.0)[1];
  fixed_heading_rad_ = std::hypot(d1_start.x(), d1_start.y()) >= kMinHeadingSpeedMps
                           ? std::atan2(d1_start.y(), d1_start.x())
                           : 0.0;
}

void Trajectory::init_waypoints() {
  const std::vector<TrajectorySpec::Waypoint>& wp = spec_.waypoints;
  const std::size_t n = wp.size();
  require(n >= 2,
          "trajectory.waypoints must have at least 2 entries (got " + std::to_string(n) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string field = "trajectory.waypoints[" + std::to_string(i) + "]";
    require(std::isfinite(wp[i].t_s), field + ".t_s must be finite");
    require(wp[i].p_world_m.allFinite(), field + ".p_world_m must be finite");
    require(wp[i].rpy_rad.allFinite(), field + ".rpy_rad must be finite");
    if (i > 0) {
      require(wp[i].t_s > wp[i - 1].t_s, field + ".t_s must be greater than the previous (" +
                                             num(wp[i].t_s) + " <= " + num(wp[i - 1].t_s) + ")");
    }
  }
  require(wp[0].t_s == 0.0,
          "trajectory.waypoints[0].t_s must be 0 (waypoint times are measured "
          "from the start of the moving part; got " +
              num(wp[0].t_s) + ")");
  require(wp.back().t_s >= spec_.duration_s, "trajectory.waypoints[" + std::to_string(n - 1) +
                                                 "].t_s must be >= trajectory.duration_s (" +
                                                 num(wp.back().t_s) + " < " +
                                                 num(spec_.duration_s) + ")");

  knot_s_.resize(n);
  std::vector<Mat3> R(n);
  for (std::size_t i = 0; i < n; ++i) {
    knot_s_[i] = wp[i].t_s;
    R[i] = rot_zyx(wp[i].rpy_rad.x(), wp[i].rpy_rad.y(), wp[i].rpy_rad.z());
  }
  p0_ = wp[0].p_world_m;
  R0_ = R[0];
  dp_.resize(n - 1);
  phi_axis_.resize(n - 1);
  phi_angle_.resize(n - 1);
  for (std::size_t j = 1; j < n; ++j) {
    dp_[j - 1] = wp[j].p_world_m - wp[j - 1].p_world_m;
    const Eigen::AngleAxisd aa(Mat3(R[j - 1].transpose() * R[j]));
    require(aa.angle() < kMaxWaypointTurnRad, "trajectory.waypoints[" + std::to_string(j) +
                                                  "].rpy_rad must turn less than 179 deg from "
                                                  "the previous waypoint (got " +
                                                  num(aa.angle() * 180.0 / kPi) +
                                                  " deg); insert a waypoint");
    phi_angle_[j - 1] = aa.angle();
    phi_axis_[j - 1] = aa.angle() > 0.0 ? Vec3(aa.axis()) : Vec3::Zero();
  }

  // β_j: complete quintic splines through [i ≥ j]. Unknowns: v_i, a_i at interior knots
  // (columns 2(i−1), 2(i−1)+1); equations: jerk and snap continuous at each interior knot.
  const int nk = static_cast<int>(n), m = nk - 2, nb = nk - 1;
  beta_v_ = Eigen::MatrixXd::Zero(nb, nk);
  beta_a_ = Eigen::MatrixXd::Zero(nb, nk);
  if (m == 0) return;
  // Jerk and snap at the end (u = 1) and start (u = 0) of a segment of length h, as linear forms in
  // (p0, v0, a0, p1, v1, a1); from the quintic Hermite coefficients c3, c4, c5.
  auto jerk_end = [](double h) {
    return std::array<double, 6>{-60 / (h * h * h), -24 / (h * h), -3 / h,
                                 60 / (h * h * h),  -36 / (h * h), 9 / h};
  };
  auto jerk_start = [](double h) {
    return std::array<double, 6>{-60 / (h * h * h), -36 / (h * h), -9 / h,
                                 60 / (h * h * h),  -24 / (h * h), 3 / h};
  };
  auto snap_end = [](double h) {
    const double h2 = h * h, h3 = h2 * h, h4 = h2 * h2;
    return std::array<double, 6>{-360 / h4, -168 / h3, -24 / h2, 360 / h4, -192 / h3, 36 / h2};
  };
  auto snap_start = [](double h) {
    const double h2 = h * h, h3 = h2 * h, h4 = h2 * h2;
    return std::array<double, 6>{360 / h4, 192 / h3, 36 / h2, -360 / h4, 168 / h3, -24 / h2};
  };
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd value_coef = Eigen::MatrixXd::Zero(2 * m, nk);  // coefficients of the data y_i
  auto add = [&](int row, int knot, int which, double coef) {
    if (which == 0) {
      value_coef(row, knot) += coef;
    } else if (knot > 0 && knot < nk - 1) {  // the end knots have v = a = 0
      triplets.emplace_back(row, 2 * (knot - 1) + (which - 1), coef);
    }
  };
  for (int i = 1; i <= m; ++i) {
    const double hl = knot_s_[i] - knot_s_[i - 1], hr = knot_s_[i + 1] - knot_s_[i];
    const double hb = std::min(hl, hr);
    const double sj = hb * hb * hb, ss = sj * hb;  // row scaling to O(1)
    const std::array<double, 6> je = jerk_end(hl), js = jerk_start(hr);
    const std::array<double, 6> se = snap_end(hl), ssn = snap_start(hr);
    const int rj = 2 * (i - 1), rs = rj + 1;
    for (int k = 0; k < 6; ++k) {
      const int which = k % 3;
      const int left_knot = k < 3 ? i - 1 : i, right_knot = k < 3 ? i : i + 1;
      add(rj, left_knot, which, sj * je[k]);
      add(rj, right_knot, which, -sj * js[k]);
      add(rs, left_knot, which, ss * se[k]);
      add(rs, right_knot, which, -ss * ssn[k]);
    }
  }
  Eigen::SparseMatrix<double> M(2 * m, 2 * m);
  M.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(nk, nb);  // Y(i, j−1) = [i ≥ j]
  for (int j = 1; j <= nb; ++j) Y.col(j - 1).tail(nk - j).setOnes();
  const Eigen::MatrixXd B = -value_coef * Y;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(M);
  if (lu.info() != Eigen::Success) throw std::runtime_error("waypoint spline: singular system");
  const Eigen::MatrixXd X = lu.solve(B);
  for (int j = 0; j < nb; ++j) {
    for (int i = 1; i <= m; ++i) {
      beta_v_(j, i) = X(2 * (i - 1), j);
      beta_a_(j, i) = X(2 * (i - 1) + 1, j);
    }
  }
}

MotionState Trajectory::at(TimeNs t_ns) const {
  if (t_ns < 0 || t_ns > duration_ns()) {
    throw std::out_of_range("Trajectory::at: t_ns = " + std::to_string(t_ns) + " outside [0, " +
                            std::to_string(duration_ns()) + "]");
  }
  MotionState m =
      t_ns < static_ns_ ? start_ : moving_at(static_cast<double>(t_ns - static_ns_) / 1e9);
  m.t_ns = t_ns;
  return m;
}

MotionState Trajectory::moving_at(double s) const {
  return spec_.kind == TrajectorySpec::Kind::kWaypoints ? waypoints_at(s) : parametric_at(s);
}

MotionState Trajectory::parametric_at(double s) const {
  const TrajectorySpec& sp = spec_;
  const Jet tau = time_warp(s, ramp_s_);
  const std::array<Vec3, 4> d = path_at(path_waves(sp), tau.v);
  MotionState m;
  m.v_world = d[1] * tau.d;
  m.a_world = d[2] * tau.d * tau.d + d[1] * tau.dd;

  // Heading ψ_v = atan2(y', x') and its τ-derivatives.
  double psi = fixed_heading_rad_, psi1 = 0.0, psi2 = 0.0;
  if (heading_from_velocity_) {
    const double x1 = d[1].x(), y1 = d[1].y(), x2 = d[2].x(), y2 = d[2].y();
    const double x3 = d[3].x(), y3 = d[3].y();
    const double q = x1 * x1 + y1 * y1, cross = x1 * y2 - y1 * x2;
    psi = std::atan2(y1, x1);
    psi1 = cross / q;
    psi2 = ((x1 * y3 - y1 * x3) * q - cross * 2.0 * (x1 * x2 + y1 * y2)) / (q * q);
  }
  const Vec3& a = sp.attitude_amplitude_rad;
  const Vec3 w = kTwoPi * sp.attitude_frequency_hz;
  auto wobble = [&](int axis) {
    const double x = w[axis] * tau.v;
    return std::array<double, 3>{a[axis] * std::sin(x), a[axis] * w[axis] * std::cos(x),
                                 -a[axis] * w[axis] * w[axis] * std::sin(x)};
  };
  const std::array<double, 3> r = wobble(0), p = wobble(1), y = wobble(2);
  const Jet roll = chain(r[0], r[1], r[2], tau);
  const Jet pitch = chain(p[0], p[1], p[2], tau);
  const Jet yaw = chain(psi + y[0], psi1 + y[1], psi2 + y[2], tau);
  Mat3 R;
  zyx_motion(roll, pitch, yaw, &R, &m.omega_body, &m.alpha_body);
  m.T_world_body.linear() = R;
  m.T_world_body.translation() = d[0];
  return m;
}

MotionState Trajectory::waypoints_at(double s) const {
  const int nk = static_cast<int>(knot_s_.size());
  s = std::clamp(s, 0.0, knot_s_.back());
  const auto it = std::upper_bound(knot_s_.begin(), knot_s_.end(), s);
  const int i = std::clamp(static_cast<int>(it - knot_s_.begin()) - 1, 0, nk - 2);
  const double h = knot_s_[i + 1] - knot_s_[i], u = (s - knot_s_[i]) / h;
  Vec3 p = p0_, v = Vec3::Zero(), acc = Vec3::Zero();
  Mat3 R = R0_;
  Vec3 omega = Vec3::Zero(), alpha = Vec3::Zero();
  for (int j = 1; j < nk; ++j) {
    const double y0 = i >= j ? 1.0 : 0.0, y1 = i + 1 >= j ? 1.0 : 0.0;
    const std::array<double, 3> q =
        quintic_hermite(y0, beta_v_(j - 1, i) * h, beta_a_(j - 1, i) * h * h, y1,
                        beta_v_(j - 1, i + 1) * h, beta_a_(j - 1, i + 1) * h * h, u);
    const double b = q[0], bd = q[1] / h, bdd = q[2] / (h * h);
    const Vec3& dp = dp_[j - 1];
    p += b * dp;
    v += bd * dp;
    acc += bdd * dp;
    const double angle = phi_angle_[j - 1];
    if (angle == 0.0) continue;  // Exp(β·0) = I contributes nothing
    const Vec3 phi = angle * phi_axis_[j - 1];
    const Mat3 A = Eigen::AngleAxisd(b * angle, phi_axis_[j - 1]).toRotationMatrix();
    const Vec3 w_rot = A.transpose() * omega;
    alpha = A.transpose() * alpha - (bd * phi).cross(w_rot) + bdd * phi;
    omega = w_rot + bd * phi;
    R = R * A;
  }
  MotionState m;
  m.T_world_body.linear() = R;
  m.T_world_body.translation() = p;
  m.v_world = v;
  m.a_world = acc;
  m.omega_body = omega;
  m.alpha_body = alpha;
  return m;
}

}  // namespace sb::sim
