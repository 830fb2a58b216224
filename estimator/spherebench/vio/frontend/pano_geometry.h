// Where a 3-D point appears on the USPM panorama, and which ray a panorama pixel is, for the
// tracker on the panorama. A panorama pixel was sampled from one physical camera (the stitcher's
// source map): its ray starts at that camera's centre, not at the panorama centre, so a point at
// range r along it is exact for any r (the sphere radius only decides where it was drawn). The
// forward map tries each camera k that images the point and keeps the one whose USPM pixel
// (eqs. 1–5) the stitcher sampled from k; near a seam the two cameras agree to the sub-pixel
// parallax of their centres. Columns wrap when the panorama spans 360°.
#pragma once

#include <opencv2/core.hpp>

#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/panorama/uspm.h"

namespace sb::frontend {

struct PanoRay {
  int cam = 0;
  Vec3 bearing_cam = Vec3::UnitZ();  // unit
};

struct PanoProjection {
  Vec2 uv_pano = Vec2::Zero();
  int cam = 0;
  Vec2 uv_cam = Vec2::Zero();  // the point's pixel in that camera
};

class PanoGeometry {
 public:
  // `source_camera` is the stitcher's map (CV_8UC1, PanoramaStitcher::kNoCamera where unseen).
  PanoGeometry(const Rig& rig, const Uspm& uspm, const cv::Mat& source_camera);

  // The camera a panorama pixel was sampled from (nearest pixel), or −1 where none.
  int source_at(const Vec2& uv_pano) const;
  // The ray of a panorama pixel; false where no camera saw it.
  bool lift(const Vec2& uv_pano, PanoRay* ray) const;
  // The panorama pixel of a point given in P; false where no camera images it.
  bool project(const Vec3& p_pano, PanoProjection* out) const;
  // p_pano of the point at range_m along a ray.
  Vec3 point(const PanoRay& ray, double range_m) const;
  // Wraps u into [−½, W − ½) on a 360° panorama (unchanged otherwise).
  Vec2 wrap(const Vec2& uv_pano) const;
  bool wraps() const { return wraps_; }
  // The angle one panorama pixel spans (azimuth), for pixel errors as angles.
  double pixel_angle_rad() const;

  const Uspm& uspm() const { return uspm_; }
  const Rig& rig() const { return rig_; }

 private:
  const Rig& rig_;
  const Uspm& uspm_;
  cv::Mat source_;
  bool wraps_ = false;
};

}  // namespace sb::frontend
