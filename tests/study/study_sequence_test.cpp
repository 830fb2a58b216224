// Sequence and estimator cells of a study: a rig and its stereo subset share one rendered
// sequence, the estimator runs on each with its cameras and is evaluated against the sequence's
// truth; results do not depend on the job count; a rerun redoes only the cells whose inputs
// changed; an estimator cell without its sequence fails saying so. One short flight (3.2 s, of
// which 1.2 s at rest) keeps each run to seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "spherebench/study/study_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

fs::path write_study(const fs::path& dir, const std::string& variants) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "short_room.yaml")
      << test::edited_scenario("seeker_omni4_room.yaml", {{"duration_s", "2.0"}, {"static_start_s", "1.2"}});
  std::ofstream(dir / "study.yaml") << "name: short\n"
                                       "rigs:\n"
                                       "  - {name: four, rig: seeker_omni4}\n"
                                       "  - {name: pair, rig: seeker_omni4, cameras: [0, 1]}\n"
                                       "scenarios:\n  - {name: room, file: short_room.yaml}\n"
                                       "seeds: [7]\n"
                                       "variants:\n" +
                                           variants +
                                           "ratios:\n  - {name: four_over_pair, rig: four, baseline: pair}\n";
  return dir / "study.yaml";
}

const std::string kHofa = "  - {name: hofa, mode: images}\n";

StudyResult run_in(const fs::path& out, const StudyConfig& study, int jobs = 1) {
  StudyRunOptions o;
  o.output_dir = out;
  o.jobs = jobs;
  return run_study(study, o);
}

TEST(StudySequences, ARigAndItsSubsetShareOneSequenceAndEachIsEvaluatedAgainstItsTruth) {
  const StudyConfig study = load_study(write_study(test::temp_path("study"), kHofa), test::rigs_dir());
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const StudyResult r = run_in(out, study);
  ASSERT_EQ(r.failed, 0) << test::read_text(out / "summary.md");
  ASSERT_EQ(r.cells.size(), 3u);  // one sequence (the subset flies its full rig's), two estimator runs
  const CellResult& seq = r.cell("sequence/room/four/seed7");
  // 3.2 s at 20 Hz: 65 frames, each with all four cameras' images.
  EXPECT_EQ(seq.metric("frames"), 65.0);
  EXPECT_EQ(seq.metric("images"), 4.0 * 65.0);
  EXPECT_TRUE(fs::is_regular_file(out / "cells/sequence/room/four/seed7/seq/mav0/cam3/data.csv"));
  EXPECT_FALSE(fs::exists(out / "cells/sequence/room/four/seed7/seq/mav0/cam0/depth"));  // no depth images
  for (const char* id : {"vio/hofa/four/room/seed7", "vio/hofa/pair/room/seed7"}) {
    const CellResult& c = r.cell(id);
    EXPECT_EQ(c.metric("frames"), 65.0) << id;
    // Two seconds of flight: the full pipeline measured 1.5-2.6 mm ATE on such flights; 1 cm is
    // four times the worst, far below a lost track (decimetres).
    EXPECT_GT(c.metric("ate_rmse_m"), 0.0) << id;
    EXPECT_LT(c.metric("ate_rmse_m"), 0.01) << id;
    EXPECT_EQ(c.metric("tracking_loss_events"), 0.0) << id;
    EXPECT_GT(c.timing.frame_median_ms, 0.0) << id;
  }
  // On the same images the four cameras do better than their front pair (measured 2.14 against
  // 2.89 mm: a ratio of 0.74, the paper's four-vs-stereo ratio being 0.68).
  EXPECT_LT(r.cell("vio/hofa/four/room/seed7").metric("ate_rmse_m"), r.cell("vio/hofa/pair/room/seed7").metric("ate_rmse_m"));
  // The subset ran on its two cameras: its vio.yaml echoes them.
  EXPECT_NE(test::read_text(out / "cells/vio/hofa/pair/room/seed7/vio/vio.yaml").find("\ncameras: [cam0, cam1]\n"), std::string::npos);
  const std::string csv = test::read_text(out / "results.csv");
  EXPECT_NE(csv.find("vio/hofa/pair/room/seed7,estimator,pair,seeker_omni4,0 1,2,room,7,hofa,images,ok,"),
            std::string::npos) << csv;
  const std::string md = test::read_text(out / "summary.md");
  EXPECT_NE(md.find("| four_over_pair | four / pair | hofa | room |"), std::string::npos) << md;
  EXPECT_TRUE(fs::is_regular_file(out / "ate.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "time_per_frame.png"));
}

TEST(StudySequences, ResultsAreByteIdenticalForOneAndTwoJobs) {
  const StudyConfig study = load_study(write_study(test::temp_path("study"), kHofa), test::rigs_dir());
  const fs::path one = test::temp_path("one"), two = test::temp_path("two");
  fs::remove_all(one);
  fs::remove_all(two);
  run_in(one, study, 1);
  run_in(two, study, 2);
  EXPECT_EQ(test::read_text(one / "results.csv"), test::read_text(two / "results.csv"));
  EXPECT_EQ(test::read_text(one / "cells/vio/hofa/four/room/seed7/vio/trajectory.tum"),
            test::read_text(two / "cells/vio/hofa/four/room/seed7/vio/trajectory.tum"));
}

TEST(StudySequences, ANewVariantRunsOnTheFinishedSequenceWithoutRenderingItAgain) {
  const fs::path dir = test::temp_path("study");
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const StudyResult first = run_in(out, load_study(write_study(dir, kHofa), test::rigs_dir()));
  ASSERT_EQ(first.failed, 0);
  const StudyConfig more =
      load_study(write_study(dir, kHofa + "  - {name: tangent, mode: images, set: [eskf.residual=tangent_2d]}\n"),
                 test::rigs_dir());
  const StudyResult second = run_in(out, more);
  ASSERT_EQ(second.failed, 0);
  EXPECT_EQ(second.cells.size(), 5u);
  EXPECT_TRUE(second.cell("sequence/room/four/seed7").skipped);
  EXPECT_TRUE(second.cell("vio/hofa/pair/room/seed7").skipped);
  EXPECT_FALSE(second.cell("vio/tangent/pair/room/seed7").skipped);
  EXPECT_NE(test::read_text(out / "cells/vio/tangent/pair/room/seed7/vio/vio.yaml").find("residual: tangent_2d"), std::string::npos);
}

TEST(StudySequences, AnEstimatorCellWhoseSequenceFailedSaysSo) {
  StudyConfig study = load_study(write_study(test::temp_path("study"), kHofa), test::rigs_dir());
  study.scenarios[0].file = test::temp_path("study") / "gone.yaml";  // the scenario file vanished since loading
  const fs::path out = test::temp_path("out");
  fs::remove_all(out);
  const StudyResult r = run_in(out, study);
  EXPECT_FALSE(r.cell("sequence/room/four/seed7").ok);
  EXPECT_NE(r.cell("vio/hofa/pair/room/seed7").error.find("its sequence cell sequence/room/four/seed7 failed"),
            std::string::npos)
      << r.cell("vio/hofa/pair/room/seed7").error;
  EXPECT_EQ(r.failed, 3);
}

}  // namespace
}  // namespace sb::study
