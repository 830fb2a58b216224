#include "spherebench/vio/frontend/pano_features.h"

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace sb {

void detect_pano_features(const cv::Mat& pano, const cv::Mat& mask, const cv::Mat& source_camera,
                          const Uspm& uspm, const Rig& rig, const FeatureOptions& options,
                          PanoFeatureSet* out) {
  if (pano.type() != CV_8UC1) throw std::invalid_argument("detect_pano_features: panorama must be CV_8UC1");
  if (pano.size() != mask.size() || pano.size() != source_camera.size()) {
    throw std::invalid_argument("detect_pano_features: panorama, mask and source map differ in size");
  }
  out->features.clear();
  out->views.clear();
  std::vector<cv::KeyPoint> corners;
  cv::FAST(pano, corners, options.fast_threshold, /*nonmaxSuppression=*/true);
  cv::Mat inner;
  if (options.border_px > 0) {
    const int k = 2 * options.border_px + 1;
    cv::erode(mask, inner, cv::Mat::ones(k, k, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
              cv::Scalar(0));
  } else {
    inner = mask;
  }
  // Bucket: (cell, −score, v, u) gives a total, deterministic order.
  const int cell = std::max(1, options.cell_px);
  const int cells_x = (pano.cols + cell - 1) / cell;
  struct Candidate {
    int cell, u, v;
    float score;
  };
  std::vector<Candidate> cand;
  cand.reserve(corners.size());
  for (const cv::KeyPoint& kp : corners) {
    const int u = cvRound(kp.pt.x), v = cvRound(kp.pt.y);
    if (!inner.at<std::uint8_t>(v, u)) continue;
    cand.push_back({(v / cell) * cells_x + u / cell, u, v, kp.response});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    if (a.cell != b.cell) return a.cell < b.cell;
    if (a.score != b.score) return a.score > b.score;
    if (a.v != b.v) return a.v < b.v;
    return a.u < b.u;
  });
  const double r = uspm.spec().radius_m;
  int kept_in_cell = 0, current_cell = -1;
  for (const Candidate& c : cand) {
    kept_in_cell = (c.cell == current_cell) ? kept_in_cell + 1 : 1;
    current_cell = c.cell;
    if (kept_in_cell > options.max_per_cell) continue;
    PanoFeature f;
    f.uv_pano = Vec2(c.u, c.v);
    f.score = c.score;
    f.n_pano = uspm.direction_from_pixel(f.uv_pano);
    f.source_cam = source_camera.at<std::uint8_t>(c.v, c.u);
    f.first_view = static_cast<int>(out->views.size());
    const Vec3 X_pano = r * f.n_pano;
    for (int k = 0; k < uspm.num_cameras(); ++k) {
      const Vec3 X_cam = uspm.T_cam_pano(k) * X_pano;
      Vec2 uv;
      if (!rig.cameras[k].camera.project_to_image(X_cam, &uv)) continue;
      out->views.push_back({k, uv, X_cam.normalized()});
    }
    f.num_views = static_cast<int>(out->views.size()) - f.first_view;
    out->features.push_back(f);
  }
}

}  // namespace sb
