#include "spherebench/vio/eskf/schur_update.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace sb::eskf {

bool eliminate_landmark(const LandmarkSystem& sys, int num_clones, EliminatedLandmark* out) {
  // The clones it is seen in, and each slot's compact block.
  out->slots.assign(sys.clone.begin(), sys.clone.end());
  std::sort(out->slots.begin(), out->slots.end());
  out->slots.erase(std::unique(out->slots.begin(), out->slots.end()), out->slots.end());
  if (!out->slots.empty() && (out->slots.front() < 0 || out->slots.back() >= num_clones)) return false;
  constexpr int kMaxClones = 64;
  if (num_clones > kMaxClones) throw std::invalid_argument("eliminate_landmark: at most 64 clones");
  int block[kMaxClones];
  for (std::size_t k = 0; k < out->slots.size(); ++k) block[out->slots[k]] = static_cast<int>(k);
  const int n = kCloneDim * static_cast<int>(out->slots.size());
  MatX& A = out->A_reduced;
  VecX& b = out->b_reduced;
  MatX& W = out->W;
  A.setZero(n, n);
  b.setZero(n);
  W.setZero(n, 3);
  Mat3 V = sys.prior_information;
  Vec3 g = Vec3::Zero();
  double rr = 0.0;
  int observations = 0;
  for (std::size_t i = 0; i < sys.rows.size(); ++i) {
    const WhitenedResidual& w = sys.rows[i];
    const int c = kCloneDim * block[sys.clone[i]];
    const auto r = w.r.head(w.rows);
    const auto Hx = w.H_pose.topRows(w.rows);
    const auto Hl = w.H_point.topRows(w.rows);
    A.block<6, 6>(c, c).noalias() += Hx.transpose() * Hx;
    b.segment<6>(c).noalias() += Hx.transpose() * r;
    W.block<6, 3>(c, 0).noalias() += Hx.transpose() * Hl;
    V.noalias() += Hl.transpose() * Hl;
    g.noalias() += Hl.transpose() * r;
    rr += r.squaredNorm();
    ++observations;
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(V);  // closed form for 3×3
  // V must be well conditioned for V⁻¹ to mean anything (parallax).
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(2)) || !(eig.eigenvalues()(0) > 0.0)) return false;
  out->id = sys.id;
  out->p_world = sys.p_world;
  out->V_inv = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  out->g = g;
  // A' = A − W V⁻¹ Wᵀ and b' = b − W V⁻¹ g, a rank-3 correction (V⁻¹ = L Lᵀ, WL: n × 3).
  const Mat3 L = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal();
  thread_local Eigen::Matrix<double, Eigen::Dynamic, 3> WL;
  WL.noalias() = W * L;
  A.noalias() -= WL * WL.transpose();
  b.noalias() -= WL * (L.transpose() * g);
  out->rr_reduced = rr - g.dot(out->V_inv * g);
  out->dof = 2 * observations - 3;
  return true;
}

void accumulate(const EliminatedLandmark& e, MatX* A, VecX* b) {
  const int k = static_cast<int>(e.slots.size());
  for (int i = 0; i < k; ++i) {
    const int si = kCloneDim * e.slots[static_cast<std::size_t>(i)];
    b->segment<6>(si) += e.b_reduced.segment<6>(kCloneDim * i);
    for (int j = 0; j < k; ++j) {
      A->block<6, 6>(si, kCloneDim * e.slots[static_cast<std::size_t>(j)]) +=
          e.A_reduced.block<6, 6>(kCloneDim * i, kCloneDim * j);
    }
  }
}

double landmark_chi2(const EliminatedLandmark& e, const MatX& P_cc_inv) {
  MatX M = P_cc_inv;
  VecX b = VecX::Zero(P_cc_inv.rows());
  accumulate(e, &M, &b);
  const Eigen::LLT<MatX> llt(M);  // positive definite: P_cc⁻¹ is, A'_j is semi-definite
  return e.rr_reduced - b.dot(llt.solve(b));
}

MatX gather_slots(const MatX& M, const std::vector<int>& slots) {
  const int k = static_cast<int>(slots.size());
  MatX out(kCloneDim * k, kCloneDim * k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      out.block<6, 6>(kCloneDim * i, kCloneDim * j) = M.block<6, 6>(kCloneDim * slots[static_cast<std::size_t>(i)],
                                                                    kCloneDim * slots[static_cast<std::size_t>(j)]);
  return out;
}

double landmark_chi2_on_slots(const EliminatedLandmark& e, const MatX& P_ss_inv, MatX* workspace) {
  MatX local;
  MatX& M = workspace ? *workspace : local;
  M = P_ss_inv + e.A_reduced;
  const Eigen::LLT<Eigen::Ref<MatX>> llt(M);  // in place
  return e.rr_reduced - e.b_reduced.dot(llt.solve(e.b_reduced));
}

EquivalentMeasurement equivalent_measurement(const MatX& A, const VecX& b, double rel_eps) {
  EquivalentMeasurement m;
  const Eigen::SelfAdjointEigenSolver<MatX> eig(0.5 * (A + A.transpose()));
  const VecX& lambda = eig.eigenvalues();
  const double lambda_max = lambda.size() > 0 ? lambda.maxCoeff() : 0.0;
  if (!(lambda_max > 0.0)) return m;
  std::vector<int> keep;
  for (int i = 0; i < lambda.size(); ++i) {
    if (lambda(i) > rel_eps * lambda_max) keep.push_back(i);
  }
  m.rank = static_cast<int>(keep.size());
  m.H.resize(m.rank, A.cols());
  m.r.resize(m.rank);
  for (int k = 0; k < m.rank; ++k) {
    const int i = keep[static_cast<std::size_t>(k)];
    const double s = std::sqrt(lambda(i));
    const auto u = eig.eigenvectors().col(i);
    m.H.row(k) = s * u.transpose();
    m.r(k) = u.dot(b) / s;
  }
  return m;
}

VecX joseph_update(const EquivalentMeasurement& m, int col_offset, MatX* P_ptr) {
  MatX& P = *P_ptr;
  const int n = static_cast<int>(P.rows());
  if (m.rank == 0) return VecX::Zero(n);
  const int c = static_cast<int>(m.H.cols());
  const MatX PHt = P.middleCols(col_offset, c) * m.H.transpose();                    // n × rank
  MatX S = m.H * PHt.middleRows(col_offset, c);                                       // rank × rank
  S.diagonal().array() += 1.0;
  const Eigen::LLT<MatX> llt(S);
  const MatX K = llt.solve(PHt.transpose()).transpose();                              // n × rank
  const VecX dx = K * m.r;
  // Joseph form: (I − KH) P (I − KH)ᵀ + K Kᵀ, with H = [0 … H_eq … 0].
  MatX IKH = MatX::Identity(n, n);
  IKH.middleCols(col_offset, c).noalias() -= K * m.H;
  MatX P_new = IKH * P * IKH.transpose();
  P_new.noalias() += K * K.transpose();
  P = 0.5 * (P_new + P_new.transpose());
  return dx;
}

void back_substitute(const EliminatedLandmark& e, const VecX& dx_clones, const MatX& P_cc, Vec3* p_world,
                     Mat3* cov_world) {
  const int k = static_cast<int>(e.slots.size());
  Vec3 Wt_dx = Vec3::Zero();
  for (int i = 0; i < k; ++i) {
    Wt_dx.noalias() += e.W.middleRows<6>(kCloneDim * i).transpose() *
                       dx_clones.segment<6>(kCloneDim * e.slots[static_cast<std::size_t>(i)]);
  }
  *p_world = e.p_world + e.V_inv * (e.g - Wt_dx);
  // Σ_l = V⁻¹ + V⁻¹ Wᵀ P_SS W V⁻¹ over the landmark's own clones.
  thread_local Eigen::Matrix<double, Eigen::Dynamic, 3> WVi;
  WVi.noalias() = e.W * e.V_inv;
  Mat3 cov = e.V_inv;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      cov.noalias() += WVi.middleRows<6>(kCloneDim * i).transpose() *
                       P_cc.block<6, 6>(kCloneDim * e.slots[static_cast<std::size_t>(i)],
                                        kCloneDim * e.slots[static_cast<std::size_t>(j)]) *
                       WVi.middleRows<6>(kCloneDim * j);
    }
  }
  *cov_world = 0.5 * (cov + cov.transpose());
}

}  // namespace sb::eskf
