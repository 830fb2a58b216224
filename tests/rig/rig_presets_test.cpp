// The shipped rig presets (rigs/<name>/), each checked against its SOURCE numbers. The numbers below
// are typed in from shared/reference/calibrations.md, independently of rigs/make_presets.py and of
// the YAML files, so a transcription or convention error in the generator shows up here.
//
// Exact comparisons (EXPECT_EQ on doubles) are right where the preset stores a source number as
// given: the same decimal text parses to the same double.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

using test::load_preset_imu;
using test::load_preset_rig;

constexpr double kDeg = std::numbers::pi / 180.0;

// Optical axis (camera +z) in the IMU frame.
Vec3 optical_axis_in_imu(const RigCamera& c) { return c.T_imu_cam().linear().col(2); }
// Camera centre in the IMU frame.
Vec3 centre_in_imu(const RigCamera& c) { return c.T_imu_cam().translation(); }
// |t| of T_cb_ca = T_cb_imu · T_imu_ca: the distance between the two camera centres.
double baseline(const RigCamera& a, const RigCamera& b) {
  return (b.T_cam_imu * a.T_imu_cam()).translation().norm();
}

Mat3 rows3(const std::array<std::array<double, 3>, 3>& r) {
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[i][j];
  return m;
}

// A source rotation printed with a limited number of digits is orthonormal only to that precision.
// The preset stores T_cam_imu = [Rᵀ, −Rᵀt] (not re-orthonormalized), so T_imu_cam() = [R, R·Rᵀ·t]
// and its translation differs from the source t by (R·Rᵀ − I)·t, at most max|R·Rᵀ − I|·‖t‖₁.
// This returns that bound plus 1e-16 for the rounding of the two 3x3 products (|t| < 0.2 m, a few
// ulps of 2.8e-17 each).
double inverse_translation_tolerance(const Mat3& R_src, const Vec3& t_src) {
  const double defect = (R_src * R_src.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  return defect * t_src.cwiseAbs().sum() + 1e-16;
}

// ---------------------------------------------------------------------------------------------
// Every preset loads.
// ---------------------------------------------------------------------------------------------

class EveryPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPreset, CamchainLoads) {
  const Rig rig = load_preset_rig(GetParam());
  EXPECT_GE(rig.cameras.size(), 2u);
}

TEST_P(EveryPreset, ImuLoads) {
  const ImuNoise imu = load_preset_imu(GetParam());
  EXPECT_GT(imu.rate_hz, 0.0);
}

INSTANTIATE_TEST_SUITE_P(RigPresets, EveryPreset, ::testing::ValuesIn(rig_preset_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(RigPresets, UnknownNameIsInputErrorListingThePresets) {
  EXPECT_TRUE(test::throws_input_error_containing(
      [] { (void)rig_preset_camchain(test::rigs_dir(), "euroc_sterio"); },
      {"euroc_sterio", "expected one of:", "euroc_stereo", "hetero_mix"}));
}

// ---------------------------------------------------------------------------------------------
// euroc_stereo: EuRoC mav0/camN/sensor.yaml (T_BS = T_imu_cam).
// ---------------------------------------------------------------------------------------------

const std::array<std::array<double, 4>, 3> kEurocTbs0 = {{
    {0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975},
    {0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768},
    {-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949},
}};
const std::array<std::array<double, 4>, 3> kEurocTbs1 = {{
    {0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556},
    {0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024},
    {-0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038},
}};

TEST(EurocStereoPreset, IsTwoPinholeRadtanCameras752x480) {
  const Rig rig = load_preset_rig("euroc_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_EQ(c.camera.model_name(), "pinhole-radtan") << c.label;
    EXPECT_EQ(c.camera.width_px(), 752) << c.label;
    EXPECT_EQ(c.camera.height_px(), 480) << c.label;
  }
}

TEST(EurocStereoPreset, IntrinsicsAndDistortionEqualSource) {
  const Rig rig = load_preset_rig("euroc_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.cameras[0].camera.intrinsics(), (std::vector<double>{458.654, 457.296, 367.215, 248.375}));
  EXPECT_EQ(rig.cameras[0].camera.distortion(),
            (std::vector<double>{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}));
  EXPECT_EQ(rig.cameras[1].camera.intrinsics(), (std::vector<double>{457.587, 456.134, 379.999, 255.238}));
  EXPECT_EQ(rig.cameras[1].camera.distortion(),
            (std::vector<double>{-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05}));
}

// T_imu_cam() equals T_BS to rounding in the rotation (exact: a transpose of a transpose) but not
// in the translation: EuRoC's 12-digit rotations are orthonormal only to ~6e-13, so the translation
// comes back as R·Rᵀ·t, up to 2.2e-14 away from t. The tolerance is that computed bound instead.
TEST(EurocStereoPreset, TImuCamEqualsSourceTbs) {
  const Rig rig = load_preset_rig("euroc_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const auto& src = k == 0 ? kEurocTbs0 : kEurocTbs1;
    const Transform T = rig.cameras[k].T_imu_cam();
    Mat3 R_src;
    Vec3 t_src;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        R_src(i, j) = src[i][j];
        EXPECT_EQ(T.linear()(i, j), src[i][j]) << "cam" << k << " R(" << i << "," << j << ")";
      }
      t_src(i) = src[i][3];
    }
    const double tol = inverse_translation_tolerance(R_src, t_src);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(T.translation()(i), t_src(i), tol) << "cam" << k << " t(" << i << ")";
    }
    EXPECT_EQ(T.matrix().row(3), Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)) << "cam" << k;
  }
}

TEST(EurocStereoPreset, BaselineIsSourceValue) {
  const Rig rig = load_preset_rig("euroc_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  // The source prints 0.110078 m (6 decimals): half a unit of the last digit.
  EXPECT_NEAR(baseline(rig.cameras[0], rig.cameras[1]), 0.110078, 5e-7);
}

TEST(EurocStereoPreset, ImuIsAdis16448At200Hz) {
  const ImuNoise imu = load_preset_imu("euroc_stereo");
  EXPECT_EQ(imu.gyro_white_radps_per_rthz, 1.6968e-4);
  EXPECT_EQ(imu.gyro_walk_radps2_per_rthz, 1.9393e-5);
  EXPECT_EQ(imu.accel_white_mps2_per_rthz, 2.0e-3);
  EXPECT_EQ(imu.accel_walk_mps3_per_rthz, 3.0e-3);
  EXPECT_EQ(imu.rate_hz, 200.0);
}

// ---------------------------------------------------------------------------------------------
// tumvi_stereo: OpenVINS config/tum_vi/kalibr_imucam_chain.yaml (T_cam_imu as given).
// ---------------------------------------------------------------------------------------------

const std::array<std::array<double, 4>, 3> kTumviTCamImu0 = {{
    {-0.9995250378696743, 0.029615343885863205, -0.008522328211654736, 0.04727988224914392},
    {0.0075019185074052044, -0.03439736061393144, -0.9993800792498829, -0.047443232143367084},
    {-0.02989013031643309, -0.998969345370175, 0.03415885127385616, -0.0681999605066297},
}};
const std::array<std::array<double, 4>, 3> kTumviTCamImu1 = {{
    {-0.9995110484978581, 0.030299116376600627, -0.0077218830287333565, -0.053697434688869734},
    {0.008104079263822521, 0.012511643720192351, -0.9998888851620987, -0.046131737923635924},
    {-0.030199136245891378, -0.9994625667418545, -0.012751072573940885, -0.07149261284195751},
}};

TEST(TumviStereoPreset, IsTwoPinholeEquiCameras512x512) {
  const Rig rig = load_preset_rig("tumvi_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_EQ(c.camera.model_name(), "pinhole-equi") << c.label;
    EXPECT_EQ(c.camera.width_px(), 512) << c.label;
    EXPECT_EQ(c.camera.height_px(), 512) << c.label;
  }
}

TEST(TumviStereoPreset, IntrinsicsAndDistortionEqualSource) {
  const Rig rig = load_preset_rig("tumvi_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.cameras[0].camera.intrinsics(),
            (std::vector<double>{190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504}));
  EXPECT_EQ(rig.cameras[0].camera.distortion(),
            (std::vector<double>{0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
                                 0.00020293673591811182}));
  EXPECT_EQ(rig.cameras[1].camera.intrinsics(),
            (std::vector<double>{190.44236969414825, 190.4344384721956, 252.59949716835982, 254.91723064636983}));
  EXPECT_EQ(rig.cameras[1].camera.distortion(),
            (std::vector<double>{0.0034003170790442797, 0.001766278153469831, -0.00266312569781606,
                                 0.0003299517423931039}));
}

TEST(TumviStereoPreset, TCamImuRowsEqualSource) {
  const Rig rig = load_preset_rig("tumvi_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const auto& src = k == 0 ? kTumviTCamImu0 : kTumviTCamImu1;
    const Mat4& T = rig.cameras[k].T_cam_imu.matrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) EXPECT_EQ(T(i, j), src[i][j]) << "cam" << k << " (" << i << "," << j << ")";
    EXPECT_EQ(T.row(3), Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)) << "cam" << k;
  }
}

TEST(TumviStereoPreset, BaselineIsSourceValue) {
  const Rig rig = load_preset_rig("tumvi_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  // The source prints 0.10109 m (5 decimals): half a unit of the last digit.
  EXPECT_NEAR(baseline(rig.cameras[0], rig.cameras[1]), 0.10109, 5e-6);
}

// The reference's direction check: T_cam_imu really maps IMU into camera coordinates, because its
// inverse puts cam0 where Basalt's independent estimate does.
TEST(TumviStereoPreset, Cam0CentreMatchesDirectionCheck) {
  const Rig rig = load_preset_rig("tumvi_stereo");
  ASSERT_EQ(rig.cameras.size(), 2u);
  const Vec3 t = centre_in_imu(rig.cameras[0]);
  // The source prints 4 decimals: half a unit of the last digit.
  constexpr double kTol = 5e-5;
  EXPECT_NEAR(t.x(), 0.0456, kTol);
  EXPECT_NEAR(t.y(), -0.0712, kTol);
  EXPECT_NEAR(t.z(), -0.0447, kTol);
}

TEST(TumviStereoPreset, ImuIsBmi160At200Hz) {
  const ImuNoise imu = load_preset_imu("tumvi_stereo");
  EXPECT_EQ(imu.accel_white_mps2_per_rthz, 0.0028);
  EXPECT_EQ(imu.accel_walk_mps3_per_rthz, 0.00086);
  EXPECT_EQ(imu.gyro_white_radps_per_rthz, 0.00016);
  EXPECT_EQ(imu.gyro_walk_radps2_per_rthz, 2.2e-5);
  EXPECT_EQ(imu.rate_hz, 200.0);
}

// ---------------------------------------------------------------------------------------------
// hilti2022_alphasense: the swift_vio-derived HILTI 2022 table (T_SC = T_imu_cam).
// ---------------------------------------------------------------------------------------------

struct HiltiSource {
  std::vector<double> intrinsics;  // fu fv cu cv
  std::vector<double> distortion;  // k1..k4
  Vec3 t_imu_cam;
  std::array<std::array<double, 3>, 3> R_imu_cam;
  Vec3 axis;
  double timeshift;
};

const std::vector<HiltiSource>& hilti_source() {
  static const std::vector<HiltiSource> s = {
      {{351.31400364193297, 351.4911744656785, 367.8522793375995, 253.8402144980996},
       {-0.03696737352869157, -0.008917880497032812, 0.008912969593422046, -0.0037685977496087313},
       Vec3(0.05126355, 0.045390122, -0.013214913),
       {{{0.006708021, 0.002425644, 0.999974559},
         {0.99992642, 0.010091197, -0.006732177},
         {-0.01010727, 0.999946141, -0.002357773}}},
       Vec3(1, 0, 0),
       0.0019071204237431304},
      {{352.6489794433894, 352.8586498571586, 347.8170010310082, 270.5806692485468},
       {-0.039086652082708805, -0.005525347047415151, 0.004398151558986798, -0.0019701263170917808},
       Vec3(0.050392018, -0.062783167, -0.013143268),
       {{{0.001655613, 0.000935009, 0.999998192},
         {0.999984064, 0.005395691, -0.001660634},
         {-0.005397234, 0.999985006, -0.000926061}}},
       Vec3(1, 0, 0),
       0.001901867458041627},
      {{350.70040966794545, 350.8792449525716, 375.2977403521422, 268.5927747079796},
       {-0.041202246303621064, -0.0012607385825244833, 0.0006712169937177444, -0.0006234254968089226},
       Vec3(0.006841138, -0.007996774, -0.034113804),
       {{{0.999989755, 0.004238471, -0.001588954},
         {0.004234052, -0.999987188, -0.002774217},
         {-0.001600692, 0.002767461, -0.999994889}}},
       Vec3(0, 0, -1),
       0.001939579925335353},
      {{352.9514843860555, 353.32837903547403, 363.93345228274336, 266.14511705007413},
       {-0.03890973498616883, -0.002604676547864069, 0.0004634700730293949, -0.00036698216675371063},
       Vec3(-0.002741699, 0.057230165, -0.011011484),
       {{{-0.999891689, 0.01270714, 0.007425498},
         {0.007396042, -0.002363531, 0.999969856},
         {0.012724308, 0.999916468, 0.002269292}}},
       Vec3(0, 1, 0),
       0.0018128742099424312},
      {{351.5132148653381, 351.7557554938886, 342.8425988673232, 259.91793254535776},
       {-0.03842764034005408, -0.005841411460411122, 0.003451041303088915, -0.0011463543672005018},
       Vec3(-0.006567639, -0.074837542, -0.016833275),
       {{{0.99998804, 0.004797009, -0.000952925},
         {-0.000942428, -0.00219009, -0.999997158},
         {-0.004799082, 0.999986096, -0.002185543}}},
       Vec3(0, -1, 0),
       0.0017123033924705262},
  };
  return s;
}

TEST(Hilti2022Preset, IsFivePinholeEquiCameras720x540) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_EQ(c.camera.model_name(), "pinhole-equi") << c.label;
    EXPECT_EQ(c.camera.width_px(), 720) << c.label;
    EXPECT_EQ(c.camera.height_px(), 540) << c.label;
  }
}

TEST(Hilti2022Preset, IntrinsicsAndDistortionEqualSource) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(rig.cameras[k].camera.intrinsics(), hilti_source()[k].intrinsics) << "cam" << k;
    EXPECT_EQ(rig.cameras[k].camera.distortion(), hilti_source()[k].distortion) << "cam" << k;
  }
}

TEST(Hilti2022Preset, TImuCamRotationEqualsSource) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const Mat3 R = rig.cameras[k].T_imu_cam().linear();
    // Exact: the preset stores Rᵀ of the source and T_imu_cam() transposes it back.
    EXPECT_EQ(R, rows3(hilti_source()[k].R_imu_cam)) << "cam" << k << "\n" << R;
  }
}

// Not to rounding: HILTI's rotations are printed with 9 digits and are
// orthonormal only to ~9e-10, so the round trip through the rigid inverse returns R·Rᵀ·t, which is
// up to 7.4e-11 away from the table's t. The tolerance is that bound, computed from the table.
TEST(Hilti2022Preset, TImuCamTranslationEqualsSource) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const HiltiSource& src = hilti_source()[k];
    const double tol = inverse_translation_tolerance(rows3(src.R_imu_cam), src.t_imu_cam);
    const Vec3 t = centre_in_imu(rig.cameras[k]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t(i), src.t_imu_cam(i), tol) << "cam" << k << " t(" << i << ")";
  }
}

TEST(Hilti2022Preset, TimeshiftsEqualSource) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(rig.cameras[k].timeshift_cam_imu_s, hilti_source()[k].timeshift) << "cam" << k;
  }
}

TEST(Hilti2022Preset, OpticalAxesPointAlongTableAxes) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    // Within 0.02 rad of the nominal axis (cos 0.02 = 0.9998): the table gives axes, the real
    // mounting is a few mrad off them.
    EXPECT_GT(optical_axis_in_imu(rig.cameras[k]).dot(hilti_source()[k].axis), std::cos(0.02)) << "cam" << k;
  }
}

TEST(Hilti2022Preset, FrontStereoBaselineIsSourceValue) {
  const Rig rig = load_preset_rig("hilti2022_alphasense");
  ASSERT_EQ(rig.cameras.size(), 5u);
  // The source prints 0.1082 m (4 decimals): half a unit of the last digit.
  EXPECT_NEAR(baseline(rig.cameras[0], rig.cameras[1]), 0.1082, 5e-5);
}

// ---------------------------------------------------------------------------------------------
// quad_fisheye_omni: D2SLAM/OmniNxt intrinsics (omni-radtan), designed ring at ±45°/±135°.
// ---------------------------------------------------------------------------------------------

struct OmniSource {
  std::vector<double> intrinsics;  // xi fu fv pu pv
  std::vector<double> radtan;      // k1 k2 p1 p2
};

const std::vector<OmniSource>& omni_source() {
  static const std::vector<OmniSource> s = {
      {{2.0049454939611144, 1100.7576209311985, 1100.7553892778865, 633.4406713878041, 385.55567241428605},
       {-0.23329725249619607, 0.33143720745911415, 0.0006446556832693709, -0.000943259726244044}},
      {{2.0436956730886595, 1115.043213832541, 1115.5513341372236, 645.7652869527604, 375.84850075305417},
       {-0.22393910952463467, 0.408003965557457, -7.560142757879889e-05, -0.00017112432791507146}},
      {{1.9061741126367198, 1067.548228161144, 1067.6771295849874, 646.6116098182167, 364.7174605462046},
       {-0.23479730857757508, 0.192134977639519, -7.77260515936517e-05, -0.0004935439712459048}},
      {{2.1284399844124504, 1151.2122310472582, 1151.3187312413327, 653.7551647113282, 342.6744014746011},
       {-0.20765618738522187, 0.5518464298957714, -0.0007304937345228117, 0.00034838786831104955}},
  };
  return s;
}

// Radtan on the model plane, written out here so the lift-limit test does not rely on the library's
// own undistortion.
Vec2 radtan_distort(const Vec2& m, const std::vector<double>& d) {
  const double x = m.x(), y = m.y(), r2 = x * x + y * y;
  const double rho = 1.0 + d[0] * r2 + d[1] * r2 * r2;
  return Vec2(x * rho + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
              y * rho + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y);
}
// Fixed-point undistortion m = (m_d − tangential(m)) / rho(m), the classic iteration; it converges
// for these mild coefficients. Returns the residual |distort(m) − m_d|.
double radtan_undistort(const Vec2& m_d, const std::vector<double>& d, Vec2* m_u) {
  Vec2 m = m_d;
  for (int it = 0; it < 200; ++it) {
    const double x = m.x(), y = m.y(), r2 = x * x + y * y;
    const double rho = 1.0 + d[0] * r2 + d[1] * r2 * r2;
    const Vec2 tang(2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x), d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y);
    m = (m_d - tang) / rho;
  }
  *m_u = m;
  return (radtan_distort(m, d) - m_d).norm();
}

TEST(QuadFisheyeOmniPreset, IsFourOmniRadtanCameras1280x720) {
  const Rig rig = load_preset_rig("quad_fisheye_omni");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_EQ(c.camera.model_name(), "omni-radtan") << c.label;
    EXPECT_EQ(c.camera.width_px(), 1280) << c.label;
    EXPECT_EQ(c.camera.height_px(), 720) << c.label;
  }
}

TEST(QuadFisheyeOmniPreset, IntrinsicsAndDistortionEqualSource) {
  const Rig rig = load_preset_rig("quad_fisheye_omni");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(rig.cameras[k].camera.intrinsics(), omni_source()[k].intrinsics) << "cam" << k;
    EXPECT_EQ(rig.cameras[k].camera.distortion(), omni_source()[k].radtan) << "cam" << k;
  }
}

TEST(QuadFisheyeOmniPreset, OpticalAxesAreHorizontalAtDesignYaws) {
  const Rig rig = load_preset_rig("quad_fisheye_omni");
  ASSERT_EQ(rig.cameras.size(), 4u);
  const std::array<double, 4> yaw_deg = {45.0, -45.0, -135.0, 135.0};
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec3 want(std::cos(yaw_deg[k] * kDeg), std::sin(yaw_deg[k] * kDeg), 0.0);
    const Vec3 axis = optical_axis_in_imu(rig.cameras[k]);
    // A designed rotation with entries ±sqrt(1/2) and 0: only the rounding of cos/sin remains
    // (measured ≤ 1.1e-16; 1e-14 leaves ~90x).
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(axis(i), want(i), 1e-14) << "cam" << k << " axis(" << i << ")";
  }
}

TEST(QuadFisheyeOmniPreset, CamOverlapsFormTheRing) {
  const Rig rig = load_preset_rig("quad_fisheye_omni");
  ASSERT_EQ(rig.cameras.size(), 4u);
  const std::array<std::vector<int>, 4> ring = {{{1, 3}, {0, 2}, {1, 3}, {0, 2}}};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(rig.cameras[k].overlaps, ring[k]) << "cam" << k;
}

// ξ > 1: the Mei lift exists only for undistorted model-plane radius r < 1/sqrt(ξ² − 1). The far
// edge of the image row through the principal point is beyond that radius for all four cameras, so
// those image pixels must be reported as not liftable.
TEST(QuadFisheyeOmniPreset, PixelBeyondLiftLimitIsNotLiftable) {
  const Rig rig = load_preset_rig("quad_fisheye_omni");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const OmniSource& src = omni_source()[k];
    const double xi = src.intrinsics[0], fu = src.intrinsics[1], fv = src.intrinsics[2];
    const double pu = src.intrinsics[3], pv = src.intrinsics[4];
    const Camera& cam = rig.cameras[k].camera;
    const double u_far = pu < 0.5 * (cam.width_px() - 1) ? cam.width_px() - 1.0 : 0.0;
    const Vec2 pixel(u_far, pv);
    ASSERT_TRUE(cam.in_image(pixel)) << "cam" << k;
    Vec2 m_u;
    const double residual = radtan_undistort(Vec2((pixel.x() - pu) / fu, (pixel.y() - pv) / fv), src.radtan, &m_u);
    // The fixed-point iteration must have converged to double precision (|m| ~ 0.6).
    ASSERT_LT(residual, 1e-14) << "cam" << k;
    EXPECT_GT(m_u.norm(), 1.0 / std::sqrt(xi * xi - 1.0)) << "cam" << k;
    Vec3 bearing;
    EXPECT_FALSE(cam.unproject(pixel, &bearing)) << "cam" << k << " lifted to " << bearing.transpose();
  }
}

// The projection domain is Mei's z > −d/ξ, i.e. θ < acos(−1/ξ), and radtan does not cut it shorter
// because its radial profile r(1 + k1 r² + k2 r⁴) never turns: 1 + 3 k1 s + 5 k2 s² has no real root
// (discriminant 9 k1² − 20 k2 < 0).
TEST(QuadFisheyeOmniPreset, ModelDomainIsTheMeiLimitAcosMinusOneOverXi) {
  const Rig rig = load_preset_rig("quad_fisheye_omni");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const OmniSource& src = omni_source()[k];
    const double k1 = src.radtan[0], k2 = src.radtan[1];
    ASSERT_LT(9.0 * k1 * k1 - 20.0 * k2, 0.0) << "cam" << k << ": radtan folds";
    // The domain limit is the closed form acos(−1/ξ) on both sides (no fold: the radtan profile
    // never turns), so rounding only (measured 0; 1e-15 rad is a few ulps of ~2 rad).
    EXPECT_NEAR(rig.cameras[k].camera.fov().model_max_angle_rad, std::acos(-1.0 / src.intrinsics[0]), 1e-15)
        << "cam" << k;
  }
}

// ---------------------------------------------------------------------------------------------
// seeker_omni4: the Sphere-VIO paper's Seeker OMNI-D rig (design: four 206° fisheyes, 5 cm
// neighbour baseline, 360° horizontal coverage with overlaps).
// ---------------------------------------------------------------------------------------------

TEST(SeekerOmni4Preset, IsFourDoubleSphereCameras640x480) {
  const Rig rig = load_preset_rig("seeker_omni4");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_EQ(c.camera.model_name(), "ds-none") << c.label;
    EXPECT_EQ(c.camera.width_px(), 640) << c.label;
    EXPECT_EQ(c.camera.height_px(), 480) << c.label;
  }
}

TEST(SeekerOmni4Preset, HorizontalFieldOfViewExceeds206Degrees) {
  const Rig rig = load_preset_rig("seeker_omni4");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (const RigCamera& c : rig.cameras) {
    EXPECT_GT(c.camera.fov().horizontal_rad, 206.0 * kDeg) << c.label << ": "
                                                            << c.camera.fov().horizontal_rad / kDeg << " deg";
  }
}

TEST(SeekerOmni4Preset, OpticalAxesAreHorizontalAtDesignYaws) {
  const Rig rig = load_preset_rig("seeker_omni4");
  ASSERT_EQ(rig.cameras.size(), 4u);
  const std::array<double, 4> yaw_deg = {0.0, -90.0, 180.0, 90.0};
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec3 want(std::cos(yaw_deg[k] * kDeg), std::sin(yaw_deg[k] * kDeg), 0.0);
    const Vec3 axis = optical_axis_in_imu(rig.cameras[k]);
    // Designed rotations with entries 0 and ±1: only the rounding of cos/sin of the yaw remains
    // (measured ≤ 1.2e-16; 1e-14 leaves ~80x).
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(axis(i), want(i), 1e-14) << "cam" << k << " axis(" << i << ")";
  }
}

TEST(SeekerOmni4Preset, NeighbourCentresAre5cmApart) {
  const Rig rig = load_preset_rig("seeker_omni4");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t j = (k + 1) % 4;
    const double d = (centre_in_imu(rig.cameras[j]) - centre_in_imu(rig.cameras[k])).norm();
    // Designed value 0.05 m: centres 0.025·sqrt(2) along perpendicular axes, rounding only
    // (measured ≤ 6.9e-18 m, one ulp; 5e-16 m leaves ~70x).
    EXPECT_NEAR(d, 0.05, 5e-16) << "cam" << k << "-cam" << j;
  }
}

TEST(SeekerOmni4Preset, NeighbourFieldsOfViewOverlap) {
  const Rig rig = load_preset_rig("seeker_omni4");
  ASSERT_EQ(rig.cameras.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t j = (k + 1) % 4;
    const double angle = std::acos(std::clamp(
        optical_axis_in_imu(rig.cameras[k]).dot(optical_axis_in_imu(rig.cameras[j])), -1.0, 1.0));
    const double half_sum =
        0.5 * rig.cameras[k].camera.fov().horizontal_rad + 0.5 * rig.cameras[j].camera.fov().horizontal_rad;
    EXPECT_LT(angle, half_sum) << "cam" << k << "-cam" << j << ": axes " << angle / kDeg
                               << " deg apart, half-FOVs sum to " << half_sum / kDeg << " deg";
  }
}

TEST(SeekerOmni4Preset, CamOverlapsFormTheRing) {
  const Rig rig = load_preset_rig("seeker_omni4");
  ASSERT_EQ(rig.cameras.size(), 4u);
  const std::array<std::vector<int>, 4> ring = {{{1, 3}, {0, 2}, {1, 3}, {0, 2}}};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(rig.cameras[k].overlaps, ring[k]) << "cam" << k;
}

// ---------------------------------------------------------------------------------------------
// hetero_mix: designed front pinhole stereo, T265 KB4 cam0, TUM-VI DS cam0 (Basalt refits).
// ---------------------------------------------------------------------------------------------

TEST(HeteroMixPreset, ModelsArePinholePinholeKb4DoubleSphere) {
  const Rig rig = load_preset_rig("hetero_mix");
  ASSERT_EQ(rig.cameras.size(), 4u);
  EXPECT_EQ(rig.cameras[0].camera.model_name(), "pinhole-none");
  EXPECT_EQ(rig.cameras[1].camera.model_name(), "pinhole-none");
  EXPECT_EQ(rig.cameras[2].camera.model_name(), "pinhole-equi");
  EXPECT_EQ(rig.cameras[3].camera.model_name(), "ds-none");
}

TEST(HeteroMixPreset, Cam2IsT265Cam0) {
  const Rig rig = load_preset_rig("hetero_mix");
  ASSERT_EQ(rig.cameras.size(), 4u);
  const Camera& c = rig.cameras[2].camera;
  EXPECT_EQ(c.intrinsics(),
            (std::vector<double>{286.60144163375528, 286.4617087423328, 422.2765876951761, 395.2246466040553}));
  EXPECT_EQ(c.distortion(), (std::vector<double>{-0.006762412326815424, 0.045170283325720008,
                                                 -0.043515167278210638, 0.008374959821591333}));
  EXPECT_EQ(c.width_px(), 848);
  EXPECT_EQ(c.height_px(), 800);
}

// Basalt prints DS as fx fy cx cy ξ α; Kalibr's ds order is [ξ α fu fv pu pv].
TEST(HeteroMixPreset, Cam3IsTumviDsCam0InKalibrOrder) {
  const Rig rig = load_preset_rig("hetero_mix");
  ASSERT_EQ(rig.cameras.size(), 4u);
  const Camera& c = rig.cameras[3].camera;
  EXPECT_EQ(c.intrinsics(), (std::vector<double>{-0.17213086034353243, 0.5931177593944744, 158.28600034966977,
                                                 158.2743455478755, 254.96116578191653, 256.8894394501779}));
  EXPECT_EQ(c.width_px(), 512);
  EXPECT_EQ(c.height_px(), 512);
}

TEST(HeteroMixPreset, FrontStereoBaselineIs10cm) {
  const Rig rig = load_preset_rig("hetero_mix");
  ASSERT_EQ(rig.cameras.size(), 4u);
  // Designed 0.1 m with 0/±1 rotations: the product is exact, the norm rounds once.
  EXPECT_NEAR(baseline(rig.cameras[0], rig.cameras[1]), 0.1, 1e-15);
}

}  // namespace
}  // namespace sb
