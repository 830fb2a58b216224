// HOFA's multi-camera observations over rendered sequences (real MuJoCo + OSMesa), with
// ground-truth poses, against the rendered truth of spherebench track (truth_errors.csv: each
// point placed at the rendered range of its first observation's pixel, every later observation
// compared with its projection): a point that several cameras see is observed in each of them in
// the same frame, as exactly as in its own camera; cameras looking straight up and down (beyond
// the panorama's latitude limit) keep tracking throughout.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "spherebench/vio/pipeline/track_run.h"
#include "support/csv_rows.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::frontend {
namespace {

namespace fs = std::filesystem;

// The updown_mix rig (a front double sphere, a KB4 straight up, a pinhole straight down) on the
// default ellipse in the room, 4 s from a moving start.
fs::path updown_sequence() {
  static const fs::path dir = test::generated_sequence(
      "hofa_updown", test::edited_scenario("seeker_omni4_room.yaml", {{"rig", "updown_mix"},
                                                                      {"static_start_s", "0.0"},
                                                                      {"duration_s", "4.0"},
                                                                      {"depth", "true"}}));
  return dir;
}

vio::TrackRunResult track(const fs::path& sequence, const fs::path& out, const std::vector<std::string>& overrides) {
  vio::TrackRunOptions o;
  o.dataset_dir = sequence;
  o.output_dir = out;
  o.overrides = overrides;
  o.overlay_every = 0;
  std::ostringstream summary, warnings;
  return vio::run_track(o, {}, summary, warnings);
}

using test::csv_rows;
using test::quantile;

// The truth errors of the observations made in the point's own (first) camera and in the others.
struct ErrorsByCamera {
  std::vector<double> own, other;
};
ErrorsByCamera errors_by_camera(const fs::path& out) {
  std::map<long, int> first_cam;  // points.csv: id, created_t_ns, cam, …
  for (const auto& r : csv_rows(out / "points.csv")) first_cam[std::stol(r[0])] = std::stoi(r[2]);
  ErrorsByCamera e;
  for (const auto& r : csv_rows(out / "truth_errors.csv")) {  // t_ns, id, cam, age, error_px
    (std::stoi(r[2]) == first_cam.at(std::stol(r[1])) ? e.own : e.other).push_back(std::stod(r[4]));
  }
  return e;
}

TEST(HofaMultiCamera, APointTwoCamerasSeeIsObservedInBothInTheSameFrameAsExactlyAsInItsOwn) {
  const fs::path out = test::temp_path("multi");
  const vio::TrackRunResult r = track(test::default_moving_cut(), out, {});
  // Points observed in two or more cameras in one frame (observations.csv: t_ns, cam, id, u, v).
  std::map<std::pair<long long, long>, std::set<int>> cams_of;
  for (const auto& row : csv_rows(out / "observations.csv")) {
    cams_of[{std::stoll(row[0]), std::stol(row[2])}].insert(std::stoi(row[1]));
  }
  long multi = 0;
  for (const auto& [key, cams] : cams_of) multi += cams.size() >= 2 ? 1 : 0;
  const ErrorsByCamera e = errors_by_camera(out);
  std::printf("[ figures ] seeker_omni4, 4 s: %ld cross-camera observations, %ld of %zu point-frames in two or more "
              "cameras, %ld cross-camera seed updates; own camera median %.3f p95 %.3f px (%zu), other cameras "
              "median %.3f p95 %.3f px (%zu)\n",
              r.counters.cross_camera_observations, multi, cams_of.size(), r.counters.cross_camera_seed_updates,
              quantile(e.own, 0.5), quantile(e.own, 0.95), e.own.size(), quantile(e.other, 0.5),
              quantile(e.other, 0.95), e.other.size());
  // The four 213° fisheyes overlap by about 120° each side: most points lie in two cameras'
  // images (measured 13 266 of 15 874 point-frames observed in two or more).
  EXPECT_GT(multi, static_cast<long>(cams_of.size()) / 4);
  EXPECT_EQ(static_cast<long>(e.other.size()) > 0, true);
  EXPECT_GT(r.counters.cross_camera_seed_updates, 1000);
  // The same sub-pixel targets as the point's own camera (median 0.3 px, p95 1 px): aligned in
  // that camera's own image, verified against the anchor ray's epipolar segment.
  EXPECT_LT(quantile(e.other, 0.5), 0.3);
  EXPECT_LT(quantile(e.other, 0.95), 1.0);
  EXPECT_LT(quantile(e.own, 0.95), 1.0);
}

TEST(HofaMultiCamera, SingleCameraModeObservesEachPointOncePerFrame) {
  const fs::path out = test::temp_path("single");
  const vio::TrackRunResult r = track(test::default_moving_cut(), out, {"frontend.multi_camera=false"});
  std::set<std::pair<long long, long>> seen;
  long repeated = 0;
  for (const auto& row : csv_rows(out / "observations.csv")) {
    repeated += seen.insert({std::stoll(row[0]), std::stol(row[2])}).second ? 0 : 1;
  }
  EXPECT_EQ(repeated, 0);
  EXPECT_EQ(r.counters.cross_camera_observations, 0);
  EXPECT_EQ(r.counters.cross_camera_seed_updates, 0);
}

// Observations per camera over the last second (the last 20 frames) of observations.csv.
std::map<int, long> last_second_per_camera(const fs::path& out) {
  const auto rows = csv_rows(out / "observations.csv");
  long long t_last = 0;
  for (const auto& row : rows) t_last = std::max(t_last, std::stoll(row[0]));
  std::map<int, long> n;
  for (const auto& row : rows) {
    if (std::stoll(row[0]) > t_last - 1'000'000'000LL) ++n[std::stoi(row[1])];
  }
  return n;
}

TEST(HofaMultiCamera, CamerasLookingStraightUpAndDownTrackThroughoutAsTheHorizontalOneDoes) {
  const fs::path out = test::temp_path("updown"), single = test::temp_path("updown_single");
  const vio::TrackRunResult r = track(updown_sequence(), out, {});
  const vio::TrackRunResult s = track(updown_sequence(), single, {"frontend.multi_camera=false"});
  ASSERT_TRUE(r.truth.has_value());
  const std::map<int, long> n = last_second_per_camera(out), n_single = last_second_per_camera(single);
  const auto at = [](const std::map<int, long>& m, int cam) { return m.count(cam) ? m.at(cam) : 0L; };
  std::printf("[ figures ] updown_mix, room, 4 s: last second's observations per camera (front, up, down) %ld %ld %ld; "
              "panorama only %ld %ld %ld; error median %.3f p95 %.3f px over %ld observations\n",
              at(n, 0), at(n, 1), at(n, 2), at(n_single, 0), at(n_single, 1), at(n_single, 2), r.truth->median_px,
              r.truth->p95_px, r.truth->observations);
  // The ceiling and floor are textured: the up and down cameras contribute through the last second
  // (20 frames; a few tens of points each at the least; measured 1788 and 584) …
  EXPECT_GT(at(n, 1), 400);
  EXPECT_GT(at(n, 2), 400);
  // … where the panorama alone (whose latitudes beyond 70° are not aligned on) loses the downward
  // camera (measured 0), whose view of the floor 1.2 m below changes fastest.
  EXPECT_GT(at(n, 2), 10 * std::max(at(n_single, 2), 1L));
  // Young observations are verified before they are handed on: at most 1 % of those aged 1–5
  // frames more than 2 px off (measured 0 of 1704).
  long young = 0, young_off = 0;
  for (const auto& row : csv_rows(out / "truth_errors.csv")) {  // t_ns, id, cam, age, error_px
    if (std::stoi(row[3]) > 5) continue;
    ++young;
    young_off += std::stod(row[4]) > 2.0 ? 1 : 0;
  }
  std::printf("[ figures ] updown_mix: %ld of %ld observations aged 1-5 frames more than 2 px off\n", young_off, young);
  EXPECT_GT(young, 1000);
  EXPECT_LE(young_off, young / 100);
  EXPECT_LT(r.truth->median_px, 0.3);
}

}  // namespace
}  // namespace sb::frontend
