// The KLT front-end over the rendered sequence the HOFA truth test uses (real MuJoCo + OSMesa: the
// default scenario cut to 4 s of motion, depth maps on; the same scenario edits, so the same
// frames), with ground-truth poses, measured against the rendered truth the same way: every
// observation against the true projection of its point, placed at the rendered range of its first
// observation. HOFA runs beside it so that every figure is printed for both. Then what KLT must do
// on its own: determinism for any thread count, the hazards its checks are there for (a part of
// the vehicle in view, which only RANSAC can tell from the scene; a camera gap, after which
// forward-backward tracking drops what LK followed wrongly), the grid's spacing and cap, and the
// frames real logs have (a camera missing, all-black and saturated frames, a frame without images).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/io/pfm.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/vio/frontend/klt_tracker.h"
#include "spherebench/vio/pipeline/track_run.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"
#include "support/frontend_frames.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::frontend {
namespace {

namespace fs = std::filesystem;

// 4 s of the default ellipse from its moving start (81 frames × 4 fisheyes), with depth maps: the
// HOFA truth test's sequence (same name and edits).
fs::path sequence() { return test::default_moving_cut(); }

vio::TrackRunResult track(const fs::path& out, const std::vector<std::string>& overrides) {
  vio::TrackRunOptions o;
  o.dataset_dir = sequence();
  o.output_dir = out;
  o.overlay_every = 0;
  o.overrides = overrides;
  std::ostringstream summary, warnings;
  return vio::run_track(o, {}, summary, warnings);
}

void print_figures(const char* name, const vio::TrackRunResult& r) {
  const vio::TrackTruthFigures& t = *r.truth;
  std::printf("[ figures ] %-4s %zu frames, %ld points with truth, %ld observations: error median %.3f p95 %.3f "
              "max %.2f px; median at age 5 %.3f (%ld), at age 50 %.3f (%ld); %.2f ms/frame median\n",
              name, r.frames, t.points, t.observations, t.median_px, t.p95_px, t.max_px, t.median_age5_px,
              t.observations_age5, t.median_age50_px, t.observations_age50, r.stage_ms_median.back());
}

TEST(KltTrackingTruth, ObservationsDriftFrameToFrameWithinTheMeasuredBounds) {
  const vio::TrackRunResult klt = track(test::temp_path("klt"), {"frontend.kind=klt"});
  const vio::TrackRunResult hofa = track(test::temp_path("hofa"), {"frontend.kind=hofa"});
  ASSERT_TRUE(klt.truth.has_value() && hofa.truth.has_value());
  print_figures("klt", klt);
  print_figures("hofa", hofa);
  const vio::TrackTruthFigures &k = *klt.truth, &h = *hofa.truth;
  std::printf("[ figures ] klt | hofa: error median %.3f | %.3f px, p95 %.3f | %.3f px, median at age 5 %.3f | %.3f px, "
              "at age 50 %.3f | %.3f px; %ld | %ld points, %ld | %ld observations, %.2f | %.2f ms/frame\n",
              k.median_px, h.median_px, k.p95_px, h.p95_px, k.median_age5_px, h.median_age5_px, k.median_age50_px,
              h.median_age50_px, k.points, h.points, k.observations, h.observations, klt.stage_ms_median.back(),
              hofa.stage_ms_median.back());
  const vio::TrackTruthFigures& t = *klt.truth;
  EXPECT_EQ(klt.frames, 81u);
  // Measured: 1578 points with truth, 53169 observations (4 cameras × up to 200 tracks).
  // Lower bounds: about two thirds of the measured counts.
  EXPECT_GT(t.points, 1000);
  EXPECT_GT(t.observations, 30000);
  // Measured median 0.651 px, p95 4.06 px: bounds about 2x, room for other builds of the
  // renderer and OpenCV, tight enough that a tracker half as good fails.
  EXPECT_LT(t.median_px, 1.3);
  EXPECT_LT(t.p95_px, 8.0);
  // Frame to frame, the error adds up with the track's age (measured 0.255 px at age 5, 1.17 px at
  // age 50): the drift HOFA avoids by aligning against the keyframe. Bounds about 2.5x.
  ASSERT_GT(t.observations_age5, 500);   // measured 1364
  ASSERT_GT(t.observations_age50, 150);  // measured 472
  EXPECT_LT(t.median_age5_px, 0.6);
  EXPECT_LT(t.median_age50_px, 3.0);
  EXPECT_GT(t.median_age50_px, 2.0 * t.median_age5_px);  // measured 4.6x: the drift is there
  // No seeds: the depth-filter figures stay zero.
  EXPECT_EQ(t.seeds_initialised, 0);
  EXPECT_EQ(t.seeds_converged, 0);
  EXPECT_EQ(klt.counters.keyframes, 0);
}

TEST(KltTrackingTruth, OneWorkerAndOnePerCameraGiveTheSameBytes) {
  const fs::path a = test::temp_path("a"), b = test::temp_path("b");
  track(a, {"frontend.kind=klt", "frontend.klt_threads=1"});
  track(b, {"frontend.kind=klt", "frontend.klt_threads=0"});
  for (const char* f : {"observations.csv", "points.csv", "truth_errors.csv"}) {
    const std::string x = test::read_text(a / f), y = test::read_text(b / f);
    // Compared as a whole, reported by the first differing line: EXPECT_EQ on megabytes of text
    // would print an edit-distance diff that takes gigabytes.
    const auto at = std::mismatch(x.begin(), x.end(), y.begin(), y.end());
    const std::size_t line = static_cast<std::size_t>(std::count(x.begin(), at.first, '\n')) + 1;
    EXPECT_TRUE(x == y) << f << " differs from line " << line << " (" << x.size() << " vs " << y.size() << " bytes)";
    EXPECT_FALSE(x.empty()) << f;
  }
}

// ---------------------------------------------------------------------------------------------
// The tracker driven frame by frame, with edits to the images, measured against the same truth.

const test::TruthFrames& loaded() {
  static const test::TruthFrames s = test::load_truth_frames(sequence());
  return s;
}

using Edit = std::function<void(std::size_t, std::vector<cv::Mat>&)>;

std::vector<FrontendOutput> run_with(const Edit& edit, FrontendCounters* counters, KltOptions options = {}) {
  KltTracker tracker(loaded().rig, options);
  std::vector<FrontendOutput> outs = test::run_frontend(tracker, sequence(), loaded(), edit);
  if (counters) *counters = tracker.counters();
  return outs;
}

void no_edit(std::size_t, std::vector<cv::Mat>&) {}

// One observation after its point's first, against the truth as spherebench track measures it
// (track_run.h): the point at the rendered range of its first pixel, bilinear where the four
// neighbours agree within 1 % (else the point has no truth), projected at the true pose.
struct TruthError {
  std::size_t frame = 0;
  int cam = 0, id = 0, age = 0;
  double px = 0.0;
};


std::vector<TruthError> truth_errors(const std::vector<FrontendOutput>& outs) {
  const test::TruthFrames& s = loaded();
  std::map<int, std::pair<std::size_t, Vec3>> points;  // id → first frame, p_world
  std::vector<TruthError> errors;
  for (std::size_t f = 0; f < outs.size(); ++f) {
    std::map<int, cv::Mat> depth;
    for (const PixelObservation& o : outs[f].observations) {
      const RigCamera& rc = s.rig.cameras[o.cam];
      const Transform T_world_cam = s.T_world_body[f] * rc.T_body_cam();
      if (std::binary_search(outs[f].created.begin(), outs[f].created.end(), o.id)) {
        if (!depth.count(o.cam)) {
          depth[o.cam] = read_pfm(sequence() / "mav0" / ("cam" + std::to_string(o.cam)) / "depth" /
                                  (std::to_string(s.t_ns[f]) + ".pfm"));
        }
        Vec3 bearing_cam;
        const std::optional<double> r =
            rc.camera.unproject(o.uv_px, &bearing_cam) ? vio::rendered_range_at(depth[o.cam], o.uv_px) : std::nullopt;
        if (r) points[o.id] = {f, T_world_cam * (*r * bearing_cam)};
        continue;
      }
      const auto it = points.find(o.id);
      Vec2 uv_true;
      if (it == points.end() || !rc.camera.project(T_world_cam.inverse() * it->second.second, &uv_true)) continue;
      errors.push_back({f, o.cam, o.id, static_cast<int>(f - it->second.first), (o.uv_px - uv_true).norm()});
    }
  }
  return errors;
}

int observations_in(const FrontendOutput& o, int cam) {
  int n = 0;
  for (const PixelObservation& p : o.observations) n += p.cam == cam ? 1 : 0;
  return n;
}

long rejected(const FrontendCounters& c, Rejection r) { return c.rejected[static_cast<int>(r)]; }

TEST(KltTracking, TracksOnAPartOfTheVehicleInViewAreRejectedByRansac) {
  // A textured part of the vehicle seen by cam0 (an arm, a landing leg): a fixed 120 × 120 px crop
  // of cam0's first image pasted at the same place in every frame. It does not move in the image
  // while the scene does, so LK follows its corners perfectly and forward-backward passes them;
  // only the epipolar geometry of the camera's other tracks tells them apart.
  const cv::Rect part(260, 330, 120, 120);
  cv::Mat texture;
  const Edit paste = [&](std::size_t f, std::vector<cv::Mat>& images) {
    if (f == 0) texture = images[0](cv::Rect(380, 120, part.width, part.height)).clone();
    texture.copyTo(images[0](part));
  };
  // Observations inside the part (away from its edges by more than half the LK window) of tracks
  // at least 5 frames old: new corners are found on the part every frame, a track lasting 5
  // frames there is one the check let through.
  const cv::Rect inner(part.x + 10, part.y + 10, part.width - 20, part.height - 20);
  auto on_part = [&](const std::vector<FrontendOutput>& outs) {
    std::map<int, std::size_t> first;
    int n = 0;
    for (std::size_t f = 0; f < outs.size(); ++f) {
      for (const int id : outs[f].created) first[id] = f;
      for (const PixelObservation& o : outs[f].observations) {
        if (o.cam == 0 && f - first[o.id] >= 5 && inner.contains(cv::Point2d(o.uv_px.x(), o.uv_px.y()))) ++n;
      }
    }
    return n;
  };
  FrontendCounters with_ransac, without_ransac;
  const int kept = on_part(run_with(paste, &with_ransac));
  KltOptions off;
  off.ransac_angle_deg = 89.9;  // every pair an inlier: the check disabled
  const int kept_without = on_part(run_with(paste, &without_ransac, off));
  std::printf("[ figures ] cam0 observations of tracks >= 5 frames old on the vehicle part: %d with RANSAC, %d "
              "without; rejected by RANSAC %ld (clean sequence: see tracks.yaml)\n",
              kept, kept_without, rejected(with_ransac, Rejection::ransac));
  // Without the check the part's first corners are tracked for the whole sequence (measured 584
  // observations): the baseline this test needs to mean anything.
  ASSERT_GT(kept_without, 300);
  // With it they end within a few frames while the camera moves: measured 27, a twentieth of the
  // unchecked count; the bound is a tenth.
  EXPECT_LT(kept, kept_without / 10);
}

TEST(KltTracking, TracksFollowedAcrossACameraGapAreKeptOnlyWhereTheyReturnForwardBackward) {
  // cam2's images missing for frames 20 … 29 (half a second): when it comes back its tracks are
  // followed from frame 19, far further than LK's usual step, and a few converge on the wrong
  // corner. Tracking back from there does not return, so the forward-backward check drops them.
  const Edit gap = [](std::size_t f, std::vector<cv::Mat>& images) {
    if (f >= 20 && f < 30) images[2] = cv::Mat();
  };
  auto at_return = [](const std::vector<FrontendOutput>& outs, int* n) {
    double worst = 0.0;
    *n = 0;
    for (const TruthError& t : truth_errors(outs)) {
      if (t.frame != 30 || t.cam != 2) continue;
      worst = std::max(worst, t.px);
      ++*n;
    }
    return worst;
  };
  int n_checked = 0, n_unchecked = 0;
  const double max_checked = at_return(run_with(gap, nullptr), &n_checked);
  KltOptions off;
  off.forward_backward_px = 1e6;  // the check disabled
  const double max_unchecked = at_return(run_with(gap, nullptr, off), &n_unchecked);
  std::printf("[ figures ] cam2 at its return after 10 missing frames: worst error %.2f px over %d tracks with the "
              "forward-backward check, %.2f px over %d without\n",
              max_checked, n_checked, max_unchecked, n_unchecked);
  // Measured 84 tracks kept with the check, 94 without.
  ASSERT_GT(n_checked, 50);
  // Measured worst 3.60 px with the check (the drift of tracks 20 to 30 frames old), 19.06 px
  // without: the bound is about twice the measured worst.
  EXPECT_LT(max_checked, 8.0);
}

TEST(KltTracking, TracksKeepTheMinimumDistanceTheCapAndTheLensArea) {
  const test::TruthFrames& s = loaded();
  const KltOptions o;
  KltTracker lens(s.rig, o);  // for its valid areas
  const std::vector<FrontendOutput> outs = run_with(no_edit, nullptr, o);
  long pairs_too_close = 0, over_cap = 0, outside = 0;
  for (const FrontendOutput& out : outs) {
    for (int cam = 0; cam < static_cast<int>(s.rig.cameras.size()); ++cam) {
      std::vector<Vec2> uv;
      for (const PixelObservation& p : out.observations) {
        if (p.cam != cam) continue;
        uv.push_back(p.uv_px);
        const cv::Mat& valid = lens.valid_mask(cam);
        const int u = static_cast<int>(std::lround(p.uv_px.x())), v = static_cast<int>(std::lround(p.uv_px.y()));
        outside += valid.at<std::uint8_t>(v, u) ? 0 : 1;
      }
      over_cap += static_cast<int>(uv.size()) > o.max_features_per_camera ? 1 : 0;
      for (std::size_t i = 0; i < uv.size(); ++i) {
        for (std::size_t j = i + 1; j < uv.size(); ++j) {
          // The distance is checked on FAST's integer pixel; cornerSubPix then moves a new corner
          // by well under 1 px (hence the 1 px allowance).
          pairs_too_close += (uv[i] - uv[j]).norm() < o.min_distance_px - 1.0 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_EQ(pairs_too_close, 0);
  EXPECT_EQ(over_cap, 0);
  EXPECT_EQ(outside, 0);
  // The lens' valid area excludes its black surround (DS model, 640 × 480: the corners).
  EXPECT_EQ(lens.valid_mask(0).at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(lens.valid_mask(0).at<std::uint8_t>(240, 320), 255);
}

TEST(KltTrackingFaults, ACameraMissingForASpanHidesItsTracksAndTrackingResumes) {
  FrontendCounters clean_counters, counters;
  const std::vector<FrontendOutput> clean = run_with(no_edit, &clean_counters);
  const std::vector<FrontendOutput> out = run_with(
      [](std::size_t f, std::vector<cv::Mat>& images) {
        if (f >= 20 && f < 30) images[2] = cv::Mat();
      },
      &counters);
  for (std::size_t f = 20; f < 30; ++f) EXPECT_EQ(observations_in(out[f], 2), 0) << f;
  // Back at frame 30: what survived the gap plus the top-up fill cam2 again (measured 197
  // observations, 184 in the clean run).
  EXPECT_GT(observations_in(out[30], 2), observations_in(clean[30], 2) / 2);
  EXPECT_GT(out.back().tracked, clean.back().tracked / 2);
}

TEST(KltTrackingFaults, BlackAndSaturatedFramesEndTheTracksAndNewOnesStart) {
  FrontendCounters clean_counters, counters;
  const std::vector<FrontendOutput> clean = run_with(no_edit, &clean_counters);
  const std::vector<FrontendOutput> out = run_with(
      [](std::size_t f, std::vector<cv::Mat>& images) {
        for (cv::Mat& m : images) {
          if (f == 30 || f == 31) m.setTo(0);
          if (f == 45) m.setTo(255);
        }
      },
      &counters);
  // No gradient: nothing is tracked into those frames (measured 0), and the losses are counted:
  // frames 30 and 45 each end every track (measured 1485 more than the clean run's 90, twice the
  // 740 tracks of frame 29; the bound is once).
  for (const std::size_t f : {30u, 31u, 45u}) EXPECT_LT(out[f].tracked, clean[f].tracked / 4) << f;
  EXPECT_GT(rejected(counters, Rejection::klt_lost) + rejected(counters, Rejection::forward_backward),
            rejected(clean_counters, Rejection::klt_lost) + rejected(clean_counters, Rejection::forward_backward) +
                clean[29].tracked);
  // New tracks from the first textured frame on (32, 46), tracked from the next (measured 762 at
  // frame 33, 749 at 48, as many as the clean run).
  EXPECT_GT(out[33].tracked, clean[33].tracked / 2);
  EXPECT_GT(out[48].tracked, clean[48].tracked / 2);
  EXPECT_GT(out.back().tracked, clean.back().tracked / 2);
}

TEST(KltTrackingFaults, AFrameWithoutImagesIsCountedAndSkipped) {
  FrontendCounters counters;
  const std::vector<FrontendOutput> out = run_with(
      [](std::size_t f, std::vector<cv::Mat>& images) {
        if (f == 10) {
          for (cv::Mat& m : images) m = cv::Mat();
        }
      },
      &counters);
  EXPECT_EQ(counters.frames_without_images, 1);
  EXPECT_EQ(out[10].tracked, 0);
  EXPECT_TRUE(out[10].observations.empty());
  // The tracks are followed from frame 9 to 11: measured 717 of the 771 of frame 9.
  EXPECT_GT(out[11].tracked, 500);
}



}  // namespace
}  // namespace sb::frontend
