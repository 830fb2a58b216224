#include "spherebench/eval/alignment.h"

#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "spherebench/core/common/error.h"

namespace sb::eval {

std::string_view to_string(AlignMode mode) {
  switch (mode) {
    case AlignMode::se3: return "se3";
    case AlignMode::sim3: return "sim3";
    case AlignMode::posyaw: return "posyaw";
    case AlignMode::none: return "none";
  }
  return "unknown";
}

AlignMode parse_align_mode(std::string_view text) {
  for (AlignMode m : {AlignMode::se3, AlignMode::sim3, AlignMode::posyaw, AlignMode::none}) {
    if (text == to_string(m)) return m;
  }
  std::string msg = "unknown alignment '";
  msg += text;
  msg += "' (expected se3, sim3, posyaw or none)";
  throw InputError(msg);
}

std::vector<PosePair> associate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                double max_dt_s) {
  std::vector<PosePair> pairs;
  if (gt.empty()) return pairs;
  const TimeNs max_dt_ns = std::llround(max_dt_s * 1e9);
  std::size_t j = 0;  // first truth pose with t ≥ the estimate's (advances monotonically)
  for (std::size_t i = 0; i < est.size(); ++i) {
    const TimeNs t = est[i].t_ns;
    while (j < gt.size() && gt[j].t_ns < t) ++j;
    std::size_t best = j;
    if (j == gt.size() || (j > 0 && t - gt[j - 1].t_ns <= gt[j].t_ns - t)) best = j - 1;
    const TimeNs dt = t > gt[best].t_ns ? t - gt[best].t_ns : gt[best].t_ns - t;
    if (dt <= max_dt_ns) pairs.push_back({i, best});
  }
  return pairs;
}

StampedPose Alignment::apply(const StampedPose& pose) const {
  StampedPose out;
  out.t_ns = pose.t_ns;
  out.T_world_body.linear() = R * pose.T_world_body.linear();
  out.T_world_body.translation() = apply(Vec3(pose.T_world_body.translation()));
  return out;
}

std::vector<StampedPose> Alignment::apply(const std::vector<StampedPose>& poses) const {
  std::vector<StampedPose> out;
  out.reserve(poses.size());
  for (const StampedPose& p : poses) out.push_back(apply(p));
  return out;
}

Alignment align_positions(const std::vector<Vec3>& p_est, const std::vector<Vec3>& p_gt, AlignMode mode) {
  if (p_est.size() != p_gt.size()) throw std::invalid_argument("align_positions: sizes differ");
  Alignment a;
  a.mode = mode;
  if (mode == AlignMode::none) return a;
  const std::size_t n = p_est.size();
  const std::size_t needed = mode == AlignMode::posyaw ? 2 : 3;
  if (n < needed) {
    throw InputError(std::string(to_string(mode)) + " alignment needs at least " + std::to_string(needed) +
                     " associated poses, got " + std::to_string(n));
  }
  Vec3 mu_est = Vec3::Zero(), mu_gt = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mu_est += p_est[i];
    mu_gt += p_gt[i];
  }
  mu_est /= static_cast<double>(n);
  mu_gt /= static_cast<double>(n);

  if (mode == AlignMode::posyaw) {
    // min Σ‖y − Rz(ψ)x‖² over centred points: only x–y components depend on ψ, and the optimum is
    // ψ = atan2(Σ x_x y_y − x_y y_x, Σ x_x y_x + x_y y_y).
    double s = 0.0, c = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 x = p_est[i] - mu_est, y = p_gt[i] - mu_gt;
      s += x.x() * y.y() - x.y() * y.x();
      c += x.x() * y.x() + x.y() * y.y();
    }
    a.R = Eigen::AngleAxisd(std::atan2(s, c), Vec3::UnitZ()).toRotationMatrix();
    a.t = mu_gt - a.R * mu_est;
    return a;
  }

  // Umeyama (1991): Σ = (1/n) Σ (y − μy)(x − μx)ᵀ = U D Vᵀ, R = U S Vᵀ with S fixing det(R) = +1,
  // scale = tr(D S) / σx², t = μy − scale·R·μx.
  Mat3 sigma = Mat3::Zero();
  double var_est = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = p_est[i] - mu_est;
    sigma += (p_gt[i] - mu_gt) * x.transpose();
    var_est += x.squaredNorm();
  }
  sigma /= static_cast<double>(n);
  var_est /= static_cast<double>(n);
  const Eigen::JacobiSVD<Mat3> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3 S = Vec3::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S.z() = -1.0;
  a.R = svd.matrixU() * S.asDiagonal() * svd.matrixV().transpose();
  if (mode == AlignMode::sim3) {
    if (!(var_est > 0.0)) {
      throw InputError("sim3 alignment needs estimate positions that are not all equal (the scale is undefined)");
    }
    a.scale = svd.singularValues().dot(S) / var_est;
  }
  a.t = mu_gt - a.scale * (a.R * mu_est);
  return a;
}

Alignment align_trajectory(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                           const std::vector<PosePair>& pairs, AlignMode mode) {
  std::vector<Vec3> p_est, p_gt;
  p_est.reserve(pairs.size());
  p_gt.reserve(pairs.size());
  for (const PosePair& pr : pairs) {
    p_est.push_back(est[pr.est].T_world_body.translation());
    p_gt.push_back(gt[pr.gt].T_world_body.translation());
  }
  return align_positions(p_est, p_gt, mode);
}

}  // namespace sb::eval
