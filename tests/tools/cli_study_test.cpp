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

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path kStudy = test::rigs_dir().parent_path() / "scenarios" / "studies" / "paper_coverage.yaml";

TEST(CliStudy, TheShippedStudyWritesTheLibrarysResultsAndSaysWhatItDid) {
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);  // a fresh run: nothing to skip
  const test::ProgramRun r = test::run_spherebench({"study", kStudy.string(), "-o", out.string(), "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study paper_coverage: 4 cells, 0 skipped, 0 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("study: 4/4 cells, ETA 0.0 s"), std::string::npos) << r.err;  // the progress lines
  study::StudyRunOptions o;
  o.output_dir = test::temp_path("library");
  study::run_study(study::load_study(kStudy, test::rigs_dir()), o);
  EXPECT_EQ(slurp(out / "results.csv"), slurp(o.output_dir / "results.csv"));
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

}  // namespace
}  // namespace sb
