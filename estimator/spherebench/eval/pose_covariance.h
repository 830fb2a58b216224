// Per-pose 6×6 covariances of a pose estimate, as the filter writes them for evaluation, and the
// file that carries them.
//
// The error state is [δθ_body, δp_world], in the convention stated in estimator/eval/metrics.h.
//
// File `pose_covariance.csv`: '#' comment lines, then one row per pose with 22 comma-separated
// fields: t_ns, then the 21 upper-triangle entries, row-major, of the covariance of
// [dtheta_body, dp_world] (P00 P01 … P05 P11 … P55). Timestamps strictly increase; every matrix
// must be symmetric positive definite (Cholesky succeeds). The writer prints shortest-round-trip
// doubles, so a symmetric matrix reads back bit for bit. Every violation is an InputError
// "<file>: line N: <what was expected>".
#pragma once

#include <filesystem>
#include <vector>

#include "spherebench/core/common/types.h"

namespace sb::eval {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct PoseCovariance {
  TimeNs t_ns = 0;
  Mat6 P_dtheta_dp = Mat6::Identity();  // order [δθ_body, δp_world]; rad², rad·m, m²
};

std::vector<PoseCovariance> read_pose_covariance_csv(const std::filesystem::path& file);
void write_pose_covariance_csv(const std::filesystem::path& file, const std::vector<PoseCovariance>& rows);

}  // namespace sb::eval
