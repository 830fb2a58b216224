// A fixed sample of the shipped truth matrix (scenarios/studies/truth_matrix.yaml), run through the
// study's own cells: three of its rigs, scenes and motions, each a few seconds, and the matrix's
// bounds asserted on each. The rigs are the shipped study's random rigs (their specs copied from
// it), the scenarios its files with the moving part cut to 1.5 s (the hover keeps its waypoints).
//   front-end alone on the truth poses (track): median < 0.3 px, p95 < 1 px, at most 1 % of the
//     observations aged 1-5 frames off by more than 2 px, no camera fading or silent;
//   the whole pipeline on the images (hofa): no tracking-loss event, ATE within 2x (3x in the
//     hall) of the back-end alone on the same sequence's truth tracks with 1 px noise.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "spherebench/study/study_run.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

struct SampleCell {
  std::string rig, scenario;
  double ate_factor;  // the bound on ATE(images) / ATE(truth tracks)
};

// One cell per row: six cameras fast in the room, four walking in the hall, one (monocular)
// hovering in the room.
const std::vector<SampleCell> kSample = {
    {"random21", "room_fast", 2.0}, {"random8", "hall_walk", 3.0}, {"random7", "room_hover", 2.0}};

fs::path shipped_study() { return test::rigs_dir().parent_path() / "scenarios" / "studies" / "truth_matrix.yaml"; }

// The sample's study file in `dir`: the shipped rigs' specs, the sample's scenarios shortened.
fs::path write_sample_study(const fs::path& dir) {
  const StudyConfig shipped = load_study(shipped_study(), test::rigs_dir());
  fs::create_directories(dir);
  std::string text = "name: truth_matrix_sample\nrigs:\n";
  for (const StudyRig& r : shipped.rigs) text += "  - {name: " + r.name + ", " + r.rig + "}\n";
  text += "scenarios:\n";
  for (const SampleCell& c : kSample) {
    const std::string file = "studies/truth_matrix/" + c.scenario + ".yaml";
    const bool waypoints = c.scenario.find("hover") != std::string::npos;
    std::ofstream(dir / (c.scenario + ".yaml"))
        << (waypoints ? test::edited_scenario(file, {}) : test::edited_scenario(file, {{"duration_s", "1.5"}}));
    text += "  - {name: " + c.scenario + ", file: " + c.scenario + ".yaml}\n";
  }
  text += "seeds: [1]\nvariants:\n  - {name: track, mode: track}\n  - {name: hofa, mode: images}\n"
          "  - {name: backend, mode: truth_features, pixel_sigma_px: 1}\n";
  std::ofstream(dir / "study.yaml") << text;
  return dir / "study.yaml";
}

CellResult cell(const StudyConfig& study, const fs::path& out, const std::string& variant, const SampleCell& c) {
  for (const StudyCell& p : plan_cells(study)) {
    if (p.id == "vio/" + variant + "/" + c.rig + "/" + c.scenario + "/seed1") return read_cell(out, p);
  }
  ADD_FAILURE() << "no cell for " << variant << " " << c.rig << " " << c.scenario;
  return {};
}

// One test for the whole sample: its cells are rendered once (CTest runs each test in its own
// process), then every bound is checked on every cell.
TEST(TruthMatrixSample, EverySampledCellMeetsTheMatrixBounds) {
  const fs::path dir = test::temp_path("sample");
  fs::remove_all(dir);
  const StudyConfig study = load_study(write_sample_study(dir / "study"), test::rigs_dir());
  StudyRunOptions o;
  o.output_dir = dir / "out";
  for (const SampleCell& c : kSample) {
    run_study_cell(study, o, "sequence/" + c.scenario + "/" + c.rig + "/seed1");
    for (const char* v : {"track", "hofa", "backend"}) {
      run_study_cell(study, o, std::string("vio/") + v + "/" + c.rig + "/" + c.scenario + "/seed1");
    }
  }
  for (const SampleCell& c : kSample) {
    SCOPED_TRACE(c.rig + " " + c.scenario);
    const CellResult track = cell(study, o.output_dir, "track", c);
    ASSERT_TRUE(track.ok) << track.error;
    EXPECT_LT(track.metric("track_median_px"), 0.3);
    EXPECT_LT(track.metric("track_p95_px"), 1.0);
    EXPECT_GT(track.metric("young_observations"), 300.0);  // a 1 % rate is then at least 3 observations
    EXPECT_LE(track.metric("young_over_2px_fraction"), 0.01);
    // Every camera sees texture in these scenes (the floor and furniture at least): none fades out
    // or stays silent.
    EXPECT_EQ(track.metric("cameras_fading"), 0.0);
    EXPECT_EQ(track.metric("cameras_silent"), 0.0);

    const CellResult images = cell(study, o.output_dir, "hofa", c), truth = cell(study, o.output_dir, "backend", c);
    ASSERT_TRUE(images.ok) << images.error;
    ASSERT_TRUE(truth.ok) << truth.error;
    EXPECT_EQ(images.metric("tracking_loss_events"), 0.0);
    EXPECT_LE(images.metric("ate_rmse_m"), c.ate_factor * truth.metric("ate_rmse_m"))
        << "images " << images.metric("ate_rmse_m") << " m, truth tracks " << truth.metric("ate_rmse_m") << " m";
  }
  // The report: one row per sequence with every variant side by side, and its plot.
  collect_study(study, o.output_dir);
  const std::string md = test::read_text(o.output_dir / "summary.md");
  EXPECT_NE(md.find("## Per sequence"), std::string::npos) << md;
  EXPECT_NE(md.find("| room_fast | random21 | 6 | 1 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::is_regular_file(o.output_dir / "matrix.png"));
  EXPECT_NE(test::read_text(o.output_dir / "results.csv").find(",track_median_px,track_p95_px,"), std::string::npos);
}

}  // namespace
}  // namespace sb::study
