// Rigid transforms from calibration matrices. Published calibrations print rotations with 9–16
// digits, so RᵀR − I is up to ~1e-9 (HILTI 2022) and Rᵀ is not exactly R⁻¹. Geometry that maps back
// and forth (panorama remaps, triangulation, the filter) uses the nearest rotation instead.
#pragma once

#include <Eigen/SVD>

#include "spherebench/core/common/types.h"

namespace sb {

// The rotation closest to M in the Frobenius norm: U·diag(1, 1, det(UVᵀ))·Vᵀ from M = U S Vᵀ.
inline Mat3 nearest_rotation(const Mat3& M) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// T with its rotation block replaced by the nearest rotation; the translation is kept.
inline Transform nearest_rigid(const Transform& T) {
  Transform out = Transform::Identity();
  out.linear() = nearest_rotation(T.linear());
  out.translation() = T.translation();
  return out;
}

}  // namespace sb
