#include "spherebench/render/face_renderer.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace sb::sim {

FaceRenderer::FaceRenderer(const MjScene& scene, int max_width_px, int max_height_px) : scene_(scene) {
  mjModel* m = scene.model();
  m->vis.global.offwidth = std::max(max_width_px, 16);
  m->vis.global.offheight = std::max(max_height_px, 16);
  m->vis.quality.offsamples = 0;
  m->vis.quality.shadowsize = 0;
  m->vis.headlight.active = 0;
  m->stat.extent = 1.0;
  m->vis.map.znear = static_cast<float>(kNearM);
  m->vis.map.zfar = static_cast<float>(kFarM);
  for (int i = 0; i < m->nmat; ++i) {
    m->mat_specular[i] = 0.0f;
    m->mat_shininess[i] = 0.0f;
    m->mat_reflectance[i] = 0.0f;
  }
  for (int i = 0; i < m->nlight; ++i) {
    m->light_castshadow[i] = 0;
    for (int c = 0; c < 3; ++c) m->light_specular[3 * i + c] = 0.0f;
  }
  gl_ = std::make_unique<OsMesaContext>(m->vis.global.offwidth, m->vis.global.offheight);
  mjv_defaultScene(&scn_);
  mjv_defaultCamera(&cam_);
  mjv_defaultOption(&opt_);
  opt_.geomgroup[MjScene::kRigGeomGroup] = 0;  // the rig's own geoms stay out of its images
  mjr_defaultContext(&con_);
  mjv_makeScene(m, &scn_, 2000);
  mjr_makeContext(m, &con_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo: off-screen buffer unavailable");
  scn_.flags[mjRND_SHADOW] = 0;
  scn_.flags[mjRND_REFLECTION] = 0;
  scn_.flags[mjRND_SKYBOX] = 0;
  scn_.flags[mjRND_FOG] = 0;
  scn_.flags[mjRND_HAZE] = 0;
  rgb_.resize(static_cast<std::size_t>(m->vis.global.offwidth) * m->vis.global.offheight * 3);
  depth_.resize(static_cast<std::size_t>(m->vis.global.offwidth) * m->vis.global.offheight);
}

FaceRenderer::~FaceRenderer() {
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
}

void FaceRenderer::render(const Transform& T_world_cam, const FaceSpec& face, cv::Mat gray, cv::Mat z_m,
                          cv::Mat bgr) {
  const int w = face.width_px, h = face.height_px;
  if (w > scene_.model()->vis.global.offwidth || h > scene_.model()->vis.global.offheight) {
    throw std::invalid_argument("FaceRenderer: face larger than the off-screen buffer");
  }
  gl_->make_current();
  mjv_updateScene(scene_.model(), scene_.data(), &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  for (int i = 0; i < scn_.ngeom; ++i) {
    scn_.geoms[i].specular = 0.0f;
    scn_.geoms[i].shininess = 0.0f;
    scn_.geoms[i].reflectance = 0.0f;
  }
  const Mat3 R = T_world_cam.linear() * face.R_cam_face;
  const Vec3 p = T_world_cam.translation();
  const Vec3 forward = R.col(2), up = -R.col(1);
  // Tangent rectangle → GL frustum at the near plane (y up in GL).
  const double n = kNearM;
  const double x_hi = face.x_lo + w / face.px_per_tangent, y_hi = face.y_lo + h / face.px_per_tangent;
  for (int e = 0; e < 2; ++e) {
    mjvGLCamera& c = scn_.camera[e];
    for (int k = 0; k < 3; ++k) {
      c.pos[k] = static_cast<float>(p[k]);
      c.forward[k] = static_cast<float>(forward[k]);
      c.up[k] = static_cast<float>(up[k]);
    }
    c.frustum_center = static_cast<float>(n * 0.5 * (face.x_lo + x_hi));
    c.frustum_bottom = static_cast<float>(-n * y_hi);
    c.frustum_top = static_cast<float>(-n * face.y_lo);
    c.frustum_near = static_cast<float>(n);
    c.frustum_far = static_cast<float>(kFarM);
  }
  const mjrRect viewport{0, 0, w, h};
  mjr_render(viewport, &scn_, &con_);
  const bool with_depth = !z_m.empty();
  mjr_readPixels(rgb_.data(), with_depth ? depth_.data() : nullptr, viewport, &con_);
  // Flip rows (GL is bottom-up), convert to gray, linearise depth.
  const double a = 1.0 - n / kFarM;
  for (int r = 0; r < h; ++r) {
    const unsigned char* src = &rgb_[static_cast<std::size_t>(h - 1 - r) * w * 3];
    const float* dsrc = &depth_[static_cast<std::size_t>(h - 1 - r) * w];
    auto* g = gray.ptr<std::uint8_t>(r);
    auto* z = with_depth ? z_m.ptr<float>(r) : nullptr;
    auto* colour = bgr.empty() ? nullptr : bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < w; ++c) {
      // ITU-R BT.601 luma in fixed point (the same integers on every machine).
      g[c] = static_cast<std::uint8_t>((299 * src[3 * c] + 587 * src[3 * c + 1] + 114 * src[3 * c + 2] + 500) / 1000);
      if (colour != nullptr) colour[c] = cv::Vec3b(src[3 * c + 2], src[3 * c + 1], src[3 * c]);
    }
    if (z == nullptr) continue;
    for (int c = 0; c < w; ++c) {
      const double d = dsrc[c];
      z[c] = d >= 1.0 ? static_cast<float>(kFarM) : static_cast<float>(n / (1.0 - d * a));
    }
  }
}

}  // namespace sb::sim
