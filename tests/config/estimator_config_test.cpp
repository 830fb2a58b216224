// The estimator configuration: the shipped default file, exact format→parse round trips,
// command-line overrides, and every bad input naming the file, the field and the expectation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "spherebench/vio/config/estimator_config.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

using test::same_bits;
using test::throws_input_error_containing;

std::filesystem::path default_file() {
  return test::rigs_dir().parent_path() / "scenarios" / "estimator_default.yaml";
}

::testing::AssertionResult configs_bitwise_equal(const EstimatorConfig& a, const EstimatorConfig& b) {
  const PanoramaConfig& p = a.panorama;
  const PanoramaConfig& q = b.panorama;
  bool ok = same_bits(p.radius_m, q.radius_m) && same_bits(p.fov_h_deg, q.fov_h_deg) &&
            same_bits(p.fov_v_deg, q.fov_v_deg) && p.width_px == q.width_px &&
            p.height_px == q.height_px && a.features == b.features &&
            p.T_body_pano.has_value() == q.T_body_pano.has_value();
  if (ok && p.T_body_pano) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ok = ok && same_bits(p.T_body_pano->matrix()(r, c), q.T_body_pano->matrix()(r, c));
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "configs differ:\n"
                                       << format_estimator_config(a) << "vs\n"
                                       << format_estimator_config(b);
}

EstimatorConfig parse(const std::string& text) { return parse_estimator_config(text, "test.yaml"); }

// A rotation about an awkward axis, so that the matrix has full-precision entries.
Transform awkward_pose() {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(0.7345678901234567, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.012345678901234567, -0.1, 1.0 / 3.0);
  return T;
}

// ---------------------------------------------------------------------------------------------

TEST(EstimatorConfig, ShippedDefaultFileEqualsDefaultConstructed) {
  const EstimatorConfig loaded = load_estimator_config(default_file());
  EXPECT_TRUE(configs_bitwise_equal(loaded, EstimatorConfig{}));
  EXPECT_TRUE(loaded == EstimatorConfig{});
}

TEST(EstimatorConfig, DefaultsMatchPanoramaSpecDefaults) {
  const PanoramaSpec s = EstimatorConfig{}.panorama.to_spec();
  const PanoramaSpec d;
  EXPECT_TRUE(same_bits(s.radius_m, d.radius_m));
  EXPECT_TRUE(same_bits(s.fov_h_rad, d.fov_h_rad));  // 360° → exactly 2π
  EXPECT_TRUE(same_bits(s.fov_v_rad, d.fov_v_rad));  // 180° → exactly π
  EXPECT_EQ(s.width_px, d.width_px);
  EXPECT_EQ(s.height_px, d.height_px);
  EXPECT_FALSE(s.T_body_pano.has_value());
}

TEST(EstimatorConfig, ToSpecConvertsDegreesToRadians) {
  PanoramaConfig p;
  p.fov_h_deg = 90.0;
  p.fov_v_deg = 45.5;
  p.T_body_pano = awkward_pose();
  const PanoramaSpec s = p.to_spec();
  EXPECT_DOUBLE_EQ(s.fov_h_rad, std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(s.fov_v_rad, 45.5 * std::numbers::pi / 180.0);
  ASSERT_TRUE(s.T_body_pano.has_value());
  EXPECT_EQ(s.T_body_pano->matrix(), awkward_pose().matrix());
}

TEST(EstimatorConfig, EmptyDocumentAndMissingKeysTakeDefaults) {
  EXPECT_TRUE(configs_bitwise_equal(parse(""), EstimatorConfig{}));
  EXPECT_TRUE(configs_bitwise_equal(parse("# nothing\n"), EstimatorConfig{}));
  EXPECT_TRUE(configs_bitwise_equal(parse("panorama:\nfeatures: {}\n"), EstimatorConfig{}));
  const EstimatorConfig c = parse("panorama:\n  width_px: 1024\nfeatures:\n  border_px: 0\n");
  EstimatorConfig expected;
  expected.panorama.width_px = 1024;
  expected.features.border_px = 0;
  EXPECT_TRUE(configs_bitwise_equal(c, expected));
}

TEST(EstimatorConfig, ParsesEveryKey) {
  const EstimatorConfig c = parse(
      "panorama:\n  radius_m: 2.5\n  fov_h_deg: 200\n  fov_v_deg: 90\n  width_px: 4000\n"
      "  height_px: 1800\n  T_body_pano:\n    - [0, 0, 1, 0.1]\n    - [-1, 0, 0, 0]\n"
      "    - [0, -1, 0, 0.2]\n    - [0, 0, 0, 1]\n"
      "features:\n  fast_threshold: 255\n  cell_px: 4\n  max_per_cell: 3\n  border_px: 0\n");
  EXPECT_EQ(c.panorama.radius_m, 2.5);
  EXPECT_EQ(c.panorama.fov_h_deg, 200.0);
  EXPECT_EQ(c.panorama.fov_v_deg, 90.0);
  EXPECT_EQ(c.panorama.width_px, 4000);
  EXPECT_EQ(c.panorama.height_px, 1800);
  ASSERT_TRUE(c.panorama.T_body_pano.has_value());
  EXPECT_EQ(c.panorama.T_body_pano->matrix()(0, 3), 0.1);
  EXPECT_EQ(c.panorama.T_body_pano->matrix()(1, 0), -1.0);
  EXPECT_EQ(c.features, (FeatureConfig{255, 4, 3, 0}));
  // The EuRoC/OpenCV {rows, cols, data} form is accepted as well.
  const EstimatorConfig o = parse(
      "panorama:\n  T_body_pano: {rows: 4, cols: 4, data: [0, 0, 1, 0.1, -1, 0, 0, 0, 0, -1, 0, 0.2, 0, 0, 0, 1]}\n");
  EXPECT_EQ(o.panorama.T_body_pano->matrix(), c.panorama.T_body_pano->matrix());
}

TEST(EstimatorConfig, FormatParseRoundTripIsExact) {
  EXPECT_TRUE(configs_bitwise_equal(parse(format_estimator_config(EstimatorConfig{})), EstimatorConfig{}));
  EstimatorConfig c;
  c.panorama.radius_m = 0.1 + 0.2;  // not representable in fewer than 17 digits
  c.panorama.fov_h_deg = 359.99999999999994;
  c.panorama.fov_v_deg = 1e-300;
  c.panorama.width_px = 16384;
  c.panorama.height_px = 1;
  c.panorama.T_body_pano = awkward_pose();
  c.features = FeatureConfig{1, 1000, 7, 123};
  const std::string text = format_estimator_config(c);
  const EstimatorConfig back = parse_estimator_config(text, "echo.yaml");
  EXPECT_TRUE(configs_bitwise_equal(back, c)) << text;
  EXPECT_EQ(format_estimator_config(back), text);
  // Through a file, as when echoed into an output folder.
  const std::filesystem::path file = test::temp_path("resolved.yaml");
  test::write_text(file, text);
  EXPECT_TRUE(configs_bitwise_equal(load_estimator_config(file), c));
}

TEST(EstimatorConfig, OverridesApply) {
  EstimatorConfig c;
  apply_override(c, "panorama.width_px=1024");
  apply_override(c, " panorama.radius_m = 0.75 ");
  apply_override(c, "features.fast_threshold=40");
  apply_override(c, "panorama.T_body_pano=[[1,0,0,0.5],[0,1,0,0],[0,0,1,0],[0,0,0,1]]");
  EXPECT_EQ(c.panorama.width_px, 1024);
  EXPECT_EQ(c.panorama.radius_m, 0.75);
  EXPECT_EQ(c.features.fast_threshold, 40);
  ASSERT_TRUE(c.panorama.T_body_pano.has_value());
  EXPECT_EQ(c.panorama.T_body_pano->translation().x(), 0.5);
  EXPECT_EQ(c.panorama.height_px, 768);  // untouched keys keep their values
  EXPECT_EQ(c.features.cell_px, 24);
}

TEST(EstimatorConfig, ResolvedConfigIsTheFileThenEachOverrideInOrder) {
  const std::filesystem::path file = test::temp_path("estimator.yaml");
  test::write_text(file, "panorama:\n  width_px: 512\n  height_px: 256\n");
  const EstimatorConfig c =
      resolve_estimator_config(file, {"panorama.width_px=1024", "features.fast_threshold=40", "panorama.width_px=640"});
  EXPECT_EQ(c.panorama.width_px, 640);  // the last override of a key wins
  EXPECT_EQ(c.panorama.height_px, 256);  // from the file
  EXPECT_EQ(c.features.fast_threshold, 40);
  EXPECT_TRUE(configs_bitwise_equal(resolve_estimator_config({}, {}), EstimatorConfig{}));  // no file: defaults
  EXPECT_TRUE(throws_input_error_containing([] { resolve_estimator_config({}, {"panorama.widht_px=10"}); },
                                            {"command line", "unknown field 'widht_px'"}));
}

TEST(EstimatorConfig, BadOverridesFailNamingCommandLineFieldAndExpectationAndChangeNothing) {
  struct Case {
    std::string arg;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"panorama.width_px=0", {"command line", "panorama.width_px", "expected an integer in [1, 16384]", "'0'"}},
      {"panorama.width_px=abc", {"command line", "panorama.width_px", "expected a number", "'abc'"}},
      {"panorama.radius_m=-1", {"command line", "panorama.radius_m", "expected a radius > 0"}},
      {"panorama.fov_v_deg=181", {"command line", "panorama.fov_v_deg", "expected a value in (0, 180] degrees"}},
      {"features.cell_px=2", {"command line", "features.cell_px", "expected an integer >= 4", "'2'"}},
      {"panorama.widht_px=10", {"command line", "panorama", "unknown field 'widht_px'", "width_px"}},
      {"pano.width_px=10", {"command line", "unknown field 'pano'", "expected one of: panorama features"}},
      {"width_px=10", {"command line", "expected a key of the form section.key"}},
      {"panorama.width_px", {"command line", "expected section.key=value"}},
      {"panorama.width_px=", {"command line", "panorama.width_px", "expected a value after '='"}},
      {"panorama.T_body_pano=[[1,0", {"command line", "panorama.T_body_pano", "malformed value"}},
      {"panorama.T_body_pano=[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
       {"command line", "panorama.T_body_pano", "rotation is not orthonormal"}},
  };
  for (const Case& k : cases) {
    EstimatorConfig c;
    c.panorama.width_px = 999;
    const EstimatorConfig before = c;
    try {
      apply_override(c, k.arg);
      ADD_FAILURE() << k.arg << ": nothing thrown";
    } catch (const InputError& e) {
      for (const std::string& p : k.parts) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
            << k.arg << ": message lacks '" << p << "'\n  message: " << e.what();
      }
    }
    EXPECT_TRUE(configs_bitwise_equal(c, before)) << k.arg;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input in a file: each message names the file, the field and the expectation.

struct BadCase {
  const char* name;
  std::string yaml;
  std::vector<std::string> parts;  // besides the file name
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class EstimatorConfigBadFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(EstimatorConfigBadFile, MessageNamesFileFieldAndExpectation) {
  const BadCase& c = GetParam();
  const std::filesystem::path file = test::temp_path("estimator.yaml");
  test::write_text(file, c.yaml);
  try {
    load_estimator_config(file);
    FAIL() << "nothing thrown for:\n" << c.yaml;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << "message lacks the file\n  message: " << msg;
    for (const std::string& p : c.parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "message lacks '" << p << "'\n  message: " << msg;
    }
  }
}

const std::string kRows = "    - [1, 0, 0, 0]\n    - [0, 1, 0, 0]\n    - [0, 0, 1, 0]\n    - [0, 0, 0, 1]\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, EstimatorConfigBadFile,
    ::testing::Values(
        BadCase{"UnknownTopLevelKey", "panorama: {}\nfeaturs: {}\n",
                {"unknown field 'featurs'", "expected one of: panorama features eskf"}},
        BadCase{"UnknownPanoramaKey", "panorama:\n  radius: 5\n",
                {"panorama: unknown field 'radius'", "radius_m", "fov_h_deg", "T_body_pano"}},
        BadCase{"UnknownFeatureKey", "features:\n  threshold: 5\n",
                {"features: unknown field 'threshold'", "fast_threshold", "border_px"}},
        BadCase{"DuplicateKey", "panorama:\n  width_px: 10\n  width_px: 20\n",
                {"panorama", "duplicate field 'width_px'", "expected each key once"}},
        BadCase{"SectionNotAMapping", "panorama: 5\n", {"panorama", "expected a mapping"}},
        BadCase{"TopLevelNotAMapping", "- 1\n- 2\n", {"expected a YAML mapping at the top level"}},
        BadCase{"WrongTypeString", "panorama:\n  radius_m: far\n",
                {"panorama.radius_m", "expected a number", "'far'"}},
        BadCase{"WrongTypeList", "features:\n  cell_px: [1, 2]\n",
                {"features.cell_px", "expected a number", "a list"}},
        BadCase{"WrongTypeNull", "panorama:\n  width_px:\n", {"panorama.width_px", "expected a number"}},
        BadCase{"NonIntegerWidth", "panorama:\n  width_px: 10.5\n",
                {"panorama.width_px", "expected an integer", "'10.5'"}},
        BadCase{"WidthTooLarge", "panorama:\n  width_px: 16385\n",
                {"panorama.width_px", "expected an integer in [1, 16384]", "'16385'"}},
        BadCase{"HeightZero", "panorama:\n  height_px: 0\n",
                {"panorama.height_px", "expected an integer in [1, 16384]", "'0'"}},
        BadCase{"NegativeRadius", "panorama:\n  radius_m: -2\n",
                {"panorama.radius_m", "expected a radius > 0 metres", "'-2'"}},
        BadCase{"ZeroRadius", "panorama:\n  radius_m: 0\n", {"panorama.radius_m", "expected a radius > 0"}},
        BadCase{"InfiniteRadius", "panorama:\n  radius_m: .inf\n",
                {"panorama.radius_m", "expected a number", "'.inf'"}},
        BadCase{"FovHZero", "panorama:\n  fov_h_deg: 0\n",
                {"panorama.fov_h_deg", "expected a value in (0, 360] degrees", "'0'"}},
        BadCase{"FovHTooLarge", "panorama:\n  fov_h_deg: 360.5\n",
                {"panorama.fov_h_deg", "expected a value in (0, 360] degrees", "'360.5'"}},
        BadCase{"FovVZero", "panorama:\n  fov_v_deg: 0\n",
                {"panorama.fov_v_deg", "expected a value in (0, 180] degrees", "'0'"}},
        BadCase{"FovVTooLarge", "panorama:\n  fov_v_deg: 190\n",
                {"panorama.fov_v_deg", "expected a value in (0, 180] degrees", "'190'"}},
        BadCase{"FastThresholdZero", "features:\n  fast_threshold: 0\n",
                {"features.fast_threshold", "expected an integer in [1, 255]", "'0'"}},
        BadCase{"FastThresholdTooLarge", "features:\n  fast_threshold: 256\n",
                {"features.fast_threshold", "expected an integer in [1, 255]", "'256'"}},
        BadCase{"CellTooSmall", "features:\n  cell_px: 3\n", {"features.cell_px", "expected an integer >= 4"}},
        BadCase{"MaxPerCellZero", "features:\n  max_per_cell: 0\n",
                {"features.max_per_cell", "expected an integer >= 1"}},
        BadCase{"NegativeBorder", "features:\n  border_px: -1\n", {"features.border_px", "expected an integer >= 0"}},
        BadCase{"NonRigidScaled", "panorama:\n  T_body_pano:\n    - [2, 0, 0, 0]\n    - [0, 1, 0, 0]\n"
                                  "    - [0, 0, 1, 0]\n    - [0, 0, 0, 1]\n",
                {"panorama.T_body_pano", "rotation is not orthonormal", "expected < 1e-06"}},
        BadCase{"NonRigidReflection", "panorama:\n  T_body_pano:\n    - [-1, 0, 0, 0]\n    - [0, 1, 0, 0]\n"
                                      "    - [0, 0, 1, 0]\n    - [0, 0, 0, 1]\n",
                {"panorama.T_body_pano", "determinant < 0", "expected +1"}},
        BadCase{"NonRigidLastRow", "panorama:\n  T_body_pano:\n    - [1, 0, 0, 0]\n    - [0, 1, 0, 0]\n"
                                   "    - [0, 0, 1, 0]\n    - [0, 0, 0.1, 1]\n",
                {"panorama.T_body_pano", "expected the last row to be [0, 0, 0, 1]"}},
        BadCase{"MatrixWrongShape", "panorama:\n  T_body_pano:\n    - [1, 0, 0]\n    - [0, 1, 0]\n"
                                    "    - [0, 0, 1]\n    - [0, 0, 0]\n",
                {"panorama.T_body_pano[0]", "expected a row of 4 numbers"}},
        BadCase{"MatrixThreeRows", "panorama:\n  T_body_pano:\n" + kRows.substr(0, 3 * 19) ,
                {"panorama.T_body_pano", "expected a 4x4 matrix"}},
        BadCase{"MalformedYaml", "panorama:\n  radius_m: [1, 2\n  width_px: 3\n",
                {"malformed YAML at line"}},
        BadCase{"EskfUnknownPolicy", "eskf:\n  policy: sometimes\n",
                {"eskf.policy", "expected once or window", "'sometimes'"}},
        BadCase{"EskfUnknownResidual", "eskf:\n  residual: pixel\n",
                {"eskf.residual", "expected bearing_3d or tangent_2d", "'pixel'"}},
        BadCase{"EskfWindowTooSmall", "eskf:\n  window: 1\n", {"eskf.window", "expected an integer in [2, 32]"}},
        BadCase{"EskfZeroPixelSigma", "eskf:\n  pixel_sigma_px: 0\n", {"eskf.pixel_sigma_px", "> 0"}},
        BadCase{"EskfProbabilityOne", "eskf:\n  chi2_probability: 1\n",
                {"eskf.chi2_probability", "expected a probability in (0, 1)"}},
        BadCase{"EskfDepthRangeInverted", "eskf:\n  min_depth_m: 5\n  max_depth_m: 2\n",
                {"eskf", "expected max_depth_m > min_depth_m"}},
        BadCase{"EskfUnknownKey", "eskf:\n  windows: 4\n", {"eskf: unknown field 'windows'", "window"}},
        BadCase{"MalformedYamlTab", "panorama:\n\tradius_m: 1\n", {"malformed YAML at line 2"}},
        BadCase{"FrontendUnknownKind", "frontend:\n  kind: orb\n",
                {"frontend.kind", "expected hofa or klt", "'orb'"}},
        BadCase{"KltWindowTooSmall", "frontend:\n  klt_window_px: 2\n",
                {"frontend.klt_window_px", "expected an integer in [3, 101]", "'2'"}},
        BadCase{"KltPyramidTooDeep", "frontend:\n  klt_pyramid_levels: 9\n",
                {"frontend.klt_pyramid_levels", "expected an integer in [0, 8]", "'9'"}},
        BadCase{"KltZeroEpsilon", "frontend:\n  klt_epsilon: 0\n", {"frontend.klt_epsilon", "> 0", "'0'"}},
        BadCase{"KltNoFeatures", "frontend:\n  klt_max_features_per_camera: 0\n",
                {"frontend.klt_max_features_per_camera", "expected an integer in [1, 100000]"}},
        BadCase{"KltFastThresholdTooLarge", "frontend:\n  klt_fast_threshold: 256\n",
                {"frontend.klt_fast_threshold", "expected an integer in [1, 255]", "'256'"}},
        BadCase{"KltMinDistanceBelowAPixel", "frontend:\n  klt_min_distance_px: 0.5\n",
                {"frontend.klt_min_distance_px", "expected a distance in [1, 1000] pixels", "'0.5'"}},
        BadCase{"KltNegativeForwardBackward", "frontend:\n  klt_forward_backward_px: -1\n",
                {"frontend.klt_forward_backward_px", "> 0", "'-1'"}},
        BadCase{"KltRansacRightAngle", "frontend:\n  klt_ransac_angle_deg: 90\n",
                {"frontend.klt_ransac_angle_deg", "expected an angle in (0, 90) degrees", "'90'"}},
        BadCase{"KltNegativeThreads", "frontend:\n  klt_threads: -1\n",
                {"frontend.klt_threads", "expected an integer in [0, 64]", "'-1'"}},
        BadCase{"KltUnprefixedKey", "frontend:\n  window_px: 15\n",
                {"frontend: unknown field 'window_px'", "klt_window_px"}},
        BadCase{"HealthZeroLostFrames", "health:\n  lost_frames: 0\n",
                {"health.lost_frames", "expected an integer in [1, 1000000]", "'0'"}},
        BadCase{"HealthNegativeObservations", "health:\n  min_observations: -2\n",
                {"health.min_observations", "expected an integer in [0, 1000000]", "'-2'"}},
        BadCase{"HealthZeroRejectedFraction", "health:\n  max_rejected_fraction: 0\n",
                {"health.max_rejected_fraction", "expected a fraction in (0, 1]", "'0'"}},
        BadCase{"HealthReinitializeNotABoolean", "health:\n  reinitialize: yes please\n",
                {"health.reinitialize", "expected true or false", "'yes please'"}},
        BadCase{"InitBlockLongerThanAQuarterWindow", "init:\n  block_s: 0.5\n",
                {"init", "block_s 0.5 must be at most a quarter of window_s 1"}},
        BadCase{"InitNegativeAccelLimit", "init:\n  max_accel_std_mps2: -0.2\n",
                {"init.max_accel_std_mps2", "> 0", "'-0.2'"}},
        BadCase{"InitDynamicOneObservation", "init:\n  dynamic_min_observations: 1\n",
                {"init.dynamic_min_observations", "expected an integer in [2, 100000]", "'1'"}},
        BadCase{"InitDynamicZeroResidual", "init:\n  dynamic_max_residual_deg: 0\n",
                {"init.dynamic_max_residual_deg", "'0'"}},
        BadCase{"ZuptZeroSigma", "zupt:\n  sigma_mps: 0\n", {"zupt.sigma_mps", "> 0", "'0'"}},
        BadCase{"ZuptNotABoolean", "zupt:\n  enabled: maybe\n", {"zupt.enabled", "'maybe'"}},
        BadCase{"ZuptUnknownKey", "zupt:\n  max_disparity_px: 0.5\n", {"zupt: unknown field 'max_disparity_px'"}}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

TEST(EstimatorConfig, EskfKeysParseAndRoundTrip) {
  EstimatorConfig c = parse("eskf:\n  window: 6\n  policy: window\n  residual: tangent_2d\n  pixel_sigma_px: 0.75\n"
                            "  chi2_probability: 0.95\n  gravity_mps2: 9.80665\n  max_imu_step_s: 0.01\n");
  EXPECT_EQ(c.eskf.window, 6);
  EXPECT_EQ(c.eskf.policy, eskf::ObservationPolicy::window);
  EXPECT_EQ(c.eskf.residual, eskf::ResidualForm::tangent_2d);
  EXPECT_EQ(c.eskf.pixel_sigma_px, 0.75);
  EXPECT_EQ(c.eskf.propagation.gravity_world, Vec3(0, 0, -9.80665));
  apply_override(c, "eskf.min_parallax_deg=2.5");
  EXPECT_EQ(c.eskf.triangulation.min_parallax_rad, 2.5 * std::numbers::pi / 180.0);
  EXPECT_TRUE(parse(format_estimator_config(c)) == c);
}

TEST(EstimatorConfig, FrontendKindAndKltKeysParseAndRoundTrip) {
  EXPECT_EQ(EstimatorConfig{}.frontend.kind, FrontendKind::hofa);  // HOFA unless asked otherwise
  EstimatorConfig c = parse(
      "frontend:\n  kind: klt\n  klt_window_px: 21\n  klt_pyramid_levels: 3\n  klt_max_iterations: 50\n"
      "  klt_epsilon: 0.003\n  klt_max_features_per_camera: 150\n  klt_grid_cells: 8\n  klt_fast_threshold: 12\n"
      "  klt_min_distance_px: 7.5\n  klt_forward_backward_px: 0.3\n  klt_ransac_angle_deg: 0.4\n"
      "  klt_threads: 0\n  cell_px: 48\n");
  EXPECT_EQ(c.frontend.kind, FrontendKind::klt);
  const frontend::KltOptions& k = c.frontend.klt;
  EXPECT_EQ(k.window_px, 21);
  EXPECT_EQ(k.pyramid_levels, 3);
  EXPECT_EQ(k.max_iterations, 50);
  EXPECT_EQ(k.epsilon, 0.003);
  EXPECT_EQ(k.max_features_per_camera, 150);
  EXPECT_EQ(k.grid_cells, 8);
  EXPECT_EQ(k.fast_threshold, 12);
  EXPECT_EQ(k.min_distance_px, 7.5);
  EXPECT_EQ(k.forward_backward_px, 0.3);
  EXPECT_EQ(k.ransac_angle_deg, 0.4);
  EXPECT_EQ(k.threads, 0);
  EXPECT_EQ(c.frontend.hofa.cell_px, 48);  // HOFA's keys beside them, unprefixed
  EXPECT_EQ(c.hofa_options().cell_px, 48);
  apply_override(c, "frontend.kind=hofa");
  apply_override(c, "frontend.klt_epsilon=0.1");
  EXPECT_EQ(c.frontend.kind, FrontendKind::hofa);
  EXPECT_EQ(c.frontend.klt.epsilon, 0.1);
  EXPECT_TRUE(parse(format_estimator_config(c)) == c);
  EXPECT_NE(format_estimator_config(c).find("  kind: hofa\n"), std::string::npos);
  EXPECT_TRUE(throws_input_error_containing([] { resolve_estimator_config({}, {"frontend.kind=sift"}); },
                                            {"command line", "frontend.kind", "expected hofa or klt", "'sift'"}));
}

TEST(EstimatorConfig, HealthKeysParseAndRoundTrip) {
  EstimatorConfig c =
      parse("health:\n  min_observations: 25\n  lost_frames: 3\n  max_rejected_fraction: 0.7\n  min_tested: 8\n"
            "  reinitialize: false\n");
  EXPECT_FALSE(c.health.reinitialize);
  EXPECT_EQ(c.health.min_observations, 25);
  EXPECT_EQ(c.health.lost_frames, 3);
  EXPECT_EQ(c.health.max_rejected_fraction, 0.7);
  EXPECT_EQ(c.health.min_tested, 8);
  apply_override(c, "health.lost_frames=8");
  EXPECT_EQ(c.health.lost_frames, 8);
  EXPECT_TRUE(parse(format_estimator_config(c)) == c);
}

TEST(EstimatorConfig, InitAndZuptKeysParseAndRoundTrip) {
  EstimatorConfig c = parse(
      "init:\n  window_s: 2\n  block_s: 0.25\n  max_accel_std_mps2: 0.4\n  max_gyro_std_radps: 0.05\n"
      "  accel_bias_prior_mps2: 0.1\n  dynamic_window_s: 1.5\n  dynamic_min_frames: 12\n  dynamic_min_landmarks: 40\n"
      "  dynamic_min_observations: 4\n  dynamic_max_residual_deg: 0.5\nzupt:\n  enabled: false\n  span_s: 0.5\n  max_disparity_deg: 0.1\n"
      "  min_features: 20\n  sigma_mps: 0.02\n");
  EXPECT_EQ(c.init.window_s, 2.0);
  EXPECT_EQ(c.init.block_s, 0.25);
  EXPECT_EQ(c.init.max_accel_std_mps2, 0.4);
  EXPECT_EQ(c.init.max_gyro_std_radps, 0.05);
  EXPECT_EQ(c.init.accel_bias_prior_mps2, 0.1);
  EXPECT_EQ(c.dynamic_init.window_s, 1.5);
  EXPECT_EQ(c.dynamic_init.min_frames, 12);
  EXPECT_EQ(c.dynamic_init.max_residual_deg, 0.5);
  EXPECT_EQ(c.dynamic_init.min_landmarks, 40);
  EXPECT_EQ(c.dynamic_init.min_observations, 4);
  EXPECT_FALSE(c.zupt.enabled);
  EXPECT_EQ(c.zupt.span_s, 0.5);
  EXPECT_EQ(c.zupt.max_disparity_deg, 0.1);
  EXPECT_EQ(c.zupt.min_features, 20);
  EXPECT_EQ(c.zupt.sigma_mps, 0.02);
  apply_override(c, "zupt.enabled=true");
  EXPECT_TRUE(c.zupt.enabled);
  EXPECT_TRUE(parse(format_estimator_config(c)) == c);
}

TEST(EstimatorConfig, MissingFileNamesIt) {
  const std::filesystem::path file = test::temp_path("absent.yaml");
  EXPECT_TRUE(throws_input_error_containing([&] { load_estimator_config(file); },
                                            {file.string(), "file not found"}));
}

TEST(EstimatorConfig, ParseNamesTheGivenSource) {
  EXPECT_TRUE(throws_input_error_containing([] { parse_estimator_config("panorama: {width_px: -3}\n", "my.yaml"); },
                                            {"my.yaml: panorama.width_px: expected an integer in [1, 16384], got '-3'"}));
}

}  // namespace
}  // namespace sb
