#include "spherebench/render/exposure_renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sb::sim {

int band_first_row(int height_px, int bands, int band) {
  return static_cast<int>(static_cast<long>(band) * height_px / bands);
}

TimeNs band_sample_time_ns(const ExposureTiming& t, int height_px, int band, int sample) {
  const int r0 = band_first_row(height_px, t.bands, band), r1 = band_first_row(height_px, t.bands, band + 1);
  const double middle_row = 0.5 * (r0 + r1 - 1);
  const double slice = static_cast<double>(t.exposure_ns) / t.samples;
  const double offset = middle_row * t.line_delay_ns + (sample - 0.5 * (t.samples - 1)) * slice;
  return t.t_capture_ns + static_cast<TimeNs>(std::llround(offset));
}

TimeNs first_sample_time_ns(const ExposureTiming& t, int height_px) { return band_sample_time_ns(t, height_px, 0, 0); }

TimeNs last_sample_time_ns(const ExposureTiming& t, int height_px) {
  return band_sample_time_ns(t, height_px, t.bands - 1, t.samples - 1);
}

ExposureRenderer::ExposureRenderer(const CameraRenderer& camera, int height_px, int bands)
    : height_px_(height_px), bands_(bands) {
  if (bands < 1 || bands > height_px) throw std::invalid_argument("ExposureRenderer: bands must be in [1, height]");
  for (int b = 0; b < bands; ++b) {
    band_faces_.push_back(
        camera.faces_of_rows(band_first_row(height_px, bands, b), band_first_row(height_px, bands, b + 1)));
  }
  mosaic_ = camera.make_mosaic();
}

void ExposureRenderer::render(FaceRenderer& gl, CameraRenderer& camera, const ExposureTiming& timing,
                              const std::function<Transform(TimeNs)>& T_world_cam_at, bool with_depth, bool colour,
                              ExposedImage* out) {
  if (timing.bands != bands_) throw std::invalid_argument("ExposureRenderer: timing.bands differs from the layout");
  if (timing.samples < 1) throw std::invalid_argument("ExposureRenderer: samples must be >= 1");
  const int w = camera.liftable().cols, h = height_px_;
  out->sum.create(h, w, CV_16UC1);
  out->sum.setTo(0);
  if (colour) {
    out->sum_bgr.create(h, w, CV_16UC3);
    out->sum_bgr.setTo(cv::Scalar::all(0));
  }
  if (with_depth) {
    out->depth.range_m.create(h, w, CV_32FC1);
    out->depth.valid.create(h, w, CV_8UC1);
  }
  out->samples = camera.samples_per_pixel() * timing.samples;
  last_face_seconds_ = 0.0;
  last_faces_rendered_ = 0;
  const int middle = timing.samples / 2;  // mid exposure for an odd count
  for (int b = 0; b < bands_; ++b) {
    const int r0 = band_first_row(h, bands_, b), r1 = band_first_row(h, bands_, b + 1);
    if (r1 <= r0) continue;
    for (int s = 0; s < timing.samples; ++s) {
      const bool depth_here = with_depth && s == middle;
      camera.render_faces(gl, T_world_cam_at(band_sample_time_ns(timing, h, b, s)), depth_here, &mosaic_,
                          &band_faces_[static_cast<std::size_t>(b)]);
      last_face_seconds_ += camera.last_face_seconds();
      for (const char f : band_faces_[static_cast<std::size_t>(b)]) last_faces_rendered_ += f ? 1 : 0;
      camera.accumulate(mosaic_, r0, r1, &scratch_, &out->sum, colour ? &out->sum_bgr : nullptr);
      if (depth_here) camera.resample_depth(mosaic_, r0, r1, &out->depth);
    }
  }
}

cv::Mat vignette_factors(const Camera& camera, double k) {
  if (k == 0.0) return {};
  const int w = camera.width_px(), h = camera.height_px();
  const double cx = camera.focal_center().cx(), cy = camera.focal_center().cy();
  double r_max = 0.0;
  for (const double x : {0.0, w - 1.0}) {
    for (const double y : {0.0, h - 1.0}) r_max = std::max(r_max, std::hypot(x - cx, y - cy));
  }
  cv::Mat v(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y) {
    auto* row = v.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const double rho = std::hypot(x - cx, y - cy) / r_max;
      row[x] = static_cast<float>(std::max(0.0, 1.0 - k * rho * rho));
    }
  }
  return v;
}

}  // namespace sb::sim
