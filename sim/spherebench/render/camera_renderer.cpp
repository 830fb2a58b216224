#include "spherebench/render/camera_renderer.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "spherebench/render/face_plan.h"

namespace sb::sim {

CameraRenderer::CameraRenderer(const Camera& camera, int supersample, bool colour)
    : camera_(camera), supersample_(supersample), colour_(colour) {
  faces_ = plan_faces(camera, supersample);
  int rows = 0, cols = 0;
  for (const FaceSpec& s : faces_) {
    face_row_.push_back(rows);
    rows += s.height_px + 1;
    cols = std::max(cols, s.width_px);
  }
  mosaic_rows_ = rows;
  mosaic_cols_ = cols;
  mosaic_ = make_mosaic();

  // The lookup tables.
  const int w = camera.width_px(), h = camera.height_px(), k = supersample;
  // A ray's mosaic position: its face pixel shifted down to the face's rows.
  auto locate = [&](const Vec3& d, Vec2* xy, int* face, double* range_per_z) {
    *face = locate_on_faces(faces_, d, xy, range_per_z);
    if (*face < 0) return false;
    xy->y() += face_row_[static_cast<std::size_t>(*face)];
    return true;
  };
  std::vector<cv::Mat> mx(k * k), my(k * k);
  for (auto& m : mx) m.create(h, w, CV_32FC1);
  for (auto& m : my) m.create(h, w, CV_32FC1);
  depth_face_.create(h, w, CV_32SC1);
  depth_xy_.create(h, w, CV_32FC2);
  range_per_z_.create(h, w, CV_32FC1);
  valid_.create(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      Vec3 b;
      Vec2 xy(0.0, 0.0);
      int face = -1;
      double rpz = 0.0;
      const bool lifts = camera.unproject(Vec2(u, v), &b) && locate(b, &xy, &face, &rpz);
      valid_.at<std::uint8_t>(v, u) = lifts ? 255 : 0;
      depth_face_.at<int>(v, u) = lifts ? face : -1;
      depth_xy_.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(xy.x()), static_cast<float>(xy.y()));
      range_per_z_.at<float>(v, u) = static_cast<float>(rpz);
      for (int s = 0; s < k * k; ++s) {
        const double du = (s % k + 0.5) / k - 0.5, dv = (s / k + 0.5) / k - 0.5;
        Vec3 bs;
        Vec2 xys = xy;
        int fs = -1;
        double unused = 0.0;
        const bool ok = lifts && camera.unproject(Vec2(u + du, v + dv), &bs) && locate(bs, &xys, &fs, &unused);
        mx[s].at<float>(v, u) = ok ? static_cast<float>(xys.x()) : (lifts ? static_cast<float>(xy.x()) : -16.0f);
        my[s].at<float>(v, u) = ok ? static_cast<float>(xys.y()) : (lifts ? static_cast<float>(xy.y()) : -16.0f);
      }
    }
  }
  map_xy_.resize(k * k);
  map_frac_.resize(k * k);
  for (int s = 0; s < k * k; ++s) cv::convertMaps(mx[s], my[s], map_xy_[s], map_frac_[s], CV_16SC2);
}

FaceMosaic CameraRenderer::make_mosaic() const {
  FaceMosaic m;
  m.gray = cv::Mat::zeros(mosaic_rows_, mosaic_cols_, CV_8UC1);
  m.z_m = cv::Mat(mosaic_rows_, mosaic_cols_, CV_32FC1, cv::Scalar(FaceRenderer::kFarM));
  if (colour_) m.bgr = cv::Mat::zeros(mosaic_rows_, mosaic_cols_, CV_8UC3);
  return m;
}

int CameraRenderer::max_face_width() const {
  int m = 0;
  for (const FaceSpec& s : faces_) m = std::max(m, s.width_px);
  return m;
}
int CameraRenderer::max_face_height() const {
  int m = 0;
  for (const FaceSpec& s : faces_) m = std::max(m, s.height_px);
  return m;
}

void CameraRenderer::render(FaceRenderer& gl, const Transform& T_world_cam, double brightness, CameraImages* out) {
  render_faces(gl, T_world_cam, /*with_depth=*/true, &mosaic_);
  resample(mosaic_, brightness, /*with_depth=*/true, &scratch_, out);
}

void CameraRenderer::render_faces(FaceRenderer& gl, const Transform& T_world_cam, bool with_depth,
                                  FaceMosaic* mosaic, const std::vector<char>* only_faces) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    if (only_faces && !(*only_faces)[i]) continue;
    const cv::Rect roi(0, face_row_[i], faces_[i].width_px, faces_[i].height_px);
    gl.render(T_world_cam, faces_[i], mosaic->gray(roi), with_depth ? mosaic->z_m(roi) : cv::Mat(),
              mosaic->bgr.empty() ? cv::Mat() : mosaic->bgr(roi));
  }
  last_face_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CameraRenderer::resample(const FaceMosaic& mosaic, double brightness, bool with_depth,
                              ResampleScratch* scratch, CameraImages* out) const {
  const int w = camera_.width_px(), h = camera_.height_px(), n = static_cast<int>(map_xy_.size());
  out->gray.create(h, w, CV_8UC1);
  // Intensity: mean of the sub-ray samples, in integers (deterministic), then the exposure gain.
  if (n == 1) {
    cv::remap(mosaic.gray, scratch->sample, map_xy_[0], map_frac_[0], cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    scratch->sample.convertTo(out->gray, CV_8UC1, brightness);
  } else {
    scratch->accum.create(h, w, CV_16UC1);
    scratch->accum.setTo(0);
    for (int s = 0; s < n; ++s) {
      cv::remap(mosaic.gray, scratch->sample, map_xy_[s], map_frac_[s], cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                cv::Scalar(0));
      cv::add(scratch->accum, scratch->sample, scratch->accum, cv::noArray(), CV_16UC1);
    }
    scratch->accum.convertTo(out->gray, CV_8UC1, brightness / n);
  }
  // Pixels that do not lift have every sub-ray at (−16, −16), outside the mosaic: the constant
  // border makes them 0 without a mask.
  if (!mosaic.bgr.empty()) {
    scratch->accum_bgr.create(h, w, CV_16UC3);
    scratch->accum_bgr.setTo(cv::Scalar::all(0));
    for (int s = 0; s < n; ++s) {
      cv::remap(mosaic.bgr, scratch->sample_bgr, map_xy_[s], map_frac_[s], cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                cv::Scalar::all(0));
      cv::add(scratch->accum_bgr, scratch->sample_bgr, scratch->accum_bgr, cv::noArray(), CV_16UC3);
    }
    scratch->accum_bgr.convertTo(out->bgr, CV_8UC3, brightness / n);
  }
  if (!with_depth) return;
  out->range_m.create(h, w, CV_32FC1);
  out->valid.create(h, w, CV_8UC1);
  resample_depth(mosaic, 0, h, out);
}

void CameraRenderer::resample_depth(const FaceMosaic& mosaic, int row_begin, int row_end, CameraImages* out) const {
  const int w = camera_.width_px();
  const cv::Mat& mz = mosaic.z_m;
  for (int v = row_begin; v < row_end; ++v) {
    const auto* lift = valid_.ptr<std::uint8_t>(v);
    const auto* xy = depth_xy_.ptr<cv::Vec2f>(v);
    const auto* rpz = range_per_z_.ptr<float>(v);
    auto* range = out->range_m.ptr<float>(v);
    auto* ok = out->valid.ptr<std::uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      if (!lift[u]) {
        range[u] = 0.0f;
        ok[u] = 0;
        continue;
      }
      // Depth along the central ray: taps of the face's planar z.
      const int x0 = static_cast<int>(std::floor(xy[u][0])), y0 = static_cast<int>(std::floor(xy[u][1]));
      const float fx = xy[u][0] - static_cast<float>(x0), fy = xy[u][1] - static_cast<float>(y0);
      const float* row0 = mz.ptr<float>(y0) + x0;
      const float* row1 = mz.ptr<float>(y0 + 1) + x0;
      const float z00 = row0[0], z01 = row0[1], z10 = row1[0], z11 = row1[1];
      const float lo = std::min({z00, z01, z10, z11}), hi = std::max({z00, z01, z10, z11});
      double z;
      if (hi <= 1.02f * lo) {
        const double iz = (1 - fy) * ((1 - fx) / z00 + fx / z01) + fy * ((1 - fx) / z10 + fx / z11);
        z = 1.0 / iz;
      } else {
        const float zn[4] = {z00, z01, z10, z11};
        z = zn[(fy >= 0.5f ? 2 : 0) + (fx >= 0.5f ? 1 : 0)];
      }
      const bool hit = z < 0.999 * FaceRenderer::kFarM;
      range[u] = hit ? static_cast<float>(z * rpz[u]) : 0.0f;
      ok[u] = hit ? 255 : 0;
    }
  }
}


void CameraRenderer::accumulate(const FaceMosaic& mosaic, int row_begin, int row_end, ResampleScratch* scratch,
                                cv::Mat* sum, cv::Mat* sum_bgr) const {
  const cv::Range rows(row_begin, row_end);
  for (std::size_t s = 0; s < map_xy_.size(); ++s) {
    cv::remap(mosaic.gray, scratch->sample, map_xy_[s].rowRange(rows), map_frac_[s].rowRange(rows), cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::Mat dst = sum->rowRange(rows);
    cv::add(dst, scratch->sample, dst, cv::noArray(), CV_16UC1);
    if (sum_bgr && !mosaic.bgr.empty()) {
      cv::remap(mosaic.bgr, scratch->sample_bgr, map_xy_[s].rowRange(rows), map_frac_[s].rowRange(rows),
                cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
      cv::Mat dst_bgr = sum_bgr->rowRange(rows);
      cv::add(dst_bgr, scratch->sample_bgr, dst_bgr, cv::noArray(), CV_16UC3);
    }
  }
}

void CameraRenderer::develop_image(const cv::Mat& sum, int samples, double gain, const cv::Mat& vignette,
                                   cv::Mat* image) {
  const int type = CV_MAKETYPE(CV_8U, sum.channels());
  if (vignette.empty()) {
    sum.convertTo(*image, type, gain / samples);
    return;
  }
  cv::Mat f;
  sum.convertTo(f, CV_MAKETYPE(CV_32F, sum.channels()), gain / samples);
  if (sum.channels() == 1) {
    cv::multiply(f, vignette, f);
  } else {
    cv::Mat v3;
    cv::merge(std::vector<cv::Mat>(static_cast<std::size_t>(sum.channels()), vignette), v3);
    cv::multiply(f, v3, f);
  }
  f.convertTo(*image, type);
}

std::vector<char> CameraRenderer::faces_of_rows(int row_begin, int row_end) const {
  std::vector<char> used(faces_.size(), 0);
  for (const cv::Mat& m : map_xy_) {
    for (int v = row_begin; v < row_end; ++v) {
      const auto* xy = m.ptr<cv::Vec2s>(v);
      for (int u = 0; u < m.cols; ++u) {
        const int y = xy[u][1];
        if (y < 0) continue;  // a pixel that does not lift
        // The faces whose mosaic rows hold the bilinear taps y and y + 1 (faces are stacked with
        // one spare row below each, counted with the face above).
        for (const int yy : {y, y + 1}) {
          std::size_t f = 0;
          while (f + 1 < faces_.size() && face_row_[f + 1] <= yy) ++f;
          used[f] = 1;
        }
      }
    }
  }
  return used;
}

}  // namespace sb::sim
