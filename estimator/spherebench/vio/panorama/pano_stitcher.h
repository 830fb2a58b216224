// Panorama synthesis (Sphere-VIO Parallel Unit 1): every camera image remapped through the USPM
// into one equirectangular panorama.
//
// Built once per rig and panorama spec: for each panorama pixel, the sphere point r·n is projected
// into every camera; among those that see it inside their image, the source is the camera whose
// optical axis is closest to that point (smallest off-axis angle; ties go to the lower index), a
// fixed deterministic rule. The camera images live in one mosaic buffer (camera k in its own band of
// rows, separated by a zero guard row), so that one fixed-point cv::remap (bilinear, 1/32 px)
// produces the whole panorama: parallel over output rows inside OpenCV, bit-identical for any
// thread count because every output pixel is computed alone in integer arithmetic, and free of
// per-frame allocation once the output exists. Pixels no camera sees are 0, with mask 0.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/vio/panorama/uspm.h"
#include "spherebench/core/rig/rig.h"

namespace sb {

class PanoramaStitcher {
 public:
  static constexpr std::uint8_t kNoCamera = 255;

  // `image_type` is the type of every camera image and of the panorama (CV_8UC1, CV_32FC1, …).
  PanoramaStitcher(const Rig& rig, const Uspm& uspm, int image_type = CV_8UC1);

  // A view of the mosaic where camera `cam`'s image belongs: write the image here to avoid a copy.
  cv::Mat camera_slot(int cam);
  // Remaps what the slots hold into `pano` (allocated on the first call only).
  void stitch(cv::Mat& pano) const;
  // Copies `images` (one per camera, its resolution and image_type) into the slots, then stitches.
  // Throws std::invalid_argument naming the camera on a size or type mismatch.
  void stitch(const std::vector<cv::Mat>& images, cv::Mat& pano);

  const cv::Mat& mask() const { return mask_; }                   // CV_8UC1: 255 where seen
  const cv::Mat& source_camera() const { return source_camera_; } // CV_8UC1: index or kNoCamera
  int width_px() const { return width_; }
  int height_px() const { return height_; }

 private:
  std::vector<cv::Size> sizes_;
  std::vector<int> row_offset_;  // first mosaic row of each camera
  int width_ = 0, height_ = 0, type_ = 0;
  cv::Mat mosaic_;
  cv::Mat map_xy_, map_frac_;    // fixed-point remap tables (CV_16SC2, CV_16UC1)
  cv::Mat mask_, source_camera_;
};

}  // namespace sb
