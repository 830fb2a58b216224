#include "spherebench/vio/eskf/bearing_measurement.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "spherebench/core/geometry/so3.h"

namespace sb::eskf {

Mat32 tangent_basis(const Vec3& z) {
  // The axis least aligned with z seeds the basis.
  const Vec3 a = std::abs(z.x()) < 0.6 ? Vec3::UnitX() : (std::abs(z.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  const Vec3 b1 = (a - a.dot(z) * z).normalized();
  const Vec3 b2 = z.cross(b1);
  Mat32 B;
  B.col(0) = b1;
  B.col(1) = b2;
  return B;
}

bool make_bearing_observation(const Camera& camera, int cam, const Vec2& uv_px, double sigma_px,
                              BearingObservation* out) {
  Vec3 b;
  Mat32 J;
  if (!camera.unproject_from_image(uv_px, &b, &J)) return false;
  out->cam = cam;
  out->z_cam = b.normalized();
  out->cov_z = sigma_px * sigma_px * J * J.transpose();
  out->sigma_rad = std::sqrt(0.5 * out->cov_z.trace());
  return out->sigma_rad > 0.0 && std::isfinite(out->sigma_rad);
}

bool predict_point_cam(const Mat3& R_wb, const Vec3& p_wb, const Transform& T_bc, const Vec3& p_world,
                       Vec3* p_body, Vec3* p_cam) {
  *p_body = R_wb.transpose() * (p_world - p_wb);
  *p_cam = T_bc.linear().transpose() * (*p_body - T_bc.translation());
  return p_cam->norm() > 1e-9;
}

Eigen::MatrixXd bearing_noise(const BearingObservation& obs, ResidualForm form) {
  if (form == ResidualForm::tangent_2d) {
    const Mat32 B = tangent_basis(obs.z_cam);
    return B.transpose() * obs.cov_z * B;
  }
  const double radial = obs.sigma_rad * obs.sigma_rad;
  return obs.cov_z + radial * obs.z_cam * obs.z_cam.transpose();
}

bool bearing_residual(const BearingObservation& obs, ResidualForm form, const Mat3& R_wb, const Vec3& p_wb,
                      const Transform& T_bc, const Vec3& p_world, Eigen::VectorXd* r, Eigen::MatrixXd* H_pose,
                      Eigen::MatrixXd* H_point) {
  Vec3 p_body, p_cam;
  if (!predict_point_cam(R_wb, p_wb, T_bc, p_world, &p_body, &p_cam)) return false;
  const double d = p_cam.norm();
  const Vec3 zhat = p_cam / d;
  const Mat3 Jb = (Mat3::Identity() - zhat * zhat.transpose()) / d;  // ∂ẑ/∂p_cam (eq. 8, J_{p^C}^z)
  const Mat3 R_cb = T_bc.linear().transpose();
  const Mat3 R_cw = R_cb * R_wb.transpose();
  Eigen::Matrix<double, 3, 6> Hp;
  Hp.block<3, 3>(0, 0) = Jb * R_cb * skew(p_body);  // ∂ẑ/∂δθ: ∂p_body/∂δθ = [p_body]×
  Hp.block<3, 3>(0, 3) = -Jb * R_cw;                 // ∂ẑ/∂δp: ∂p_body/∂δp = −R_wbᵀ
  const Mat3 Hl = Jb * R_cw;                         // ∂ẑ/∂p_world
  const Vec3 r3 = obs.z_cam - zhat;
  if (form == ResidualForm::tangent_2d) {
    const Mat32 B = tangent_basis(obs.z_cam);
    *r = B.transpose() * r3;
    *H_pose = B.transpose() * Hp;
    *H_point = B.transpose() * Hl;
  } else {
    *r = r3;
    *H_pose = Hp;
    *H_point = Hl;
  }
  return true;
}

bool whitened_residual(const BearingObservation& obs, ResidualForm form, const Mat3& R_wb, const Vec3& p_wb,
                       const Transform& T_bc, const Vec3& p_world, WhitenedResidual* out) {
  // The same algebra as bearing_residual, in fixed-size matrices (this is the per-observation hot
  // path: no heap allocation).
  Vec3 p_body, p_cam;
  if (!predict_point_cam(R_wb, p_wb, T_bc, p_world, &p_body, &p_cam)) return false;
  const double d = p_cam.norm();
  const Vec3 zhat = p_cam / d;
  const Mat3 Jb = (Mat3::Identity() - zhat * zhat.transpose()) / d;
  const Mat3 JR_cb = Jb * T_bc.linear().transpose();
  const Mat3 JR_cw = JR_cb * R_wb.transpose();
  Eigen::Matrix<double, 3, 6> Hp;
  Hp.leftCols<3>() = JR_cb * skew(p_body);
  Hp.rightCols<3>() = -JR_cw;
  const Vec3 r3 = obs.z_cam - zhat;
  out->r.setZero();
  out->H_pose.setZero();
  out->H_point.setZero();
  // Whitening by the inverse Cholesky factor of R (a small triangular inverse, then plain
  // fixed-size products).
  if (form == ResidualForm::tangent_2d) {
    const Mat32 B = tangent_basis(obs.z_cam);
    const Eigen::LLT<Mat2> llt(B.transpose() * obs.cov_z * B);
    if (llt.info() != Eigen::Success) return false;
    const Mat23 Wt = llt.matrixL().solve(Mat2::Identity()) * B.transpose();
    out->rows = 2;
    out->r.head<2>().noalias() = Wt * r3;
    out->H_pose.topRows<2>().noalias() = Wt * Hp;
    out->H_point.topRows<2>().noalias() = Wt * JR_cw;
  } else {
    const Eigen::LLT<Mat3> llt(obs.cov_z + obs.sigma_rad * obs.sigma_rad * obs.z_cam * obs.z_cam.transpose());
    if (llt.info() != Eigen::Success) return false;
    const Mat3 Wt = llt.matrixL().solve(Mat3::Identity());
    out->rows = 3;
    out->r.noalias() = Wt * r3;
    out->H_pose.noalias() = Wt * Hp;
    out->H_point.noalias() = Wt * JR_cw;
  }
  // The angle between z and ẑ, as the chord |z − ẑ| (equal to the angle to 1e-4 relative below 3°,
  // and monotonic in it everywhere).
  out->angle_rad = r3.norm();
  return true;
}

}  // namespace sb::eskf
