// The spherical bearing measurement against numerical differentiation and against its own noise
// model: Jacobians of the predicted bearing w.r.t. the clone pose (right δθ, δp) and the landmark
// for every camera of every preset, bearings beyond 90° off-axis included, in both residual forms;
// and the whitened residual of pixel-noise samples has the χ² statistics the gates assume.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "spherebench/core/common/counter_rng.h"
#include "spherebench/vio/eskf/bearing_measurement.h"
#include "spherebench/core/geometry/so3.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/numeric_jacobian.h"
#include "support/test_paths.h"

namespace sb::eskf {
namespace {

struct Pose {
  Mat3 R_world_body;
  Vec3 p_world_body;
};

Pose test_pose() {
  return {so3_exp(Vec3(0.3, -0.2, 0.9)), Vec3(0.4, -0.3, 1.1)};
}

// World points seen by camera `cam` at off-axis angles up to the lens's reach (beyond 90° for the
// fisheyes), at 1.5–6 m.
std::vector<Vec3> points_for(const Camera& camera, const Pose& pose, const Transform& T_bc) {
  std::vector<Vec3> out;
  const double theta_max = std::min(camera.fov().max_half_angle_rad, camera.fov().model_max_angle_rad) - 0.02;
  for (double theta = 0.0; theta <= theta_max; theta += 0.15) {
    for (int j = 0; j < 6; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / 6.0 + theta;
      const Vec3 d(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
      Vec2 uv;
      if (!camera.project_to_image(d, &uv)) continue;
      const double range = 1.5 + 4.5 * (j / 5.0);
      const Vec3 p_cam = range * d;
      out.push_back(pose.R_world_body * (T_bc * p_cam) + pose.p_world_body);
    }
  }
  return out;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-12, b.norm());
}

void check_jacobians(ResidualForm form) {
  double worst = 0.0, widest_deg = 0.0;
  int checked = 0;
  for (const std::string& preset : rig_preset_names()) {
    const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), preset));
    for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
      const Camera& camera = rig.cameras[k].camera;
      const Transform T_bc = rig.cameras[k].T_body_cam();
      const Pose pose = test_pose();
      for (const Vec3& p_world : points_for(camera, pose, T_bc)) {
        // The measured bearing: the true one through a slightly different point (non-zero residual).
        Vec3 p_body, p_cam;
        ASSERT_TRUE(predict_point_cam(pose.R_world_body, pose.p_world_body, T_bc, p_world, &p_body, &p_cam));
        Vec2 uv;
        ASSERT_TRUE(camera.project_to_image(p_cam, &uv));
        BearingObservation obs;
        if (!make_bearing_observation(camera, static_cast<int>(k), uv, 1.0, &obs)) continue;
        obs.z_cam = (obs.z_cam + Vec3(1e-3, -2e-3, 1.5e-3)).normalized();
        Eigen::VectorXd r;
        Eigen::MatrixXd Hp, Hl;
        ASSERT_TRUE(bearing_residual(obs, form, pose.R_world_body, pose.p_world_body, T_bc, p_world, &r, &Hp, &Hl));
        // ẑ = z − r as a function of the 9 perturbations [δθ, δp, δp_world].
        auto zhat = [&](const Eigen::Matrix<double, 9, 1>& d, Eigen::Matrix<double, 3, 1>* out) {
          const Mat3 R = pose.R_world_body * so3_exp(d.head<3>());
          Eigen::VectorXd rr;
          Eigen::MatrixXd a, b;
          if (!bearing_residual(obs, form, R, pose.p_world_body + d.segment<3>(3), T_bc, p_world + d.tail<3>(), &rr,
                                &a, &b)) {
            return false;
          }
          out->setZero();
          out->head(rr.size()) = -rr;  // ∂ẑ = −∂r
          return true;
        };
        bool ok = false;
        // Step 1e-6: central-difference truncation ~h²·|f'''| ≈ 1e-12 and round-off ~1e-16/1e-6 = 1e-10,
        // both well below the 1e-6 contract (points are ≥ 1.5 m away, so f''' is O(1)).
        const Eigen::Matrix<double, 3, 9> J =
            test::numeric_jacobian<3, 9>(zhat, Eigen::Matrix<double, 9, 1>::Zero(), 1e-6, &ok);
        ASSERT_TRUE(ok);
        const int m = static_cast<int>(r.size());
        Eigen::MatrixXd analytic(m, 9);
        analytic << Hp, Hl;
        worst = std::max(worst, relative_error(analytic, J.topRows(m)));
        const double off_axis = std::acos(std::clamp(p_cam.normalized().z(), -1.0, 1.0));
        widest_deg = std::max(widest_deg, off_axis * 180.0 / std::numbers::pi);
        ++checked;
      }
    }
  }
  std::printf("[ figures ] %s: %d bearings, up to %.1f deg off-axis, worst relative Jacobian error %.2e\n",
              form == ResidualForm::bearing_3d ? "bearing_3d" : "tangent_2d", checked, widest_deg, worst);
  EXPECT_GT(widest_deg, 100.0);  // the seeker and quad fisheyes reach beyond 90°
  EXPECT_LT(worst, 1e-6);        // relative 1e-6: central differences at this step resolve ~1e-8
}

TEST(BearingMeasurement, JacobiansMatchNumericalDifferentiationIn3d) {
  EXPECT_NO_FATAL_FAILURE(check_jacobians(ResidualForm::bearing_3d));
}

TEST(BearingMeasurement, JacobiansMatchNumericalDifferentiationInTheTangentPlane) {
  EXPECT_NO_FATAL_FAILURE(check_jacobians(ResidualForm::tangent_2d));
}

TEST(BearingMeasurement, PinholeCentrePixelHasSigmaOverFocalLength) {
  const Camera c = Camera::from_kalibr("pinhole", std::vector<double>{400, 400, 319.5, 239.5}, "none", {}, 640, 480);
  BearingObservation obs;
  ASSERT_TRUE(make_bearing_observation(c, 0, Vec2(319.5, 239.5), 2.0, &obs));
  EXPECT_NEAR(obs.sigma_rad, 2.0 / 400.0, 1e-12);  // exact at the principal point: J_u = I/f there
  EXPECT_NEAR(obs.cov_z.trace(), 2.0 * std::pow(2.0 / 400.0, 2), 1e-15);
  EXPECT_NEAR((obs.cov_z * obs.z_cam).norm(), 0.0, 1e-15);  // no variance along the ray
}

TEST(BearingMeasurement, FisheyeRimResolvesDifferentlyFromItsCentre) {
  // The double-sphere seeker lens at ~97° off-axis: the bearing covariance is anisotropic (radial
  // and tangential resolution differ) and its mean σ differs from the centre's — what one global
  // focal length would miss.
  const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  const Camera& c = rig.cameras[0].camera;
  BearingObservation centre, rim;
  ASSERT_TRUE(make_bearing_observation(c, 0, Vec2(c.width_px() / 2.0, c.height_px() / 2.0), 1.0, &centre));
  Vec2 uv_rim;
  const double t = 1.7;
  ASSERT_TRUE(c.project_to_image(Vec3(std::sin(t), 0.0, std::cos(t)), &uv_rim));
  ASSERT_TRUE(make_bearing_observation(c, 0, uv_rim, 1.0, &rim));
  const Eigen::SelfAdjointEigenSolver<Mat3> eig_rim(rim.cov_z), eig_centre(centre.cov_z);
  const double aniso_rim = std::sqrt(eig_rim.eigenvalues()(2) / eig_rim.eigenvalues()(1));
  const double aniso_centre = std::sqrt(eig_centre.eigenvalues()(2) / eig_centre.eigenvalues()(1));
  std::printf("[ figures ] seeker cam0: mean sigma %.3e rad at the centre, %.3e rad at 97 deg; "
              "radial/tangential sigma ratio %.3f at the centre, %.3f at 97 deg\n",
              centre.sigma_rad, rim.sigma_rad, aniso_centre, aniso_rim);
  EXPECT_NEAR(aniso_centre, 1.0, 0.01);  // fx = fy: isotropic on the axis
  EXPECT_GT(aniso_rim, 1.1);
  EXPECT_GT(std::abs(rim.sigma_rad / centre.sigma_rad - 1.0), 0.05);
}

// Pixel noise → bearing → whitened residual at the true pose and point: its squared norm must be
// χ² with 2 dof (mean 2) in both forms, at every off-axis angle, if the noise model is right.
void check_whitened_chi2(ResidualForm form) {
  const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "seeker_omni4"));
  const Camera& camera = rig.cameras[1].camera;
  const Transform T_bc = rig.cameras[1].T_body_cam();
  const Pose pose = test_pose();
  const std::vector<Vec3> points = points_for(camera, pose, T_bc);
  double sum = 0.0;
  int n = 0;
  const double sigma_px = 0.7;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec3 p_body, p_cam;
    predict_point_cam(pose.R_world_body, pose.p_world_body, T_bc, points[i], &p_body, &p_cam);
    Vec2 uv;
    camera.project_to_image(p_cam, &uv);
    for (std::uint64_t s = 0; s < 400; ++s) {
      const Vec2 noisy = uv + sigma_px * Vec2(standard_normal(5, i, s, 0), standard_normal(5, i, s, 1));
      BearingObservation obs;
      if (!make_bearing_observation(camera, 1, noisy, sigma_px, &obs)) continue;
      WhitenedResidual w;
      ASSERT_TRUE(whitened_residual(obs, form, pose.R_world_body, pose.p_world_body, T_bc, points[i], &w));
      sum += w.r.head(w.rows).squaredNorm();
      ++n;
    }
  }
  const double mean = sum / n;
  std::printf("[ figures ] %s: %d noisy bearings, mean whitened chi2 %.4f (expected 2)\n",
              form == ResidualForm::bearing_3d ? "bearing_3d" : "tangent_2d", n, mean);
  // The mean of n χ²₂ samples has σ = 2/√n ≈ 0.007 here; 0.05 also covers the second-order bias of
  // linearising the projection over 0.7 px.
  EXPECT_NEAR(mean, 2.0, 0.05);
}

TEST(BearingMeasurement, WhitenedNoiseIsChiSquareWithTwoDofIn3d) {
  EXPECT_NO_FATAL_FAILURE(check_whitened_chi2(ResidualForm::bearing_3d));
}

TEST(BearingMeasurement, WhitenedNoiseIsChiSquareWithTwoDofInTheTangentPlane) {
  EXPECT_NO_FATAL_FAILURE(check_whitened_chi2(ResidualForm::tangent_2d));
}

}  // namespace
}  // namespace sb::eskf
