// A study submitted to Slurm gives the same results as the same study run here: a single-node
// cluster on localhost (tools/slurm_local_cluster.sh: munged, slurmctld, slurmd with a generated
// slurm.conf) runs a 4-cell study — a coverage cell, a rendered sequence and two estimator cells
// on it, as two job arrays, the second after the first — and its results.csv equals the local
// run's byte for byte. Skips, saying why, where the daemons cannot start (not root, no slurm-wlm).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "spherebench/study/study_run.h"
#include "spherebench/study/study_slurm.h"
#include "support/generated_sequence.h"
#include "support/run_spherebench.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

const fs::path kClusterScript = test::rigs_dir().parent_path() / "tools" / "slurm_local_cluster.sh";

// Starts the cluster in `dir`, points SLURM_CONF at it, and stops it on destruction.
class LocalCluster {
 public:
  explicit LocalCluster(const fs::path& dir) : dir_(dir) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path log = dir_.string() + ".log";
    started_ = std::system(("bash '" + kClusterScript.string() + "' start '" + dir_.string() + "' > '" + log.string() +
                            "' 2>&1")
                               .c_str()) == 0;
    message_ = test::read_text(log);
    if (started_) ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  }
  ~LocalCluster() {
    std::system(("bash '" + kClusterScript.string() + "' stop '" + dir_.string() + "' > /dev/null 2>&1").c_str());
    ::unsetenv("SLURM_CONF");
  }
  bool started() const { return started_; }
  const std::string& message() const { return message_; }

 private:
  fs::path dir_;
  bool started_ = false;
  std::string message_;
};

// One rig, one 3.2 s scenario (1.2 s at rest) and seed, two estimator variants: 4 cells.
fs::path write_study(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "short_room.yaml")
      << test::edited_scenario("seeker_omni4_room.yaml", {{"duration_s", "2.0"}, {"static_start_s", "1.2"}});
  std::ofstream(dir / "study.yaml") << "name: slurm_check\n"
                                       "coverage: {depth_m: 3}\n"
                                       "rigs:\n  - {name: seeker_omni4, rig: seeker_omni4}\n"
                                       "scenarios:\n  - {name: room, file: short_room.yaml}\n"
                                       "seeds: [3]\n"
                                       "variants:\n"
                                       "  - {name: backend, mode: truth_features, pixel_sigma_px: 1}\n"
                                       "  - {name: klt, mode: images, set: [frontend.kind=klt]}\n";
  return dir / "study.yaml";
}

TEST(StudyOnSlurm, TheBatchScriptRunsOneListedCellPerArrayTask) {
  const fs::path file = write_study(test::temp_path("slurm_study"));
  const StudyConfig study = load_study(file, test::rigs_dir());
  StudyRunOptions run;
  run.output_dir = "/data/out dir";
  run.force = true;
  SlurmOptions slurm;
  slurm.program = "/opt/sb/bin/spherebench";
  slurm.cpus_per_task = 2;
  const std::string s = format_batch_script(study, run, slurm, "/data/out dir/slurm/cells-1.txt", 3, "sb-x-cells");
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u) << s;
  EXPECT_NE(s.find("#SBATCH --array=0-2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --output=/data/out dir/slurm/logs/sb-x-cells-%a.out\n"), std::string::npos) << s;
  EXPECT_NE(s.find("cell=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" '/data/out dir/slurm/cells-1.txt')\n"),
            std::string::npos)
      << s;
  // Quoted paths (the space), the task's one cell, and --force passed on.
  EXPECT_NE(s.find("exec '/opt/sb/bin/spherebench' study '" + fs::absolute(file).lexically_normal().string() +
                   "' -o '/data/out dir' --cell \"$cell\" --quiet --force\n"),
            std::string::npos)
      << s;
}

TEST(StudyOnSlurm, AJobArrayGivesByteForByteTheResultsOfTheLocalRun) {
  if (::geteuid() != 0) GTEST_SKIP() << "skipped: the single-node Slurm cluster needs root (munged, slurmd)";
  const fs::path file = write_study(test::temp_path("slurm_study"));
  const StudyConfig study = load_study(file, test::rigs_dir());
  StudyRunOptions local;
  local.output_dir = test::temp_path("slurm_local_out");
  fs::remove_all(local.output_dir);
  const StudyResult here = run_study(study, local);
  ASSERT_EQ(here.cells.size(), 4u);
  ASSERT_EQ(here.failed, 0) << test::read_text(local.output_dir / "summary.md");

  LocalCluster cluster(test::temp_path("slurm_cluster"));
  if (!cluster.started()) GTEST_SKIP() << "skipped: the Slurm daemons did not start: " << cluster.message();
  const fs::path out = test::temp_path("slurm_out");
  fs::remove_all(out);
  const test::ProgramRun r = test::run_spherebench({"study", file.string(), "-o", out.string(), "--slurm", "--wait"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // Two arrays: the coverage and sequence cells, then the estimator cells after them.
  EXPECT_NE(r.err.find("submitted job array"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--dependency=afterany:"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_text(out / "slurm" / "cells-1.txt"), "coverage/seeker_omni4\nsequence/room/seeker_omni4/seed3\n");
  EXPECT_EQ(test::read_text(out / "slurm" / "cells-2.txt"),
            "vio/backend/seeker_omni4/room/seed3\nvio/klt/seeker_omni4/room/seed3\n");
  EXPECT_EQ(test::read_text(out / "results.csv"), test::read_text(local.output_dir / "results.csv"));
  // Collecting again reads the same cells back.
  const test::ProgramRun again = test::run_spherebench({"study", "--collect", out.string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(test::read_text(out / "results.csv"), test::read_text(local.output_dir / "results.csv"));
}

}  // namespace
}  // namespace sb::study
