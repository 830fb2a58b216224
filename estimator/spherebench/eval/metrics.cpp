#include "spherebench/eval/metrics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "spherebench/core/geometry/so3.h"

namespace sb::eval {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void require_same_size(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt) {
  if (est.size() != gt.size()) throw std::invalid_argument("metrics: est and gt must be matched (same size)");
}

// Round to 2 significant digits.
double round2(double v) {
  // Scale by an exact power of ten (multiply or divide, whichever keeps the factor ≥ 1) so that
  // e.g. 5.8 comes out as the double nearest 5.8, not 58 × 0.1.
  const int e = static_cast<int>(std::floor(std::log10(v))) - 1;
  const double p = std::pow(10.0, std::abs(e));
  return e < 0 ? std::round(v * p) / p : std::round(v / p) * p;
}

// xᵀP⁻¹x by Cholesky; NaN when P is not positive definite.
template <int N>
double mahalanobis2(const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& P) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  if (llt.info() != Eigen::Success) return kNan;
  return x.dot(llt.solve(x));
}

NeesStats nees_stats(const std::vector<NeesSample>& samples, double NeesSample::*field, int dof) {
  NeesStats s;
  s.dof = dof;
  s.per_pose_95 = chi2_interval(dof);
  double sum = 0.0;
  std::size_t inside = 0;
  for (const NeesSample& n : samples) {
    const double v = n.*field;
    if (!std::isfinite(v)) continue;
    ++s.count;
    sum += v;
    inside += v >= s.per_pose_95.lower && v <= s.per_pose_95.upper;
  }
  s.mean = s.count ? sum / static_cast<double>(s.count) : kNan;
  s.fraction_inside = s.count ? static_cast<double>(inside) / static_cast<double>(s.count) : kNan;
  return s;
}

}  // namespace

Vec6 pose_error(const Transform& T_world_est, const Transform& T_world_true) {
  Vec6 e;
  e.head<3>() = so3_log(T_world_est.linear().transpose() * T_world_true.linear());
  e.tail<3>() = T_world_true.translation() - T_world_est.translation();
  return e;
}

ErrorStats error_stats(const std::vector<double>& values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) {
    s.rmse = s.mean = s.median = s.max = kNan;
    return s;
  }
  double sum = 0.0, sum2 = 0.0;
  s.max = -std::numeric_limits<double>::infinity();
  for (double v : values) {
    sum += v;
    sum2 += v * v;
    s.max = std::max(s.max, v);
  }
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum2 / n);
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return s;
}

AteResult compute_ate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt) {
  require_same_size(est, gt);
  AteResult r;
  r.translation_error_m.reserve(est.size());
  r.rotation_error_deg.reserve(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Vec6 e = pose_error(est[i].T_world_body, gt[i].T_world_body);
    r.translation_error_m.push_back(e.tail<3>().norm());
    r.rotation_error_deg.push_back(e.head<3>().norm() * kRadToDeg);
  }
  r.translation_m = error_stats(r.translation_error_m);
  r.rotation_deg = error_stats(r.rotation_error_deg);
  return r;
}

std::vector<double> travelled_distance(const std::vector<StampedPose>& gt) {
  std::vector<double> d(gt.size(), 0.0);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    d[i] = d[i - 1] + (gt[i].T_world_body.translation() - gt[i - 1].T_world_body.translation()).norm();
  }
  return d;
}

std::vector<double> default_rpe_lengths(double length_m) {
  std::vector<double> out;
  if (!(length_m > 0.0) || !std::isfinite(length_m)) return out;
  for (double f : {0.1, 0.2, 0.3, 0.4, 0.5}) out.push_back(round2(f * length_m));
  return out;
}

std::vector<RpeSegment> compute_rpe(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                    const std::vector<double>& lengths_m) {
  require_same_size(est, gt);
  const std::vector<double> d = travelled_distance(gt);
  std::vector<RpeSegment> out;
  for (double length : lengths_m) {
    RpeSegment seg;
    seg.length_m = length;
    std::size_t j = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      // d is non-decreasing, so the end pose of successive starts never moves back.
      j = std::max(j, i);
      while (j < gt.size() && d[j] - d[i] < length) ++j;
      if (j == gt.size()) break;
      const Transform d_gt = gt[i].T_world_body.inverse(Eigen::Isometry) * gt[j].T_world_body;
      const Transform d_est = est[i].T_world_body.inverse(Eigen::Isometry) * est[j].T_world_body;
      const Transform E = d_gt.inverse(Eigen::Isometry) * d_est;
      seg.start.push_back(i);
      seg.translation_error_m.push_back(E.translation().norm());
      seg.rotation_error_deg.push_back(so3_log(E.linear()).norm() * kRadToDeg);
    }
    seg.translation_m = error_stats(seg.translation_error_m);
    seg.rotation_deg = error_stats(seg.rotation_error_deg);
    out.push_back(std::move(seg));
  }
  return out;
}

NeesSample pose_nees(const Transform& T_world_est, const Transform& T_world_true, const Mat6& P_dtheta_dp) {
  const Vec6 e = pose_error(T_world_est, T_world_true);
  NeesSample n;
  n.orientation = mahalanobis2<3>(e.head<3>(), P_dtheta_dp.topLeftCorner<3, 3>());
  n.position = mahalanobis2<3>(e.tail<3>(), P_dtheta_dp.bottomRightCorner<3, 3>());
  n.pose = mahalanobis2<6>(e, P_dtheta_dp);
  return n;
}

Mat6 align_covariance(const Alignment& a, const Mat6& P_dtheta_dp) {
  Mat6 J = Mat6::Identity();
  J.bottomRightCorner<3, 3>() = a.scale * a.R;
  return J * P_dtheta_dp * J.transpose();
}

NeesResult compute_nees(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                        const std::vector<const Mat6*>& cov, const Alignment& a) {
  require_same_size(est, gt);
  if (cov.size() != est.size()) throw std::invalid_argument("compute_nees: one covariance pointer per pose");
  NeesResult r;
  r.per_pose.reserve(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (!cov[i]) {
      r.per_pose.push_back({kNan, kNan, kNan});
      continue;
    }
    r.per_pose.push_back(pose_nees(est[i].T_world_body, gt[i].T_world_body, align_covariance(a, *cov[i])));
  }
  r.orientation = nees_stats(r.per_pose, &NeesSample::orientation, 3);
  r.position = nees_stats(r.per_pose, &NeesSample::position, 3);
  r.pose = nees_stats(r.per_pose, &NeesSample::pose, 6);
  return r;
}

}  // namespace sb::eval
