// Rig what-if studies: the shipped paper_coverage study reproduces the paper's coverage comparison
// (four cameras all around, a stereo pair no more than what both its cameras see); cells are
// deterministic, independent of the job count, and skipped when finished with the same inputs;
// bad study files are refused naming the file and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/random_rig.h"
#include "spherebench/study/study_run.h"
#include "rig/rig_test_util.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

fs::path shipped(const std::string& name) { return test::rigs_dir().parent_path() / "scenarios" / "studies" / name; }

double metric(const StudyResult& r, const std::string& id, const std::string& key) { return r.cell(id).metric(key); }

TEST(PaperCoverageStudy, FourCamerasCoverTheHorizonAndEachStereoPairOnlyWhatBothItsCamerasSee) {
  const StudyConfig study = load_study(shipped("paper_coverage.yaml"), test::rigs_dir());
  ASSERT_EQ(study.rigs.size(), 4u);
  StudyRunOptions o;
  o.output_dir = test::temp_path("out");
  const StudyResult r = run_study(study, o);
  EXPECT_EQ(r.failed, 0);
  // The paper: the four-camera rig all 360°, stereo its central part. Measured 100 %.
  EXPECT_GE(metric(r, "coverage/seeker_omni4", "horizon_fraction"), 0.95);
  // No more than the horizon both cameras see at 3 m (122.3° for seeker 0+1, from the lenses'
  // 213.6° and their 90° apart: coverage_test; about 150° for TUM-VI), and measured all of it.
  const double seeker_pair_deg = 360.0 * metric(r, "coverage/seeker_stereo", "horizon_fraction");
  const double tumvi_deg = 360.0 * metric(r, "coverage/tumvi_stereo", "horizon_fraction");
  EXPECT_LE(seeker_pair_deg, 122.6);
  EXPECT_GE(seeker_pair_deg, 0.95 * 122.3);
  EXPECT_LE(tumvi_deg, 152.0);
  EXPECT_GE(tumvi_deg, 140.0);
  // HILTI's five cameras: a forward stereo pair and three singles with small overlaps (measured
  // 36.3 %): more cameras, not more coverage.
  EXPECT_LT(metric(r, "coverage/hilti2022_alphasense", "horizon_fraction"), 0.5);
  // The summary ranks the four-camera rig first.
  const std::string md = test::read_text(o.output_dir / "summary.md");
  EXPECT_NE(md.find("| 1 | seeker_omni4 | 4 | 100 % (360 deg)"), std::string::npos) << md;
  EXPECT_TRUE(fs::is_regular_file(o.output_dir / "cells" / "coverage" / "tumvi_stereo" / "coverage.png"));
}

TEST(StudyRun, ResultsAreByteIdenticalForOneAndTwoJobs) {
  const StudyConfig study = load_study(shipped("paper_coverage.yaml"), test::rigs_dir());
  StudyRunOptions one, two;
  one.output_dir = test::temp_path("one");
  two.output_dir = test::temp_path("two");
  two.jobs = 2;
  run_study(study, one);
  run_study(study, two);
  EXPECT_EQ(test::read_text(one.output_dir / "results.csv"), test::read_text(two.output_dir / "results.csv"));
  EXPECT_EQ(test::read_text(one.output_dir / "cells/coverage/seeker_omni4/coverage.csv"),
            test::read_text(two.output_dir / "cells/coverage/seeker_omni4/coverage.csv"));
}

TEST(StudyRun, ARerunSkipsFinishedCellsUnlessTheirInputsChangedOrForced) {
  StudyConfig study = load_study(shipped("paper_coverage.yaml"), test::rigs_dir());
  // The skip logic, not the figures: coarse grids (10° cells, 1° horizon steps) make each of the
  // four runs 100 times cheaper with every cell's inputs still the study's own.
  study.coverage_options.cell_deg = 10.0;
  study.coverage_options.horizon_step_deg = 1.0;
  StudyRunOptions o;
  o.output_dir = test::temp_path("out");
  fs::remove_all(o.output_dir);
  const StudyResult first = run_study(study, o);
  const std::string csv = test::read_text(o.output_dir / "results.csv");
  const StudyResult again = run_study(study, o);
  EXPECT_EQ(first.skipped, 0);
  EXPECT_EQ(again.skipped, 4);
  EXPECT_EQ(test::read_text(o.output_dir / "results.csv"), csv);  // the skipped cells' figures read back exactly
  study.coverage_options.depth_m = 6.0;  // every cell's inputs change
  EXPECT_EQ(run_study(study, o).skipped, 0);
  o.force = true;
  EXPECT_EQ(run_study(study, o).skipped, 0);
}

TEST(StudyRun, AFailedCellIsRecordedAndTheOthersGoOn) {
  StudyConfig study = load_study(shipped("paper_coverage.yaml"), test::rigs_dir());
  study.rigs[1].loaded.cameras.clear();  // a rig without cameras: its coverage cannot be computed
  StudyRunOptions o;
  o.output_dir = test::temp_path("out");
  const StudyResult r = run_study(study, o);
  EXPECT_EQ(r.failed, 1);
  EXPECT_FALSE(r.cell("coverage/hilti2022_alphasense").ok);
  EXPECT_NE(r.cell("coverage/hilti2022_alphasense").error.find("the rig has no cameras"), std::string::npos);
  EXPECT_TRUE(r.cell("coverage/tumvi_stereo").ok);
  const std::string csv = test::read_text(o.output_dir / "results.csv");
  EXPECT_NE(csv.find("coverage/hilti2022_alphasense,coverage,hilti2022_alphasense,hilti2022_alphasense,,0,,,,,failed,3,1,0.1,"),
            std::string::npos) << csv;
  EXPECT_NE(csv.find(",,,,,,coverage: the rig has no cameras"), std::string::npos) << csv;
  EXPECT_NE(test::read_text(o.output_dir / "cells/coverage/hilti2022_alphasense/cell.yaml").find("status: failed"),
            std::string::npos);
}

TEST(CameraCountStudy, CoverageOfTheHorizonGrowsWithTheCameraCountUntilFourCamerasCloseIt) {
  StudyConfig study = load_study(shipped("camera_count.yaml"), test::rigs_dir());
  ASSERT_EQ(study.rigs.size(), 6u);
  ASSERT_EQ(study.scenarios.size(), 1u);
  study.scenarios.clear();  // the coverage cells only: the sequences take minutes
  study.variants.clear();
  StudyRunOptions o;
  o.output_dir = test::temp_path("out");
  const StudyResult r = run_study(study, o);
  EXPECT_EQ(r.failed, 0);
  // One camera triangulates nothing; two opposite 200° lenses share two 17.8° arcs (9.9 %), three
  // 64.8 %, four or more all of it (coverage_test works these out from the lenses' geometry).
  EXPECT_EQ(metric(r, "coverage/ring1", "horizon_fraction"), 0.0);
  EXPECT_NEAR(metric(r, "coverage/ring2", "horizon_fraction"), 0.099, 0.005);
  EXPECT_NEAR(metric(r, "coverage/ring3", "horizon_fraction"), 0.648, 0.005);
  for (const char* id : {"coverage/ring4", "coverage/ring5", "coverage/ring6"}) {
    EXPECT_EQ(metric(r, id, "horizon_fraction"), 1.0) << id;
  }
  // The ring's spec is the recorded rig source.
  EXPECT_NE(test::read_text(o.output_dir / "results.csv").find("\"ring: {cameras: 3, yaw_spacing_deg: 120,"), std::string::npos);
}

TEST(StudyRigs, ARandomRigIsTheGeneratorsRigForItsSeedAndRecordsItsSpec) {
  const fs::path file = test::temp_path("random_study.yaml");
  std::ofstream(file) << "name: s\ncoverage: {}\nrigs:\n  - {name: r, random: {seed: 8, max_cameras: 4}}\n";
  const StudyConfig study = load_study(file, test::rigs_dir());
  RandomRigSpec spec;
  spec.seed = 8;
  spec.max_cameras = 4;
  // The same rig, number for number, as the generator's (core/rig/random_rig.h) for that spec.
  EXPECT_EQ(format_kalibr_camchain(study.rigs[0].full), format_kalibr_camchain(make_random_rig(spec)));
  EXPECT_EQ(study.rigs[0].rig,
            "random: {seed: 8, min_cameras: 1, max_cameras: 4, min_baseline_m: 0.03, max_baseline_m: 0.5, "
            "min_width_px: 320, max_width_px: 1280}");
}

TEST(StudyRigs, TheShippedTruthMatrixHoldsAllEightCameraModelsAndSixtySequences) {
  const StudyConfig study = load_study(shipped("truth_matrix.yaml"), test::rigs_dir());
  std::set<std::string> models;
  for (const StudyRig& r : study.rigs) {
    for (const RigCamera& c : r.full.cameras) models.insert(std::string(c.camera.model_name()));
  }
  EXPECT_EQ(models.size(), kRandomRigModels.size());
  EXPECT_EQ(study.rigs.size() * study.scenarios.size() * study.seeds.size(), 60u);
  EXPECT_TRUE(study.needs_depth());
}

struct BadStudy {
  std::string name, text;
  std::vector<std::string> parts;
};

class BadStudyFile : public ::testing::TestWithParam<BadStudy> {};

TEST_P(BadStudyFile, IsRefusedNamingTheFileAndTheField) {
  const fs::path file = test::temp_path("study.yaml");
  std::ofstream(file) << GetParam().text;
  try {
    load_study(file, test::rigs_dir());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    for (const std::string& p : GetParam().parts) EXPECT_NE(m.find(p), std::string::npos) << p << "\n" << m;
  }
}

constexpr const char* kRig = "rigs:\n  - {name: a, rig: seeker_omni4}\n";
// A scenario entry naming `file`, relative to the study file (the shipped room, from the temp folder).
std::string kScenarios(const std::string& file) { return "scenarios:\n  - {name: r, file: '" + file + "'}\n"; }
const std::string kRoom = (test::rigs_dir().parent_path() / "scenarios" / "studies" / "room.yaml").string();
constexpr const char* kVariants = "variants:\n  - {name: v, mode: images}\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadStudyFile,
    ::testing::Values(
        BadStudy{"UnknownKey", std::string("name: s\ncoverage: {}\nseed: 1\n") + kRig, {"unknown field 'seed'"}},
        BadStudy{"NoRigs", "name: s\ncoverage: {}\nrigs: []\n", {"rigs", "expected a list of at least one rig"}},
        BadStudy{"BadName", std::string("name: 'a b'\ncoverage: {}\n") + kRig, {"name", "expected a name of letters"}},
        BadStudy{"NothingAsked", std::string("name: s\n") + kRig, {"the study asks for nothing"}},
        BadStudy{"UnknownRig", "name: s\ncoverage: {}\nrigs:\n  - {name: a, rig: no_such_rig}\n",
                 {"rigs[0].rig", "expected a rig preset or a Kalibr camchain file", "no_such_rig"}},
        BadStudy{"RepeatedRigName",
                 "name: s\ncoverage: {}\nrigs:\n  - {name: a, rig: seeker_omni4}\n  - {name: a, rig: tumvi_stereo}\n",
                 {"rigs[1].name", "'a' is repeated"}},
        BadStudy{"CameraOutOfRange", "name: s\ncoverage: {}\nrigs:\n  - {name: a, rig: tumvi_stereo, cameras: [0, 2]}\n",
                 {"rigs[0].cameras"}},
        BadStudy{"NegativeDepth", std::string("name: s\ncoverage: {depth_m: -1}\n") + kRig, {"coverage.depth_m", "'-1'"}},
        BadStudy{"ParallaxTooLarge", std::string("name: s\ncoverage: {min_parallax_deg: 90}\n") + kRig,
                 {"coverage.min_parallax_deg", "expected an angle in [0, 90)"}},
        BadStudy{"RingCamerasOutOfRange", "name: s\ncoverage: {}\nrigs:\n  - {name: a, ring: {cameras: 0}}\n",
                 {"rigs[0].ring.cameras", "expected an integer in [1, 16]"}},
        BadStudy{"RigAndRing", "name: s\ncoverage: {}\nrigs:\n  - {name: a, rig: tumvi_stereo, ring: {}}\n",
                 {"rigs[0]", "expected one of rig (a file or preset), ring (parametric) and random"}},
        BadStudy{"RingAndRandom", "name: s\ncoverage: {}\nrigs:\n  - {name: a, ring: {}, random: {seed: 1}}\n",
                 {"rigs[0]", "expected one of rig (a file or preset), ring (parametric) and random"}},
        BadStudy{"RandomWithoutSeed", "name: s\ncoverage: {}\nrigs:\n  - {name: a, random: {max_cameras: 2}}\n",
                 {"rigs[0].random", "seed"}},
        BadStudy{"RandomBaselinesTooNarrow",
                 "name: s\ncoverage: {}\nrigs:\n  - {name: a, random: {seed: 1, max_baseline_m: 0.04}}\n",
                 {"rigs[0].random", "max_baseline_m: expected a distance >= 2 x min_baseline_m, got 0.04"}},
        BadStudy{"RandomUnknownKey", "name: s\ncoverage: {}\nrigs:\n  - {name: a, random: {seed: 1, fov_deg: 90}}\n",
                 {"rigs[0].random", "unknown field 'fov_deg'"}},
        BadStudy{"TrackOnACameraSubset",
                 "name: s\nrigs:\n  - {name: a, rig: seeker_omni4, cameras: [0, 1]}\n" + kScenarios(kRoom) +
                     "variants:\n  - {name: t, mode: track}\n",
                 {"rigs[0].cameras", "a track variant runs on every camera of a sequence"}},
        BadStudy{"MalformedYaml", "name: [s\n", {}},
        BadStudy{"MissingScenarioFile", std::string("name: s\n") + kRig + kScenarios("no_such.yaml") + kVariants,
                 {"scenarios[0].file", "no_such.yaml does not exist"}},
        BadStudy{"RepeatedSeed", std::string("name: s\n") + kRig + kScenarios(kRoom) + "seeds: [1, 1]\n" + kVariants,
                 {"seeds[1]", "1 is repeated"}},
        BadStudy{"NegativeSeed", std::string("name: s\n") + kRig + kScenarios(kRoom) + "seeds: [-1]\n" + kVariants,
                 {"seeds[0]", "expected a non-negative integer"}},
        BadStudy{"SeedsWithoutScenarios", std::string("name: s\ncoverage: {}\n") + kRig + "seeds: [1]\n",
                 {"seeds: only with scenarios"}},
        BadStudy{"ScenariosWithoutVariants", std::string("name: s\n") + kRig + kScenarios(kRoom),
                 {"expected a variants list too"}},
        BadStudy{"UnknownMode", std::string("name: s\n") + kRig + kScenarios(kRoom) + "variants:\n  - {name: v, mode: x}\n",
                 {"variants[0].mode", "expected images, truth_features or track"}},
        BadStudy{"MalformedOverride",
                 std::string("name: s\n") + kRig + kScenarios(kRoom) + "variants:\n  - {name: v, mode: images, set: [kind]}\n",
                 {"variants[0].set[0]", "expected section.key=value"}},
        BadStudy{"PixelSigmaOnImages",
                 std::string("name: s\n") + kRig + kScenarios(kRoom) +
                     "variants:\n  - {name: v, mode: images, pixel_sigma_px: 1}\n",
                 {"variants[0].pixel_sigma_px", "only with mode truth_features"}},
        BadStudy{"RatioOfAnUnknownRig",
                 std::string("name: s\n") + kRig + kScenarios(kRoom) + kVariants +
                     "ratios:\n  - {name: q, rig: a, baseline: b}\n",
                 {"ratios[0].baseline", "expected the name of one of the study's rigs"}}),
    [](const ::testing::TestParamInfo<BadStudy>& bad) { return bad.param.name; });

}  // namespace
}  // namespace sb::study
