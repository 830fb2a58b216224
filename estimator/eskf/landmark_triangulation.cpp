#include "eskf/landmark_triangulation.h"

#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

namespace sb::eskf {
namespace {

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

bool linear_point(const std::vector<Ray>& rays, const std::vector<bool>& use, Vec3* p) {
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!use[i]) continue;
    const Vec3 d = rays[i].R_world_cam * rays[i].z_cam;
    const Mat3 M = Mat3::Identity() - d * d.transpose();
    A += M;
    b += M * rays[i].origin_world;
  }
  const Eigen::LDLT<Mat3> ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  *p = ldlt.solve(b);
  return p->allFinite();
}

void gauss_newton(const std::vector<Ray>& rays, const std::vector<bool>& use, int iterations, Vec3* p) {
  for (int it = 0; it < iterations; ++it) {
    Mat3 H = Mat3::Zero();
    Vec3 g = Vec3::Zero();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!use[i]) continue;
      const Mat3 R_cw = rays[i].R_world_cam.transpose();
      const Vec3 pc = R_cw * (*p - rays[i].origin_world);
      const double d = pc.norm();
      if (d < 1e-9) continue;
      const Vec3 zhat = pc / d;
      const Mat3 J = -(Mat3::Identity() - zhat * zhat.transpose()) / d * R_cw;  // ∂(z − ẑ)/∂p
      const double w = 1.0 / (rays[i].sigma_rad * rays[i].sigma_rad);
      const Vec3 r = rays[i].z_cam - zhat;
      H += w * J.transpose() * J;
      g += w * J.transpose() * r;
    }
    const Eigen::LDLT<Mat3> ldlt(H);
    if (ldlt.info() != Eigen::Success) return;
    const Vec3 step = -ldlt.solve(g);
    if (!step.allFinite()) return;
    *p += step;
    if (step.norm() < 1e-10 * (1.0 + p->norm())) return;
  }
}

}  // namespace

bool triangulate_rays(const std::vector<Ray>& rays, const RayTriangulationOptions& o, Vec3* p_world,
                      std::vector<bool>* inlier, const Vec3* initial_guess) {
  std::vector<bool>& use = *inlier;
  use.assign(rays.size(), true);
  int n_used = static_cast<int>(rays.size());
  if (n_used < 2) return false;
  Vec3 p;
  if (initial_guess != nullptr) {
    p = *initial_guess;
  } else if (!linear_point(rays, use, &p)) {
    return false;
  }
  for (;;) {
    gauss_newton(rays, use, o.iterations, &p);
    // The worst ray, in units of its σ.
    double worst = 0.0;
    std::size_t worst_i = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!use[i]) continue;
      const Vec3 pc = rays[i].R_world_cam.transpose() * (p - rays[i].origin_world);
      const double e = angle_between(rays[i].z_cam, pc) / rays[i].sigma_rad;
      if (e > worst) {
        worst = e;
        worst_i = i;
      }
    }
    if (worst <= o.outlier_sigma) break;
    use[worst_i] = false;
    if (--n_used < 2) return false;
    if (!linear_point(rays, use, &p)) return false;
  }
  // Parallax and depth.
  double parallax = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!use[i]) continue;
    const Vec3 di = p - rays[i].origin_world;
    const double depth = di.norm();
    const Vec3 ray = rays[i].R_world_cam * rays[i].z_cam;
    if (ray.dot(di) <= 0.0 || depth < o.min_depth_m || depth > o.max_depth_m) return false;
    for (std::size_t j = i + 1; j < rays.size(); ++j) {
      if (!use[j]) continue;
      parallax = std::max(parallax, angle_between(di, p - rays[j].origin_world));
    }
  }
  if (parallax < o.min_parallax_deg * std::numbers::pi / 180.0) return false;
  *p_world = p;
  return true;
}

}  // namespace sb::eskf
