#include "spherebench/vio/eskf/imu_propagator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/geometry/so3.h"

namespace sb::eskf {
namespace {

double seconds(TimeNs dt_ns) { return static_cast<double>(dt_ns) * 1e-9; }

// Quaternion derivative q̇ = ½ q ⊗ (0, ω) as a 4-vector (w, x, y, z).
Vec4 quat_rate(const Vec4& q, const Vec3& w) {
  return 0.5 * Vec4(-q[1] * w[0] - q[2] * w[1] - q[3] * w[2], q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                    q[0] * w[1] - q[1] * w[2] + q[3] * w[0], q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

Mat3 quat_matrix(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

}  // namespace

bool ImuBuffer::add(const ImuSample& s, const std::string& source) {
  if (!s.gyro_radps.allFinite() || !s.accel_mps2.allFinite()) {
    ++non_finite_;
    return false;
  }
  if (!samples_.empty()) {
    if (s.t_ns == samples_.back().t_ns) {
      ++duplicates_;
      return false;
    }
    if (s.t_ns < samples_.back().t_ns) {
      throw InputError(source + ": sample at t_ns " + std::to_string(s.t_ns) + " is before the previous one (" +
                       std::to_string(samples_.back().t_ns) + "); timestamps must increase");
    }
  }
  samples_.push_back(s);
  return true;
}

void ImuBuffer::reading_at(TimeNs t, Vec3* gyro, Vec3* accel) const {
  const std::size_t n = samples_.size();
  if (n == 0 || t < samples_.front().t_ns || t > samples_.back().t_ns) {
    throw std::out_of_range("ImuBuffer::reading_at: t_ns " + std::to_string(t) + " outside the buffered samples");
  }
  if (n == 1) {
    *gyro = samples_[0].gyro_radps;
    *accel = samples_[0].accel_mps2;
    return;
  }
  // k: the interval [t_k, t_{k+1}] holding t.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](TimeNs v, const ImuSample& s) { return v < s.t_ns; });
  std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - samples_.begin()) - 1));
  if (k >= n - 1) k = n - 2;
  if (samples_[k].t_ns == t) {
    *gyro = samples_[k].gyro_radps;
    *accel = samples_[k].accel_mps2;
    return;
  }
  // Up to four nodes k−1 … k+2 (those that exist).
  const std::size_t lo = k > 0 ? k - 1 : k, hi = std::min(n - 1, k + 2);
  const TimeNs t_ref = samples_[k].t_ns;
  const double x = seconds(t - t_ref);
  gyro->setZero();
  accel->setZero();
  for (std::size_t i = lo; i <= hi; ++i) {
    double L = 1.0;
    const double xi = seconds(samples_[i].t_ns - t_ref);
    for (std::size_t j = lo; j <= hi; ++j) {
      if (j == i) continue;
      const double xj = seconds(samples_[j].t_ns - t_ref);
      L *= (x - xj) / (xi - xj);
    }
    *gyro += L * samples_[i].gyro_radps;
    *accel += L * samples_[i].accel_mps2;
  }
}

void ImuBuffer::times_between(TimeNs a, TimeNs b, std::vector<TimeNs>* out) const {
  out->clear();
  auto it = std::upper_bound(samples_.begin(), samples_.end(), a,
                             [](TimeNs v, const ImuSample& s) { return v < s.t_ns; });
  for (; it != samples_.end() && it->t_ns < b; ++it) out->push_back(it->t_ns);
}

void ImuBuffer::bracket(TimeNs a, TimeNs b, TimeNs* before, TimeNs* after) const {
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), b,
                             [](const ImuSample& s, TimeNs v) { return s.t_ns < v; });
  auto lo = std::upper_bound(samples_.begin(), samples_.end(), a,
                             [](TimeNs v, const ImuSample& s) { return v < s.t_ns; });
  *before = lo == samples_.begin() ? samples_.front().t_ns : std::prev(lo)->t_ns;
  *after = hi == samples_.end() ? samples_.back().t_ns : hi->t_ns;
}

void ImuBuffer::discard_before(TimeNs t) {
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                             [](const ImuSample& s, TimeNs v) { return s.t_ns < v; });
  const std::ptrdiff_t keep_from = std::max<std::ptrdiff_t>(0, (it - samples_.begin()) - 2);
  if (keep_from > 0) {
    samples_.erase(samples_.begin(), samples_.begin() + keep_from);
  }
}

ImuPropagator::ImuPropagator(const ImuNoise& noise, const PropagatorOptions& options) : options_(options) {
  Qc_.setZero();
  Qc_.block<3, 3>(0, 0) = std::pow(noise.gyro_white_radps_per_rthz, 2) * Mat3::Identity();
  Qc_.block<3, 3>(3, 3) = std::pow(noise.accel_white_mps2_per_rthz, 2) * Mat3::Identity();
  Qc_.block<3, 3>(6, 6) = std::pow(noise.accel_walk_mps3_per_rthz, 2) * Mat3::Identity();
  Qc_.block<3, 3>(9, 9) = std::pow(noise.gyro_walk_radps2_per_rthz, 2) * Mat3::Identity();
  if (!(options_.max_step_s > 0.0)) throw InputError("eskf: max_imu_step_s must be > 0");
  if (!(options_.max_gap_s > 0.0)) throw InputError("eskf: max_imu_gap_s must be > 0");
  if (!(options_.gap_gyro_noise_radps_per_rthz >= 0.0) || !(options_.gap_accel_noise_mps2_per_rthz >= 0.0)) {
    throw InputError("eskf: the IMU gap noise densities must be >= 0");
  }
  Qc_gap_ = Qc_;
  Qc_gap_.block<3, 3>(0, 0) += std::pow(options_.gap_gyro_noise_radps_per_rthz, 2) * Mat3::Identity();
  Qc_gap_.block<3, 3>(3, 3) += std::pow(options_.gap_accel_noise_mps2_per_rthz, 2) * Mat3::Identity();
}

ImuState ImuPropagator::rk4_step(const ImuState& x, const ImuBuffer& imu, TimeNs t_end) const {
  const double h = seconds(t_end - x.t_ns);
  const TimeNs t_mid = x.t_ns + (t_end - x.t_ns) / 2;
  Vec3 w[3], a[3];
  imu.reading_at(x.t_ns, &w[0], &a[0]);
  imu.reading_at(t_mid, &w[1], &a[1]);
  imu.reading_at(t_end, &w[2], &a[2]);
  for (int i = 0; i < 3; ++i) {
    w[i] -= x.gyro_bias;
    a[i] -= x.accel_bias;
  }
  // The midpoint in integer ns may differ from the exact midpoint by ½ ns: use its true fraction.
  const double c_mid = h > 0.0 ? seconds(t_mid - x.t_ns) / h : 0.5;
  const Eigen::Quaterniond q0(x.R_world_body);
  const Vec4 q(q0.w(), q0.x(), q0.y(), q0.z());
  const Vec3& g = options_.gravity_world;
  // Stage derivatives of (q, p, v).
  auto deriv = [&](const Vec4& qs, const Vec3& vs, const Vec3& ws, const Vec3& as, Vec4* dq, Vec3* dp, Vec3* dv) {
    *dq = quat_rate(qs, ws);
    *dp = vs;
    *dv = quat_matrix(qs) * as + g;
  };
  Vec4 k1q, k2q, k3q, k4q;
  Vec3 k1p, k2p, k3p, k4p, k1v, k2v, k3v, k4v;
  const double hm = c_mid * h;  // stage offset of the midpoint (= h/2 up to ½ ns)
  deriv(q, x.v_world, w[0], a[0], &k1q, &k1p, &k1v);
  deriv(q + hm * k1q, x.v_world + hm * k1v, w[1], a[1], &k2q, &k2p, &k2v);
  deriv(q + hm * k2q, x.v_world + hm * k2v, w[1], a[1], &k3q, &k3p, &k3v);
  deriv(q + h * k3q, x.v_world + h * k3v, w[2], a[2], &k4q, &k4p, &k4v);
  ImuState y = x;
  y.t_ns = t_end;
  const Vec4 q1 = q + h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
  y.R_world_body = quat_matrix(q1);
  y.p_world = x.p_world + h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
  y.v_world = x.v_world + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  return y;
}

ImuState ImuPropagator::propagate(const ImuState& x0, const ImuBuffer& imu, TimeNs t_end, Mat15* Phi_out,
                                  Mat15* Qd_out, PropagationStats* stats) const {
  if (imu.empty() || x0.t_ns < imu.first_ns() || t_end > imu.last_ns() || t_end < x0.t_ns) {
    throw std::out_of_range("ImuPropagator::propagate: [" + std::to_string(x0.t_ns) + ", " + std::to_string(t_end) +
                            "] ns is not covered by the IMU buffer");
  }
  std::vector<TimeNs> nodes;
  imu.times_between(x0.t_ns, t_end, &nodes);
  nodes.push_back(t_end);
  Mat15 Phi = Mat15::Identity(), Qd = Mat15::Zero();
  ImuState x = x0;
  const TimeNs max_step_ns = static_cast<TimeNs>(std::llround(options_.max_step_s * 1e9));
  const TimeNs max_gap_ns = static_cast<TimeNs>(std::llround(options_.max_gap_s * 1e9));
  for (const TimeNs node : nodes) {
    const TimeNs span = node - x.t_ns;
    if (span <= 0) continue;
    const TimeNs parts = (span + max_step_ns - 1) / max_step_ns;
    if (parts > 1 && stats) ++stats->gaps_substepped;
    // Inside a gap (a frame time may split it across two calls): the samples around this interval.
    TimeNs before = 0, after = 0;
    imu.bracket(x.t_ns, node, &before, &after);
    const bool in_gap = after - before > max_gap_ns;
    if (in_gap && node == after && stats) stats->gaps.push_back({before, after});
    const Eigen::Matrix<double, 12, 12>& Qc = in_gap ? Qc_gap_ : Qc_;
    const TimeNs t_start = x.t_ns;
    for (TimeNs s = 1; s <= parts; ++s) {
      const TimeNs t_next = s == parts ? node : t_start + span * s / parts;
      const double h = seconds(t_next - x.t_ns);
      const ImuState x_next = rk4_step(x, imu, t_next);
      if (Phi_out || Qd_out) {
        // Φ̇ = F(t)Φ by RK4 over the step (the paper's "covariance prediction by RK4"), with F at the
        // step's start, midpoint and end: R from the nominal states (the midpoint by slerp), the
        // readings from the interpolated IMU.
        const TimeNs t_mid = x.t_ns + (t_next - x.t_ns) / 2;
        const Eigen::Quaterniond q0(x.R_world_body), q1(x_next.R_world_body);
        const Mat3 R_stage[3] = {x.R_world_body, q0.slerp(0.5, q1).toRotationMatrix(), x_next.R_world_body};
        const TimeNs t_stage[3] = {x.t_ns, t_mid, t_next};
        Mat15 F[3];
        Eigen::Matrix<double, 15, 12> G[3];
        for (int k = 0; k < 3; ++k) {
          Vec3 w, a;
          imu.reading_at(t_stage[k], &w, &a);
          w -= x.gyro_bias;
          a -= x.accel_bias;
          F[k].setZero();
          F[k].block<3, 3>(kTheta, kTheta) = -skew(w);
          F[k].block<3, 3>(kTheta, kBg) = -Mat3::Identity();
          F[k].block<3, 3>(kPos, kVel) = Mat3::Identity();
          F[k].block<3, 3>(kVel, kTheta) = -R_stage[k] * skew(a);
          F[k].block<3, 3>(kVel, kBa) = -R_stage[k];
          G[k].setZero();
          G[k].block<3, 3>(kTheta, 0) = -Mat3::Identity();
          G[k].block<3, 3>(kVel, 3) = -R_stage[k];
          G[k].block<3, 3>(kBa, 6) = Mat3::Identity();
          G[k].block<3, 3>(kBg, 9) = Mat3::Identity();
        }
        const Mat15 I = Mat15::Identity();
        const Mat15 k1 = F[0];
        const Mat15 k2 = F[1] * (I + 0.5 * h * k1);
        const Mat15 k3 = F[1] * (I + 0.5 * h * k2);
        const Mat15 k4 = F[2] * (I + h * k3);
        const Mat15 Phi_k = I + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        // Q_d = ∫ Φ(t₁, s) G Qc Gᵀ Φ(t₁, s)ᵀ ds by the trapezoidal rule.
        const Mat15 Qd_k =
            0.5 * h * (Phi_k * G[0] * Qc * G[0].transpose() * Phi_k.transpose() + G[2] * Qc * G[2].transpose());
        Phi = Phi_k * Phi;
        Qd = Phi_k * Qd * Phi_k.transpose() + Qd_k;
      }
      x = x_next;
      if (stats) ++stats->steps;
    }
  }
  x.t_ns = t_end;
  if (Phi_out) *Phi_out = Phi;
  if (Qd_out) *Qd_out = 0.5 * (Qd + Qd.transpose());
  return x;
}

}  // namespace sb::eskf
