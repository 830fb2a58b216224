// The Schur-complement EKF update (SchurVINS, the paper's eqs. 9–10).
//
// Each landmark j contributes whitened rows r ≈ H_x δx_c + H_l δl + n (n ~ N(0, I)), where δx_c
// are the pose clones' errors ([δθ_i, δp_i], 6 each) and δl the landmark's. Its normal equations
//   [A_j  W_j] [δx_c]   [b_j]      A_j = H_xᵀH_x, W_j = H_xᵀH_l, V_j = H_lᵀH_l (+ Λ₀ prior),
//   [W_jᵀ V_j] [δl  ] = [g_j]      b_j = H_xᵀr,   g_j = H_lᵀr
// are reduced by eliminating δl: A' = Σ_j (A_j − W_j V_j⁻¹ W_jᵀ), b' = Σ_j (b_j − W_j V_j⁻¹ g_j).
// b' = A' δx_c + ñ with Cov(ñ) = A' is the equivalent measurement on the clones. A' has a gauge null
// space (the window's global position and yaw are unobservable from vision alone), so it is never
// inverted: A' = U Λ Uᵀ, keeping the eigenvalues λ > ε·λ_max, gives the well-posed measurement
//   r_eq = Λ^{-½} Uᵀ b',  H_eq = Λ^{½} Uᵀ,  R_eq = I,
// applied by a Joseph-form EKF update on the full state. The landmarks then follow by
// back-substitution: δl_j = V_j⁻¹(g_j − W_jᵀ δx_c), Σ_l = V_j⁻¹ + V_j⁻¹ W_jᵀ P_cc⁺ W_j V_j⁻¹.
// With no landmark prior (Λ₀ = 0) this equals the MSCKF null-space projection of the same rows.
//
// The per-landmark χ² gate uses the same quantities (Woodbury identity, no null-space basis):
//   χ²_j = (rᵀr − g_jᵀV_j⁻¹g_j) − b'_jᵀ (P_cc⁻¹ + A'_j)⁻¹ b'_j
// which is r_oᵀ(H_o P_cc H_oᵀ + I)⁻¹ r_o for the null-space-projected rows r_o, H_o; its degrees of
// freedom are the observations' 2 each minus the landmark's 3.
#pragma once

#include <vector>

#include "spherebench/vio/eskf/bearing_measurement.h"
#include "spherebench/vio/eskf/imu_state.h"

namespace sb::eskf {

// One landmark's whitened rows: observation i is clone `clone[i]` (0-based window slot).
struct LandmarkSystem {
  int id = 0;
  Vec3 p_world = Vec3::Zero();          // linearisation point
  std::vector<int> clone;               // per observation
  std::vector<WhitenedResidual> rows;   // per observation
  Mat3 prior_information = Mat3::Zero();  // Λ₀ at p_world (zero: a flat prior)
};

// The reduced blocks of one landmark, in the compact coordinates of the clones it is observed in:
// slot i of the window is block k where slots[k] == i (A', b', W vanish outside those clones).
struct EliminatedLandmark {
  int id = 0;
  Vec3 p_world = Vec3::Zero();
  std::vector<int> slots;  // the window slots it is observed in, sorted
  Mat3 V_inv = Mat3::Zero();
  MatX W;             // 6|S| × 3
  Vec3 g = Vec3::Zero();
  MatX A_reduced;     // 6|S| × 6|S|: A_j − W V⁻¹ Wᵀ
  VecX b_reduced;     // 6|S|: b_j − W V⁻¹ g
  double rr_reduced = 0.0;  // rᵀr − gᵀV⁻¹g
  int dof = 0;        // 2·observations − 3
};

// Reduces one landmark (its rows name window slots < num_clones); false when V is not
// invertible (the rows do not fix the point: no parallax). *out's matrices keep their storage.
bool eliminate_landmark(const LandmarkSystem& sys, int num_clones, EliminatedLandmark* out);
// A' += A'_j and b' += b'_j in window coordinates (6N).
void accumulate(const EliminatedLandmark& e, MatX* A, VecX* b);

// χ²_j of an eliminated landmark against the clones' prior covariance, given P_cc⁻¹ (6N).
double landmark_chi2(const EliminatedLandmark& e, const MatX& P_cc_inv);
// The same, exactly, from the marginal covariance of the landmark's own clones only: P_ss_inv is
// the inverse of P_cc restricted to e.slots (A'_j is zero outside them, and the marginal is all
// the gate needs), so the system is 6|S|. `workspace` avoids an allocation per landmark.
double landmark_chi2_on_slots(const EliminatedLandmark& e, const MatX& P_ss_inv, MatX* workspace = nullptr);
// Gathers the rows/columns of `slots` (6 each) from a clone-space matrix.
MatX gather_slots(const MatX& M, const std::vector<int>& slots);

struct EquivalentMeasurement {
  MatX H;       // rank × 6N
  VecX r;       // rank
  int rank = 0;
};

// The eigen-decomposed equivalent measurement of (A', b'); eigenvalues ≤ rel_eps·λ_max are dropped.
EquivalentMeasurement equivalent_measurement(const MatX& A, const VecX& b, double rel_eps = 1e-10);

// Joseph-form EKF update with R = I: H acts on the state columns [col_offset, col_offset + H.cols()).
// Returns δx; P is updated in place and symmetrised.
VecX joseph_update(const EquivalentMeasurement& m, int col_offset, MatX* P);

// Back-substitution of a landmark after the clone update δx_c (6N) with the updated P_cc.
void back_substitute(const EliminatedLandmark& e, const VecX& dx_clones, const MatX& P_cc, Vec3* p_world,
                     Mat3* cov_world);

}  // namespace sb::eskf
