// spherebench eval, run as a user runs it: on trajectories written here whose errors are known
// exactly, across the three file formats, on bad flags and files, and on the real EuRoC ground
// truths in ../shared.
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "spherebench/eval/metrics.h"
#include "spherebench/eval/pose_covariance.h"
#include "spherebench/eval/trajectory.h"
#include "eval_test_util.h"
#include "rig/rig_test_util.h"
#include "support/csv_rows.h"
#include "support/run_spherebench.h"

namespace sb::eval {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

// Runs `spherebench eval ARGS…`; stdout and stderr in the result.
test::ProgramRun run_eval(std::vector<std::string> args) {
  args.insert(args.begin(), "eval");
  return test::run_spherebench(args);
}

std::string fmt17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// EuRoC ground truth (17 columns, quaternion w first), %.17g.
void write_euroc_csv(const fs::path& file, const std::vector<StampedPose>& poses) {
  std::string text = "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
                     "v_x, v_y, v_z, bw_x, bw_y, bw_z, ba_x, ba_y, ba_z\n";
  for (const StampedPose& p : poses) {
    const Eigen::Quaterniond q(p.T_world_body.linear());
    const Vec3 t = p.T_world_body.translation();
    text += std::to_string(p.t_ns);
    for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) {
      text += ',';
      text += fmt17(v);
    }
    text += ",0,0,0,0,0,0,0,0,0\n";
  }
  test::write_text(file, text);
}

// TUM-VI mocap (8 columns, quaternion w first), %.17g.
void write_mocap_csv(const fs::path& file, const std::vector<StampedPose>& poses) {
  std::string text = "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n";
  for (const StampedPose& p : poses) {
    const Eigen::Quaterniond q(p.T_world_body.linear());
    const Vec3 t = p.T_world_body.translation();
    text += std::to_string(p.t_ns);
    for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) {
      text += ',';
      text += fmt17(v);
    }
    text += "\n";
  }
  test::write_text(file, text);
}

std::vector<std::vector<std::string>> read_csv(const fs::path& file) { return test::csv_rows(file); }

TEST(CliEval, HelpDescribesEveryOption) {
  const test::ProgramRun r = run_eval({"--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"usage: spherebench eval", "--gt PATH", "--est PATH", "-o OUTDIR", "--align", "posyaw",
                        "--max-dt", "--rpe-lengths", "--covariance", "--strict", "eval.yaml", "errors.csv",
                        "aligned_trajectory.tum", "nees.png"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

TEST(CliEval, FullRunReportsTheKnownErrorsInEveryOutput) {
  // The estimate is the truth 5 cm off in the world (a 3-4-5 triangle) and tilted 2° about the
  // body x axis; its covariance says σθ = 1° and σp = 5 cm per axis. So, without alignment:
  // ATE 0.05 m and 2°, NEES orientation (2/1)² = 4, position (5/5)² = 1, pose 5.
  const auto gt = test::lissajous_trajectory();
  auto est = gt;
  for (StampedPose& p : est) {
    p.T_world_body.translation() += Vec3(0.03, -0.04, 0.0);
    p.T_world_body.linear() = p.T_world_body.linear() * test::rot_x(2.0 * kDeg);
  }
  const fs::path dataset = test::temp_path("gt_dataset");
  fs::remove_all(dataset);
  write_euroc_csv(dataset / "mav0" / "state_groundtruth_estimate0" / "data.csv", gt);
  const fs::path est_file = test::temp_path("est.tum");
  write_tum_trajectory(est_file, est);
  std::vector<PoseCovariance> cov;
  for (const StampedPose& p : est) {
    PoseCovariance c;
    c.t_ns = p.t_ns;
    c.P_dtheta_dp.setZero();
    c.P_dtheta_dp.diagonal() << Vec3::Constant(kDeg * kDeg), Vec3::Constant(0.05 * 0.05);
    cov.push_back(c);
  }
  const fs::path cov_file = test::temp_path("pose_covariance.csv");
  write_pose_covariance_csv(cov_file, cov);
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);

  const test::ProgramRun r = run_eval({"--gt", dataset.string(), "--est", est_file.string(), "--align", "none",
                                             "--rpe-lengths", "1,2,5", "--covariance", cov_file.string(), "-o",
                                             out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"401 matched", "ATE translation [m]   rmse 0.05 ", "ATE rotation [deg]    rmse 2 ",
                        "NEES orientation mean 4 (expected 3", "NEES position    mean 1 (expected 3",
                        "NEES pose        mean 5 (expected 6"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }

  // eval.yaml. Tolerances: positions subtract to ~1e-15 m; angles go through the exact TUM text and
  // a quaternion (1e-16 rad on 0.035 rad), so NEES ratios are exact to ~1e-13.
  const YAML::Node y = YAML::LoadFile((out / "eval.yaml").string());
  EXPECT_EQ(y["inputs"]["gt_format"].as<std::string>(), "euroc_ground_truth");
  EXPECT_EQ(y["inputs"]["est_format"].as<std::string>(), "tum");
  EXPECT_EQ(y["poses"]["matched"].as<int>(), 401);
  EXPECT_EQ(y["alignment"]["mode"].as<std::string>(), "none");
  EXPECT_EQ(y["alignment"]["scale"].as<double>(), 1.0);
  for (const char* k : {"rmse", "mean", "median", "max"}) {
    EXPECT_NEAR(y["ate"]["translation_m"][k].as<double>(), 0.05, 1e-14) << k;
    EXPECT_NEAR(y["ate"]["rotation_deg"][k].as<double>(), 2.0, 1e-9) << k;
  }
  ASSERT_EQ(y["rpe"].size(), 3u);
  const double lengths[] = {1.0, 2.0, 5.0};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(y["rpe"][i]["length_m"].as<double>(), lengths[i]);
    EXPECT_GT(y["rpe"][i]["translation_m"]["count"].as<int>(), 100);
  }
  const double nees[][2] = {{4.0, 3.0}, {1.0, 3.0}, {5.0, 6.0}};
  const char* kinds[] = {"orientation", "position", "pose"};
  for (int i = 0; i < 3; ++i) {
    const YAML::Node n = y["nees"][kinds[i]];
    EXPECT_NEAR(n["mean"].as<double>(), nees[i][0], 1e-9 * nees[i][0]) << kinds[i];
    EXPECT_EQ(n["dof"].as<double>(), nees[i][1]) << kinds[i];
    EXPECT_EQ(n["count"].as<int>(), 401);
    EXPECT_EQ(n["fraction_inside"].as<double>(), 1.0) << kinds[i];  // every value inside its 95 % band
    const Chi2Interval b = chi2_interval(static_cast<int>(nees[i][1]));
    EXPECT_EQ(n["per_pose_95"][0].as<double>(), b.lower);
    EXPECT_EQ(n["per_pose_95"][1].as<double>(), b.upper);
  }

  // errors.csv: one row per matched pose, t_ns and the five per-pose figures.
  const auto rows = read_csv(out / "errors.csv");
  ASSERT_EQ(rows.size(), 401u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 6u);
    EXPECT_EQ(std::stoll(rows[k][0]), gt[k].t_ns);
    EXPECT_NEAR(std::stod(rows[k][1]), 0.05, 1e-14);
    EXPECT_NEAR(std::stod(rows[k][2]), 2.0, 1e-9);
    EXPECT_NEAR(std::stod(rows[k][3]), 4.0, 1e-9);
    EXPECT_NEAR(std::stod(rows[k][4]), 1.0, 1e-9);
    EXPECT_NEAR(std::stod(rows[k][5]), 5.0, 1e-9);
  }

  // The aligned trajectory (alignment none: the estimate itself, bit for bit in position).
  const auto aligned = read_trajectory(out / "aligned_trajectory.tum").poses;
  ASSERT_EQ(aligned.size(), est.size());
  for (std::size_t k = 0; k < est.size(); ++k) {
    EXPECT_EQ(aligned[k].T_world_body.translation(), est[k].T_world_body.translation());
  }

  // The figures.
  const std::pair<const char*, cv::Size> pngs[] = {{"trajectory_xy.png", {800, 800}},
                                                   {"translation_error.png", {960, 540}},
                                                   {"nees.png", {960, 1200}}};
  for (const auto& [name, size] : pngs) {
    const cv::Mat img = cv::imread((out / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.size(), size) << name;
  }
}

TEST(CliEval, Se3AlignmentRecoversTheEstimateFrameAcrossFormats) {
  // The estimate (EuRoC CSV) is exact but expressed in a frame rotated and shifted from the truth's
  // (TUM-VI mocap folder): se3 alignment finds the frame and leaves no error.
  const auto gt = test::lissajous_trajectory();
  const Mat3 R0 = test::rot_z(1.2) * test::rot_y(0.3);
  const Vec3 t0(-5.0, 2.0, 0.7);
  const auto est = test::transformed(gt, R0.transpose(), -(R0.transpose() * t0));  // truth = R0·est + t0
  const fs::path dataset = test::temp_path("tumvi");
  fs::remove_all(dataset);
  write_mocap_csv(dataset / "mav0" / "mocap0" / "data.csv", gt);
  const fs::path est_file = test::temp_path("est.csv");
  write_euroc_csv(est_file, est);
  const fs::path out = test::temp_path("out");
  const test::ProgramRun r = run_eval({"--gt", dataset.string(), "--est", est_file.string(), "--align", "se3", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "eval.yaml").string());
  EXPECT_EQ(y["inputs"]["gt_format"].as<std::string>(), "tumvi_mocap");
  EXPECT_EQ(y["inputs"]["est_format"].as<std::string>(), "euroc_ground_truth");
  EXPECT_TRUE(y["nees"].IsNull());
  // Exact data printed with %.17g: the fit is exact to ~1e-15; 1e-9 as in the alignment tests.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(y["alignment"]["R"][i][j].as<double>(), R0(i, j), 1e-9);
    EXPECT_NEAR(y["alignment"]["t_m"][i].as<double>(), t0[i], 1e-9);
  }
  EXPECT_LT(y["ate"]["translation_m"]["max"].as<double>(), 1e-9);
  EXPECT_LT(y["ate"]["rotation_deg"]["max"].as<double>(), 1e-9);
  // Default RPE lengths: 10–50 % of the travelled length, 2 significant digits.
  const auto expected = default_rpe_lengths(y["trajectory_length_m"].as<double>());
  ASSERT_EQ(y["rpe"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(y["rpe"][i]["length_m"].as<double>(), expected[i]);
  EXPECT_FALSE(fs::exists(out / "nees.png"));
}

TEST(CliEval, BadFlagsExitWith2AndSayWhy) {
  const fs::path f = test::temp_path("t.tum");
  test::write_text(f, "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 1 1 0 0 0 0 1\n");
  const std::vector<std::string> io = {"--gt", f.string(), "--est", f.string(), "-o", test::temp_path("out").string()};
  auto with = [&io](std::vector<std::string> extra) {
    extra.insert(extra.begin(), io.begin(), io.end());
    return extra;
  };
  // Unknown and missing arguments are worded by the parser (CLI11); bad values name their option
  // and say what was expected.
  const std::pair<std::vector<std::string>, const char*> cases[] = {
      {with({"--frobnicate"}), "The following argument was not expected: --frobnicate"},
      {with({"--align", "SE3"}), "--align: unknown alignment 'SE3' (expected se3, sim3, posyaw or none)"},
      {with({"--max-dt", "-0.1"}), "--max-dt: expected a positive number of seconds, got '-0.1'"},
      {with({"--rpe-lengths", "1,,2"}),
       "--rpe-lengths: expected comma-separated positive lengths in metres, got '' in '1,,2'"},
      {with({"--max-dt"}), "--max-dt: 1 required SECONDS missing"},
      {{"--gt", f.string(), "-o", "x"}, "--est is required"},
      {with({"extra"}), "The following argument was not expected: extra"},
  };
  for (const auto& [args, message] : cases) {
    const test::ProgramRun r = run_eval(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args);
    EXPECT_NE(r.err.find(std::string("spherebench eval: error: ") + message), std::string::npos)
        << ::testing::PrintToString(args) << "\n" << r.err;
  }
}

TEST(CliEval, BadFilesExitWith2NamingFileAndLine) {
  const fs::path gt = test::temp_path("gt.tum"), bad = test::temp_path("bad.tum");
  test::write_text(gt, "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 1 1 0 0 0 0 1\n");
  test::write_text(bad, "# t x y z qx qy qz qw\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  const std::string out = test::temp_path("out").string();
  test::ProgramRun r = run_eval({"--gt", gt.string(), "--est", bad.string(), "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string() + ": line 3: expected 8 space-separated fields"), std::string::npos) << r.err;
  r = run_eval({"--gt", test::temp_path("absent.csv").string(), "--est", gt.string(), "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("absent.csv: file not found"), std::string::npos) << r.err;
  // Times that never meet.
  const fs::path later = test::temp_path("later.tum");
  test::write_text(later, "100 0 0 0 0 0 0 1\n101 1 0 0 0 0 0 1\n102 1 1 0 0 0 0 1\n");
  r = run_eval({"--gt", gt.string(), "--est", later.string(), "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no estimate pose has a ground-truth pose within 0.02 s"), std::string::npos) << r.err;
  // A covariance file of another run.
  const fs::path cov = test::temp_path("cov.csv");
  write_pose_covariance_csv(cov, {PoseCovariance{999, Mat6::Identity()}});
  r = run_eval({"--gt", gt.string(), "--est", gt.string(), "--covariance", cov.string(), "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no covariance timestamp equals the timestamp of a matched estimate pose"), std::string::npos)
      << r.err;
}

TEST(CliEval, RealEurocRecomputedTruthAgainstOriginalAslTruth) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  // ../shared/data/README.md: the vicon2gt ground truth differs from the original ASL one by a
  // near-constant ~4.3 cm position offset (another reference point). Without alignment the ATE is
  // that offset; a rigid alignment cannot remove a body-frame lever arm, so it stays centimetres.
  const fs::path data = test::shared_dir() / "data" / "euroc_v101_micro";
  const std::string est = data.string(),
                    gt = (data / "extras" / "V1_01_easy_original_groundtruth.tum.txt").string();
  const fs::path out_none = test::temp_path("none"), out_se3 = test::temp_path("se3");
  test::ProgramRun r = run_eval({"--est", est, "--gt", gt, "-o", out_none.string(), "--align", "none"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node none = YAML::LoadFile((out_none / "eval.yaml").string());
  r = run_eval({"--est", est, "--gt", gt, "-o", out_se3.string(), "--align", "se3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node se3 = YAML::LoadFile((out_se3 / "eval.yaml").string());
  // 2895 estimate poses at 20 Hz over 145 s; the 200 Hz original starts 1.04 s later.
  EXPECT_EQ(none["poses"]["est"].as<int>(), 2895);
  EXPECT_EQ(none["poses"]["gt"].as<int>(), 28712);
  EXPECT_GT(none["poses"]["matched"].as<int>(), 2800);
  const double ate_none = none["ate"]["translation_m"]["rmse"].as<double>();
  const double ate_se3 = se3["ate"]["translation_m"]["rmse"].as<double>();
  EXPECT_NEAR(ate_none, 0.043, 0.003);
  EXPECT_LT(ate_se3, ate_none);  // se3 is optimal over a superset of `none`
  EXPECT_GT(ate_se3, 0.02);
  std::printf("[ figures  ] EuRoC V1_01 vicon2gt vs original ASL truth: %d matched, ATE none %.4f m / %.3f deg, "
              "se3 %.4f m / %.3f deg\n",
              none["poses"]["matched"].as<int>(), ate_none, none["ate"]["rotation_deg"]["rmse"].as<double>(), ate_se3,
              se3["ate"]["rotation_deg"]["rmse"].as<double>());
}


// ---- repeated timestamps, against evo ----
//
// tests/eval/data (README.md there): a real TUM RGB-D fr2_desk ground-truth excerpt that lists
// 1311868229.5760 twice with two poses (lines 104 and 105), and a float-seconds estimate of EuRoC
// V1_01 whose 6-decimal stamps repeat three times (first at line 503, repeating line 502). The
// expected ATE figures are what evo_ape computes for these files (-a, i.e. SE(3) Umeyama; max_diff
// 0.01 s), from the independent oracle tests/eval/data/evo_reference.py. Regenerate them with
// (one command each, from the source root):
//   /usr/bin/python3 tests/eval/data/evo_reference.py --ref tests/eval/data/fr2_desk_groundtruth_excerpt.txt
//       --est tests/eval/data/fr2_desk_estimate.txt --align se3
//   /usr/bin/python3 tests/eval/data/evo_reference.py --ref-format euroc
//       --ref ../shared/data/euroc_v101_micro/mav0/state_groundtruth_estimate0/data.csv
//       --est tests/eval/data/euroc_v101_float_seconds_estimate.txt --align se3
// Both compute the same closed form from the same decimal inputs in double precision; they differ
// in summation order and SVD routine (Eigen vs LAPACK), measured at ≤ 1e-13 relative. 1e-12
// relative leaves that margin and is far below the effect of matching the other row of a repeat
// (≈ 1e-4 relative here).
constexpr double kEvoRelTol = 1e-12;

// The committed fixtures (SPHEREBENCH_TESTS_DIR: the source tree's tests/ folder).
fs::path eval_data() { return fs::path(SPHEREBENCH_TESTS_DIR) / "eval" / "data"; }

struct EvoApe {
  int matched;
  double rmse, mean, median, max;
};

void expect_evo_ate(const YAML::Node& y, const EvoApe& evo) {
  EXPECT_EQ(y["poses"]["matched"].as<int>(), evo.matched);
  const YAML::Node ate = y["ate"]["translation_m"];
  EXPECT_NEAR(ate["rmse"].as<double>(), evo.rmse, kEvoRelTol * evo.rmse);
  EXPECT_NEAR(ate["mean"].as<double>(), evo.mean, kEvoRelTol * evo.mean);
  EXPECT_NEAR(ate["median"].as<double>(), evo.median, kEvoRelTol * evo.median);
  EXPECT_NEAR(ate["max"].as<double>(), evo.max, kEvoRelTol * evo.max);
}

// Lines of `text` containing `needle`.
std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) out.push_back(line);
  }
  return out;
}

// evo_ape's association (0.01 s) and `-a` alignment (SE(3) Umeyama).
std::vector<std::string> fr2_args(const fs::path& out) {
  return {"--gt", (eval_data() / "fr2_desk_groundtruth_excerpt.txt").string(), "--est",
          (eval_data() / "fr2_desk_estimate.txt").string(), "--align", "se3", "--max-dt", "0.01", "-o", out.string()};
}

std::vector<std::string> euroc_float_args(const fs::path& out) {
  return {"--gt", (test::shared_dir() / "data" / "euroc_v101_micro").string(), "--est",
          (eval_data() / "euroc_v101_float_seconds_estimate.txt").string(), "--align", "se3", "--max-dt", "0.01",
          "-o", out.string()};
}

std::vector<std::string> strict(std::vector<std::string> args) {
  args.push_back("--strict");
  return args;
}

TEST(CliEvalRepeatedStamps, TumRgbdGroundTruthRepeatGivesEvosAte) {
  const fs::path out = test::temp_path("out");
  const test::ProgramRun r = run_eval(fr2_args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "eval.yaml").string());
  EXPECT_EQ(y["poses"]["gt"].as<int>(), 237);  // 238 rows, the repeat skipped
  EXPECT_EQ(y["poses"]["est"].as<int>(), 24);
  // evo_reference.py: 24 of 24 matched, the estimate at 1311868229.576633 to the FIRST row of
  // 1311868229.5760 (truth row 100, 0-based).
  expect_evo_ate(y, {24, 0.001202294179933761, 0.0011629805033591045, 0.0011813226392816624, 0.00172492277812197});
}

TEST(CliEvalRepeatedStamps, FloatSecondsEurocEstimateRepeatGivesEvosAte) {
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path out = test::temp_path("out");
  const test::ProgramRun r = run_eval(euroc_float_args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node y = YAML::LoadFile((out / "eval.yaml").string());
  EXPECT_EQ(y["poses"]["gt"].as<int>(), 2895);
  EXPECT_EQ(y["poses"]["est"].as<int>(), 2895);  // 2898 rows, three repeats skipped
  // evo_reference.py: the estimate (2898 rows) is the longer trajectory, so evo matches each truth
  // pose to its nearest estimate row, the FIRST of a repeated stamp: 2895 pairs.
  expect_evo_ate(y, {2895, 0.003674762956180918, 0.0035794307917685676, 0.003771097149318455, 0.005074170253275369});
}

TEST(CliEvalRepeatedStamps, OneWarningPerFileWithTheCountAndTheFirstLine) {
  const fs::path out = test::temp_path("out");
  const test::ProgramRun r = run_eval(fr2_args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto warnings = lines_with(r.err, "warning:");
  ASSERT_EQ(warnings.size(), 1u) << r.err;
  EXPECT_EQ(warnings[0], "spherebench eval: warning: " + (eval_data() / "fr2_desk_groundtruth_excerpt.txt").string() +
                             ": 1 row with a repeated timestamp skipped (the first at line 105 repeats line 104; the "
                             "first row of each timestamp is kept) (--strict refuses such files)");
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const test::ProgramRun e = run_eval(euroc_float_args(test::temp_path("out_euroc")));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto euroc_warnings = lines_with(e.err, "warning:");
  ASSERT_EQ(euroc_warnings.size(), 1u) << e.err;
  EXPECT_NE(euroc_warnings[0].find("euroc_v101_float_seconds_estimate.txt: 3 rows with a repeated timestamp skipped "
                                   "(the first at line 503 repeats line 502;"),
            std::string::npos)
      << euroc_warnings[0];
}

TEST(CliEvalRepeatedStamps, EvalYamlRecordsTheSkippedRowsPerInput) {
  const fs::path out = test::temp_path("out");
  ASSERT_EQ(run_eval(fr2_args(out)).exit_code, 0);
  const YAML::Node y = YAML::LoadFile((out / "eval.yaml").string())["repeated_timestamps"];
  EXPECT_EQ(y["policy"].as<std::string>(), "skip");
  EXPECT_EQ(y["gt"]["skipped"].as<int>(), 1);
  EXPECT_EQ(y["gt"]["first_line"].as<int>(), 105);
  EXPECT_EQ(y["est"]["skipped"].as<int>(), 0);
  EXPECT_TRUE(y["est"]["first_line"].IsNull());
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const fs::path out_euroc = test::temp_path("out_euroc");
  ASSERT_EQ(run_eval(euroc_float_args(out_euroc)).exit_code, 0);
  const YAML::Node e = YAML::LoadFile((out_euroc / "eval.yaml").string())["repeated_timestamps"];
  EXPECT_EQ(e["gt"]["skipped"].as<int>(), 0);
  EXPECT_EQ(e["est"]["skipped"].as<int>(), 3);
  EXPECT_EQ(e["est"]["first_line"].as<int>(), 503);
}

TEST(CliEvalRepeatedStamps, StrictRefusesARepeatNamingFileAndLines) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);  // a leftover of an earlier run would hide a written eval.yaml
  const test::ProgramRun r = run_eval(strict(fr2_args(out)));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("spherebench eval: error: " + (eval_data() / "fr2_desk_groundtruth_excerpt.txt").string() +
                       ": line 105: timestamp 1311868229576000000 ns repeats timestamp 1311868229576000000 ns at "
                       "line 104 (expected strictly increasing timestamps)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "eval.yaml"));
  if (!test::shared_available()) GTEST_SKIP() << test::shared_missing_message();
  const test::ProgramRun e = run_eval(strict(euroc_float_args(test::temp_path("out_euroc"))));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("euroc_v101_float_seconds_estimate.txt: line 503: timestamp 1403715298262143000 ns repeats"),
            std::string::npos)
      << e.err;
}

}  // namespace
}  // namespace sb::eval
