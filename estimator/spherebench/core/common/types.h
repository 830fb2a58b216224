// Eigen aliases and time types shared by the whole estimator.
//
// Conventions (see README "Conventions"): SI units unless a name says otherwise, timestamps are
// int64 nanoseconds (`t_ns`), T_a_b maps b-coordinates into frame a (p_a = T_a_b * p_b).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace sb {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using VecX = Eigen::VectorXd;
// Rigid transform; T_a_b maps b-coordinates into a.
using Transform = Eigen::Isometry3d;

using TimeNs = std::int64_t;

}  // namespace sb
