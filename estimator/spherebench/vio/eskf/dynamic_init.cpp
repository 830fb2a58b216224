#include "spherebench/vio/eskf/dynamic_init.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "spherebench/core/common/error.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/vio/eskf/imu_propagator.h"
#include "spherebench/core/io/number_text.h"

namespace sb::eskf {
namespace {

using Mat36 = Eigen::Matrix<double, 3, 6>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// A landmark's rays must spread: the smallest to largest eigenvalue of Σ(I − d dᵀ), ~ sin² of
// the spread (1e-3: about 2°).
constexpr double kMinParallax = 1e-3;

std::string fmt(double v) { return format_significant(v, 3); }

// One observation as the linear system takes it: the ray direction d and the known part of the
// camera centre (α_k + R_k t_bc) in body 0, and Δt_k.
struct Ray {
  Vec3 d = Vec3::Zero();
  Vec3 c_known = Vec3::Zero();
  double dt = 0.0;
  double w = 1.0;  // 1 / the range: the rows' residual then is the sine of the angular error
};

// The rows of one observation: A X + B [v₀; g] = r with A = [d]×, B = −[d]×[Δt I, ½Δt² I],
// r = [d]× c_known.
void rows_of(const Ray& ray, Mat3* A, Mat36* B, Vec3* r) {
  *A = ray.w * skew(ray.d);
  B->leftCols<3>() = -ray.dt * *A;
  B->rightCols<3>() = -0.5 * ray.dt * ray.dt * *A;
  *r = *A * ray.c_known;
}

// Landmark blocks of the normal equations.
struct LandmarkBlock {
  Mat3 U = Mat3::Zero();
  Eigen::Matrix<double, 3, 6> W = Eigen::Matrix<double, 3, 6>::Zero();
  Vec3 u = Vec3::Zero();
  std::vector<Ray> rays;
};

}  // namespace

DynamicInitResult dynamic_initialize(const std::vector<ImuSample>& imu, const std::vector<DynamicInitFrame>& frames,
                                     const Rig& rig, const ImuNoise& noise, const DynamicInitOptions& o,
                                     const std::string& source) {
  const std::string need = " — the dynamic initialisation needs the rig to move (accelerate and turn) while it "
                           "tracks features over the first " + fmt(o.window_s) + " s";
  if (frames.empty()) throw InputError(source + ": dynamic initialisation: no frames");
  const TimeNs t0 = frames.front().t_ns;
  const auto window_ns = static_cast<TimeNs>(std::llround(o.window_s * 1e9));
  std::vector<const DynamicInitFrame*> used;
  for (const DynamicInitFrame& f : frames) {
    if (f.t_ns - t0 <= window_ns) used.push_back(&f);
  }
  if (static_cast<int>(used.size()) < o.min_frames) {
    throw InputError(source + ": dynamic initialisation: " + std::to_string(used.size()) + " frames in the first " +
                     fmt(o.window_s) + " s, at least " + std::to_string(o.min_frames) + " needed");
  }
  const TimeNs t_end = used.back()->t_ns;

  // IMU integration from the first frame with zero biases and zero gravity: R_k, α_k.
  ImuBuffer buffer;
  for (const ImuSample& s : imu) {
    if (s.t_ns + 100'000'000 >= t0 && s.t_ns <= t_end + 100'000'000) buffer.add(s, source);
  }
  if (buffer.empty() || buffer.first_ns() > t0 || buffer.last_ns() < t_end) {
    throw InputError(source + ": dynamic initialisation: the IMU does not cover the first " + fmt(o.window_s) +
                     " s of frames");
  }
  PropagatorOptions po;
  po.gravity_world = Vec3::Zero();
  const ImuPropagator propagator(noise, po);
  ImuState x;
  x.t_ns = t0;
  std::vector<Mat3> R(used.size());
  std::vector<Vec3> alpha(used.size());
  std::vector<double> dt(used.size());
  for (std::size_t k = 0; k < used.size(); ++k) {
    x = propagator.propagate(x, buffer, used[k]->t_ns);
    R[k] = x.R_world_body;
    alpha[k] = x.p_world;
    dt[k] = static_cast<double>(used[k]->t_ns - t0) * 1e-9;
  }

  // Rays per landmark id.
  std::vector<Transform> T_body_cam;
  for (const RigCamera& c : rig.cameras) T_body_cam.push_back(c.T_body_cam());
  std::map<int, LandmarkBlock> blocks;
  std::map<int, std::vector<std::size_t>> frames_of;
  for (std::size_t k = 0; k < used.size(); ++k) {
    for (const PixelObservation& ob : used[k]->observations) {
      if (ob.cam < 0 || ob.cam >= static_cast<int>(rig.cameras.size())) continue;
      Vec3 b;
      if (!rig.cameras[static_cast<std::size_t>(ob.cam)].camera.unproject(ob.uv_px, &b)) continue;
      const Transform& Tbc = T_body_cam[static_cast<std::size_t>(ob.cam)];
      Ray ray;
      ray.d = (R[k] * Tbc.linear() * b).normalized();
      ray.c_known = alpha[k] + R[k] * Tbc.translation();
      ray.dt = dt[k];
      blocks[ob.id].rays.push_back(ray);
      std::vector<std::size_t>& fk = frames_of[ob.id];
      if (fk.empty() || fk.back() != k) fk.push_back(k);
    }
  }

  // Landmarks with enough frames and parallax only.
  std::vector<int> kept;
  int observations = 0;
  for (auto& [id, blk] : blocks) {
    if (static_cast<int>(frames_of[id].size()) < o.min_observations) continue;
    Mat3 U = Mat3::Zero();
    for (const Ray& ray : blk.rays) U += Mat3::Identity() - ray.d * ray.d.transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(U);
    if (!(eig.eigenvalues()(0) >= kMinParallax * eig.eigenvalues()(2))) continue;
    kept.push_back(id);
    observations += static_cast<int>(blk.rays.size());
  }
  if (static_cast<int>(kept.size()) < o.min_landmarks) {
    throw InputError(source + ": dynamic initialisation: " + std::to_string(kept.size()) +
                     " landmarks seen in at least " + std::to_string(o.min_observations) +
                     " frames with parallax, at least " + std::to_string(o.min_landmarks) + " needed" + need);
  }
  // The normal equations with the landmarks eliminated, for the rays' current weights.
  Mat6 N = Mat6::Zero();
  Vec6 n = Vec6::Zero();
  const auto accumulate = [&] {
    N.setZero();
    n.setZero();
    for (const int id : kept) {
      LandmarkBlock& blk = blocks[id];
      blk.U.setZero();
      blk.W.setZero();
      blk.u.setZero();
      for (const Ray& ray : blk.rays) {
        Mat3 A;
        Mat36 B;
        Vec3 r;
        rows_of(ray, &A, &B, &r);
        blk.U += A.transpose() * A;
        blk.W += A.transpose() * B;
        blk.u += A.transpose() * r;
        N += B.transpose() * B;
        n += B.transpose() * r;
      }
      const Mat3 U_inv = blk.U.inverse();
      N -= blk.W.transpose() * U_inv * blk.W;
      n -= blk.W.transpose() * U_inv * blk.u;
    }
  };
  // Unit weights first (the residual in metres: far points dominate), then each ray weighted by
  // 1 / its range from the last solution, twice: the residual becomes angular, as the noise is.
  for (int pass = 0; pass < 3; ++pass) {
    accumulate();
    if (pass == 2) break;
    const Vec6 x_pass = N.ldlt().solve(n);
    for (const int id : kept) {
      LandmarkBlock& blk = blocks[id];
      const Vec3 X = blk.U.ldlt().solve(blk.u - blk.W * x_pass);
      for (Ray& ray : blk.rays) {
        const Vec3 c = ray.c_known + x_pass.head<3>() * ray.dt + 0.5 * x_pass.tail<3>() * ray.dt * ray.dt;
        ray.w = 1.0 / std::max((X - c).norm(), 0.1);
      }
    }
  }
  // The linear solution is biased towards zero velocity by the noise in the ray directions (they
  // are the regressors: errors in variables, about 40 % at 1 px). Gauss–Newton on the angular
  // residual — the tangent-plane components of the predicted unit ray u = (X − c_k)/‖X − c_k‖
  // against d — from it, the landmarks eliminated per 3×3 block as above.
  Vec6 xs = N.ldlt().solve(n);
  std::map<int, Vec3> X;
  for (const int id : kept) {
    const LandmarkBlock& blk = blocks[id];
    X[id] = blk.U.ldlt().solve(blk.u - blk.W * xs);
  }
  Mat6 H = Mat6::Zero();
  const auto tangent_basis = [](const Vec3& d) {
    const Vec3 a = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    Eigen::Matrix<double, 3, 2> Bd;
    Bd.col(0) = d.cross(a).normalized();
    Bd.col(1) = d.cross(Bd.col(0));
    return Bd;
  };
  double rss = 0.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    H.setZero();
    Vec6 b = Vec6::Zero();
    rss = 0.0;
    struct Block {
      Mat3 U = Mat3::Zero();
      Eigen::Matrix<double, 3, 6> W = Eigen::Matrix<double, 3, 6>::Zero();
      Vec3 u = Vec3::Zero();
    };
    std::vector<Block> lm(kept.size());
    for (std::size_t j = 0; j < kept.size(); ++j) {
      const LandmarkBlock& blk = blocks[kept[j]];
      const Vec3& Xj = X[kept[j]];
      for (const Ray& ray : blk.rays) {
        const Vec3 c = ray.c_known + xs.head<3>() * ray.dt + 0.5 * xs.tail<3>() * ray.dt * ray.dt;
        const Vec3 delta = Xj - c;
        const double rho = delta.norm();
        if (!(rho > 1e-6)) continue;
        const Vec3 u = delta / rho;
        const Eigen::Matrix<double, 3, 2> Bd = tangent_basis(ray.d);
        const Eigen::Vector2d r = -Bd.transpose() * u;  // 0 − the predicted tangent components
        const Eigen::Matrix<double, 2, 3> JX = Bd.transpose() * (Mat3::Identity() - u * u.transpose()) / rho;
        Eigen::Matrix<double, 2, 6> Jx;
        Jx.leftCols<3>() = -ray.dt * JX;
        Jx.rightCols<3>() = -0.5 * ray.dt * ray.dt * JX;
        lm[j].U += JX.transpose() * JX;
        lm[j].W += JX.transpose() * Jx;
        lm[j].u += JX.transpose() * r;
        H += Jx.transpose() * Jx;
        b += Jx.transpose() * r;
        rss += r.squaredNorm();
      }
    }
    Mat6 S = H;
    Vec6 sb = b;
    for (const Block& l : lm) {
      const Mat3 U_inv = (l.U + 1e-12 * Mat3::Identity()).inverse();
      S -= l.W.transpose() * U_inv * l.W;
      sb -= l.W.transpose() * U_inv * l.u;
    }
    const Vec6 dx = S.ldlt().solve(sb);
    xs += dx;
    for (std::size_t j = 0; j < kept.size(); ++j) {
      X[kept[j]] += (lm[j].U + 1e-12 * Mat3::Identity()).ldlt().solve(lm[j].u - lm[j].W * dx);
    }
    H = S;
    if (dx.norm() < 1e-9) break;
  }
  const Vec3 g_free = xs.tail<3>();
  const double g_norm = g_free.norm();
  if (!(std::abs(g_norm - o.gravity_mps2) <= 0.1 * o.gravity_mps2)) {
    throw InputError(source + ": dynamic initialisation: the alignment's gravity is " + fmt(g_norm) +
                     " m/s^2, not " + fmt(o.gravity_mps2) + " within 10 % (" + std::to_string(kept.size()) +
                     " landmarks, " + std::to_string(observations) + " observations)" + need);
  }
  // Gravity scaled to its known magnitude; the velocity as estimated with it.
  const Vec3 g = g_free * (o.gravity_mps2 / g_norm);
  const Vec3 v0 = xs.head<3>();
  // Each observation carries 2 residuals; unknowns: 6 + 3 per landmark.
  const double dof = std::max(1.0, 2.0 * observations - 6.0 - 3.0 * static_cast<double>(kept.size()));
  const double sigma2 = rss / dof;
  const Mat6 cov = sigma2 * H.ldlt().solve(Mat6::Identity());
  DynamicInitResult out;
  out.frames = static_cast<int>(used.size());
  out.landmarks = static_cast<int>(kept.size());
  out.observations = observations;
  out.gravity_norm_unconstrained_mps2 = g_norm;
  out.residual_rms_deg = std::sqrt(rss / std::max(1, observations)) * 180.0 / 3.14159265358979;
  if (!(out.residual_rms_deg <= o.max_residual_deg)) {
    throw InputError(source + ": dynamic initialisation: the alignment's RMS residual is " +
                     fmt(out.residual_rms_deg) + " deg, above " + fmt(o.max_residual_deg) +
                     " deg: the IMU and the images disagree (" + std::to_string(kept.size()) + " landmarks, " +
                     std::to_string(observations) + " observations)");
  }
  ImuState& s = out.state;
  s.t_ns = t0;
  s.R_world_body = Eigen::Quaterniond::FromTwoVectors(g.normalized(), -Vec3::UnitZ()).toRotationMatrix();
  s.v_world = s.R_world_body * v0;
  // P0. Tilt: the direction of g, δθ ≈ ĝ × δg / |g| in body 0, its component along g (yaw) the
  // gauge; floors of 0.5° and 0.05 m/s cover what the linear model leaves out (the biases).
  const Vec3 g_hat = g.normalized();
  const Mat3 C = skew(g_hat) / o.gravity_mps2;
  const double tilt_floor = 0.5 * 3.14159265358979 / 180.0, v_floor = 0.05;
  Mat15& P = out.P0;
  P.block<3, 3>(kTheta, kTheta) = C * cov.bottomRightCorner<3, 3>() * C.transpose() +
                                  tilt_floor * tilt_floor * (Mat3::Identity() - g_hat * g_hat.transpose()) +
                                  1e-8 * g_hat * g_hat.transpose();
  P.block<3, 3>(kPos, kPos) = 1e-8 * Mat3::Identity();
  P.block<3, 3>(kVel, kVel) = s.R_world_body * cov.topLeftCorner<3, 3>() * s.R_world_body.transpose() +
                              v_floor * v_floor * Mat3::Identity();
  P.block<3, 3>(kBa, kBa) = o.accel_bias_prior_mps2 * o.accel_bias_prior_mps2 * Mat3::Identity();
  P.block<3, 3>(kBg, kBg) = o.gyro_bias_prior_radps * o.gyro_bias_prior_radps * Mat3::Identity();
  return out;
}

}  // namespace sb::eskf
