#include "spherebench/vio/triangulation/triangulate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "spherebench/core/common/chi2.h"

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

// The observations taking part: use[i] != 0 (every one when `use` is empty).
bool used(std::span<const std::uint8_t> use, std::size_t i) { return use.empty() || use[i] != 0; }

// Σ whitened ‖r‖² at X; +∞ where a residual is undefined or, with `in_front_only`, X is behind any
// ray (the angular residual wraps there, so such trial points must never look better than a
// current point that is in front of every ray).
double cost_at(std::span<const TriangulationObservation> obs, std::span<const std::uint8_t> use,
               const Vec3& X, bool in_front_only = true) {
  double cost = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!used(use, i)) continue;
    const TriangulationObservation& o = obs[i];
    Prepared p;
    if (!prepare(o, &p)) return kInf;
    if (in_front_only && !(p.bearing_ref.dot(X - p.centre_ref) > 0.0)) return kInf;
    Vec2 r;
    if (!residual_of(p, X, &r, nullptr)) return kInf;
    cost += r.squaredNorm();
  }
  return cost;
}

// Normal equations H = Σ JᵀJ, g = Σ Jᵀr and the cost at X; false where a residual is undefined.
bool normal_equations(std::span<const TriangulationObservation> obs,
                      std::span<const std::uint8_t> use, const Vec3& X, Mat3* H, Vec3* g,
                      double* cost) {
  H->setZero();
  g->setZero();
  *cost = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!used(use, i)) continue;
    const TriangulationObservation& o = obs[i];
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

// The gate's threshold: the exact χ²(dof) quantile, +∞ when the gate is off (probability ≥ 1).
double chi2_gate(int dof, double probability) {
  if (!(probability < 1.0)) return kInf;
  return chi2_quantile(probability, static_cast<double>(dof));
}

// Largest angle between any two rays (reference frame).
double max_parallax(std::span<const TriangulationObservation> obs, std::span<const std::uint8_t> use) {
  double best = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!used(use, i)) continue;
    const Vec3 bi = obs[i].T_ref_cam.linear() * obs[i].bearing_cam;
    for (std::size_t j = i + 1; j < obs.size(); ++j) {
      if (!used(use, j)) continue;
      const Vec3 bj = obs[j].T_ref_cam.linear() * obs[j].bearing_cam;
      best = std::max(best, std::atan2(bi.cross(bj).norm(), bi.dot(bj)));
    }
  }
  return best;
}

// Index of the first observation whose ray does not have X in front, or -1; its depth in *depth.
int first_behind(std::span<const TriangulationObservation> obs, std::span<const std::uint8_t> use,
                 const Vec3& X, double* depth) {
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!used(use, i)) continue;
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

bool triangulate_midpoint(std::span<const TriangulationObservation> obs, Vec3* point_ref,
                          std::span<const std::uint8_t> use) {
  std::size_t n = 0;
  Mat3 A = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!used(use, i)) continue;
    ++n;
    const TriangulationObservation& o = obs[i];
    const Vec3 b = (o.T_ref_cam.linear() * o.bearing_cam).normalized();
    const Mat3 P = Mat3::Identity() - b * b.transpose();
    A += P;
    rhs += P * o.T_ref_cam.translation();
  }
  if (n < 2) return false;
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

namespace {

// Gauss-Newton with backtracking from X over the used observations; false when it did not converge.
bool refine(std::span<const TriangulationObservation> obs, std::span<const std::uint8_t> use,
            const TriangulationOptions& opt, const Vec3& c0, Vec3* X_io, TriangulationResult* res,
            double* last_rel_step) {
  Vec3& X = *X_io;
  Mat3 H;
  Vec3 g;
  double cost = 0.0;
  for (int it = 0; it < opt.max_iterations; ++it) {
    ++res->iterations;
    if (!normal_equations(obs, use, X, &H, &g, &cost)) return false;
    const Eigen::LDLT<Mat3> ldlt(H);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
    const Vec3 step = -ldlt.solve(g);
    if (!step.allFinite()) return false;
    const double scale = (X - c0).norm();
    const double tol = opt.step_tolerance * scale;
    *last_rel_step = step.norm() / scale;
    if (step.norm() <= tol) {
      X += step;
      return true;
    }
    // From a point behind some ray (a midpoint pulled by an outlier) the in-front guard would refuse
    // every step; there the plain cost decides until the point is in front of every ray.
    const bool in_front = std::isfinite(cost_at(obs, use, X));
    double t = 1.0;
    bool accepted = false;
    for (int h = 0; h <= opt.max_step_halvings; ++h, t *= 0.5) {
      if (t * step.norm() <= tol) {
        // No step down to the tolerance lowers the cost: the cost is at its rounding floor and X
        // is stationary to within the tolerance.
        return true;
      }
      const Vec3 trial = X + t * step;
      if (cost_at(obs, use, trial, in_front) < cost) {
        X = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted) return false;
  }
  return false;
}

// The used observation with the largest whitened residual norm at X, or -1; its norm in *worst.
int worst_observation(std::span<const TriangulationObservation> obs, std::span<const std::uint8_t> use,
                      const Vec3& X, double* worst) {
  int worst_i = -1;
  *worst = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!used(use, i)) continue;
    Vec2 r;
    if (!triangulation_residual(obs[i], X, &r)) return static_cast<int>(i);
    const double e = r.norm();
    if (e > *worst) {
      *worst = e;
      worst_i = static_cast<int>(i);
    }
  }
  return worst_i;
}

// A start that outliers cannot pull: the midpoint of the pair of used observations (with enough
// parallax, the point in front of both) that the most used observations agree with to within
// outlier_sigma; `use` is narrowed to those. The plain midpoint of all rays is no such start: the
// rays of a small rig leave from nearly one place, so one wrong ray drags the least-squares point
// towards the camera centres, where every residual is large. Exhaustive over the pairs (n ≤ a few
// dozen in practice) and so deterministic. False when no pair qualifies.
bool consensus_start(std::span<const TriangulationObservation> obs, std::span<std::uint8_t> use,
                     const TriangulationOptions& opt, Vec3* X, int* kept) {
  const std::size_t n = obs.size();
  int best = 1;
  Vec3 best_X = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (use[i] == 0) continue;
    const Vec3 bi = obs[i].T_ref_cam.linear() * obs[i].bearing_cam;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (use[j] == 0) continue;
      const Vec3 bj = obs[j].T_ref_cam.linear() * obs[j].bearing_cam;
      if (!(std::atan2(bi.cross(bj).norm(), bi.dot(bj)) >= opt.min_parallax_rad)) continue;
      std::array<TriangulationObservation, 2> pair{obs[i], obs[j]};
      Vec3 Xp;
      if (!triangulate_midpoint(pair, &Xp)) continue;
      if (!(bi.dot(Xp - obs[i].T_ref_cam.translation()) > 0.0) ||
          !(bj.dot(Xp - obs[j].T_ref_cam.translation()) > 0.0)) {
        continue;
      }
      int agree = 0;
      for (std::size_t k = 0; k < n; ++k) {
        if (use[k] == 0) continue;
        Vec2 r;
        if (triangulation_residual(obs[k], Xp, &r) && r.norm() <= opt.outlier_sigma) ++agree;
      }
      if (agree > best) {
        best = agree;
        best_X = Xp;
      }
    }
  }
  if (best < 2) return false;
  *kept = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (use[k] == 0) continue;
    Vec2 r;
    const bool agrees = triangulation_residual(obs[k], best_X, &r) && r.norm() <= opt.outlier_sigma;
    use[k] = agrees ? 1 : 0;
    *kept += agrees ? 1 : 0;
  }
  *X = best_X;
  return true;
}

}  // namespace

TriangulationResult triangulate(std::span<const TriangulationObservation> obs,
                                const TriangulationOptions& opt, std::span<std::uint8_t> inlier,
                                const Vec3* initial_point_ref) {
  TriangulationResult res;
  const int n_all = static_cast<int>(obs.size());
  if (!inlier.empty() && inlier.size() != obs.size()) {
    throw std::invalid_argument("triangulate: the inlier mask must have one entry per observation");
  }
  // The mask of kept observations: the caller's, else a stack buffer (a heap one past 128).
  std::array<std::uint8_t, 128> local{};
  std::vector<std::uint8_t> heap;
  std::span<std::uint8_t> use = inlier;
  if (use.empty()) {
    if (obs.size() <= local.size()) {
      use = std::span<std::uint8_t>(local.data(), obs.size());
    } else {
      heap.resize(obs.size());
      use = heap;
    }
  }
  std::fill(use.begin(), use.end(), std::uint8_t{1});
  if (n_all < 2) {
    res.status = TriangulationStatus::kTooFewObservations;
    res.gate_value = n_all;
    return res;
  }
  for (int i = 0; i < n_all; ++i) {
    Prepared p;
    if (!prepare(obs[i], &p)) {
      res.status = TriangulationStatus::kInvalidInput;
      res.failed_observation = i;
      return res;
    }
  }
  int n = n_all;

  // Parallax gate, then the closed-form midpoint (or the caller's starting point).
  res.parallax_rad = max_parallax(obs, use);
  if (!(res.parallax_rad >= opt.min_parallax_rad)) {
    res.status = TriangulationStatus::kInsufficientParallax;
    res.gate_value = res.parallax_rad;
    return res;
  }
  Vec3 X;
  if (initial_point_ref != nullptr && initial_point_ref->allFinite()) {
    X = *initial_point_ref;
  } else if (!triangulate_midpoint(obs, &X, use)) {
    res.status = TriangulationStatus::kInsufficientParallax;
    res.gate_value = res.parallax_rad;
    return res;
  }
  // Without outlier rejection a midpoint behind a camera is final; with it, the offending ray is
  // usually the outlier, which the loop below drops.
  const bool drop_outliers = std::isfinite(opt.outlier_sigma);
  if (!drop_outliers) {
    double d = 0.0;
    const int behind = first_behind(obs, use, X, &d);
    if (behind >= 0) {
      res.status = TriangulationStatus::kBehindCamera;
      res.failed_observation = behind;
      res.gate_value = d;
      res.point_ref = X;
      return res;
    }
  }

  // Gauss-Newton; with outlier rejection, the worst observation beyond outlier_sigma is dropped
  // (whether or not GN converged with it) and the point re-solved from the midpoint of the rest.
  const Vec3 c0 = obs[0].T_ref_cam.translation();
  double last_rel_step = kInf;
  bool converged = false;
  bool consensus_tried = false;
  for (;;) {
    converged = refine(obs, use, opt, c0, &X, &res, &last_rel_step);
    if (!drop_outliers) break;
    double worst = 0.0;
    const int w = worst_observation(obs, use, X, &worst);
    if (w < 0 || worst <= opt.outlier_sigma) break;
    if (!consensus_tried) {
      // An outlier is present: restart from the pair most observations agree with, then keep
      // dropping worst-first from there.
      consensus_tried = true;
      int kept = 0;
      if (consensus_start(obs, use, opt, &X, &kept)) {
        res.outliers_dropped += n - kept;
        n = kept;
        res.parallax_rad = max_parallax(obs, use);
        if (!(res.parallax_rad >= opt.min_parallax_rad)) {
          res.status = TriangulationStatus::kInsufficientParallax;
          res.gate_value = res.parallax_rad;
          return res;
        }
        continue;
      }
    }
    use[static_cast<std::size_t>(w)] = 0;
    ++res.outliers_dropped;
    if (--n < 2) {
      res.status = TriangulationStatus::kTooFewObservations;
      res.gate_value = n;
      return res;
    }
    res.parallax_rad = max_parallax(obs, use);
    if (!(res.parallax_rad >= opt.min_parallax_rad) || !triangulate_midpoint(obs, &X, use)) {
      res.status = TriangulationStatus::kInsufficientParallax;
      res.gate_value = res.parallax_rad;
      return res;
    }
  }
  res.dof = 2 * n - 3;
  res.chi2_threshold = chi2_gate(res.dof, opt.chi2_gate_probability);

  // Uncertainty at the final point (also filled for the later gates, for diagnostics).
  res.point_ref = X;
  Mat3 H;
  Vec3 g;
  double cost = 0.0;
  if (normal_equations(obs, use, X, &H, &g, &cost)) {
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
  std::size_t first = 0;
  while (!used(use, first)) ++first;
  const Vec3 b0 = obs[first].T_ref_cam.linear() * obs[first].bearing_cam;
  res.depth_m = b0.dot(X - obs[first].T_ref_cam.translation());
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
    const int behind = first_behind(obs, use, X, &d);
    if (behind >= 0) {
      res.status = TriangulationStatus::kBehindCamera;
      res.failed_observation = behind;
      res.gate_value = d;
      return res;
    }
  }
  for (int i = 0; i < n_all; ++i) {
    if (!used(use, static_cast<std::size_t>(i))) continue;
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
