// The spherebench study command, run as a user runs it: the shipped study through the program
// gives the library's results file, says what it did, and names a bad file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "spherebench/study/study_run.h"
#include "support/run_spherebench.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb {
namespace {

namespace fs = std::filesystem;

const fs::path kStudy = test::rigs_dir().parent_path() / "scenarios" / "studies" / "paper_coverage.yaml";

TEST(CliStudy, TheShippedStudyWritesTheLibrarysResultsAndSaysWhatItDid) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);  // a fresh run: nothing to skip
  const test::ProgramRun r = test::run_spherebench({"study", kStudy.string(), "-o", out.string(), "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study paper_coverage: 4 cells, 0 skipped, 0 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("study: 4/4 cells, "), std::string::npos) << r.err;  // the progress lines
  EXPECT_NE(r.err.find(" s, ETA 0 s: coverage/"), std::string::npos) << r.err;
  study::StudyRunOptions o;
  o.output_dir = test::temp_path("library");
  study::run_study(study::load_study(kStudy, test::rigs_dir()), o);
  EXPECT_EQ(test::read_text(out / "results.csv"), test::read_text(o.output_dir / "results.csv"));
  // Run again: every cell is skipped.
  const test::ProgramRun again = test::run_spherebench({"study", kStudy.string(), "-o", out.string(), "--quiet"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("4 cells, 4 skipped, 0 failed"), std::string::npos) << again.out;
  EXPECT_TRUE(again.err.empty()) << again.err;
}

TEST(CliStudy, ABadStudyFileIsAnErrorNamingTheFileAndTheField) {
  const fs::path file = test::temp_path("bad.yaml");
  std::ofstream(file) << "name: s\ncoverage: {depth_m: 0}\nrigs:\n  - {name: a, rig: seeker_omni4}\n";
  const test::ProgramRun r = test::run_spherebench({"study", file.string(), "-o", test::temp_path("out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(file.string() + ": coverage.depth_m"), std::string::npos) << r.err;
}

TEST(CliStudy, PrintsHelpAndRefusesZeroJobs) {
  const test::ProgramRun help = test::run_spherebench({"study", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: spherebench study STUDY.yaml -o OUTDIR"), std::string::npos) << help.out;
  const test::ProgramRun zero =
      test::run_spherebench({"study", kStudy.string(), "-o", test::temp_path("out").string(), "--jobs", "0"});
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--jobs: expected at least 1, got 0"), std::string::npos) << zero.err;
}

TEST(CliStudy, OneCellRunsAloneAndCollectMergesTheFolderIntoTheReport) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const test::ProgramRun one =
      test::run_spherebench({"study", kStudy.string(), "-o", out.string(), "--cell", "coverage/tumvi_stereo"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("study: cell coverage/tumvi_stereo done"), std::string::npos) << one.out;
  EXPECT_FALSE(fs::exists(out / "results.csv"));  // one cell: no report
  // Collect: the finished cell is merged, the three others are missing (exit status 2).
  const test::ProgramRun partial = test::run_spherebench({"study", "--collect", out.string()});
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.out.find("4 cells, 0 skipped, 0 failed, 3 missing"), std::string::npos) << partial.out;
  EXPECT_NE(test::read_text(out / "results.csv").find("coverage/tumvi_stereo,coverage,tumvi_stereo,tumvi_stereo,,2,,,,,ok,"),
            std::string::npos);
  EXPECT_NE(test::read_text(out / "results.csv").find("coverage/seeker_omni4,coverage,seeker_omni4,seeker_omni4,,4,,,,,missing,"),
            std::string::npos);
}

TEST(CliStudy, AnUnknownCellOrAFolderThatIsNoStudyIsAnError) {
  const test::ProgramRun cell =
      test::run_spherebench({"study", kStudy.string(), "-o", test::temp_path("out").string(), "--cell", "coverage/x"});
  EXPECT_EQ(cell.exit_code, 2);
  EXPECT_NE(cell.err.find("--cell: the study " + kStudy.string() + " has no cell 'coverage/x'"), std::string::npos)
      << cell.err;
  const fs::path empty = test::temp_path("empty");
  fs::remove_all(empty);
  fs::create_directories(empty);
  const test::ProgramRun collect = test::run_spherebench({"study", "--collect", empty.string()});
  EXPECT_EQ(collect.exit_code, 2);
  EXPECT_NE(collect.err.find((empty / "study.yaml").string() + ": missing"), std::string::npos) << collect.err;
  const test::ProgramRun both =
      test::run_spherebench({"study", kStudy.string(), "--collect", empty.string()});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--collect OUTDIR: takes no study file"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace sb
