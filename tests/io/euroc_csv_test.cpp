// The EuRoC CSV readers (estimator/io/euroc_csv.h): the real EuRoC V1_01 ground truth and IMU
// from ../shared, lossless number parsing, and one test per kind of bad file, each an InputError
// naming the file and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "spherebench/core/io/euroc_csv.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

std::filesystem::path euroc_mav0() { return test::shared_dir() / "data" / "euroc_v101_micro" / "mav0"; }

const char* kGtHeader = "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
                        "q_RS_z [], v_x, v_y, v_z, bw_x, bw_y, bw_z, ba_x, ba_y, ba_z\n";
const char* kImuHeader = "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

std::string gt_row(long long t, const char* q = "1,0,0,0") {
  return std::to_string(t) + ",1,2,3," + q + ",0.1,0.2,0.3,0.01,0.02,0.03,-0.1,-0.2,-0.3\n";
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const std::filesystem::path f = test::temp_path(name);
  test::write_text(f, text);
  return f;
}

TEST(EurocCsv, RealEurocGroundTruth) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const ReadRows<GroundTruthState> read = read_ground_truth_csv(euroc_mav0() / "state_groundtruth_estimate0" / "data.csv");
  EXPECT_FALSE(read.report.any_skipped());
  const std::vector<GroundTruthState>& gt = read.rows;
  ASSERT_EQ(gt.size(), 2895u);
  // First row: 1403715273262142976,0.878895,2.1834,0.948427,0.069433,-0.824237,-0.106942,-0.551702,
  // 0.00157587,0.00179383,-0.00231615,-0.00224703,0.0215352,0.0770299,-0.0180115,0.0659796,0.0309774
  EXPECT_EQ(gt[0].t_ns, 1403715273262142976LL);
  EXPECT_EQ(gt[0].p_world, Vec3(0.878895, 2.1834, 0.948427));
  EXPECT_EQ(gt[0].q_world_body.w(), 0.069433);
  EXPECT_EQ(gt[0].q_world_body.x(), -0.824237);
  EXPECT_EQ(gt[0].q_world_body.y(), -0.106942);
  EXPECT_EQ(gt[0].q_world_body.z(), -0.551702);
  EXPECT_EQ(gt[0].v_world, Vec3(0.00157587, 0.00179383, -0.00231615));
  EXPECT_EQ(gt[0].gyro_bias, Vec3(-0.00224703, 0.0215352, 0.0770299));
  EXPECT_EQ(gt[0].accel_bias, Vec3(-0.0180115, 0.0659796, 0.0309774));
  for (std::size_t i = 1; i < gt.size(); ++i) ASSERT_GT(gt[i].t_ns, gt[i - 1].t_ns);
  // This slice keeps the ground truth at 20 Hz (every 10th row of EuRoC's 200 Hz).
  EXPECT_NEAR(static_cast<double>(gt[1].t_ns - gt[0].t_ns), 5e7, 1e3);
}

TEST(EurocCsv, RealEurocImu) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const ReadRows<ImuSample> read = read_imu_csv(euroc_mav0() / "imu0" / "data.csv");
  EXPECT_FALSE(read.report.any_skipped());
  EXPECT_EQ(read.report.rows_kept, 29120);
  const std::vector<ImuSample>& imu = read.rows;
  ASSERT_EQ(imu.size(), 29120u);
  EXPECT_EQ(imu[0].t_ns, 1403715273262142976LL);
  EXPECT_EQ(imu[0].gyro_radps, Vec3(-0.0020943951023931952, 0.017453292519943295, 0.07749261878854824));
  EXPECT_EQ(imu[0].accel_mps2, Vec3(9.0874956666666655, 0.13075533333333333, -3.6938381666666662));
  // At rest the specific force is about g.
  EXPECT_NEAR(imu[0].accel_mps2.norm(), 9.81, 0.2);
}

// The real EuRoC V1_01 IMU log (29 120 rows, a header line first) with data row `row` changed by
// `edit` (given the row's fields), written under `name`; returns the file and the row's line.
std::pair<std::filesystem::path, int> real_imu_log_with(const std::string& name, std::size_t row,
                                                        const std::function<void(std::vector<std::string>&)>& edit) {
  std::istringstream in(test::read_text(euroc_mav0() / "imu0" / "data.csv"));
  std::string text;
  int line = 0, edited_line = 0;
  std::size_t data_row = 0;
  for (std::string l; std::getline(in, l);) {
    ++line;
    if (!l.empty() && l[0] != '#' && data_row++ == row) {
      std::vector<std::string> fields;
      std::stringstream ls(l);
      for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
      edit(fields);
      l.clear();
      for (std::size_t k = 0; k < fields.size(); ++k) l += (k ? "," : "") + fields[k];
      edited_line = line;
    }
    text += l + "\n";
  }
  return {write(name, text), edited_line};
}

TEST(EurocCsv, RealImuLogWithOneNonFiniteRowLosesOnlyThatRow) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const std::vector<ImuSample> clean = read_imu_csv(euroc_mav0() / "imu0" / "data.csv").rows;
  const std::size_t row = 12000;
  const auto [file, line] = real_imu_log_with("imu_nan.csv", row, [](std::vector<std::string>& f) { f[5] = "nan"; });
  EXPECT_EQ(line, 12002);  // header on line 1
  const ReadRows<ImuSample> read = read_imu_csv(file);
  ASSERT_EQ(read.rows.size(), clean.size() - 1);
  EXPECT_EQ(read.report.nonfinite_rows_skipped, 1);
  EXPECT_EQ(read.report.first_nonfinite_line, line);
  EXPECT_EQ(read.report.first_nonfinite_field, "column 6: 'nan'");
  // Every other sample is read as in the clean log: a 10 ms gap instead of two 5 ms steps.
  for (std::size_t k = 0; k < read.rows.size(); ++k) {
    const ImuSample& want = clean[k < row ? k : k + 1];
    ASSERT_EQ(read.rows[k].t_ns, want.t_ns) << k;
    ASSERT_EQ(read.rows[k].gyro_radps, want.gyro_radps) << k;
    ASSERT_EQ(read.rows[k].accel_mps2, want.accel_mps2) << k;
  }
  EXPECT_EQ(read.rows[row].t_ns - read.rows[row - 1].t_ns, clean[row + 1].t_ns - clean[row - 1].t_ns);
}

TEST(EurocCsvErrors, RealImuLogWithOneMalformedRowIsAnErrorNamingFileAndLine) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const auto [text_file, text_line] =
      real_imu_log_with("imu_text.csv", 20000, [](std::vector<std::string>& f) { f[2] = "0.01x"; });
  EXPECT_TRUE(test::throws_input_error_containing(
      [&file = text_file] { read_imu_csv(file); },
      {text_file.string() + ": line " + std::to_string(text_line) + ": column 3: expected a number, got '0.01x'"}));
  const auto [short_file, short_line] =
      real_imu_log_with("imu_short.csv", 20000, [](std::vector<std::string>& f) { f.pop_back(); });
  EXPECT_TRUE(test::throws_input_error_containing(
      [&file = short_file] { read_imu_csv(file); },
      {short_file.string() + ": line " + std::to_string(short_line) + ": expected 7 comma-separated fields", "got 6"}));
}

TEST(EurocCsv, NumbersReadBackBitForBitAndFormattingIsTolerated) {
  const auto f = write("imu.csv", std::string(kImuHeader) + "\n# comment\n" +
                                      "100, 0.1 ,-0,1e-300,+2.5,-1.7976931348623157e308,4.9406564584124654e-324\r\n" +
                                      "200,1,2,3,4,5,6\n\n");
  const auto imu = read_imu_csv(f).rows;
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].t_ns, 100);
  EXPECT_TRUE(test::same_bits(imu[0].gyro_radps.x(), 0.1));
  EXPECT_TRUE(test::same_bits(imu[0].gyro_radps.y(), -0.0));
  EXPECT_TRUE(test::same_bits(imu[0].gyro_radps.z(), 1e-300));
  EXPECT_EQ(imu[0].accel_mps2.x(), 2.5);
  EXPECT_EQ(imu[0].accel_mps2.y(), -1.7976931348623157e308);
  EXPECT_EQ(imu[0].accel_mps2.z(), 4.9406564584124654e-324);
}

TEST(EurocCsv, TracksAndLandmarks) {
  const auto tracks = read_tracks_csv(write("tracks.csv", "# t_ns, id, u [px], v [px]\n"
                                                          "50,3,10.5,20.25\n50,1,0,0\n100,3,11,21\n"));
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[1].t_ns, 50);
  EXPECT_EQ(tracks[1].id, 1);
  EXPECT_EQ(tracks[0].uv_px, Vec2(10.5, 20.25));
  EXPECT_TRUE(read_tracks_csv(write("empty.csv", "# t_ns, id, u [px], v [px]\n")).empty());
  const auto lm = read_landmarks_csv(write("lm.csv", "# id, x [m], y [m], z [m]\n7,1,2,3\n-2,0.5,0.25,0\n"));
  ASSERT_EQ(lm.size(), 2u);
  EXPECT_EQ(lm[1].id, -2);
  EXPECT_EQ(lm[0].p_world, Vec3(1, 2, 3));
}

// ---- bad files: each an InputError naming the file and the line ----

TEST(EurocCsvErrors, MissingFile) {
  const auto f = test::temp_path("absent.csv");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(f); }, {f.string(), "file not found"}));
}

TEST(EurocCsvErrors, WrongColumnCount) {
  const auto g = write("gt.csv", std::string(kGtHeader) + gt_row(1) + "2,1,2,3,1,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_ground_truth_csv(g); },
                                                  {g.string() + ": line 3: expected 17 comma-separated fields",
                                                   "got 16"}));
  const auto i = write("imu.csv", std::string(kImuHeader) + "1,0,0,0,0,0,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(i); },
                                                  {i.string() + ": line 2: expected 7 comma-separated fields",
                                                   "got 8"}));
  const auto t = write("tracks.csv", "1,2,3\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_tracks_csv(t); },
                                                  {t.string() + ": line 1: expected 4 comma-separated fields"}));
}

TEST(EurocCsvErrors, NonMonotonicTimestamps) {
  const auto g = write("gt.csv", std::string(kGtHeader) + gt_row(10) + gt_row(20) + gt_row(15));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_ground_truth_csv(g); },
      {g.string() + ": line 4: timestamp 15 ns is less than timestamp 20 ns at line 3", "strictly increasing"}));
  const auto t = write("tracks.csv", "20,1,0,0\n10,1,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_tracks_csv(t); },
                                                  {t.string() + ": line 2: timestamp 10 ns is less than"}));
}

TEST(EurocCsv, AnImuRowLoggedOutOfOrderIsSkippedAndCounted) {
  // 10, 20, then 15 (the sample logged late) and 30: the late row is skipped, the stream goes on.
  const auto i = write("imu.csv", std::string(kImuHeader) + "10,0,0,0,0,0,9.8\n20,0,0,0,0,0,9.8\n"
                                                              "15,0,0,0,0,0,9.8\n30,0,0,0,0,0,9.8\n");
  const ReadRows<ImuSample> r = read_imu_csv(i);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[2].t_ns, 30);
  EXPECT_EQ(r.report.out_of_order_rows_skipped, 1);
  EXPECT_EQ(r.report.first_out_of_order_line, 4);
  EXPECT_EQ(r.report.first_out_of_order_kept_line, 3);
  const std::vector<std::string> w = read_warnings(r.report);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("1 row stamped before an earlier row skipped (the first at line 4, after line 3"),
            std::string::npos) << w[0];
}

TEST(EurocCsvErrors, StrictRefusesAnImuRowLoggedOutOfOrder) {
  const auto i = write("imu.csv", std::string(kImuHeader) + "10,0,0,0,0,0,9.8\n20,0,0,0,0,0,9.8\n15,0,0,0,0,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_imu_csv(i, RepeatedStamps::refuse); },
      {i.string() + ": line 4: timestamp 15 ns is less than timestamp 20 ns at line 3"}));
}

TEST(EurocCsvErrors, StrictRefusesARepeatedTimestampNamingBothLines) {
  const auto i = write("imu.csv", std::string(kImuHeader) + "5,0,0,0,0,0,9.8\n5,0,0,0,0,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_imu_csv(i, RepeatedStamps::refuse); },
      {i.string() + ": line 3: timestamp 5 ns repeats timestamp 5 ns at line 2", "strictly increasing"}));
  const auto g = write("gt.csv", std::string(kGtHeader) + gt_row(1) + gt_row(2) + gt_row(2));
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_ground_truth_csv(g, RepeatedStamps::refuse); },
      {g.string() + ": line 4: timestamp 2 ns repeats timestamp 2 ns at line 3"}));
}

TEST(EurocCsvErrors, DuplicateIdsInTracksAndLandmarks) {
  const auto t = write("tracks.csv", "5,1,0,0\n5,2,0,0\n5,1,3,3\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_tracks_csv(t); },
                                                  {t.string() + ": line 3: landmark id 1 appears twice"}));
  const auto l = write("lm.csv", "1,0,0,0\n1,1,1,1\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_landmarks_csv(l); },
                                                  {l.string() + ": line 2: landmark id 1 repeats"}));
}

TEST(EurocCsv, ImuRepeatedTimestampsKeepTheFirstRowAndAreCounted) {
  // The Seeker rig's IMU logs some samples twice, with other readings.
  const auto i = write("imu_dup.csv", std::string(kImuHeader) + "5,1,0,0,0,0,9.8\n5,2,0,0,0,0,9.8\n10,3,0,0,0,0,9.8\n" +
                                          "15,4,0,0,0,0,9.8\n15,5,0,0,0,0,9.8\n");
  const ReadRows<ImuSample> read = read_imu_csv(i);
  ASSERT_EQ(read.rows.size(), 3u);
  EXPECT_EQ(read.rows[0].gyro_radps.x(), 1.0);  // the first of the repeated rows is kept
  EXPECT_EQ(read.rows[1].t_ns, 10);
  EXPECT_EQ(read.rows[2].gyro_radps.x(), 4.0);
  EXPECT_EQ(read.report.repeated_stamps_skipped, 2);
  EXPECT_EQ(read.report.first_repeated_line, 3);
  EXPECT_EQ(read.report.first_repeated_kept_line, 2);
  EXPECT_EQ(read.report.rows_kept, 3);
}

TEST(EurocCsv, GroundTruthRepeatedTimestampsKeepTheFirstRowAndAreCounted) {
  const auto g = write("gt_dup.csv", std::string(kGtHeader) + gt_row(1) + gt_row(2) +
                                         "2,9,9,9,1,0,0,0,0,0,0,0,0,0,0,0,0\n" + gt_row(3));
  const ReadRows<GroundTruthState> read = read_ground_truth_csv(g);
  ASSERT_EQ(read.rows.size(), 3u);
  EXPECT_EQ(read.rows[1].p_world, Vec3(1, 2, 3));
  EXPECT_EQ(read.report.repeated_stamps_skipped, 1);
  EXPECT_EQ(read.report.first_repeated_line, 4);
}

TEST(EurocCsvErrors, ASkippedRepeatIsStillValidated) {
  const auto bad = write("imu_dup_bad.csv", std::string(kImuHeader) + "5,1,0,0,0,0,9.8\n5,abc,0,0,0,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(bad); },
                                                  {bad.string() + ": line 3: column 2: expected a number, got 'abc'"}));
}

TEST(EurocCsv, ImuRowWithANonFiniteReadingIsSkippedAndCounted) {
  const auto i = write("imu.csv", std::string(kImuHeader) + "5,0,0,0,0,0,9.8\n10,0,nan,0,0,0,9.8\n" +
                                      "15,0,0,0,-inf,0,9.8\n20,1,0,0,0,0,9.8\n");
  const ReadRows<ImuSample> read = read_imu_csv(i);
  ASSERT_EQ(read.rows.size(), 2u);
  EXPECT_EQ(read.rows[0].t_ns, 5);
  EXPECT_EQ(read.rows[1].t_ns, 20);  // 10 and 15 are a gap
  EXPECT_EQ(read.report.nonfinite_rows_skipped, 2);
  EXPECT_EQ(read.report.first_nonfinite_line, 3);
  EXPECT_EQ(read.report.first_nonfinite_field, "column 3: 'nan'");
  EXPECT_EQ(read.report.repeated_stamps_skipped, 0);
  const std::vector<std::string> warnings = read_warnings(read.report);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], i.string() + ": 2 rows with a non-finite reading skipped (the first at line 3, column 3: "
                                      "'nan'; the stream has a gap there)");
}

TEST(EurocCsv, ImuRowAfterANonFiniteRowWithItsTimestampIsKept) {
  // The first row of t = 10 is unusable; the next row of t = 10 is the first usable one.
  const auto i = write("imu.csv", std::string(kImuHeader) + "5,0,0,0,0,0,9.8\n10,inf,0,0,0,0,9.8\n10,2,0,0,0,0,9.8\n");
  const ReadRows<ImuSample> read = read_imu_csv(i);
  ASSERT_EQ(read.rows.size(), 2u);
  EXPECT_EQ(read.rows[1].gyro_radps.x(), 2.0);
  EXPECT_EQ(read.report.nonfinite_rows_skipped, 1);
  EXPECT_EQ(read.report.repeated_stamps_skipped, 0);
  // Strict reading still refuses the repeated timestamp.
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(i, RepeatedStamps::refuse); },
                                                  {i.string() + ": line 4: timestamp 10 ns repeats timestamp 10 ns at line 3"}));
}

TEST(EurocCsvErrors, NanReading) {
  const auto g = write("gt.csv", std::string(kGtHeader) + gt_row(1, "1,0,0,inf"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_ground_truth_csv(g); },
                                                  {g.string() + ": line 2: column 8: expected a finite number"}));
}

TEST(EurocCsvErrors, NonNumericField) {
  const auto i = write("imu.csv", std::string(kImuHeader) + "5,0,0,0,abc,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(i); },
                                                  {i.string() + ": line 2: column 5: expected a number, got 'abc'"}));
  const auto e = write("empty_field.csv", std::string(kImuHeader) + "5,0,,0,0,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(e); },
                                                  {e.string() + ": line 2: column 3: expected a number, got ''"}));
  const auto t = write("t.csv", std::string(kImuHeader) + "1.5e9,0,0,0,0,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing(
      [&] { read_imu_csv(t); },
      {t.string() + ": line 2: column 1: expected a non-negative integer timestamp in nanoseconds, got '1.5e9'"}));
  const auto n = write("neg.csv", std::string(kImuHeader) + "-5,0,0,0,0,0,9.8\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(n); },
                                                  {n.string() + ": line 2: column 1: expected a non-negative integer"}));
  const auto id = write("tr.csv", "5,x1,0,0\n");
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_tracks_csv(id); },
                                                  {id.string() + ": line 1: column 2: expected an integer landmark id"}));
}

TEST(EurocCsvErrors, NonUnitQuaternion) {
  const auto g = write("gt.csv", std::string(kGtHeader) + gt_row(1, "0.5,0,0,0"));
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_ground_truth_csv(g); },
                                                  {g.string() + ": line 2: columns 5-8: quaternion", "norm 0.5",
                                                   "expected a unit quaternion"}));
}

TEST(EurocCsvErrors, NoDataRows) {
  const auto g = write("gt.csv", kGtHeader);
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_ground_truth_csv(g); },
                                                  {g.string() + ": no data rows"}));
  const auto i = write("imu.csv", kImuHeader);
  EXPECT_TRUE(test::throws_input_error_containing([&] { read_imu_csv(i); }, {i.string() + ": no data rows"}));
}

}  // namespace
}  // namespace sb
