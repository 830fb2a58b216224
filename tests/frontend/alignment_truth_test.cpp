// The patch alignment against rendered truth (real MuJoCo + OSMesa): two views 0.1 s apart on a
// preset scenario's trajectory, the 3-D point of each FAST corner of the first view from its
// rendered range, its true pixel in the second view from the ground-truth poses (independent of
// the simulator's landmark list), then the alignment started 0.5–3 px away from that pixel.
// One camera of each distortion family: double sphere (seeker_omni4), Kannala–Brandt
// (hetero_mix's side camera) and radial-tangential (euroc_stereo).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/features2d.hpp>

#include "spherebench/motion/trajectory.h"
#include "spherebench/render/camera_renderer.h"
#include "spherebench/render/mj_scene.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/vio/frontend/image_pyramid.h"
#include "spherebench/vio/frontend/patch_align.h"
#include "spherebench/vio/frontend/patch_warp.h"
#include "support/test_paths.h"

namespace sb::frontend {
namespace {

namespace fs = std::filesystem;

struct View {
  Transform T_world_cam;
  sim::CameraImages images;
  std::vector<cv::Mat> pyramid;
};

// A corner of the reference view with a rendered 3-D point that the current view sees unoccluded.
struct TruthCorner {
  Vec2 uv_ref, uv_cur;
  double range_ref_m = 0.0;
};

struct Case {
  const char* scenario;
  int cam;
  const char* family;
};

class AlignmentTruth : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const fs::path root = test::rigs_dir().parent_path();
    sc_ = sim::load_scenario(root / "scenarios" / GetParam().scenario,
                             {.rigs_dir = test::rigs_dir(), .models_dir = root / "models"});
  }

  const Camera& camera() const { return sc_.rig.cameras[GetParam().cam].camera; }

  // Renders both views; `brightness_cur` is the exposure of the second one.
  void render(double brightness_cur) {
    const sim::Trajectory trajectory(sc_.trajectory);
    const TimeNs t_ref = trajectory.static_duration_ns() + 3'000'000'000;
    const Transform T_body_cam = sc_.rig.cameras[GetParam().cam].T_body_cam();
    sim::MjScene scene = sim::MjScene::from_file(sc_.scene_file.string());
    sim::CameraRenderer renderer(camera(), sc_.render.supersample);
    sim::FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
    ref_.T_world_cam = trajectory.at(t_ref).T_world_body * T_body_cam;
    cur_.T_world_cam = trajectory.at(t_ref + 100'000'000).T_world_body * T_body_cam;
    renderer.render(gl, ref_.T_world_cam, 1.0, &ref_.images);
    renderer.render(gl, cur_.T_world_cam, brightness_cur, &cur_.images);
    build_pyramid(ref_.images.gray, 4, &ref_.pyramid);
    build_pyramid(cur_.images.gray, 4, &cur_.pyramid);
  }

  // The rendered range at an integer pixel when its 5×5 neighbourhood is one smooth surface (no
  // depth edge: max/min < 1.02), else 0.
  static double smooth_range(const sim::CameraImages& img, int u, int v) {
    double lo = 1e30, hi = 0.0;
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        if (img.valid.at<uchar>(v + dv, u + du) == 0) return 0.0;
        const double r = img.range_m.at<float>(v + dv, u + du);
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
    }
    return hi < 1.02 * lo ? img.range_m.at<float>(v, u) : 0.0;
  }

  // Pixel of the reference view → current view, the point held at range_m along its ray.
  bool map_ref_to_cur(const Vec2& uv_ref, double range_m, Vec2* uv_cur) const {
    Vec3 b;
    if (!camera().unproject(uv_ref, &b)) return false;
    const Vec3 p_cur = cur_.T_world_cam.inverse() * (ref_.T_world_cam * (range_m * b));
    return camera().project_to_image(p_cur, uv_cur);
  }

  // FAST corners of the reference view, the strongest per 24 px cell, 16 px from the edges, with
  // a smooth rendered range and an unoccluded true pixel in the current view 16 px inside it.
  std::vector<TruthCorner> truth_corners() const {
    std::vector<cv::KeyPoint> kps;
    cv::FAST(ref_.images.gray, kps, 20, true);
    std::sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      return a.response != b.response ? a.response > b.response
                                      : std::tie(a.pt.y, a.pt.x) < std::tie(b.pt.y, b.pt.x);
    });
    const int cell = 24, w = camera().width_px(), h = camera().height_px();
    std::vector<char> taken((w / cell + 1) * (h / cell + 1), 0);
    std::vector<TruthCorner> out;
    for (const cv::KeyPoint& kp : kps) {
      const int u = static_cast<int>(kp.pt.x), v = static_cast<int>(kp.pt.y);
      if (u < 16 || v < 16 || u >= w - 16 || v >= h - 16) continue;
      char& t = taken[(v / cell) * (w / cell + 1) + u / cell];
      if (t) continue;
      const double r = smooth_range(ref_.images, u, v);
      if (r <= 0.0) continue;
      TruthCorner c{Vec2(u, v), Vec2::Zero(), r};
      if (!map_ref_to_cur(c.uv_ref, r, &c.uv_cur)) continue;
      if (c.uv_cur.x() < 16 || c.uv_cur.y() < 16 || c.uv_cur.x() >= w - 16 || c.uv_cur.y() >= h - 16) continue;
      // Unoccluded: the current view's rendered range at the true pixel is the point's range.
      Vec3 b;
      camera().unproject(c.uv_ref, &b);
      const double r_cur = (cur_.T_world_cam.inverse() * (ref_.T_world_cam * (r * b))).norm();
      const double r_seen = smooth_range(cur_.images, static_cast<int>(std::lround(c.uv_cur.x())),
                                         static_cast<int>(std::lround(c.uv_cur.y())));
      if (r_seen <= 0.0 || std::abs(r_seen - r_cur) > 0.02 * r_cur) continue;
      t = 1;
      out.push_back(c);
    }
    return out;
  }

  struct Figures {
    std::vector<double> errors_px;  // converged alignments, every offset
    int tried_le2 = 0, converged_le2 = 0;
    double median() { return quantile(0.5); }
    double p95() { return quantile(0.95); }
    double quantile(double q) {
      std::sort(errors_px.begin(), errors_px.end());
      return errors_px.empty() ? 1e9 : errors_px[static_cast<std::size_t>(q * static_cast<double>(errors_px.size() - 1))];
    }
  };

  // Each corner aligned from its true pixel offset by 0.5, 1, …, 3 px, in a direction that turns
  // by the golden angle from one start to the next.
  Figures align_all(const std::vector<TruthCorner>& corners) const {
    Figures f;
    int k = 0;
    for (const TruthCorner& c : corners) {
      const auto map = [&](const Vec2& uv, Vec2* out) { return map_ref_to_cur(uv, c.range_ref_m, out); };
      const std::optional<Mat2> A = affine_from_map(map, c.uv_ref, 5.0);
      if (!A) continue;
      for (double offset = 0.5; offset <= 3.0; offset += 0.5, ++k) {
        const double a = 2.39996323 * k;
        const Vec2 guess = c.uv_cur + offset * Vec2(std::cos(a), std::sin(a));
        const AlignResult r = align_pyramid(cur_.pyramid, false, {ref_.pyramid}, c.uv_ref, *A, guess, {});
        if (offset <= 2.0) {
          ++f.tried_le2;
          f.converged_le2 += r.ok() ? 1 : 0;
        }
        if (r.ok()) f.errors_px.push_back((r.uv_px - c.uv_cur).norm());
      }
    }
    return f;
  }

  sim::Scenario sc_;
  View ref_, cur_;
};

TEST_P(AlignmentTruth, ConvergesToTheTruePixelFromUpTo3PixelsAway) {
  render(1.0);
  const std::vector<TruthCorner> corners = truth_corners();
  ASSERT_GT(corners.size(), 60u) << "too few corners with a rendered truth";
  Figures f = align_all(corners);
  const double converged = static_cast<double>(f.converged_le2) / f.tried_le2;
  std::printf("[ figures ] %s (%s): %zu corners, converged %.3f for offsets <= 2 px, error median %.4f p95 %.4f px\n",
              GetParam().family, GetParam().scenario, corners.size(), converged, f.median(), f.p95());
  EXPECT_LT(f.median(), 0.1);
  EXPECT_LT(f.p95(), 0.3);
  EXPECT_GE(converged, 0.95);
}

TEST_P(AlignmentTruth, A20PercentBrighterViewAlignsAsAccurately) {
  render(1.2);
  const std::vector<TruthCorner> corners = truth_corners();
  ASSERT_GT(corners.size(), 60u);
  Figures f = align_all(corners);
  const double converged = static_cast<double>(f.converged_le2) / f.tried_le2;
  std::printf("[ figures ] %s, +20 %% exposure: converged %.3f, error median %.4f p95 %.4f px\n", GetParam().family,
              converged, f.median(), f.p95());
  EXPECT_LT(f.median(), 0.1);
  EXPECT_LT(f.p95(), 0.3);
  EXPECT_GE(converged, 0.95);
}

INSTANTIATE_TEST_SUITE_P(Families, AlignmentTruth,
                         ::testing::Values(Case{"seeker_omni4_room.yaml", 0, "double sphere"},
                                           Case{"hetero_mix_corridor.yaml", 2, "kannala-brandt"},
                                           Case{"euroc_stereo_room.yaml", 0, "radtan"}),
                         [](const auto& param_info) {
                           std::string n = param_info.param.family;
                           std::replace(n.begin(), n.end(), ' ', '_');
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace sb::frontend
