// Calibration rotations are projected onto SO(3) for geometry.
#include <gtest/gtest.h>

#include "spherebench/core/geometry/rigid.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/test_paths.h"

namespace sb {
namespace {

TEST(NearestRotation, IsOrthonormalToRoundingAndCloseToTheInput) {
  // HILTI cam2's rotation is printed with 9 digits: RᵀR − I ≈ 9e-10.
  const Rig rig = load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), "hilti2022_alphasense"));
  for (const RigCamera& c : rig.cameras) {
    const Mat3 R_file = c.T_imu_cam().linear();
    const Mat3 R = c.T_body_cam().linear();
    // Rounding of a 3×3 Jacobi SVD and two products: ~8 ε observed; 1e-14 (45 ε) is still five
    // orders below the file's 9e-10.
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-14) << c.label;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    // The projection moves the matrix by about its non-orthogonality (≤ 1e-9 here).
    EXPECT_LT((R - R_file).cwiseAbs().maxCoeff(), 2e-9) << c.label;
    EXPECT_EQ(c.T_body_cam().translation(), c.T_imu_cam().translation());
  }
}

TEST(NearestRotation, LeavesAnExactRotationUnchanged) {
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_LT((nearest_rotation(R) - R).cwiseAbs().maxCoeff(), 1e-15);  // SVD rounding only
}

TEST(NearestRotation, ProjectsAScaledMatrixOntoARotation) {
  const Mat3 R = Eigen::AngleAxisd(-1.2, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  EXPECT_LT((nearest_rotation(1.01 * R) - R).cwiseAbs().maxCoeff(), 1e-14);
}

}  // namespace
}  // namespace sb
