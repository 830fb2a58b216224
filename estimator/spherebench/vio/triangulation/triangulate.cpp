#include "spherebench/vio/triangulation/triangulate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Bearings must be unit to this tolerance; anything further off is a caller bug, not noise.
constexpr double kUnitTolerance = 1e-6;
// The midpoint system is treated as singular below this ratio of its extreme eigenvalues
// (≈ θ²/2 for two rays θ apart, so ≈ 1.4e-6 rad of parallax).
constexpr double kSingularRatio = 1e-12;

// One observation in the form the residual needs, built on the fly (no storage per point).
struct Prepared {
  Mat3 R_cam_ref;
  Vec3 centre_ref;
  Vec3 bearing_cam;
  Vec3 bearing_ref;
  Mat32 basis;   // orthonormal, orthogonal to bearing_cam
  Mat2 L_inv;    // inverse Cholesky factor of basisᵀ Σ_b basis
};

// A fixed orthonormal basis of the plane orthogonal to b (unit): deterministic, continuous away
// from the switch between helper axes, which never matters because b is fixed per observation.
Mat32 tangent_basis(const Vec3& b) {
  Vec3 axis = Vec3::UnitX();
  const Vec3 a = b.cwiseAbs();
  if (a.y() <= a.x() && a.y() <= a.z()) {
    axis = Vec3::UnitY();
  } else if (a.z() <= a.x() && a.z() <= a.y()) {
    axis = Vec3::UnitZ();
  }
  const Vec3 t1 = b.cross(axis).normalized();
  const Vec3 t2 = b.cross(t1);
  Mat32 B;
  B.col(0) = t1;
  B.col(1) = t2;
  return B;
}

bool prepare(const TriangulationObservation& o, Prepared* p) {
  const Vec3& b = o.bearing_cam;
  if (!b.allFinite() || !(std::abs(b.norm() - 1.0) <= kUnitTolerance)) return false;
  if (!o.T_ref_cam.matrix().allFinite() || !o.bearing_cov.allFinite()) return false;
  const Mat3 R_ref_cam = o.T_ref_cam.linear();
  p->R_cam_ref = R_ref_cam.transpose();
  p->centre_ref = o.T_ref_cam.translation();
  p->bearing_cam = b;
  p->bearing_ref = R_ref_cam * b;
  p->basis = tangent_basis(b);
  const Mat2 S = p->basis.transpose() * o.bearing_cov * p->basis;
  const Mat2 S_sym = 0.5 * (S + S.transpose());
  const Eigen::LLT<Mat2> llt(S_sym);
  if (llt.info() != Eigen::Success) return false;
  const Mat2 L = llt.matrixL();
  if (!(L(0, 0) > 0.0) || !(L(1, 1) > 0.0)) return false;
  p->L_inv = L.inverse();
  return p->L_inv.allFinite();
}

bool residual_of(const Prepared& p, const Vec3& X, Vec2* r, Mat23* J) {
  const Vec3 q = p.R_cam_ref * (X - p.centre_ref);
  const double n = q.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return false;
  const Vec3 u = q / n;
  *r = p.L_inv * (p.basis.transpose() * (u - p.bearing_cam));
  if (J != nullptr) {
    // d u / d X = (I − u uᵀ)/‖q‖ · R_cam_ref.
    const Mat23 Bt = p.basis.transpose();
    const Mat23 BtP = Bt - (Bt * u) * u.transpose();
    *J = p.L_inv * BtP * p.R_cam_ref / n;
  }
  return true;
}

// Σ whitened ‖r‖² at X; +∞ where a residual is undefined or X is behind any ray (the angular
// residual wraps there, so such trial points must never look better than the current one).
double cost_at(std::span<const TriangulationObservation> obs, const Vec3& X) {
  double cost = 0.0;
  for (const TriangulationObservation& o : obs) {
    Prepared p;
    if (!prepare(o, &p)) return kInf;
    if (!(p.bearing_ref.dot(X - p.centre_ref) > 0.0)) return kInf;
    Vec2 r;
    if (!residual_of(p, X, &r, nullptr)) return kInf;
    cost += r.squaredNorm();
  }
  return cost;
}

// Normal equations H = Σ JᵀJ, g = Σ Jᵀr and the cost at X; false where a residual is undefined.
bool normal_equations(std::span<const TriangulationObservation> obs, const Vec3& X, Mat3* H,
                      Vec3* g, double* cost) {
  H->setZero();
  g->setZero();
  *cost = 0.0;
  for (const TriangulationObservation& o : obs) {
    Prepared p;
    if (!prepare(o, &p)) return false;
    Vec2 r;
    Mat23 J;
    if (!residual_of(p, X, &r, &J)) return false;
    *H += J.transpose() * J;
    *g += J.transpose() * r;
    *cost += r.squaredNorm();
  }
  return H->allFinite() && g->allFinite();
}

// Wilson–Hilferty approximation of the χ²(k) quantile at standard-normal quantile z.
double chi2_quantile(int k, double z) {
  if (std::isinf(z)) return z > 0.0 ? kInf : 0.0;
  const double kk = static_cast<double>(k);
  const double a = 2.0 / (9.0 * kk);
  const double t = 1.0 - a + z * std::sqrt(a);
  return kk * t * t * t;
}

// Largest angle between any two rays (reference frame).
double max_parallax(std::span<const TriangulationObservation> obs) {
  double best = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Vec3 bi = obs[i].T_ref_cam.linear() * obs[i].bearing_cam;
    for (std::size_t j = i + 1; j < obs.size(); ++j) {
      const Vec3 bj = obs[j].T_ref_cam.linear() * obs[j].bearing_cam;
      best = std::max(best, std::atan2(bi.cross(bj).norm(), bi.dot(bj)));
    }
  }
  return best;
}

// Index of the first observation whose ray does not have X in front, or -1; its depth in *depth.
int first_behind(std::span<const TriangulationObservation> obs, const Vec3& X, double* depth) {
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Vec3 b = obs[i].T_ref_cam.linear() * obs[i].bearing_cam;
    const double d = b.dot(X - obs[i].T_ref_cam.translation());
    if (!(d > 0.0)) {
      *depth = d;
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace

TriangulationObservation TriangulationObservation::with_angular_sigma(const Transform& T_ref_cam,
                                                                      const Vec3& bearing_cam,
                                                                      double sigma_rad) {
  TriangulationObservation o;
  o.T_ref_cam = T_ref_cam;
  o.bearing_cam = bearing_cam;
  o.bearing_cov = sigma_rad * sigma_rad * (Mat3::Identity() - bearing_cam * bearing_cam.transpose());
  return o;
}

std::optional<TriangulationObservation> observation_from_pixel(const Camera& camera,
                                                               const Transform& T_ref_cam,
                                                               const Vec2& uv_px,
                                                               const Mat2& uv_cov_px2) {
  Vec3 b;
  Mat32 J;
  if (!camera.unproject(uv_px, &b, &J)) return std::nullopt;
  TriangulationObservation o;
  o.T_ref_cam = T_ref_cam;
  o.bearing_cam = b;
  o.bearing_cov = J * uv_cov_px2 * J.transpose();
  return o;
}

std::optional<TriangulationObservation> observation_from_pixel(const Camera& camera,
                                                               const Transform& T_ref_cam,
                                                               const Vec2& uv_px, double sigma_px) {
  return observation_from_pixel(camera, T_ref_cam, uv_px, sigma_px * sigma_px * Mat2::Identity());
}

std::string_view to_string(TriangulationStatus status) {
  switch (status) {
    case TriangulationStatus::kOk: return "ok";
    case TriangulationStatus::kTooFewObservations: return "too few observations";
    case TriangulationStatus::kInvalidInput: return "invalid observation";
    case TriangulationStatus::kInsufficientParallax: return "insufficient parallax";
    case TriangulationStatus::kBehindCamera: return "point behind a camera";
    case TriangulationStatus::kDepthOutOfRange: return "depth out of range";
    case TriangulationStatus::kNotConverged: return "Gauss-Newton did not converge";
    case TriangulationStatus::kChi2TooLarge: return "residual chi2 too large";
  }
  return "unknown";
}

std::string describe(const TriangulationResult& r, const TriangulationOptions& opt) {
  std::ostringstream os;
  os << to_string(r.status);
  switch (r.status) {
    case TriangulationStatus::kOk:
      os << ": depth " << r.depth_m << " ± " << r.depth_sigma_m << " m, chi2 " << r.chi2 << " ("
         << r.dof << " dof), " << r.iterations << " iterations";
      break;
    case TriangulationStatus::kTooFewObservations: os << ": need at least 2"; break;
    case TriangulationStatus::kInvalidInput:
      os << ": observation " << r.failed_observation
         << " has a non-unit or non-finite bearing or a covariance that is not positive on its "
            "tangent plane";
      break;
    case TriangulationStatus::kInsufficientParallax:
      os << ": largest ray angle " << r.gate_value * 180.0 / std::numbers::pi << " deg < "
         << opt.min_parallax_rad * 180.0 / std::numbers::pi << " deg";
      break;
    case TriangulationStatus::kBehindCamera:
      os << ": depth " << r.gate_value << " m along observation " << r.failed_observation;
      break;
    case TriangulationStatus::kDepthOutOfRange:
      os << ": depth " << r.gate_value << " m along observation " << r.failed_observation
         << " outside [" << opt.min_depth_m << ", " << opt.max_depth_m << "]";
      break;
    case TriangulationStatus::kNotConverged:
      os << ": relative step " << r.gate_value << " after " << r.iterations << " iterations (tol "
         << opt.step_tolerance << ")";
      break;
    case TriangulationStatus::kChi2TooLarge:
      os << ": chi2 " << r.gate_value << " > " << r.chi2_threshold << " (" << r.dof << " dof)";
      break;
  }
  return os.str();
}

bool triangulate_midpoint(std::span<const TriangulationObservation> obs, Vec3* point_ref) {
  if (obs.size() < 2) return false;
  Mat3 A = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (const TriangulationObservation& o : obs) {
    const Vec3 b = (o.T_ref_cam.linear() * o.bearing_cam).normalized();
    const Mat3 P = Mat3::Identity() - b * b.transpose();
    A += P;
    rhs += P * o.T_ref_cam.translation();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(A, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  const Vec3 ev = eig.eigenvalues();  // ascending
  if (!(ev(0) > kSingularRatio * ev(2))) return false;
  *point_ref = A.ldlt().solve(rhs);
  return point_ref->allFinite();
}

bool triangulation_residual(const TriangulationObservation& observation, const Vec3& point_ref,
                            Vec2* residual, Mat23* d_residual_d_point) {
  Prepared p;
  if (!prepare(observation, &p)) return false;
  return residual_of(p, point_ref, residual, d_residual_d_point);
}

TriangulationResult triangulate(std::span<const TriangulationObservation> obs,
                                const TriangulationOptions& opt) {
  TriangulationResult res;
  const int n = static_cast<int>(obs.size());
  if (n < 2) {
    res.status = TriangulationStatus::kTooFewObservations;
    res.gate_value = n;
    return res;
  }
  for (int i = 0; i < n; ++i) {
    Prepared p;
    if (!prepare(obs[i], &p)) {
      res.status = TriangulationStatus::kInvalidInput;
      res.failed_observation = i;
      return res;
    }
  }
  res.dof = 2 * n - 3;
  res.chi2_threshold = chi2_quantile(res.dof, opt.chi2_gate_z);

  // Parallax gate, then the closed-form midpoint.
  res.parallax_rad = max_parallax(obs);
  if (!(res.parallax_rad >= opt.min_parallax_rad)) {
    res.status = TriangulationStatus::kInsufficientParallax;
    res.gate_value = res.parallax_rad;
    return res;
  }
  Vec3 X;
  if (!triangulate_midpoint(obs, &X)) {
    res.status = TriangulationStatus::kInsufficientParallax;
    res.gate_value = res.parallax_rad;
    return res;
  }
  {
    double d = 0.0;
    const int behind = first_behind(obs, X, &d);
    if (behind >= 0) {
      res.status = TriangulationStatus::kBehindCamera;
      res.failed_observation = behind;
      res.gate_value = d;
      res.point_ref = X;
      return res;
    }
  }

  // Gauss-Newton with backtracking.
  const Vec3 c0 = obs[0].T_ref_cam.translation();
  bool converged = false;
  double last_rel_step = kInf;
  Mat3 H;
  Vec3 g;
  double cost = 0.0;
  for (int it = 0; it < opt.max_iterations; ++it) {
    res.iterations = it + 1;
    if (!normal_equations(obs, X, &H, &g, &cost)) break;
    const Eigen::LDLT<Mat3> ldlt(H);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) break;
    const Vec3 step = -ldlt.solve(g);
    if (!step.allFinite()) break;
    const double scale = (X - c0).norm();
    const double tol = opt.step_tolerance * scale;
    last_rel_step = step.norm() / scale;
    if (step.norm() <= tol) {
      X += step;
      converged = true;
      break;
    }
    double t = 1.0;
    bool accepted = false;
    for (int h = 0; h <= opt.max_step_halvings; ++h, t *= 0.5) {
      if (t * step.norm() <= tol) {
        // No step down to the tolerance lowers the cost: the cost is at its rounding floor and X
        // is stationary to within the tolerance.
        converged = true;
        break;
      }
      const Vec3 trial = X + t * step;
      if (cost_at(obs, trial) < cost) {
        X = trial;
        accepted = true;
        break;
      }
    }
    if (converged || !accepted) break;
  }

  // Uncertainty at the final point (also filled for the later gates, for diagnostics).
  res.point_ref = X;
  if (normal_equations(obs, X, &H, &g, &cost)) {
    const Eigen::LDLT<Mat3> ldlt(H);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
      res.point_cov = ldlt.solve(Mat3::Identity());
      res.point_cov = 0.5 * (res.point_cov + res.point_cov.transpose());
    } else {
      converged = false;
    }
    res.chi2 = cost;
  } else {
    converged = false;
  }
  const Vec3 b0 = obs[0].T_ref_cam.linear() * obs[0].bearing_cam;
  res.depth_m = b0.dot(X - c0);
  res.depth_sigma_m = std::sqrt(std::max(0.0, b0.dot(res.point_cov * b0)));
  res.inverse_depth = 1.0 / res.depth_m;
  res.inverse_depth_sigma = res.depth_sigma_m * res.inverse_depth * res.inverse_depth;

  if (!converged) {
    res.status = TriangulationStatus::kNotConverged;
    res.gate_value = last_rel_step;
    return res;
  }
  {
    double d = 0.0;
    const int behind = first_behind(obs, X, &d);
    if (behind >= 0) {
      res.status = TriangulationStatus::kBehindCamera;
      res.failed_observation = behind;
      res.gate_value = d;
      return res;
    }
  }
  for (int i = 0; i < n; ++i) {
    const Vec3 b = obs[i].T_ref_cam.linear() * obs[i].bearing_cam;
    const double d = b.dot(X - obs[i].T_ref_cam.translation());
    if (!(d >= opt.min_depth_m && d <= opt.max_depth_m)) {
      res.status = TriangulationStatus::kDepthOutOfRange;
      res.failed_observation = i;
      res.gate_value = d;
      return res;
    }
  }
  if (!(res.chi2 <= res.chi2_threshold)) {
    res.status = TriangulationStatus::kChi2TooLarge;
    res.gate_value = res.chi2;
    return res;
  }
  res.status = TriangulationStatus::kOk;
  return res;
}

}  // namespace sb
