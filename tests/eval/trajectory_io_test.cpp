// Reading trajectories in the three formats (estimator/eval/trajectory.h) and the covariance file
// (pose_covariance.h): real files written here and in ../shared, lossless round trips, and one test
// per kind of bad input, each an InputError naming the file, the line and what was expected.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>
#include <filesystem>
#include <string>

#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"
#include "eval_test_util.h"
#include "rig/rig_test_util.h"

namespace sb::eval {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path f = test::temp_path(name);
  test::write_text(f, text);
  return f;
}

const char* kEurocHeader = "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
                           "q_RS_z [], v_x, v_y, v_z, bw_x, bw_y, bw_z, ba_x, ba_y, ba_z\n";
const char* kMocapHeader = "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                           "q_RS_y [], q_RS_z []\n";

// The rotation of the unit quaternion (w, x, y, z) = (cos 30°, sin 30°·(0, 0.6, 0.8)).
Mat3 expected_rotation() {
  return Eigen::AngleAxisd(std::numbers::pi / 3.0, Vec3(0.0, 0.6, 0.8)).toRotationMatrix();
}
constexpr const char* kQw = "0.86602540378443865", *kQx = "0", *kQy = "0.29999999999999999", *kQz = "0.40000000000000002";

std::string mocap_row(const std::string& t, const std::string& p = "1,2,3") {
  return t + "," + p + "," + kQw + "," + kQx + "," + kQy + "," + kQz + "\n";
}
std::string tum_row(const std::string& t, const std::string& p = "1 2 3") {
  return t + " " + p + " " + kQx + " " + kQy + " " + kQz + " " + kQw + "\n";
}

// Quaternion text to rotation: a few ulp.
constexpr double kRotTol = 1e-15;

TEST(TrajectoryRead, EurocGroundTruthCsv) {
  const auto f = write("data.csv", std::string(kEurocHeader) + "100," + "1,2,3," + kQw + "," + kQx + "," + kQy +
                                       "," + kQz + ",0,0,0,0,0,0,0,0,0\n" + "200,4,5,6,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  const TrajectoryRead read = read_trajectory(f);
  const auto& poses = read.poses;
  EXPECT_EQ(read.format, TrajectoryFormat::euroc_ground_truth);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].t_ns, 100);
  EXPECT_EQ(poses[0].T_world_body.translation(), Vec3(1, 2, 3));
  EXPECT_LT(test::max_abs_diff(poses[0].T_world_body.linear(), expected_rotation()), kRotTol);
  EXPECT_EQ(poses[1].T_world_body.linear(), Mat3::Identity());
}

TEST(TrajectoryRead, TumViMocapCsvWithCrlf) {
  const auto f = write("mocap.csv", std::string(kMocapHeader) + "\r\n" + "1520530308189679351, 0.5 ,-1,2," + kQw +
                                        "," + kQx + "," + kQy + "," + kQz + "\r\n" + mocap_row("1520530308198012351"));
  const TrajectoryRead read = read_trajectory(f);
  const auto& poses = read.poses;
  EXPECT_EQ(read.format, TrajectoryFormat::tumvi_mocap);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].t_ns, 1520530308189679351LL);
  EXPECT_EQ(poses[1].t_ns, 1520530308198012351LL);
  EXPECT_EQ(poses[0].T_world_body.translation(), Vec3(0.5, -1, 2));
  EXPECT_LT(test::max_abs_diff(poses[0].T_world_body.linear(), expected_rotation()), kRotTol);
}

TEST(TrajectoryRead, TumTextWithCommentsTabsAndQuaternionLast) {
  const auto f = write("traj.txt", std::string("# timestamp tx ty tz qx qy qz qw\n\n") + tum_row("1403715274.30214") +
                                       "1403715274.3071\t4  5\t6 0 0 0 1\n# trailing comment\n");
  const TrajectoryRead read = read_trajectory(f);
  const auto& poses = read.poses;
  EXPECT_EQ(read.format, TrajectoryFormat::tum);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].t_ns, 1403715274302140000LL);
  EXPECT_EQ(poses[1].t_ns, 1403715274307100000LL);
  EXPECT_EQ(poses[1].T_world_body.translation(), Vec3(4, 5, 6));
  EXPECT_LT(test::max_abs_diff(poses[0].T_world_body.linear(), expected_rotation()), kRotTol);
}

TEST(TrajectoryRead, TumSecondsConvertToExactNanoseconds) {
  const auto f = write("t.txt", tum_row("0.5") + tum_row("12") + tum_row("1403636579.763555584") +
                                    tum_row("1403636579.7635555845") + tum_row("2.5e9"));
  const auto poses = read_trajectory(f).poses;
  ASSERT_EQ(poses.size(), 5u);
  EXPECT_EQ(poses[0].t_ns, 500000000LL);
  EXPECT_EQ(poses[1].t_ns, 12000000000LL);
  EXPECT_EQ(poses[2].t_ns, 1403636579763555584LL);
  EXPECT_EQ(poses[3].t_ns, 1403636579763555585LL);  // a tenth decimal rounds half up
  EXPECT_EQ(poses[4].t_ns, 2500000000000000000LL);  // exponent form, through a double (exact here)
}

TEST(TrajectoryRead, DatasetFolderPrefersGroundTruthThenMocap) {
  const fs::path root = test::temp_path("dataset");
  fs::remove_all(root);
  test::write_text(root / "mav0" / "mocap0" / "data.csv", std::string(kMocapHeader) + mocap_row("7"));
  EXPECT_EQ(read_trajectory(root).poses.front().t_ns, 7);
  EXPECT_EQ(read_trajectory(root).format, TrajectoryFormat::tumvi_mocap);
  EXPECT_EQ(read_trajectory(root / "mav0").poses.front().t_ns, 7);
  test::write_text(root / "mav0" / "state_groundtruth_estimate0" / "data.csv",
                   std::string(kEurocHeader) + "9,1,2,3,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_EQ(read_trajectory(root).poses.front().t_ns, 9);
  EXPECT_EQ(read_trajectory(root).format, TrajectoryFormat::euroc_ground_truth);
  EXPECT_EQ(read_trajectory(root).report.file, root / "mav0" / "state_groundtruth_estimate0" / "data.csv");
}

TEST(TrajectoryWrite, TumRoundTripIsLossless) {
  auto poses = test::lissajous_trajectory(200);
  // Timestamps that no double in seconds can hold (EuRoC-size, odd nanoseconds).
  for (std::size_t k = 0; k < poses.size(); ++k) poses[k].t_ns = 1403636579763555584LL + static_cast<TimeNs>(k) * 4999999LL;
  const fs::path f = test::temp_path("round_trip.tum");
  write_tum_trajectory(f, poses);
  EXPECT_NE(test::read_text(f).find("\n1403636579.763555584 "), std::string::npos);
  const auto back = read_trajectory(f).poses;
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(back[k].t_ns, poses[k].t_ns);
    const Vec3 a = poses[k].T_world_body.translation(), b = back[k].T_world_body.translation();
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(test::same_bits(a[i], b[i])) << k;
    // Matrix → quaternion → matrix: the quaternion is exact in the file; each conversion rounds to
    // an ulp or two of entries ≤ 1.
    EXPECT_LT(test::max_abs_diff(back[k].T_world_body.linear(), poses[k].T_world_body.linear()), 1e-15) << k;
  }
}

TEST(TrajectoryRead, RealEurocTumViAndTumFiles) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path data = test::shared_dir() / "data";
  const TrajectoryRead euroc_read = read_trajectory(data / "euroc_v101_micro");
  const auto& euroc = euroc_read.poses;
  EXPECT_EQ(euroc_read.format, TrajectoryFormat::euroc_ground_truth);
  EXPECT_FALSE(euroc_read.report.any_skipped());
  ASSERT_EQ(euroc.size(), 2895u);
  EXPECT_EQ(euroc.front().t_ns, 1403715273262142976LL);
  const TrajectoryRead tum_read = read_trajectory(data / "euroc_v101_micro/extras/V1_01_easy_original_groundtruth.tum.txt");
  const auto& tum = tum_read.poses;
  EXPECT_EQ(tum_read.format, TrajectoryFormat::tum);
  EXPECT_FALSE(tum_read.report.any_skipped());
  ASSERT_EQ(tum.size(), 28712u);
  EXPECT_EQ(tum.front().t_ns, 1403715274302140000LL);  // "1403715274.30214"
  EXPECT_EQ(tum.front().T_world_body.translation(), Vec3(0.878612, 2.142470, 0.947262));
  const TrajectoryRead mocap_read = read_trajectory(data / "tumvi_room1_calib_gt/dataset-room1_512_16");
  const auto& mocap = mocap_read.poses;
  EXPECT_EQ(mocap_read.format, TrajectoryFormat::tumvi_mocap);
  EXPECT_FALSE(mocap_read.report.any_skipped());
  ASSERT_EQ(mocap.size(), 16541u);
  EXPECT_EQ(mocap.front().t_ns, 1520530308189679351LL);
  EXPECT_EQ(mocap.front().T_world_body.translation(), Vec3(0.8417820384, -0.2193354118, 1.2499749141));
}

// ---- bad trajectories ----

TEST(TrajectoryReadErrors, MissingFileOrFolder) {
  const auto f = test::temp_path("absent.txt");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_trajectory(f); }, {f.string(), "file not found",
                                                                                 "expected a trajectory"}));
  const fs::path dir = test::temp_path("empty_dataset");
  fs::create_directories(dir / "mav0");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(dir); }, {"dataset folder without a trajectory", "state_groundtruth_estimate0", "mocap0"}));
}

TEST(TrajectoryReadErrors, WrongColumnCount) {
  const auto csv = write("seven.csv", std::string(kMocapHeader) + "1,2,3,4,5,6,7\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(csv); },
      {csv.string() + ": line 2: expected 17 comma-separated fields (EuRoC ground truth) or 8", "got 7"}));
  const auto mocap = write("mocap.csv", mocap_row("1") + mocap_row("2", "1,2,3,4"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(mocap); }, {mocap.string() + ": line 2: expected 8 comma-separated fields", "got 9"}));
  const auto tum = write("tum.txt", std::string("# t x y z qx qy qz qw\n") + tum_row("1") + "2 1 2 3 0 0 1\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); },
      {tum.string() + ": line 3: expected 8 space-separated fields (t[s] x y z qx qy qz qw), got 7"}));
  const auto euroc = write("gt.csv", std::string(kEurocHeader) + "1,1,2,3,1,0,0,0,0,0,0,0,0,0,0,0,0\n2,1,2,3,1,0,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(euroc); }, {euroc.string() + ": line 3: expected 17 comma-separated fields", "got 8"}));
}

TEST(TrajectoryReadErrors, NonNumericField) {
  const auto tum = write("tum.txt", tum_row("1") + tum_row("2", "1 abc 3"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); }, {tum.string() + ": line 2: column 3: expected a number, got 'abc'"}));
  const auto t = write("t.txt", tum_row("1.5s"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(t); },
      {t.string() + ": line 1: column 1: expected a non-negative timestamp in seconds, got '1.5s'"}));
  const auto neg = write("neg.txt", tum_row("-1.5"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_trajectory(neg); },
                                                  {neg.string() + ": line 1: column 1: expected a non-negative"}));
  const auto mocap = write("mocap.csv", mocap_row("1.5e9"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(mocap); },
      {mocap.string() + ": line 1: column 1: expected a non-negative integer timestamp in nanoseconds, got '1.5e9'"}));
}

TEST(TrajectoryReadErrors, NanField) {
  const auto tum = write("tum.txt", tum_row("1", "1 2 nan"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); }, {tum.string() + ": line 1: column 4: expected a finite number, got 'nan'"}));
  const auto mocap = write("mocap.csv", mocap_row("1", "inf,2,3"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(mocap); }, {mocap.string() + ": line 1: column 2: expected a finite number, got 'inf'"}));
}

TEST(TrajectoryReadErrors, NonMonotonicTimestamps) {
  const auto tum = write("tum.txt", tum_row("1.0") + tum_row("2.0") + tum_row("1.5"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); },
      {tum.string() + ": line 3: timestamp 1500000000 ns is less than timestamp 2000000000 ns at line 2",
       "strictly increasing"}));
}

TEST(TrajectoryRead, RepeatedTimestampKeepsTheFirstRowAndCountsTheOthers) {
  // TUM RGB-D ground truth style: a stamp listed three times with different poses.
  const auto tum = write("repeat.txt", std::string("# timestamp tx ty tz qx qy qz qw\n") + tum_row("1.5", "1 2 3") +
                                           tum_row("2.5", "4 5 6") + tum_row("2.5", "7 8 9") + tum_row("2.5", "0 0 0") +
                                           tum_row("3.5", "1 1 1"));
  const TrajectoryRead read = read_trajectory(tum);
  ASSERT_EQ(read.poses.size(), 3u);
  EXPECT_EQ(read.poses[1].t_ns, 2500000000LL);
  EXPECT_EQ(read.poses[1].T_world_body.translation(), Vec3(4, 5, 6));  // the first row of 2.5 s
  EXPECT_EQ(read.poses[2].t_ns, 3500000000LL);
  EXPECT_EQ(read.report.file, tum);
  EXPECT_EQ(read.report.rows_kept, 3);
  EXPECT_EQ(read.report.repeated_stamps_skipped, 2);
  EXPECT_EQ(read.report.first_repeated_line, 4);
  EXPECT_EQ(read.report.first_repeated_kept_line, 3);
  const std::vector<std::string> warnings = read_warnings(read.report);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], tum.string() + ": 2 rows with a repeated timestamp skipped (the first at line 4 repeats "
                                        "line 3; the first row of each timestamp is kept)");
}

TEST(TrajectoryRead, RepeatedTimestampPolicyIsTheSameInEveryFormat) {
  const auto mocap = write("mocap.csv", std::string(kMocapHeader) + mocap_row("5", "1,2,3") + mocap_row("5", "4,5,6"));
  const auto euroc = write("gt.csv", std::string(kEurocHeader) + "5,1,2,3,1,0,0,0,0,0,0,0,0,0,0,0,0\n" +
                                         "5,4,5,6,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  // 1.0000000001 s rounds to the same nanosecond as 1 s.
  const auto tum = write("tum.txt", tum_row("1", "1 2 3") + tum_row("1.0000000001", "4 5 6"));
  for (const fs::path& f : {mocap, euroc, tum}) {
    const TrajectoryRead read = read_trajectory(f);
    ASSERT_EQ(read.poses.size(), 1u) << f;
    EXPECT_EQ(read.poses[0].T_world_body.translation(), Vec3(1, 2, 3)) << f;
    EXPECT_EQ(read.report.repeated_stamps_skipped, 1) << f;
  }
}

TEST(TrajectoryReadErrors, StrictRefusesARepeatedTimestampNamingBothLines) {
  const auto mocap = write("mocap.csv", std::string(kMocapHeader) + mocap_row("5") + mocap_row("5"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(mocap, RepeatedStamps::refuse); },
      {mocap.string() + ": line 3: timestamp 5 ns repeats timestamp 5 ns at line 2", "strictly increasing"}));
  const auto tum = write("tum.txt", tum_row("1") + tum_row("1.0000000001"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_trajectory(tum, RepeatedStamps::refuse); },
                                                  {tum.string() + ": line 2: timestamp 1000000000 ns repeats"}));
}

TEST(TrajectoryReadErrors, DecreasingTimestampAfterARepeatIsStillAnError) {
  const auto tum = write("tum.txt", tum_row("2") + tum_row("2") + tum_row("1"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); },
      {tum.string() + ": line 3: timestamp 1000000000 ns is less than timestamp 2000000000 ns at line 1"}));
}

TEST(TrajectoryReadErrors, ASkippedRepeatIsStillValidated) {
  const auto tum = write("tum.txt", tum_row("2") + tum_row("2", "1 abc 3"));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); }, {tum.string() + ": line 2: column 3: expected a number, got 'abc'"}));
}

TEST(TrajectoryReadErrors, NonUnitQuaternion) {
  const auto tum = write("tum.txt", "1 0 0 0 0 0 0 0.998\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(tum); },
      {tum.string() + ": line 1: columns 5-8 (qx qy qz qw): quaternion has norm 0.998", "expected a unit quaternion"}));
  const auto mocap = write("mocap.csv", "1,0,0,0,0.5,0,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_trajectory(mocap); }, {mocap.string() + ": line 1: columns 5-8 (q_w, q_x, q_y, q_z): quaternion has norm 0.5"}));
  // Within 1e-3 of unit norm is accepted (and normalised).
  EXPECT_NO_THROW(read_trajectory(write("ok.txt", "1 0 0 0 0 0 0 1.0009\n")));
}

TEST(TrajectoryReadErrors, EmptyTrajectory) {
  const auto f = write("empty.txt", "# t x y z qx qy qz qw\n\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_trajectory(f); }, {f.string() + ": no poses"}));
  const auto g = write("gt.csv", kEurocHeader);
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_trajectory(g); }, {g.string() + ": no poses"}));
}

// ---- covariance file ----

TEST(PoseCovarianceFile, RoundTripIsBitForBit) {
  std::vector<PoseCovariance> rows;
  test::SplitMix64 rng(11);
  for (int k = 0; k < 20; ++k) {
    Mat6 A;
    for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = rng.gaussian() * 1e-2;
    PoseCovariance c;
    c.t_ns = 1403636579763555584LL + k * 50000000LL;
    c.P_dtheta_dp = A * A.transpose() + 1e-6 * Mat6::Identity();
    c.P_dtheta_dp = 0.5 * (c.P_dtheta_dp + c.P_dtheta_dp.transpose()).eval();
    rows.push_back(c);
  }
  const fs::path f = test::temp_path("pose_covariance.csv");
  write_pose_covariance_csv(f, rows);
  EXPECT_EQ(test::read_text(f).rfind("# t_ns, then the 21 upper-triangle entries (row-major) of the 6x6 covariance "
                                     "of [dtheta_body, dp_world]\n",
                                     0),
            0u);
  const auto back = read_pose_covariance_csv(f);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].t_ns, rows[k].t_ns);
    for (int i = 0; i < 36; ++i) {
      EXPECT_TRUE(test::same_bits(back[k].P_dtheta_dp(i / 6, i % 6), rows[k].P_dtheta_dp(i / 6, i % 6))) << k << " " << i;
    }
  }
}

std::string cov_row(const std::string& t, const std::string& diag = "1") {
  std::string s = t;
  for (int r = 0; r < 6; ++r) {
    for (int c = r; c < 6; ++c) s += r == c ? "," + diag : ",0";
  }
  return s + "\n";
}

TEST(PoseCovarianceFileErrors, EachBadRowNamesFileAndLine) {
  const auto count = write("count.csv", std::string("# header\n") + cov_row("1") + "2,1,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_pose_covariance_csv(count); }, {count.string() + ": line 3: expected 22 comma-separated fields", "got 4"}));
  const auto pd = write("pd.csv", cov_row("1", "-1"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_pose_covariance_csv(pd); },
                                                  {pd.string() + ": line 1: the covariance is not positive definite"}));
  const auto order = write("order.csv", cov_row("5") + cov_row("4"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_pose_covariance_csv(order); },
                                                  {order.string() + ": line 2: timestamp 4 ns is less than"}));
  const auto nan = write("nan.csv", cov_row("1", "nan"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_pose_covariance_csv(nan); },
                                                  {nan.string() + ": line 1: column 2: expected a finite number"}));
  const auto empty = write("empty.csv", "# nothing\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_pose_covariance_csv(empty); },
                                                  {empty.string() + ": no data rows"}));
  const auto missing = test::temp_path("absent.csv");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_pose_covariance_csv(missing); },
                                                  {missing.string() + ": file not found"}));
}

}  // namespace
}  // namespace sb::eval
