// Images that span time, against exact truth, with real MuJoCo + OSMesa rendering: a rolling
// shutter images each emissive marker at its own row's time, motion blur streaks a marker along
// its predicted image motion, and vignetting scales a uniform scene by V(ρ). The rig rotates at
// 90°/s about the camera's y axis (image motion along u), fast enough that a renderer ignoring
// the line delay or the exposure is off by several pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/render/exposure_renderer.h"
#include "spherebench/render/landmarks.h"
#include "support/test_paths.h"

namespace sb::sim {
namespace {

constexpr double kRateRadps = 0.5 * std::numbers::pi;  // 90°/s

Camera preset_camera(const std::string& preset, int cam) {
  return load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), preset)).cameras[cam].camera;
}

// The camera at the origin turning about its own y axis at kRateRadps (camera frame = world at t = 0).
Transform pose_at(TimeNs t_ns) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(kRateRadps * static_cast<double>(t_ns) * 1e-9, Vec3::UnitY()).toRotationMatrix();
  return T;
}

// Emissive white spheres in a black unlit world, 2 m away on a grid of directions inside the
// image (6 px margin for the rotation during readout: ≤ 0.025 s · 90°/s of motion is ~20 px).
std::vector<Vec3> grid_markers(const Camera& cam, int nu, int nv, double margin_px) {
  std::vector<Vec3> out;
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Vec2 uv(margin_px + (cam.width_px() - 2 * margin_px) * (i + 0.5) / nu,
                    margin_px + (cam.height_px() - 2 * margin_px) * (j + 0.5) / nv);
      Vec3 b;
      if (!cam.unproject(uv, &b)) continue;
      out.push_back(2.0 * b.normalized());
    }
  }
  return out;
}

std::string marker_scene(const std::vector<Vec3>& markers, double radius) {
  std::ostringstream os;
  os << "<mujoco><visual><headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>"
        "</visual><asset><material name=\"glow\" emission=\"1\" rgba=\"1 1 1 1\"/></asset><worldbody>";
  for (const Vec3& p : markers) {
    os << "<geom type=\"sphere\" size=\"" << radius << "\" pos=\"" << p.x() << " " << p.y() << " " << p.z()
       << "\" material=\"glow\" contype=\"0\" conaffinity=\"0\"/>";
  }
  os << "</worldbody></mujoco>";
  return os.str();
}

// Intensity-weighted mean and variance along u and v in a window of half-size r around uv.
struct Blob {
  double weight = 0.0;
  Vec2 mean = Vec2::Zero();
  Vec2 var = Vec2::Zero();
};
Blob blob_at(const cv::Mat& gray, const Vec2& uv, int r) {
  Blob b;
  Vec2 s1 = Vec2::Zero(), s2 = Vec2::Zero();
  for (int v = static_cast<int>(uv.y()) - r; v <= static_cast<int>(uv.y()) + r; ++v) {
    for (int u = static_cast<int>(uv.x()) - r; u <= static_cast<int>(uv.x()) + r; ++u) {
      if (u < 0 || v < 0 || u >= gray.cols || v >= gray.rows) continue;
      const double w = gray.at<std::uint8_t>(v, u);
      b.weight += w;
      s1 += w * Vec2(u, v);
      s2 += w * Vec2(double(u) * u, double(v) * v);
    }
  }
  if (b.weight > 0.0) {
    b.mean = s1 / b.weight;
    b.var = s2 / b.weight - b.mean.cwiseProduct(b.mean);
  }
  return b;
}

// Renders with `timing` and develops at gain 1.
cv::Mat render_exposed(const Camera& cam, MjScene& scene, const ExposureTiming& timing) {
  CameraRenderer renderer(cam, 2);
  ExposureRenderer exposure(renderer, cam.height_px(), timing.bands);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  ExposedImage img;
  exposure.render(gl, renderer, timing, pose_at, /*with_depth=*/false, /*colour=*/false, &img);
  cv::Mat gray;
  CameraRenderer::develop_image(img.sum, img.samples, 1.0, cv::Mat(), &gray);
  return gray;
}

struct RowTimeFigures {
  int markers = 0;
  double worst_px = 0.0;       // measured centroid vs the row-time projection
  double largest_skew_px = 0.0;  // row-time projection vs the global-shutter projection
};

RowTimeFigures check_rolling_shutter(const std::string& name, const Camera& cam) {
  const std::vector<Vec3> markers = grid_markers(cam, 7, 6, 30.0);
  MjScene scene = MjScene::from_string(marker_scene(markers, 0.02));
  ExposureTiming timing;
  timing.t_capture_ns = 0;
  timing.line_delay_ns = 30'000.0;  // 30 µs per row: a typical CMOS readout (14 ms for 480 rows)
  // Bands of 8 rows: a band's middle row is at most 4 rows (120 µs, 0.1 px at 90°/s) from any of its
  // rows, well inside the tolerance.
  timing.bands = cam.height_px() / 8;
  const cv::Mat gray = render_exposed(cam, scene, timing);
  RowTimeFigures f;
  for (const Vec3& p : markers) {
    Vec2 uv_gs;
    if (!cam.project_to_image(p, &uv_gs)) continue;
    Vec2 uv = uv_gs;
    if (!project_at_row_time(cam, pose_at, p, 0, timing.line_delay_ns, &uv)) {
      ADD_FAILURE() << name << ": the row-time projection of a marker did not settle";
      continue;
    }
    const Blob b = blob_at(gray, uv, 7);
    if (!(b.weight > 200.0)) continue;  // a marker that left the image during readout
    ++f.markers;
    f.worst_px = std::max(f.worst_px, (b.mean - uv).norm());
    f.largest_skew_px = std::max(f.largest_skew_px, (uv - uv_gs).norm());
  }
  std::printf("[ figures  ] %s: %d markers, worst centroid vs row-time projection %.3f px, largest "
              "rolling-shutter displacement %.1f px\n",
              name.c_str(), f.markers, f.worst_px, f.largest_skew_px);
  return f;
}

TEST(RollingShutter, PinholeMarkersLieAtTheirRowTimeProjections) {
  const RowTimeFigures f = check_rolling_shutter("euroc_stereo cam0", preset_camera("euroc_stereo", 0));
  EXPECT_GE(f.markers, 30);
  // 0.5 px: the contract. Marker discs are a few px across (rasterisation floor ~0.1–0.3 px, as for
  // the still renderer), the band's time quantisation adds ≤ 0.1 px.
  EXPECT_LT(f.worst_px, 0.5);
  // The effect being checked is large: the bottom rows are read 14 ms after the top, ~10 px of
  // motion at 90°/s, so a renderer ignoring the line delay fails by far.
  EXPECT_GT(f.largest_skew_px, 5.0);
}

TEST(RollingShutter, FisheyeMarkersLieAtTheirRowTimeProjections) {
  const RowTimeFigures f = check_rolling_shutter("seeker_omni4 cam0", preset_camera("seeker_omni4", 0));
  EXPECT_GE(f.markers, 20);
  EXPECT_LT(f.worst_px, 0.5);  // as for the pinhole
  EXPECT_GT(f.largest_skew_px, 2.0);
}

TEST(RollingShutter, BandTimesFollowKalibrsRowZeroAtTheStampConvention) {
  ExposureTiming t;
  t.t_capture_ns = 1'000'000;
  t.line_delay_ns = 20'000.0;
  t.bands = 4;
  t.exposure_ns = 3'000'000;
  t.samples = 3;
  // 480 rows in 4 bands of 120: band 0's middle row is 59.5, band 3's 419.5.
  EXPECT_EQ(band_first_row(480, 4, 1), 120);
  EXPECT_EQ(band_sample_time_ns(t, 480, 0, 1), 1'000'000 + 1'190'000);
  EXPECT_EQ(band_sample_time_ns(t, 480, 3, 1), 1'000'000 + 8'390'000);
  // Sub-frames at the midpoints of three 1 ms slices of the exposure: −1, 0, +1 ms.
  EXPECT_EQ(band_sample_time_ns(t, 480, 0, 0), 1'000'000 + 1'190'000 - 1'000'000);
  EXPECT_EQ(band_sample_time_ns(t, 480, 0, 2), 1'000'000 + 1'190'000 + 1'000'000);
  EXPECT_EQ(first_sample_time_ns(t, 480), 1'190'000);
  EXPECT_EQ(last_sample_time_ns(t, 480), 1'000'000 + 8'390'000 + 1'000'000);
}

TEST(MotionBlur, AMarkersStreakMatchesItsPredictedImageMotion) {
  const Camera cam = preset_camera("euroc_stereo", 0);
  const std::vector<Vec3> markers = grid_markers(cam, 5, 4, 40.0);
  MjScene scene = MjScene::from_string(marker_scene(markers, 0.02));
  ExposureTiming sharp;
  ExposureTiming blurred;
  blurred.exposure_ns = 10'000'000;  // 10 ms: ~7 px of motion at 90°/s
  blurred.samples = 15;
  const cv::Mat a = render_exposed(cam, scene, sharp), b = render_exposed(cam, scene, blurred);
  int measured = 0;
  double worst_centre_px = 0.0, worst_length_px = 0.0, shortest_px = 1e9;
  for (const Vec3& p : markers) {
    // The sub-frames' projections: their mean is where the streak's centroid lies, their spread
    // (added to the sharp disc's own) its second moment along u.
    std::vector<Vec2> uv;
    for (int s = 0; s < blurred.samples; ++s) {
      Vec2 q;
      // Midpoints of equal slices of [−exposure/2, exposure/2] (computed here, not by the renderer).
      const double t_s = (-0.5 + (s + 0.5) / blurred.samples) * static_cast<double>(blurred.exposure_ns) * 1e-9;
      if (!cam.project_to_image(pose_at(static_cast<TimeNs>(std::llround(t_s * 1e9))).inverse() * p, &q)) break;
      uv.push_back(q);
    }
    if (uv.size() != static_cast<std::size_t>(blurred.samples)) continue;
    Vec2 mean = Vec2::Zero();
    for (const Vec2& q : uv) mean += q;
    mean /= static_cast<double>(uv.size());
    double var_u = 0.0;
    for (const Vec2& q : uv) var_u += (q.x() - mean.x()) * (q.x() - mean.x());
    var_u /= static_cast<double>(uv.size());
    Vec2 sharp_uv;
    ASSERT_TRUE(cam.project_to_image(p, &sharp_uv));
    const Blob disc = blob_at(a, sharp_uv, 7), streak = blob_at(b, mean, 10);
    ASSERT_GT(disc.weight, 200.0);
    ASSERT_GT(streak.weight, 200.0);
    ++measured;
    worst_centre_px = std::max(worst_centre_px, (streak.mean - mean).norm());
    // The streak length as a uniform segment's: sqrt(12 · motion variance).
    const double length_measured = std::sqrt(12.0 * std::max(0.0, streak.var.x() - disc.var.x()));
    const double length_predicted = std::sqrt(12.0 * var_u);
    worst_length_px = std::max(worst_length_px, std::abs(length_measured - length_predicted));
    shortest_px = std::min(shortest_px, length_predicted);
  }
  std::printf("[ figures  ] blur 10 ms at 90 deg/s: %d markers, streak centroid error %.3f px, streak length "
              "error %.3f px (shortest predicted streak %.1f px)\n",
              measured, worst_centre_px, worst_length_px, shortest_px);
  EXPECT_GE(measured, 15);
  // The streaks are long (≥ 5 px), so a missing or mistimed exposure fails by pixels.
  EXPECT_GT(shortest_px, 5.0);
  // 0.5 px, as for the sharp markers' centroids (the streak is their mean).
  EXPECT_LT(worst_centre_px, 0.5);
  // 0.5 px of length: the second moment of a rasterised 8-bit streak against the sub-frames'
  // spread; a streak of the wrong duration (e.g. half the exposure) is off by half its length.
  EXPECT_LT(worst_length_px, 0.5);
}

TEST(Vignetting, AUniformSceneFallsOffAsTheRadialModel) {
  const Camera cam = preset_camera("euroc_stereo", 0);
  // A large emissive wall 1 m ahead fills the view: every pixel sees the same radiance (255).
  MjScene scene = MjScene::from_string(
      "<mujoco><visual><headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>"
      "</visual><asset><material name=\"glow\" emission=\"1\" rgba=\"1 1 1 1\"/></asset><worldbody>"
      "<geom type=\"box\" size=\"50 50 0.01\" pos=\"0 0 1\" material=\"glow\" contype=\"0\" conaffinity=\"0\"/></worldbody></mujoco>");
  const double k = 0.4;
  const cv::Mat v = vignette_factors(cam, k);
  CameraRenderer renderer(cam, 1);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  ExposureRenderer exposure(renderer, cam.height_px(), 1);
  ExposedImage img;
  exposure.render(gl, renderer, ExposureTiming{}, pose_at, false, false, &img);
  cv::Mat flat, vignetted;
  CameraRenderer::develop_image(img.sum, img.samples, 1.0, cv::Mat(), &flat);
  CameraRenderer::develop_image(img.sum, img.samples, 1.0, v, &vignetted);
  double worst = 0.0;
  for (int y = 0; y < cam.height_px(); y += 7) {
    for (int x = 0; x < cam.width_px(); x += 7) {
      const double expected = flat.at<std::uint8_t>(y, x) * v.at<float>(y, x);
      worst = std::max(worst, std::abs(vignetted.at<std::uint8_t>(y, x) - expected));
    }
  }
  // Rounding to 8 bits: half a gray level.
  EXPECT_LE(worst, 0.5 + 1e-6);
  // The model's anchors: 1 at the principal point, 1 − k at the farthest corner.
  const FocalCenter& c = cam.focal_center();
  EXPECT_NEAR(v.at<float>(static_cast<int>(std::lround(c.cy())), static_cast<int>(std::lround(c.cx()))), 1.0, 1e-5);
  const double corner = std::max({v.at<float>(0, 0), v.at<float>(0, cam.width_px() - 1),
                                  v.at<float>(cam.height_px() - 1, 0),
                                  v.at<float>(cam.height_px() - 1, cam.width_px() - 1)});
  const double farthest = std::min({v.at<float>(0, 0), v.at<float>(0, cam.width_px() - 1),
                                    v.at<float>(cam.height_px() - 1, 0),
                                    v.at<float>(cam.height_px() - 1, cam.width_px() - 1)});
  EXPECT_NEAR(farthest, 1.0 - k, 1e-6);
  EXPECT_LT(corner, 1.0);
  EXPECT_GT(cv::mean(flat)[0], 250.0);  // the scene is uniform and bright
}

}  // namespace
}  // namespace sb::sim
