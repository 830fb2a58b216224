// Renders camera images whose exposure spans time: a rolling shutter reads row v out at
// t_capture + v · line_delay (Kalibr's convention: row 0 at the stamp), and a finite exposure blurs
// each row over [t_row − exposure/2, t_row + exposure/2]. The image is rendered in `bands` row
// bands, each at the time of its middle row, and each band as the mean of `samples` sub-frames at
// the midpoints of `samples` equal slices of the exposure (the box filter's midpoint rule; with
// an odd count the middle sub-frame is at mid exposure, and it gives the band's depth and mask).
// A band renders only the faces its rows sample. Pixel sums stay integer (16-bit) until
// CameraRenderer::develop_image applies the gain, so the result is deterministic.
//
// Band b covers rows [b·h/B, (b+1)·h/B) (integer division); with B = 1 and one sample the image
// equals CameraRenderer::render at t_capture.
#pragma once

#include <functional>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/render/camera_renderer.h"

namespace sb::sim {

struct ExposureTiming {
  TimeNs t_capture_ns = 0;  // mid exposure of row 0, on the trajectory (IMU) clock
  TimeNs exposure_ns = 0;
  double line_delay_ns = 0.0;
  int bands = 1;
  int samples = 1;
};

// Rows [first, last) of band b of an image `height_px` tall.
int band_first_row(int height_px, int bands, int band);
// The instant sub-frame `sample` of band `band` is rendered at.
TimeNs band_sample_time_ns(const ExposureTiming& timing, int height_px, int band, int sample);
// The earliest and latest instants any sub-frame is rendered at (to keep frames inside the
// trajectory).
TimeNs first_sample_time_ns(const ExposureTiming& timing, int height_px);
TimeNs last_sample_time_ns(const ExposureTiming& timing, int height_px);

// Vignetting V(ρ) = max(0, 1 − k·ρ²) per pixel (CV_32FC1), ρ the distance from the principal
// point over the largest such distance to an image corner; empty for k = 0.
cv::Mat vignette_factors(const Camera& camera, double k);

// A rendered image before its gain: the per-pixel sum of `samples` samples.
struct ExposedImage {
  cv::Mat sum;      // CV_16UC1
  cv::Mat sum_bgr;  // CV_16UC3, with colour
  int samples = 0;
  CameraImages depth;  // range_m and valid, with depth
};

class ExposureRenderer {
 public:
  // `bands` fixes the band layout (its face lists are computed once); the renderer must outlive this.
  ExposureRenderer(const CameraRenderer& camera, int height_px, int bands);

  // Renders at the poses T_world_cam_at(t) of every sub-frame instant.
  void render(FaceRenderer& gl, CameraRenderer& camera, const ExposureTiming& timing,
              const std::function<Transform(TimeNs)>& T_world_cam_at, bool with_depth, bool colour,
              ExposedImage* out);
  double last_face_seconds() const { return last_face_seconds_; }
  int last_faces_rendered() const { return last_faces_rendered_; }

 private:
  int height_px_ = 0, bands_ = 1;
  std::vector<std::vector<char>> band_faces_;
  FaceMosaic mosaic_;
  ResampleScratch scratch_;
  double last_face_seconds_ = 0.0;
  int last_faces_rendered_ = 0;
};

}  // namespace sb::sim
