// Multi-view triangulation of one point from unit bearings: the project's one triangulator, used
// for cross-camera depth initialisation in a multi-camera rig (Sphere-VIO, Parallel Unit 3) and for
// the filter's landmark initialisation from its pose clones. Conventions: T_a_b maps b-coordinates
// into a (p_a = T_a_b · p_b); each observation carries the camera pose T_ref_cam in a common
// reference frame (the body, or the world for the filter), a unit bearing b in the camera frame and
// its covariance Σ_b (only the projection on b's tangent plane is used, so a rank-2 J Σ_uv Jᵀ and an
// isotropic σ²·I both work). Nothing divides by z: cameras may look any angle apart and bearings may
// lie > 90° off an axis. Angles are in radians, depths in metres.
// The point X (in the reference frame) is first found in closed form as the midpoint solution
// argmin Σ‖(I − b bᵀ)(X − c)‖² with b = R_ref_cam·b_cam and c the camera centre (or starts from a
// given initial point), then refined by Gauss-Newton on the angular error
// r = Bᵀ(normalize(R_cam_ref(X − c)) − b), B a 3x2 orthonormal basis of b's tangent plane, whitened
// by L⁻¹ with L Lᵀ = Bᵀ Σ_b B. GN is parametrised by X itself (Cartesian, not inverse depth): the
// first-order σ_ρ is invariant under reparametrisation at the optimum, so inverse depth would only
// change the GN path, and the depth gate (≤ max_depth) keeps the Cartesian normal equations well
// conditioned. Each step is backtracked (halved) until the cost falls; iteration stops, converged,
// when ‖ΔX‖ ≤ step_tolerance · ‖X − c₀‖ (or when backtracking reaches that length without lowering
// the cost: the rounding floor), else after max_iterations.
// Outliers (optional, outlier_sigma finite): after convergence the observation with the largest
// whitened residual ‖r‖ is dropped while that exceeds outlier_sigma, and the point re-solved from
// the remaining ones, worst first, one at a time; the inlier mask says which were kept.
// Gates, each reported as a TriangulationStatus with the offending observation and measured value:
// too few / invalid observations; insufficient parallax (largest angle between any two rays below
// min_parallax_rad, or a singular midpoint system); a point behind a camera (b·R_cam_ref(X − c) ≤ 0
// for the midpoint or the refined point, any observation); depth along any observation's ray
// outside [min_depth_m, max_depth_m]; GN not converged; whitened χ² above the exact χ²(2N − 3)
// quantile at chi2_gate_probability (common/chi2.h). Uncertainty: Σ_X = (Σ JᵀJ)⁻¹ of the whitened
// residuals at the solution; depth d = b₀ᵀ(X − c₀) along the first kept observation's ray
// (reference frame), σ_d² = b₀ᵀ Σ_X b₀, ρ = 1/d, σ_ρ = σ_d / d². The per-point path allocates
// nothing for up to 128 observations: they arrive as a span and everything inside is fixed-size
// Eigen. Deterministic.
#pragma once

#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "spherebench/core/camera/camera.h"
#include "spherebench/core/common/types.h"

namespace sb {

struct TriangulationObservation {
  Transform T_ref_cam = Transform::Identity();  // camera pose in the reference frame
  Vec3 bearing_cam = Vec3::UnitZ();             // unit bearing in the camera frame
  Mat3 bearing_cov = Mat3::Zero();              // of bearing_cam (rad²); zero is rejected

  // Isotropic angular noise σ (rad): Σ_b = σ²(I − b bᵀ).
  static TriangulationObservation with_angular_sigma(const Transform& T_ref_cam,
                                                     const Vec3& bearing_cam, double sigma_rad);
};

// Observation of pixel uv in `camera` (pose T_ref_cam): bearing from Camera::unproject and
// Σ_b = J Σ_uv Jᵀ with J = d(bearing)/d(uv) at that pixel — the camera's local angular resolution.
// nullopt where the pixel cannot be lifted. The pixel is not required to lie inside the image.
std::optional<TriangulationObservation> observation_from_pixel(const Camera& camera,
                                                               const Transform& T_ref_cam,
                                                               const Vec2& uv_px,
                                                               const Mat2& uv_cov_px2);
std::optional<TriangulationObservation> observation_from_pixel(const Camera& camera,
                                                               const Transform& T_ref_cam,
                                                               const Vec2& uv_px, double sigma_px);

struct TriangulationOptions {
  double min_parallax_rad = std::numbers::pi / 180.0;  // 1°: largest angle between two rays
  double min_depth_m = 0.1;                            // along every observation's ray
  double max_depth_m = 100.0;
  int max_iterations = 20;         // GN iterations
  double step_tolerance = 1e-12;   // converged when ‖ΔX‖ ≤ step_tolerance · ‖X − c₀‖
  int max_step_halvings = 30;      // backtracking per GN iteration
  // The χ² gate: reject above the χ²(2N − 3) quantile at this probability; 1 disables the gate.
  double chi2_gate_probability = 0.999;
  // Observations whose whitened residual norm exceeds this many σ are dropped (worst first) and
  // the point re-solved; +∞ keeps every observation.
  double outlier_sigma = std::numeric_limits<double>::infinity();
};

enum class TriangulationStatus : std::uint8_t {
  kOk,
  kTooFewObservations,    // fewer than 2
  kInvalidInput,          // non-unit / non-finite bearing, or Σ_b not positive on the tangent plane
  kInsufficientParallax,  // largest ray angle < min_parallax_rad, or singular midpoint system
  kBehindCamera,          // midpoint or refined point not in front of some ray
  kDepthOutOfRange,       // depth along some ray outside [min_depth_m, max_depth_m]
  kNotConverged,          // GN hit max_iterations, or no step along its direction lowered the cost
  kChi2TooLarge,          // whitened residual χ² above the gate
};

// Short reason, e.g. "insufficient parallax".
std::string_view to_string(TriangulationStatus status);

struct TriangulationResult {
  TriangulationStatus status = TriangulationStatus::kInvalidInput;
  // For per-observation gates (invalid input, behind, depth) the offending index, else -1.
  int failed_observation = -1;
  // The measured value of the gate that failed: parallax (rad), depth (m), χ², ‖ΔX‖/‖X − c₀‖.
  double gate_value = std::numeric_limits<double>::quiet_NaN();

  // Valid when status == kOk; for the later gates (behind, depth, not converged, χ²) they hold
  // the estimate that failed, for diagnostics.
  Vec3 point_ref = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Mat3 point_cov = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());  // m²
  double depth_m = std::numeric_limits<double>::quiet_NaN();          // along the first ray
  double depth_sigma_m = std::numeric_limits<double>::quiet_NaN();
  double inverse_depth = std::numeric_limits<double>::quiet_NaN();    // 1/m
  double inverse_depth_sigma = std::numeric_limits<double>::quiet_NaN();
  double parallax_rad = 0.0;  // largest angle between any two rays
  double chi2 = std::numeric_limits<double>::quiet_NaN();  // Σ whitened ‖r‖² at point_ref
  double chi2_threshold = std::numeric_limits<double>::quiet_NaN();
  int dof = 0;         // 2N − 3, N the observations kept
  int iterations = 0;  // GN iterations run (over all re-solves)
  int outliers_dropped = 0;

  bool ok() const { return status == TriangulationStatus::kOk; }
};

// Human-readable reason with the numbers ("depth 150.2 m along observation 0 outside [0.1, 100]").
// Allocates; for logs, not for the per-point path.
std::string describe(const TriangulationResult& result, const TriangulationOptions& options = {});

// `inlier`, when not empty, must have one entry per observation and receives 1 for the kept ones;
// `initial_point_ref`, when given, replaces the midpoint as the starting point (e.g. the previous
// estimate of a landmark).
TriangulationResult triangulate(std::span<const TriangulationObservation> observations,
                                const TriangulationOptions& options = {},
                                std::span<std::uint8_t> inlier = {},
                                const Vec3* initial_point_ref = nullptr);

// The closed-form midpoint solution alone (reference frame) over the observations whose `use`
// entry is non-zero (all when `use` is empty); false where the 3x3 system is singular (all rays
// parallel) or fewer than two observations.
bool triangulate_midpoint(std::span<const TriangulationObservation> observations, Vec3* point_ref,
                          std::span<const std::uint8_t> use = {});

// Whitened angular residual of one observation at X (reference frame) and, on request, its
// analytic Jacobian d r / d X. False where X coincides with the camera centre or Σ_b is not
// positive on the tangent plane. Exposed for testing and for callers that stack residuals.
bool triangulation_residual(const TriangulationObservation& observation, const Vec3& point_ref,
                            Vec2* residual, Mat23* d_residual_d_point = nullptr);

}  // namespace sb
