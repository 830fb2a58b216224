#include "spherebench/vio/frontend/essential_ransac.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace sb::frontend {
namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

// The row of pair (a, b) in the linear system: b^T E a = sum_ij b_i a_j E_ij, E row-major.
Vec9 row_of(const Vec3& a, const Vec3& b) {
  Vec9 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(3 * i + j) = b(i) * a(j);
  }
  return r;
}

// The essential matrix nearest the null vector of the normal matrix `M`.
Mat3 fit(const Mat9& M) {
  const Eigen::SelfAdjointEigenSolver<Mat9> eig(M);
  const Vec9 e = eig.eigenvectors().col(0);  // eigenvalues ascending: the least-squares null vector
  Mat3 E;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) E(i, j) = e(3 * i + j);
  }
  const Eigen::JacobiSVD<Mat3> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * Vec3(1.0, 1.0, 0.0).asDiagonal() * svd.matrixV().transpose();
}

// Whether both bearings lie within the threshold (its squared sine) of the other's epipolar plane.
bool is_inlier(const Mat3& E, const Vec3& a, const Vec3& b, double sin2) {
  const Vec3 n_cur = E * a, n_prev = E.transpose() * b;
  const double d_cur = b.dot(n_cur), d_prev = a.dot(n_prev);
  return d_cur * d_cur <= sin2 * n_cur.squaredNorm() && d_prev * d_prev <= sin2 * n_prev.squaredNorm();
}

int count_inliers(const Mat3& E, std::span<const Vec3> prev, std::span<const Vec3> cur, double sin2,
                  std::vector<std::uint8_t>* inlier) {
  int n = 0;
  for (std::size_t i = 0; i < prev.size(); ++i) {
    const bool in = is_inlier(E, prev[i], cur[i], sin2);
    if (inlier) (*inlier)[i] = in ? 1 : 0;
    n += in ? 1 : 0;
  }
  return n;
}

}  // namespace

double epipolar_angle_rad(const Mat3& E, const Vec3& prev, const Vec3& cur) {
  const Vec3 n_cur = E * prev, n_prev = E.transpose() * cur;
  auto angle = [](const Vec3& bearing, const Vec3& normal) {
    const double n = normal.norm();
    return n > 0.0 ? std::asin(std::min(1.0, std::abs(bearing.dot(normal)) / n)) : 0.0;
  };
  return std::max(angle(cur, n_cur), angle(prev, n_prev));
}

EssentialRansacResult essential_ransac(std::span<const Vec3> prev, std::span<const Vec3> cur,
                                       const EssentialRansacOptions& options, std::mt19937& rng,
                                       std::vector<std::uint8_t>* inlier) {
  constexpr int kSample = 8;
  const int n = static_cast<int>(prev.size());
  inlier->assign(prev.size(), 1);
  EssentialRansacResult result;
  if (n < std::max(options.min_points, kSample)) {
    result.inliers = n;
    return result;
  }
  result.ran = true;
  const double s = std::sin(options.threshold_rad);
  const double sin2 = s * s;
  int best = -1;
  Mat3 best_E = Mat3::Zero();
  double needed = options.max_iterations;
  int it = 0;
  for (; it < options.max_iterations && it < needed; ++it) {
    int idx[kSample];
    for (int k = 0; k < kSample; ++k) {
      bool repeated = true;
      while (repeated) {
        idx[k] = static_cast<int>(rng() % static_cast<unsigned>(n));
        repeated = std::find(idx, idx + k, idx[k]) != idx + k;
      }
    }
    Mat9 M = Mat9::Zero();
    for (const int i : idx) {
      const Vec9 r = row_of(prev[i], cur[i]);
      M.noalias() += r * r.transpose();
    }
    const Mat3 E = fit(M);
    const int count = count_inliers(E, prev, cur, sin2, nullptr);
    if (count > best) {
      best = count;
      best_E = E;
      // Iterations for `confidence` of one all-inlier sample at this inlier ratio.
      const double w = static_cast<double>(count) / n;
      const double p_good = std::pow(w, kSample);
      needed = p_good >= 1.0 ? 0.0 : std::log(1.0 - options.confidence) / std::log(1.0 - std::max(p_good, 1e-12));
    }
  }
  // One refit on all inliers of the best hypothesis: less noisy than any 8-pair sample.
  Mat9 M = Mat9::Zero();
  for (int i = 0; i < n; ++i) {
    if (!is_inlier(best_E, prev[i], cur[i], sin2)) continue;
    const Vec9 r = row_of(prev[i], cur[i]);
    M.noalias() += r * r.transpose();
  }
  const Mat3 refit = fit(M);
  if (count_inliers(refit, prev, cur, sin2, nullptr) >= best) best_E = refit;
  result.E = best_E;
  result.inliers = count_inliers(best_E, prev, cur, sin2, inlier);
  result.iterations = it;
  return result;
}

}  // namespace sb::frontend
