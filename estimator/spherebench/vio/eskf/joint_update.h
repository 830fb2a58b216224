// The reference the Schur-complement update is checked and benchmarked against: the same whitened
// rows applied by a standard EKF (Joseph form, R = I) to the joint state [x; l_1 … l_M] with the
// landmarks in it — each with the prior covariance Λ₀⁻¹ of its LandmarkSystem, centred at its
// linearisation point — after which the landmarks are marginalised (their rows and columns
// dropped). For a linear-Gaussian model this is the exact posterior, so the Schur update must agree
// with it to rounding (schur_update.h). It costs O((n + 3M)³) instead of O(n³ + M).
#pragma once

#include <vector>

#include "spherebench/vio/eskf/schur_update.h"

namespace sb::eskf {

struct JointUpdateResult {
  VecX dx;                          // correction of the n filter states
  MatX P;                           // their posterior covariance (landmarks marginalised)
  std::vector<Vec3> p_world;        // landmark posteriors
  std::vector<Mat3> cov_world;
};

// P: n × n covariance of the filter state whose clone block starts at column clone_offset; every
// system must have an invertible prior_information.
JointUpdateResult joint_state_update(const MatX& P, int clone_offset, const std::vector<LandmarkSystem>& systems);

}  // namespace sb::eskf
