#include "spherebench/vio/panorama/pano_stitcher.h"

#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace sb {

PanoramaStitcher::PanoramaStitcher(const Rig& rig, const Uspm& uspm, int image_type)
    : width_(uspm.spec().width_px), height_(uspm.spec().height_px), type_(image_type) {
  const int n = static_cast<int>(rig.cameras.size());
  if (n > kNoCamera) throw std::invalid_argument("PanoramaStitcher: at most 254 cameras");
  int rows = 0, cols = 0;
  for (const RigCamera& rc : rig.cameras) {
    sizes_.emplace_back(rc.camera.width_px(), rc.camera.height_px());
    row_offset_.push_back(rows);
    rows += rc.camera.height_px() + 1;  // + the zero guard row below each camera
    cols = std::max(cols, rc.camera.width_px());
  }
  if (rows > 32767 || cols > 32767) {
    throw std::invalid_argument("PanoramaStitcher: the camera images exceed the 32767-pixel remap limit");
  }
  mosaic_ = cv::Mat::zeros(rows, cols, image_type);

  cv::Mat map_x(height_, width_, CV_32FC1), map_y(height_, width_, CV_32FC1);
  mask_.create(height_, width_, CV_8UC1);
  source_camera_.create(height_, width_, CV_8UC1);
  const double r = uspm.spec().radius_m;
  // Each panorama pixel is decided alone, so the tables do not depend on how rows are split.
  cv::parallel_for_(cv::Range(0, height_), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      auto* mx = map_x.ptr<float>(v);
      auto* my = map_y.ptr<float>(v);
      auto* m = mask_.ptr<std::uint8_t>(v);
      auto* src = source_camera_.ptr<std::uint8_t>(v);
      for (int u = 0; u < width_; ++u) {
        const Vec3 X_pano = r * uspm.direction_from_pixel(Vec2(u, v));
        int best = -1;
        double best_cos = -2.0;
        Vec2 best_uv(0.0, 0.0);
        for (int k = 0; k < n; ++k) {
          const Vec3 X_cam = uspm.T_cam_pano(k) * X_pano;
          Vec2 uv;
          if (!rig.cameras[k].camera.project_to_image(X_cam, &uv)) continue;
          const double c = X_cam.z() / X_cam.norm();
          if (c > best_cos) {
            best_cos = c;
            best = k;
            best_uv = uv;
          }
        }
        if (best < 0) {
          mx[u] = my[u] = -16.0f;  // outside the mosaic: BORDER_CONSTANT gives 0
          m[u] = 0;
          src[u] = kNoCamera;
        } else {
          mx[u] = static_cast<float>(best_uv.x());
          my[u] = static_cast<float>(best_uv.y() + row_offset_[best]);
          m[u] = 255;
          src[u] = static_cast<std::uint8_t>(best);
        }
      }
    }
  });
  cv::convertMaps(map_x, map_y, map_xy_, map_frac_, CV_16SC2);
}

cv::Mat PanoramaStitcher::camera_slot(int cam) {
  return mosaic_(cv::Rect(0, row_offset_.at(cam), sizes_[cam].width, sizes_[cam].height));
}

void PanoramaStitcher::stitch(cv::Mat& pano) const {
  pano.create(height_, width_, type_);
  cv::remap(mosaic_, pano, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

void PanoramaStitcher::stitch(const std::vector<cv::Mat>& images, cv::Mat& pano) {
  if (images.size() != sizes_.size()) {
    throw std::invalid_argument("PanoramaStitcher: expected " + std::to_string(sizes_.size()) +
                                " images, got " + std::to_string(images.size()));
  }
  for (std::size_t k = 0; k < images.size(); ++k) {
    if (images[k].size() != sizes_[k] || images[k].type() != type_) {
      std::ostringstream os;
      os << "PanoramaStitcher: cam" << k << " image is " << images[k].cols << "x" << images[k].rows
         << " of type " << images[k].type() << ", expected " << sizes_[k].width << "x"
         << sizes_[k].height << " of type " << type_;
      throw std::invalid_argument(os.str());
    }
    cv::Mat slot = camera_slot(static_cast<int>(k));
    images[k].copyTo(slot);
  }
  stitch(pano);
}

}  // namespace sb
