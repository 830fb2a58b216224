// The spherical bearing measurement of a landmark from a pose clone (the paper's eqs. 7–8).
//
// A camera k observes landmark j at pixel uv; the measurement is its unit bearing z = π_k⁻¹(uv)
// in the camera frame, with covariance Σ_z = J_u Σ_uv J_uᵀ (J_u = ∂bearing/∂uv at that pixel):
// the pixel σ goes through each camera's own local angular resolution, never one global focal
// length (rigs are heterogeneous; fisheyes resolve differently at the centre and the rim).
//
// Prediction from the clone (R_world_body, p_world_body) and the extrinsics T_body_cam:
//   p_body = R_wbᵀ(p_world − p_wb),  p_cam = R_bcᵀ(p_body − t_bc),  ẑ = p_cam/‖p_cam‖
// Residual forms:
//   bearing_3d (the paper's): r = z − ẑ ∈ ℝ³. Σ_z has rank 2 (it lies in the tangent plane at z),
//     so the radial direction gets the mean tangential variance: R = Σ_z + σ̄² z zᵀ. The radial
//     component of r and of its Jacobian vanish to first order, so this adds no information;
//     a residual carries 2 degrees of freedom (the χ² gates count 2 per observation).
//   tangent_2d: r = Bᵀ(z − ẑ) with B an orthonormal 3×2 basis of the tangent plane at z, and
//     R = Bᵀ Σ_z B.
// Linearisation: r ≈ H_pose [δθ, δp] + H_point δp_world + n, with H the Jacobians of the predicted
// bearing ẑ (the EKF's H = ∂h/∂x; the paper's eq. 8 writes the same blocks with J_z^r = −I, i.e.
// as derivatives of −r). With J_b = ∂ẑ/∂p_cam = (I − ẑẑᵀ)/‖p_cam‖ (eq. 8's J_{p^C}^z) and the
// right/body-frame δθ of imu_state.h:
//   ∂ẑ/∂δθ = J_b R_bcᵀ [p_body]×,  ∂ẑ/∂δp = −J_b R_bcᵀ R_wbᵀ,  ∂ẑ/∂p_world = J_b R_bcᵀ R_wbᵀ
// (left-multiplied by Bᵀ in the 2-D form). Every function works for bearings at any angle from the
// optical axis, beyond 90° included.
#pragma once

#include "spherebench/core/camera/camera.h"
#include "spherebench/core/common/types.h"

namespace sb::eskf {

enum class ResidualForm { bearing_3d, tangent_2d };

// One observation, converted once from its pixel.
struct BearingObservation {
  int cam = 0;
  Vec3 z_cam = Vec3::UnitZ();       // unit bearing
  Mat3 cov_z = Mat3::Zero();        // Σ_z = J_u Σ_uv J_uᵀ (rank 2)
  double sigma_rad = 0.0;           // √(tr Σ_z / 2): the mean angular σ of this observation
};

// False when the pixel does not lift through the model (outside its domain or the image).
bool make_bearing_observation(const Camera& camera, int cam, const Vec2& uv_px, double sigma_px,
                              BearingObservation* out);

// The whitened linearisation of one observation: rows = 3 (bearing_3d) or 2 (tangent_2d).
// r_w = L⁻¹ r, H_pose_w = L⁻¹ ∂ẑ/∂[δθ, δp], H_point_w = L⁻¹ ∂ẑ/∂p_world, with R = L Lᵀ.
struct WhitenedResidual {
  int rows = 0;
  Eigen::Matrix<double, 3, 1> r;
  Eigen::Matrix<double, 3, 6> H_pose;
  Eigen::Matrix<double, 3, 3> H_point;
  double angle_rad = 0.0;  // |z − ẑ|: the angle between z and ẑ (chord; the paper's threshold uses it)
};

// The predicted point in the camera frame; false when it is at the camera centre.
bool predict_point_cam(const Mat3& R_world_body, const Vec3& p_world_body, const Transform& T_body_cam,
                       const Vec3& p_world, Vec3* p_body, Vec3* p_cam);

// Unwhitened residual and Jacobians (for tests and the joint-EKF reference).
bool bearing_residual(const BearingObservation& obs, ResidualForm form, const Mat3& R_world_body,
                      const Vec3& p_world_body, const Transform& T_body_cam, const Vec3& p_world,
                      Eigen::VectorXd* r, Eigen::MatrixXd* H_pose, Eigen::MatrixXd* H_point);
// The residual's covariance R in the given form.
Eigen::MatrixXd bearing_noise(const BearingObservation& obs, ResidualForm form);

// The whitened form of the above.
bool whitened_residual(const BearingObservation& obs, ResidualForm form, const Mat3& R_world_body,
                       const Vec3& p_world_body, const Transform& T_body_cam, const Vec3& p_world,
                       WhitenedResidual* out);

// An orthonormal basis of the plane orthogonal to the unit vector z (deterministic).
Mat32 tangent_basis(const Vec3& z);

}  // namespace sb::eskf
