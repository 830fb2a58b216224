// Renders planar-projection "faces" of a MuJoCo scene off-screen (OSMesa): any camera centre and
// orientation, any rectangle of the tangent plane (an off-centre, asymmetric frustum), returning
// 8-bit gray intensity and planar depth z (m, along the face's optical axis).
//
// Conventions pinned by tests: faces use CV axes (x right, y down, z forward); MuJoCo's GL camera
// looks along −Z with +Y up, so forward = z_face and up = −y_face. mjr_readPixels returns rows
// bottom-up; they are flipped here. The depth buffer d ∈ [0, 1] is linearised as
// z = n / (1 − d·(1 − n/f)) with n, f the near and far planes set on the frustum (the model's
// statistic extent is set to 1, so they are metres). Pixel (c, r) samples the tangent-plane point
// (x_lo + (c + ½)/f_px, y_lo + (r + ½)/f_px).
// Fast defaults: no shadows, reflections, skybox, fog or haze, no MSAA (offsamples 0); the
// headlight and all specular terms are off so that shading does not depend on the view direction
// (faces of one camera then join without seams). Geoms of MjScene::kRigGeomGroup are not drawn.
#pragma once

#include <memory>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "spherebench/core/common/types.h"
#include "spherebench/render/mj_scene.h"
#include "spherebench/render/osmesa_context.h"

namespace sb::sim {

struct FaceSpec {
  Mat3 R_cam_face = Mat3::Identity();  // orientation of the face in its camera's frame
  double x_lo = -1.0, y_lo = -1.0;      // tangent-plane rectangle (x right, y down)
  int width_px = 0, height_px = 0;
  double px_per_tangent = 0.0;          // f: pixels per unit of tangent coordinate
};

class FaceRenderer {
 public:
  static constexpr double kNearM = 0.05, kFarM = 100.0;

  // Prepares the scene's GL resources for faces up to max_width × max_height pixels.
  FaceRenderer(const MjScene& scene, int max_width_px, int max_height_px);
  ~FaceRenderer();
  FaceRenderer(const FaceRenderer&) = delete;
  FaceRenderer& operator=(const FaceRenderer&) = delete;

  // Renders one face seen from a camera at T_world_cam into gray (CV_8UC1) and z (CV_32FC1, m;
  // kFarM where nothing was hit), both height × width, written into the given views; and into
  // `bgr` (CV_8UC3) too when it is not empty. An empty `z_m` skips the depth read-back.
  void render(const Transform& T_world_cam, const FaceSpec& face, cv::Mat gray, cv::Mat z_m,
              cv::Mat bgr = cv::Mat());

 private:
  const MjScene& scene_;
  std::unique_ptr<OsMesaContext> gl_;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjrContext con_;
  std::vector<unsigned char> rgb_;
  std::vector<float> depth_;
};

}  // namespace sb::sim
