// Renders one rig camera of any model through the estimator's own camera library.
//
// Faces: planned by plan_faces (face_plan.h) — one off-centre pinhole face for cameras within 60°
// of their axis, else cube faces around the optical axis cropped to what the lens reaches.
// The lookup table, built once from Camera::unproject, holds for every output pixel supersample²
// sub-rays (face, x, y) in a mosaic of the faces: intensity is their mean of bilinear samples (one
// fixed-point cv::remap per sub-ray set). Depth uses the central ray only: planar z of the face,
// bilinear in 1/z (exact on planes) when the four taps agree within 2 %, else the nearest tap —
// never blended across depth edges — converted to range along the ray. Pixels the model cannot
// lift are invalid (mask 0, gray 0, range 0).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/core/camera/camera.h"
#include "spherebench/render/face_renderer.h"

namespace sb::sim {

// The rendered faces of one camera at one instant, stacked in a mosaic (one per in-flight frame,
// so that rendering the next frame can overlap resampling this one).
struct FaceMosaic {
  cv::Mat gray;  // CV_8UC1
  cv::Mat z_m;   // CV_32FC1, planar depth per face
  cv::Mat bgr;   // CV_8UC3, only with colour
};

// Per-thread scratch for CameraRenderer::resample.
struct ResampleScratch {
  cv::Mat accum, sample, accum_bgr, sample_bgr;
};

struct CameraImages {
  cv::Mat gray;    // CV_8UC1
  cv::Mat range_m; // CV_32FC1: distance from the camera centre along each pixel's ray
  cv::Mat valid;   // CV_8UC1: 255 where the pixel lifts and the ray hits the scene
  cv::Mat bgr;     // CV_8UC3, only when the renderer was built with colour
};

class CameraRenderer {
 public:
  // `colour`: also produce CameraImages::bgr (same sub-rays and gain, per channel).
  CameraRenderer(const Camera& camera, int supersample, bool colour = false);

  const std::vector<FaceSpec>& faces() const { return faces_; }
  // Which face each output pixel's central ray samples (−1 where it does not lift).
  const cv::Mat& face_index() const { return depth_face_; }
  int max_face_width() const;
  int max_face_height() const;

  // Renders the camera at T_world_cam with `gl`; `brightness` scales the intensity (exposure).
  void render(FaceRenderer& gl, const Transform& T_world_cam, double brightness, CameraImages* out);

  // The two halves of render(), for pipelining: the GL part (must run on the GL thread) fills a
  // mosaic; resample() (any thread, const) turns it into the camera image. With with_depth false,
  // the depth buffer is not read back and range_m and valid are left untouched (gray is the same
  // either way); pass the same flag to both halves.
  FaceMosaic make_mosaic() const;
  // `only_faces` (one flag per face; nullptr: all) renders just those faces, for a row band.
  void render_faces(FaceRenderer& gl, const Transform& T_world_cam, bool with_depth, FaceMosaic* mosaic,
                    const std::vector<char>* only_faces = nullptr);
  void resample(const FaceMosaic& mosaic, double brightness, bool with_depth, ResampleScratch* scratch,
                CameraImages* out) const;

  // The pieces of resample() for images made of several renders (rolling-shutter bands, motion-blur
  // sub-frames): accumulate() adds the samples_per_pixel() sub-ray samples of output rows
  // [row_begin, row_end) of the mosaic to `sum` (CV_16UC1, the image size) and, with colour, to
  // `sum_bgr` (CV_16UC3); resample_depth() sets those rows of out->range_m and out->valid
  // (allocated by the caller at the image size). develop_image() turns a sum of `samples` samples
  // per pixel into the 8-bit image: saturate(round(sum · gain / samples · vignette)), with
  // `vignette` a CV_32FC1 factor per pixel or empty for none.
  int samples_per_pixel() const { return static_cast<int>(map_xy_.size()); }
  void accumulate(const FaceMosaic& mosaic, int row_begin, int row_end, ResampleScratch* scratch, cv::Mat* sum,
                  cv::Mat* sum_bgr) const;
  void resample_depth(const FaceMosaic& mosaic, int row_begin, int row_end, CameraImages* out) const;
  static void develop_image(const cv::Mat& sum, int samples, double gain, const cv::Mat& vignette, cv::Mat* image);
  // The faces that output rows [row_begin, row_end) sample (one flag per face).
  std::vector<char> faces_of_rows(int row_begin, int row_end) const;
  // 255 where a pixel lifts to a ray (the lens' image circle), else 0.
  const cv::Mat& liftable() const { return valid_; }
  // Seconds the last render spent inside FaceRenderer::render (MuJoCo + OSMesa + read-back).
  double last_face_seconds() const { return last_face_seconds_; }

 private:
  const Camera& camera_;
  int supersample_ = 1;
  std::vector<FaceSpec> faces_;
  std::vector<int> face_row_;                 // first mosaic row of each face
  bool colour_ = false;
  int mosaic_rows_ = 0, mosaic_cols_ = 0;
  FaceMosaic mosaic_;                          // used by render()
  std::vector<cv::Mat> map_xy_, map_frac_;    // one fixed-point table per sub-ray
  cv::Mat depth_face_;                        // CV_32SC1: face of the central ray (−1 invalid)
  cv::Mat depth_xy_;                          // CV_32FC2: mosaic coordinates of the central ray
  cv::Mat range_per_z_;                       // CV_32FC1: range / planar z along the central ray
  cv::Mat valid_;                             // CV_8UC1: liftable pixels
  ResampleScratch scratch_;                   // used by render()
  double last_face_seconds_ = 0.0;
};

}  // namespace sb::sim
