#include "spherebench/vio/eskf/joint_update.h"

#include <stdexcept>

#include <Eigen/Cholesky>

namespace sb::eskf {

JointUpdateResult joint_state_update(const MatX& P, int clone_offset, const std::vector<LandmarkSystem>& systems) {
  const int n = static_cast<int>(P.rows());
  const int M = static_cast<int>(systems.size());
  const int N = n + 3 * M;
  MatX Pj = MatX::Zero(N, N);
  Pj.topLeftCorner(n, n) = P;
  int rows = 0;
  for (int j = 0; j < M; ++j) {
    const Eigen::LLT<Mat3> llt(systems[static_cast<std::size_t>(j)].prior_information);
    if (llt.info() != Eigen::Success) throw std::invalid_argument("joint_state_update: landmark prior not invertible");
    Pj.block<3, 3>(n + 3 * j, n + 3 * j) = llt.solve(Mat3::Identity());
    for (const WhitenedResidual& w : systems[static_cast<std::size_t>(j)].rows) rows += w.rows;
  }
  MatX H = MatX::Zero(rows, N);
  VecX r(rows);
  int row = 0;
  for (int j = 0; j < M; ++j) {
    const LandmarkSystem& s = systems[static_cast<std::size_t>(j)];
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
      const WhitenedResidual& w = s.rows[i];
      H.block(row, clone_offset + kCloneDim * s.clone[i], w.rows, kCloneDim) = w.H_pose.topRows(w.rows);
      H.block(row, n + 3 * j, w.rows, 3) = w.H_point.topRows(w.rows);
      r.segment(row, w.rows) = w.r.head(w.rows);
      row += w.rows;
    }
  }
  const MatX PHt = Pj * H.transpose();
  MatX S = H * PHt;
  S.diagonal().array() += 1.0;
  const MatX K = Eigen::LLT<MatX>(S).solve(PHt.transpose()).transpose();
  const VecX dx = K * r;
  MatX IKH = MatX::Identity(N, N) - K * H;
  MatX Pn = IKH * Pj * IKH.transpose() + K * K.transpose();
  Pn = 0.5 * (Pn + Pn.transpose());
  JointUpdateResult out;
  out.dx = dx.head(n);
  out.P = Pn.topLeftCorner(n, n);
  for (int j = 0; j < M; ++j) {
    out.p_world.push_back(systems[static_cast<std::size_t>(j)].p_world + dx.segment<3>(n + 3 * j));
    out.cov_world.push_back(Pn.block<3, 3>(n + 3 * j, n + 3 * j));
  }
  return out;
}

}  // namespace sb::eskf
