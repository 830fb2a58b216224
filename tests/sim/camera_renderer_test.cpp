// The renderer against exact truth, with real MuJoCo + OSMesa rendering: marker positions against
// the camera model's projection over the whole field of view (beyond 90° where the lens reaches),
// range depth of a known plane, and continuity across cube-face seams.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/render/camera_renderer.h"
#include "support/test_paths.h"

namespace sb::sim {
namespace {

Camera preset_camera(const std::string& preset, int cam) {
  return load_kalibr_camchain(rig_preset_camchain(test::rigs_dir(), preset)).cameras[cam].camera;
}

struct Marker {
  Vec3 p_world;
};

// Small emissive white spheres in a black, unlit world, at `distance` around the camera (at the
// world origin, camera frame = world frame) on rings of off-axis angle 0.2 rad apart, 16 azimuths
// per ring 22.5° apart, so that the image diagonals, where a fisheye's view reaches farthest (for
// some only there beyond 90°), carry markers on every ring; only markers 6 px inside the image
// are kept.
std::vector<Marker> markers_for(const Camera& cam, double distance) {
  std::vector<Marker> out;
  const double theta_max = std::min(cam.fov().max_half_angle_rad, cam.fov().model_max_angle_rad) - 0.05;
  for (int i = 0; 0.2 * i <= theta_max; ++i) {
    const double theta = 0.2 * i;
    const int n = i == 0 ? 1 : 16;
    for (int j = 0; j < n; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / n;
      const Vec3 d(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
      Vec2 uv;
      if (!cam.project_to_image(d, &uv) || uv.x() < 6 || uv.y() < 6 || uv.x() > cam.width_px() - 7 ||
          uv.y() > cam.height_px() - 7) {
        continue;
      }
      out.push_back({distance * d});
    }
  }
  return out;
}

std::string marker_scene(const std::vector<Marker>& markers, double radius) {
  std::ostringstream os;
  os << "<mujoco><visual><headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>"
        "</visual><asset><material name=\"glow\" emission=\"1\" rgba=\"1 1 1 1\"/></asset><worldbody>";
  for (const Marker& m : markers) {
    os << "<geom type=\"sphere\" size=\"" << radius << "\" pos=\"" << m.p_world.x() << " " << m.p_world.y() << " "
       << m.p_world.z() << "\" material=\"glow\" contype=\"0\" conaffinity=\"0\"/>";
  }
  os << "</worldbody></mujoco>";
  return os.str();
}

// What a marker render measured: how many markers, how many of them beyond 90° off-axis, the
// largest off-axis angle among them, and the worst centroid error over all of them.
struct MarkerFigures {
  int markers = 0, beyond_90 = 0;
  double max_theta_rad = 0.0, worst_px = 0.0;
};

MarkerFigures check_markers_of(const std::string& preset, const Camera& cam) {
  MarkerFigures f;
  const std::vector<Marker> markers = markers_for(cam, 2.0);
  EXPECT_GT(markers.size(), 10u) << preset;
  MjScene scene = MjScene::from_string(marker_scene(markers, 0.025));
  CameraRenderer renderer(cam, 2);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  CameraImages img;
  renderer.render(gl, Transform::Identity(), 1.0, &img);
  double worst_theta = 0.0;
  for (const Marker& m : markers) {
    Vec2 uv;
    EXPECT_TRUE(cam.project(m.p_world, &uv)) << preset;
    // Intensity-weighted centroid in a window around the projection.
    const int r = 8;
    double sw = 0.0, su = 0.0, sv = 0.0;
    for (int v = static_cast<int>(uv.y()) - r; v <= static_cast<int>(uv.y()) + r; ++v) {
      for (int u = static_cast<int>(uv.x()) - r; u <= static_cast<int>(uv.x()) + r; ++u) {
        if (u < 0 || v < 0 || u >= cam.width_px() || v >= cam.height_px()) continue;
        const double w = img.gray.at<std::uint8_t>(v, u);
        sw += w;
        su += w * u;
        sv += w * v;
      }
    }
    // A marker counts as seen and measured only where its disc was rendered.
    EXPECT_GT(sw, 200.0) << preset << " marker not visible at " << uv.transpose();
    if (!(sw > 200.0)) continue;
    const double err = (Vec2(su / sw, sv / sw) - uv).norm();
    const double theta = std::acos(m.p_world.normalized().z());
    ++f.markers;
    f.beyond_90 += theta > 0.5 * std::numbers::pi;
    f.max_theta_rad = std::max(f.max_theta_rad, theta);
    if (err > f.worst_px) {
      f.worst_px = err;
      worst_theta = theta;
    }
  }
  // 0.5 px: the contract. Marker discs are 2–4 px across, so rasterisation and the blob's own
  // distortion set the floor (~0.1–0.3 px); a convention error (axis flip, half-pixel shift,
  // wrong frustum) shows up as ≥ 0.5 px.
  EXPECT_LT(f.worst_px, 0.5) << preset << " worst at " << worst_theta * 180.0 / std::numbers::pi << " deg";
  std::printf("[ figures  ] %-22s %d markers (%d beyond 90 deg) up to %.1f deg off-axis, %zu faces, worst "
              "centroid error %.3f px\n",
              preset.c_str(), f.markers, f.beyond_90, f.max_theta_rad * 180.0 / std::numbers::pi,
              renderer.faces().size(), f.worst_px);
  return f;
}

MarkerFigures check_markers(const std::string& preset, int cam_index) {
  return check_markers_of(preset, preset_camera(preset, cam_index));
}

// The fisheye families must have rendered and measured markers past 90° off-axis: at least
// `min_markers` of them, on rings out to beyond `min_deg`. Both are what 16 azimuths per 0.2 rad
// ring give inside that lens's image (the layout is deterministic), so a face the renderer drops
// or rays the model refuses lose markers there.
void expect_beyond_ninety(const MarkerFigures& f, int min_markers, double min_deg) {
  EXPECT_GE(f.beyond_90, min_markers);
  EXPECT_GT(f.max_theta_rad * 180.0 / std::numbers::pi, min_deg);
}

TEST(CameraRenderer, MarkersLandOnThePinholeRadtanProjection) { EXPECT_NO_FATAL_FAILURE(check_markers("euroc_stereo", 0)); }
TEST(CameraRenderer, MarkersLandOnTheKannalaBrandtProjectionBeyondNinetyDegrees) {
  // Rings at 91.7° and 103.1°, inside the image diagonals only.
  EXPECT_NO_FATAL_FAILURE(expect_beyond_ninety(check_markers("tumvi_stereo", 0), 8, 100.0));
}
TEST(CameraRenderer, MarkersLandOnTheMeiRadtanProjectionBeyondNinetyDegrees) {
  // Rings at 91.7°, 103.1° and 114.6°.
  EXPECT_NO_FATAL_FAILURE(expect_beyond_ninety(check_markers("quad_fisheye_omni", 0), 20, 110.0));
}
TEST(CameraRenderer, MarkersLandOnTheDoubleSphereProjectionBeyondNinetyDegrees) {
  // Rings at 91.7°, 103.1° and 114.6°.
  EXPECT_NO_FATAL_FAILURE(expect_beyond_ninety(check_markers("seeker_omni4", 0), 24, 110.0));
}
TEST(CameraRenderer, MarkersLandOnThePinholeProjection) { EXPECT_NO_FATAL_FAILURE(check_markers("hetero_mix", 0)); }

TEST(CameraRenderer, MarkersLandOnTheEucmProjectionBeyondNinetyDegrees) {
  // TUM-VI cam0's EUCM refit (Basalt), 512×512; rings at 91.7° and 103.1° on the diagonals.
  EXPECT_NO_FATAL_FAILURE(expect_beyond_ninety(check_markers_of("tumvi_eucm", Camera::from_kalibr("eucm", std::vector<double>{0.6291060881178562, 1.0418067381860868,
                                                                  191.14799836282189, 191.13150963902818,
                                                                  254.9585771534443, 256.88154645599448},
                                                     "none", std::vector<double>{}, 512, 512)), 8, 100.0));
}
TEST(CameraRenderer, MarkersLandOnTheFovProjectionBeyondNinetyDegrees) {
  // Basalt's FOV test lens on a 1024×1024 image: it sees past 90° (to ~99.8°) only in the image
  // corners, where the 91.7° ring's four diagonal markers land.
  EXPECT_NO_FATAL_FAILURE(expect_beyond_ninety(check_markers_of("basalt_fov", Camera::from_kalibr("pinhole", std::vector<double>{379.045, 379.008, 505.512, 509.969},
                                                     "fov", std::vector<double>{0.9259487501905697}, 1024, 1024)), 4, 90.0));
}

TEST(CameraRenderer, FisheyeRendersFiveFacesAndAPinholeOne) {
  EXPECT_EQ(CameraRenderer(preset_camera("seeker_omni4", 0), 1).faces().size(), 5u);
  EXPECT_EQ(CameraRenderer(preset_camera("hetero_mix", 0), 1).faces().size(), 1u);
}

TEST(CameraRenderer, RangeOfAKnownPlaneIsWithinTwoMillimetres) {
  // A 12 m × 12 m wall 3 m in front of a fisheye, tilted 40° about the camera's y axis, so that
  // ranges run from ~2.3 to ~5 m and rays up to ~100° off the axis hit it.
  const Camera cam = preset_camera("seeker_omni4", 0);
  const double tilt = 40.0 * std::numbers::pi / 180.0;
  const Vec3 n(std::sin(tilt), 0.0, -std::cos(tilt));  // plane normal, towards the camera
  const Vec3 c = 3.0 * Vec3::UnitZ();
  // MuJoCo box: local z = the normal; half sizes 6, 6, 0.01; its front face passes through c.
  const Mat3 R = Eigen::AngleAxisd(-tilt, Vec3::UnitY()).toRotationMatrix();
  const Eigen::Quaterniond q(R);
  const Vec3 centre = c - 0.01 * n;
  std::ostringstream os;
  os << "<mujoco><asset><texture name=\"t\" type=\"2d\" file=\"proc_7.png\"/><material name=\"m\" texture=\"t\"/>"
        "</asset><worldbody><light pos=\"0 0 0\" dir=\"0 0 1\" directional=\"true\"/>"
        "<geom type=\"box\" size=\"6 6 0.01\" pos=\""
     << centre.x() << " " << centre.y() << " " << centre.z() << "\" quat=\"" << q.w() << " " << q.x() << " " << q.y()
     << " " << q.z() << "\" material=\"m\"/></worldbody></mujoco>";
  MjScene scene = MjScene::from_string(os.str());
  CameraRenderer renderer(cam, 1);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  CameraImages img;
  renderer.render(gl, Transform::Identity(), 1.0, &img);
  double worst = 0.0, max_theta = 0.0;
  int tested = 0;
  for (int v = 0; v < img.range_m.rows; v += 2) {
    for (int u = 0; u < img.range_m.cols; u += 2) {
      if (!img.valid.at<std::uint8_t>(v, u)) continue;
      Vec3 b;
      ASSERT_TRUE(cam.unproject(Vec2(u, v), &b));
      const double denom = n.dot(b);
      if (denom >= -1e-3) continue;
      const double truth = n.dot(c) / denom;  // ray–plane range
      // Stay off the wall's border (edge pixels mix the wall and the void) and within 5 m.
      const Vec3 hit = truth * b - c;
      if (truth > 5.0 || std::abs(hit.y()) > 5.5 || std::abs((R.transpose() * hit).x()) > 5.5) continue;
      worst = std::max(worst, std::abs(img.range_m.at<float>(v, u) - truth));
      max_theta = std::max(max_theta, std::acos(b.z()));
      ++tested;
    }
  }
  EXPECT_GT(tested, 5000);
  EXPECT_GT(max_theta, 0.5 * std::numbers::pi);
  // 2 mm: the contract. The 24-bit z-buffer with near 5 cm resolves ~30 µm at 5 m, and 1/z
  // interpolation is exact on a plane; what remains is float storage (~0.5 µm).
  EXPECT_LT(worst, 0.002);
  std::printf("[ figures  ] plane range: %d pixels up to %.1f deg off-axis, worst |range − truth| %.3f mm\n",
              tested, max_theta * 180.0 / std::numbers::pi, 1000.0 * worst);
}

TEST(CameraRenderer, NoSeamAcrossCubeFaces) {
  // A lit, textured room around a fisheye: across every face boundary the intensity step must be
  // no larger than steps between neighbouring pixels of one face (the texture's own contrast).
  const Camera cam = preset_camera("seeker_omni4", 0);
  MjScene scene = MjScene::from_string(
      "<mujoco><asset><texture name=\"t\" type=\"2d\" file=\"proc_3.png\"/>"
      "<material name=\"m\" texture=\"t\" texrepeat=\"2 2\"/></asset><worldbody>"
      "<light directional=\"true\" dir=\"0.3 0.5 -1\" diffuse=\"0.6 0.6 0.6\" ambient=\"0.35 0.35 0.35\"/>"
      // Walls as thin boxes whose local z is the wall normal (MuJoCo projects 2-D textures along z).
      "<geom type=\"box\" size=\"3 3 0.05\" pos=\"0 0 3\" material=\"m\"/>"
      "<geom type=\"box\" size=\"3 3 0.05\" pos=\"0 0 -3\" material=\"m\"/>"
      "<geom type=\"box\" size=\"3 3 0.05\" pos=\"3 0 0\" euler=\"0 90 0\" material=\"m\"/>"
      "<geom type=\"box\" size=\"3 3 0.05\" pos=\"-3 0 0\" euler=\"0 90 0\" material=\"m\"/>"
      "<geom type=\"box\" size=\"3 3 0.05\" pos=\"0 3 0\" euler=\"90 0 0\" material=\"m\"/>"
      "<geom type=\"box\" size=\"3 3 0.05\" pos=\"0 -3 0\" euler=\"90 0 0\" material=\"m\"/>"
      "</worldbody></mujoco>");
  CameraRenderer renderer(cam, 2);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  CameraImages img;
  // Off the room's centre and turned, so that no face boundary lies along a room edge (where the
  // lighting of two walls legitimately differs).
  Transform T_world_cam = Transform::Identity();
  T_world_cam.linear() = (Eigen::AngleAxisd(0.35, Vec3::UnitY()) * Eigen::AngleAxisd(0.2, Vec3::UnitX())).toRotationMatrix();
  T_world_cam.translation() = Vec3(0.7, -0.4, 0.3);
  renderer.render(gl, T_world_cam, 1.0, &img);
  const cv::Mat& face = renderer.face_index();
  std::vector<double> across, within;
  for (int v = 1; v + 1 < img.gray.rows; ++v) {
    for (int u = 1; u + 2 < img.gray.cols; ++u) {
      const int f0 = face.at<int>(v, u), f1 = face.at<int>(v, u + 1);
      if (f0 < 0 || f1 < 0 || !img.valid.at<std::uint8_t>(v, u) || !img.valid.at<std::uint8_t>(v, u + 1)) continue;
      const double step = std::abs(img.gray.at<std::uint8_t>(v, u + 1) - img.gray.at<std::uint8_t>(v, u));
      (f0 == f1 ? within : across).push_back(step);
    }
  }
  ASSERT_GT(across.size(), 200u);
  ASSERT_GT(cv::mean(img.gray)[0], 20.0);  // the room is lit: the comparison is not of black pixels
  auto mean = [](const std::vector<double>& x) {
    double s = 0.0;
    for (double a : x) s += a;
    return s / static_cast<double>(x.size());
  };
  // A seam would add a systematic step; the mean step across boundaries must match the mean step
  // within faces to 1.5 gray levels (texture contrast ≈ 5–10 gray per pixel here).
  EXPECT_LT(mean(across), mean(within) + 1.5);
  std::printf("[ figures  ] seams: mean |ΔI| across faces %.2f vs within faces %.2f gray (%zu pairs)\n",
              mean(across), mean(within), across.size());
}

TEST(CameraRenderer, ColourOutputIsTheSameImageInColour) {
  // A red-tinted textured wall in front of a fisheye: the colour image keeps the tint, and its luma
  // is the gray image (both average the same sub-rays; rounding the three channels separately
  // leaves at most 1–2 gray levels).
  const Camera cam = preset_camera("seeker_omni4", 0);
  MjScene scene = MjScene::from_string(
      "<mujoco><asset><texture name=\"t\" type=\"2d\" file=\"proc_5_100_40_40.png\"/>"
      "<material name=\"m\" texture=\"t\"/></asset><worldbody>"
      "<light directional=\"true\" dir=\"0 0 1\" diffuse=\"0.6 0.6 0.6\" ambient=\"0.4 0.4 0.4\"/>"
      "<geom type=\"box\" size=\"4 4 0.05\" pos=\"0 0 2\" material=\"m\"/></worldbody></mujoco>");
  CameraRenderer renderer(cam, 2, /*colour=*/true);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  CameraImages img;
  renderer.render(gl, Transform::Identity(), 1.0, &img);
  ASSERT_EQ(img.bgr.type(), CV_8UC3);
  ASSERT_EQ(img.bgr.size(), img.gray.size());
  const cv::Scalar mean = cv::mean(img.bgr, img.valid);
  EXPECT_GT(mean[2], 1.8 * mean[0]);  // red over blue, as tinted (100 % vs 40 %)
  int worst = 0;
  for (int v = 0; v < img.gray.rows; ++v) {
    for (int u = 0; u < img.gray.cols; ++u) {
      if (!img.valid.at<std::uint8_t>(v, u)) continue;
      const cv::Vec3b c = img.bgr.at<cv::Vec3b>(v, u);
      const int luma = (299 * c[2] + 587 * c[1] + 114 * c[0] + 500) / 1000;
      worst = std::max(worst, std::abs(luma - img.gray.at<std::uint8_t>(v, u)));
    }
  }
  EXPECT_LE(worst, 2);
}

TEST(CameraRenderer, GrayOnlyRendererLeavesTheColourImageEmpty) {
  const Camera cam = preset_camera("hetero_mix", 0);
  MjScene scene = MjScene::from_string("<mujoco><worldbody><geom type=\"box\" size=\"1 1 0.1\" pos=\"0 0 3\"/></worldbody></mujoco>");
  CameraRenderer renderer(cam, 1);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  CameraImages img;
  renderer.render(gl, Transform::Identity(), 1.0, &img);
  EXPECT_TRUE(img.bgr.empty());
  EXPECT_FALSE(img.gray.empty());
}

TEST(CameraRenderer, PipelinedHalvesGiveTheSameImageAsRender) {
  // The generator renders faces on the GL thread and resamples them on a worker; the two halves
  // must give exactly render()'s gray image (and, without depth, leave range/valid untouched).
  const Camera cam = preset_camera("seeker_omni4", 1);
  MjScene scene = MjScene::from_string(
      "<mujoco><asset><texture name=\"t\" type=\"2d\" file=\"proc_7.png\"/>"
      "<material name=\"m\" texture=\"t\"/></asset><worldbody>"
      "<light directional=\"true\" dir=\"0 0 1\" diffuse=\"0.6 0.6 0.6\" ambient=\"0.4 0.4 0.4\"/>"
      "<geom type=\"box\" size=\"4 4 0.05\" pos=\"0 0 2\" material=\"m\"/>"
      "<geom type=\"box\" size=\"0.05 4 4\" pos=\"2 0 0\" material=\"m\"/></worldbody></mujoco>");
  CameraRenderer renderer(cam, 2);
  FaceRenderer gl(scene, renderer.max_face_width(), renderer.max_face_height());
  CameraImages whole, split;
  renderer.render(gl, Transform::Identity(), 0.8, &whole);
  FaceMosaic mosaic = renderer.make_mosaic();
  ResampleScratch scratch;
  renderer.render_faces(gl, Transform::Identity(), /*with_depth=*/false, &mosaic);
  renderer.resample(mosaic, 0.8, /*with_depth=*/false, &scratch, &split);
  ASSERT_EQ(split.gray.size(), whole.gray.size());
  EXPECT_EQ(cv::norm(split.gray, whole.gray, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(split.gray), split.gray.total() / 2);  // the walls fill most of the view
  EXPECT_TRUE(split.range_m.empty());
  EXPECT_TRUE(split.valid.empty());
}

}  // namespace
}  // namespace sb::sim
