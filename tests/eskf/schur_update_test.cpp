// The Schur-complement update against its exact references: a joint EKF with the landmarks in the
// state (then marginalised), the MSCKF null-space projection, the χ² gate's Woodbury form against
// its explicit form, and the gauge null space of the vision-only equivalent information.
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "spherebench/core/common/counter_rng.h"
#include "spherebench/vio/eskf/joint_update.h"
#include "spherebench/vio/eskf/schur_update.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/test_paths.h"

namespace sb::eskf {
namespace {

constexpr int kClones = 4;
constexpr int kOffset = kImuDim;  // clones follow the IMU block
constexpr int kN = kImuDim + kCloneDim * kClones;

struct Problem {
  MatX P;
  std::vector<LandmarkSystem> systems;
};

// The seeker rig at 4 clones 0.25 m apart; `landmarks` points 2–8 m around, observed by every
// camera that sees them (1 px noise on the bearings), linearised at points off by ~5 cm.
Problem make_problem(int landmarks, double prior_information) {
  const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  std::vector<Mat3> R(kClones);
  std::vector<Vec3> p(kClones);
  for (int i = 0; i < kClones; ++i) {
    R[i] = so3_exp(Vec3(0.02 * i, -0.03 * i, 0.1 * i));
    p[i] = Vec3(0.25 * i, 0.05 * i * i, 0.02 * i);
  }
  Problem out;
  // A random SPD covariance with correlations: L Lᵀ + small diagonal, scaled to ~1e-4.
  MatX L(kN, kN);
  for (int r = 0; r < kN; ++r)
    for (int c = 0; c < kN; ++c) L(r, c) = 1e-2 * standard_normal(3, 1, static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(c));
  out.P = L * L.transpose() / kN + 1e-6 * MatX::Identity(kN, kN);
  for (int j = 0; j < landmarks; ++j) {
    const auto n = [&](std::uint64_t lane) { return standard_normal(7, 2, static_cast<std::uint64_t>(j), lane); };
    const Vec3 dir = Vec3(n(0), n(1), 0.3 * n(2)).normalized();
    const Vec3 p_true = Vec3(0.4, 0.0, 0.0) + (2.0 + 6.0 * uniform_open01(counter_hash(7, 3, static_cast<std::uint64_t>(j), 0))) * dir;
    LandmarkSystem sys;
    sys.id = j;
    sys.p_world = p_true + 0.05 * Vec3(n(3), n(4), n(5));
    sys.prior_information = prior_information * Mat3::Identity();
    for (int i = 0; i < kClones; ++i) {
      for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
        const Transform T_bc = rig.cameras[k].T_body_cam();
        Vec3 p_body, p_cam;
        predict_point_cam(R[i], p[i], T_bc, p_true, &p_body, &p_cam);
        Vec2 uv;
        if (!rig.cameras[k].camera.project_to_image(p_cam, &uv)) continue;
        uv += Vec2(n(10 + 2 * (4 * i + k)), n(11 + 2 * (4 * i + k)));
        BearingObservation obs;
        if (!make_bearing_observation(rig.cameras[k].camera, static_cast<int>(k), uv, 1.0, &obs)) continue;
        WhitenedResidual w;
        if (!whitened_residual(obs, ResidualForm::bearing_3d, R[i], p[i], T_bc, sys.p_world, &w)) continue;
        sys.clone.push_back(i);
        sys.rows.push_back(w);
      }
    }
    if (sys.rows.size() >= 3) out.systems.push_back(sys);
  }
  return out;
}

double rel(const MatX& a, const MatX& b) { return (a - b).norm() / b.norm(); }

struct SchurResult {
  VecX dx;
  MatX P;
  std::vector<Vec3> p_world;
  std::vector<Mat3> cov;
};

SchurResult schur(const Problem& pr, double rel_eps) {
  MatX A = MatX::Zero(kCloneDim * kClones, kCloneDim * kClones);
  VecX b = VecX::Zero(kCloneDim * kClones);
  std::vector<EliminatedLandmark> eliminated;
  for (const LandmarkSystem& s : pr.systems) {
    EliminatedLandmark e;
    EXPECT_TRUE(eliminate_landmark(s, kClones, &e));
    accumulate(e, &A, &b);
    eliminated.push_back(e);
  }
  SchurResult out;
  out.P = pr.P;
  out.dx = joseph_update(equivalent_measurement(A, b, rel_eps), kOffset, &out.P);
  for (const EliminatedLandmark& e : eliminated) {
    Vec3 p;
    Mat3 c;
    back_substitute(e, out.dx.tail(kCloneDim * kClones), out.P.bottomRightCorner(kCloneDim * kClones, kCloneDim * kClones), &p, &c);
    out.p_world.push_back(p);
    out.cov.push_back(c);
  }
  return out;
}

TEST(SchurUpdate, EqualsTheJointStateEkfWithTheLandmarksMarginalised) {
  const Problem pr = make_problem(40, 1e-2);  // landmark prior σ = 10 m
  ASSERT_GT(pr.systems.size(), 20u);
  const SchurResult s = schur(pr, 1e-15);
  const JointUpdateResult j = joint_state_update(pr.P, kOffset, pr.systems);
  double worst_l = 0.0, worst_lc = 0.0;
  for (std::size_t i = 0; i < s.p_world.size(); ++i) {
    worst_l = std::max(worst_l, (s.p_world[i] - j.p_world[i]).norm() / (j.p_world[i] - pr.systems[i].p_world).norm());
    worst_lc = std::max(worst_lc, rel(s.cov[i], j.cov_world[i]));
  }
  std::printf("[ figures ] %zu landmarks: dx %.2e, P %.2e, landmark correction %.2e, landmark covariance %.2e "
              "(relative differences)\n",
              pr.systems.size(), rel(s.dx, j.dx), rel(s.P, j.P), worst_l, worst_lc);
  // To 1e-9. Both are exact for the linearised model; what is left is rounding in
  // systems of condition ~1e6–1e8.
  EXPECT_LT(rel(s.dx, j.dx), 1e-9);
  EXPECT_LT(rel(s.P, j.P), 1e-9);
  EXPECT_LT(worst_l, 1e-9);
  EXPECT_LT(worst_lc, 1e-9);
}

// The MSCKF reference: project each landmark's rows on the left null space of its H_l, stack,
// and do a plain EKF update.
void msckf(const Problem& pr, VecX* dx, MatX* P_out) {
  std::vector<MatX> Hs;
  std::vector<VecX> rs;
  int rows = 0;
  for (const LandmarkSystem& s : pr.systems) {
    int m = 0;
    for (const WhitenedResidual& w : s.rows) m += w.rows;
    MatX Hx = MatX::Zero(m, kN), Hl(m, 3);
    VecX r(m);
    int row = 0;
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
      const WhitenedResidual& w = s.rows[i];
      Hx.block(row, kOffset + kCloneDim * s.clone[i], w.rows, kCloneDim) = w.H_pose.topRows(w.rows);
      Hl.middleRows(row, w.rows) = w.H_point.topRows(w.rows);
      r.segment(row, w.rows) = w.r.head(w.rows);
      row += w.rows;
    }
    const Eigen::HouseholderQR<MatX> qr(Hl);
    const MatX Q = qr.householderQ() * MatX::Identity(m, m);
    const MatX N = Q.rightCols(m - 3);
    Hs.push_back(N.transpose() * Hx);
    rs.push_back(N.transpose() * r);
    rows += m - 3;
  }
  MatX H(rows, kN);
  VecX r(rows);
  int row = 0;
  for (std::size_t i = 0; i < Hs.size(); ++i) {
    H.middleRows(row, Hs[i].rows()) = Hs[i];
    r.segment(row, rs[i].size()) = rs[i];
    row += static_cast<int>(Hs[i].rows());
  }
  MatX S = H * pr.P * H.transpose();
  S.diagonal().array() += 1.0;
  const MatX K = Eigen::LLT<MatX>(S).solve(H * pr.P).transpose();
  *dx = K * r;
  const MatX IKH = MatX::Identity(kN, kN) - K * H;
  *P_out = IKH * pr.P * IKH.transpose() + K * K.transpose();
}

TEST(SchurUpdate, WithoutLandmarkPriorsEqualsTheMsckfNullSpaceProjection) {
  const Problem pr = make_problem(40, 0.0);
  const SchurResult s = schur(pr, 1e-12);
  VecX dx;
  MatX P;
  msckf(pr, &dx, &P);
  std::printf("[ figures ] vs MSCKF null-space projection: dx %.2e, P %.2e (relative)\n", rel(s.dx, dx), rel(s.P, P));
  EXPECT_LT(rel(s.dx, dx), 1e-9);
  EXPECT_LT(rel(s.P, P), 1e-9);
}

TEST(SchurUpdate, VisionOnlyInformationHasTheSixDimensionalGaugeNullSpace) {
  // Global translation and rotation of the window are unobservable from bearings alone; the rig's
  // metric baselines fix the scale, so exactly 6 eigenvalues vanish.
  const Problem pr = make_problem(40, 0.0);
  MatX A = MatX::Zero(kCloneDim * kClones, kCloneDim * kClones);
  for (const LandmarkSystem& sys : pr.systems) {
    EliminatedLandmark e;
    ASSERT_TRUE(eliminate_landmark(sys, kClones, &e));
    VecX unused = VecX::Zero(kCloneDim * kClones);
    accumulate(e, &A, &unused);
  }
  const Eigen::SelfAdjointEigenSolver<MatX> eig(A);
  const VecX& l = eig.eigenvalues();
  int null = 0;
  for (int i = 0; i < l.size(); ++i) null += l(i) < 1e-9 * l.maxCoeff() ? 1 : 0;
  std::printf("[ figures ] eigenvalues of A' / lambda_max: 6th %.1e, 7th %.1e\n", l(5) / l.maxCoeff(),
              l(6) / l.maxCoeff());
  EXPECT_EQ(null, 6);
}

TEST(SchurUpdate, EquivalentMeasurementDoesNotDependOnTheEigenvalueCutoff) {
  const Problem pr = make_problem(40, 0.0);
  const SchurResult a = schur(pr, 1e-12), b = schur(pr, 1e-8);
  // The kept spectrum is the same for both cut-offs (the gauge eigenvalues are ~1e-16 relative, the
  // smallest informative ones ~1e-5): the updates agree to rounding.
  EXPECT_LT(rel(a.dx, b.dx), 1e-12);
  EXPECT_LT(rel(a.P, b.P), 1e-12);
}

TEST(SchurUpdate, Chi2GateEqualsTheExplicitNullSpaceForm) {
  const Problem pr = make_problem(10, 0.0);
  const int nx = kCloneDim * kClones;
  const MatX P_cc = pr.P.bottomRightCorner(nx, nx);
  const MatX P_cc_inv = P_cc.ldlt().solve(MatX::Identity(nx, nx));
  double worst = 0.0;
  for (const LandmarkSystem& s : pr.systems) {
    EliminatedLandmark e;
    ASSERT_TRUE(eliminate_landmark(s, kClones, &e));
    const double woodbury = landmark_chi2(e, P_cc_inv);
    int m = 0;
    for (const WhitenedResidual& w : s.rows) m += w.rows;
    MatX Hx = MatX::Zero(m, nx), Hl(m, 3);
    VecX r(m);
    int row = 0;
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
      const WhitenedResidual& w = s.rows[i];
      Hx.block(row, kCloneDim * s.clone[i], w.rows, kCloneDim) = w.H_pose.topRows(w.rows);
      Hl.middleRows(row, w.rows) = w.H_point.topRows(w.rows);
      r.segment(row, w.rows) = w.r.head(w.rows);
      row += w.rows;
    }
    const MatX Q = Eigen::HouseholderQR<MatX>(Hl).householderQ() * MatX::Identity(m, m);
    const MatX N = Q.rightCols(m - 3);
    const MatX Ho = N.transpose() * Hx;
    const VecX ro = N.transpose() * r;
    MatX S = Ho * P_cc * Ho.transpose();
    S.diagonal().array() += 1.0;
    const double explicit_chi2 = ro.dot(S.ldlt().solve(ro));
    worst = std::max(worst, std::abs(woodbury - explicit_chi2) / explicit_chi2);
  }
  std::printf("[ figures ] chi2 gate, Woodbury vs explicit null-space form: %.2e relative\n", worst);
  // The gate from the marginal of the landmark's own clones is the same number.
  double worst_slots = 0.0;
  for (const LandmarkSystem& s : pr.systems) {
    EliminatedLandmark e;
    ASSERT_TRUE(eliminate_landmark(s, kClones, &e));
    const MatX P_ss = gather_slots(P_cc, e.slots);
    const double on_slots = landmark_chi2_on_slots(e, P_ss.inverse());
    worst_slots = std::max(worst_slots, std::abs(on_slots - landmark_chi2(e, P_cc_inv)) / landmark_chi2(e, P_cc_inv));
  }
  EXPECT_LT(worst_slots, 1e-9);
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace sb::eskf
