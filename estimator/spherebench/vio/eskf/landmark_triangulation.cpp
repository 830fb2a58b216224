#include "spherebench/vio/eskf/landmark_triangulation.h"

#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

namespace sb::eskf {
namespace {

// The rays in the world frame: unit direction d = R_wc z and weight 1/σ².
struct WorldRay {
  Vec3 origin, dir;
  double weight;
};

bool linear_point(const std::vector<WorldRay>& rays, const std::vector<bool>& use, Vec3* p) {
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!use[i]) continue;
    const Mat3 M = Mat3::Identity() - rays[i].dir * rays[i].dir.transpose();
    A += M;
    b += M * rays[i].origin;
  }
  const Eigen::LDLT<Mat3> ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  *p = ldlt.solve(b);
  return p->allFinite();
}

// Gauss–Newton on r_i = d_i − u_i, u_i = (p − c_i)/ρ_i (the residual z − ẑ rotated into the world:
// same norm). With Π = I − u uᵀ, ∂u/∂p = Π/ρ, and Π is a projector, so JᵀJ = Π/ρ² and
// Jᵀr = −Π d/ρ (Π u = 0): a few flops per ray.
void gauss_newton(const std::vector<WorldRay>& rays, const std::vector<bool>& use, int iterations, Vec3* p) {
  for (int it = 0; it < iterations; ++it) {
    Mat3 H = Mat3::Zero();
    Vec3 g = Vec3::Zero();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!use[i]) continue;
      const Vec3 v = *p - rays[i].origin;
      const double rho = v.norm();
      if (rho < 1e-9) continue;
      const Vec3 u = v / rho;
      const Mat3 Pi = Mat3::Identity() - u * u.transpose();
      const double w = rays[i].weight;
      H += (w / (rho * rho)) * Pi;
      g -= (w / rho) * (Pi * rays[i].dir);
    }
    const Eigen::LDLT<Mat3> ldlt(H);
    if (ldlt.info() != Eigen::Success) return;
    const Vec3 step = -ldlt.solve(g);
    if (!step.allFinite()) return;
    *p += step;
    // Gauss–Newton converges quadratically here: stop once the step is far below the noise.
    if (step.norm() < 1e-9 * (1.0 + p->norm())) return;
  }
}

}  // namespace

bool triangulate_rays(const std::vector<Ray>& rays, const RayTriangulationOptions& o, Vec3* p_world,
                      std::vector<bool>* inlier, const Vec3* initial_guess) {
  std::vector<bool>& use = *inlier;
  use.assign(rays.size(), true);
  thread_local std::vector<WorldRay> world;
  world.clear();
  for (const Ray& r : rays) world.push_back({r.origin_world, r.R_world_cam * r.z_cam, 1.0 / (r.sigma_rad * r.sigma_rad)});
  int n_used = static_cast<int>(rays.size());
  if (n_used < 2) return false;
  Vec3 p;
  if (initial_guess != nullptr) {
    p = *initial_guess;
  } else if (!linear_point(world, use, &p)) {
    return false;
  }
  for (;;) {
    gauss_newton(world, use, o.iterations, &p);
    // The worst ray, in units of its σ.
    double worst = 0.0;
    std::size_t worst_i = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!use[i]) continue;
      // The angular residual as the chord |z − ẑ| (the angle to 1e-4 relative below 3°).
      const double e = (world[i].dir - (p - world[i].origin).normalized()).norm() / rays[i].sigma_rad;
      if (e > worst) {
        worst = e;
        worst_i = i;
      }
    }
    if (worst <= o.outlier_sigma) break;
    use[worst_i] = false;
    if (--n_used < 2) return false;
    if (!linear_point(world, use, &p)) return false;
  }
  // Depth, and parallax: the largest angle between two rays to the point, compared through its
  // cosine (no trigonometry per pair).
  thread_local std::vector<Vec3> to_point;
  to_point.clear();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!use[i]) continue;
    const Vec3 di = p - rays[i].origin_world;
    const double depth = di.norm();
    const Vec3 ray = rays[i].R_world_cam * rays[i].z_cam;
    if (ray.dot(di) <= 0.0 || depth < o.min_depth_m || depth > o.max_depth_m) return false;
    to_point.push_back(di / depth);
  }
  double min_cos = 1.0;
  for (std::size_t i = 0; i < to_point.size(); ++i)
    for (std::size_t j = i + 1; j < to_point.size(); ++j) min_cos = std::min(min_cos, to_point[i].dot(to_point[j]));
  if (min_cos > std::cos(o.min_parallax_deg * std::numbers::pi / 180.0)) return false;
  *p_world = p;
  return true;
}

}  // namespace sb::eskf
