#include "spherebench/vio/frontend/klt_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>
#include <random>
#include <thread>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "spherebench/vio/frontend/essential_ransac.h"
#include "spherebench/vio/frontend/grid_top_up.h"

namespace sb::frontend {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// OpenCV's default: below this minimum eigenvalue of the window's gradient matrix (per pixel) LK
// reports no flow, which is what makes all-black and saturated frames fail cleanly.
constexpr double kMinEigenvalue = 1e-4;
// RANSAC seed, mixed with the frame index and the camera so that every (frame, camera) draws its
// own fixed sequence whatever the thread count.
constexpr std::uint32_t kRansacSeed = 0x4b4c5431u;  // "KLT1"

bool usable(const cv::Mat& image, const Camera& camera) {
  return !image.empty() && image.type() == CV_8UC1 && image.cols == camera.width_px() &&
         image.rows == camera.height_px();
}

// 255 where Camera::unproject succeeds, eroded by `margin_px` (the image border counts as outside).
cv::Mat valid_area(const Camera& camera, int margin_px) {
  const int w = camera.width_px(), h = camera.height_px();
  cv::Mat lifts(h, w, CV_8UC1);
  std::vector<Vec2> uv(static_cast<std::size_t>(w));
  std::vector<Vec3> bearing(uv.size());
  std::vector<std::uint8_t> ok(uv.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) uv[u] = Vec2(u, v);
    camera.unproject_batch(uv, bearing, ok);
    std::uint8_t* row = lifts.ptr<std::uint8_t>(v);
    for (int u = 0; u < w; ++u) row[u] = ok[u] ? 255 : 0;
  }
  cv::Mat valid;
  cv::erode(lifts, valid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin_px + 1, 2 * margin_px + 1)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  return valid;
}

}  // namespace

// One camera's tracks and its scratch; process_camera writes only here.
struct KltTracker::CameraTracker {
  CameraTracker(const Camera& cam, const KltOptions& options)
      : camera(cam), valid(valid_area(cam, options.window_px / 2 + 3)), top_up(valid, options) {}

  bool inside(const cv::Point2f& p) const {
    const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
    return u >= 0 && v >= 0 && u < valid.cols && v < valid.rows && valid.at<std::uint8_t>(v, u) != 0;
  }

  const Camera& camera;
  cv::Mat valid;
  GridTopUp top_up;
  // Kept between frames: the last image's pyramid and the tracks in it, ascending id.
  std::vector<cv::Mat> pyramid;
  bool have_image = false;
  std::vector<cv::Point2f> uv;
  std::vector<int> ids;
  // Scratch, reused every frame.
  std::vector<cv::Mat> next_pyramid;
  std::vector<cv::Point2f> uv_forward, uv_moved, uv_back, uv_kept;
  std::vector<int> candidate, ids_kept;
  std::vector<std::uint8_t> status;
  std::vector<float> lk_error;
  std::vector<Vec3> bearing_prev, bearing_cur;
  std::vector<std::uint8_t> inlier;
  // This frame's result.
  bool present = false;
  std::vector<cv::Point2f> uv_new;  // new tracks, ids given when merged
  std::vector<int> dropped;
  std::array<long, kRejectionCount> rejected{};
  double pyramid_s = 0.0, tracking_s = 0.0, detection_s = 0.0;
  std::exception_ptr error;
};

KltTracker::KltTracker(const Rig& rig, const KltOptions& options) : rig_(rig), options_(options) {
  for (const RigCamera& c : rig_.cameras) cameras_.push_back(std::make_unique<CameraTracker>(c.camera, options_));
}

KltTracker::~KltTracker() = default;

const cv::Mat& KltTracker::valid_mask(int cam) const { return cameras_.at(cam)->valid; }

void KltTracker::process_camera(int cam, const cv::Mat& image) {
  CameraTracker& c = *cameras_[cam];
  c.uv_new.clear();
  c.dropped.clear();
  c.rejected.fill(0);
  c.pyramid_s = c.tracking_s = c.detection_s = 0.0;
  c.present = usable(image, c.camera);
  if (!c.present) return;  // tracks and last image kept for when the camera comes back
  auto reject = [&](int i, Rejection why) {
    ++c.rejected[static_cast<int>(why)];
    c.dropped.push_back(c.ids[i]);
  };

  // 1. Pyramid (level 0 copied: the caller may reuse the image's buffer for the next frame).
  auto t0 = Clock::now();
  const cv::Size window(options_.window_px, options_.window_px);
  cv::buildOpticalFlowPyramid(image, c.next_pyramid, window, options_.pyramid_levels, true, cv::BORDER_REFLECT_101,
                              cv::BORDER_CONSTANT, false);
  c.pyramid_s = seconds_since(t0);

  // 2-5. Follow the tracks from the last image.
  t0 = Clock::now();
  c.top_up.clear();
  c.uv_kept.clear();
  c.ids_kept.clear();
  if (c.have_image && !c.uv.empty()) {
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, options_.max_iterations,
                                    options_.epsilon);
    cv::calcOpticalFlowPyrLK(c.pyramid, c.next_pyramid, c.uv, c.uv_forward, c.status, c.lk_error, window,
                             options_.pyramid_levels, criteria, 0, kMinEigenvalue);
    c.candidate.clear();
    c.uv_moved.clear();
    for (std::size_t i = 0; i < c.uv.size(); ++i) {
      const int k = static_cast<int>(i);
      if (!c.status[i]) {
        reject(k, Rejection::klt_lost);
      } else if (!c.inside(c.uv_forward[i])) {
        reject(k, Rejection::left_image);
      } else {
        c.candidate.push_back(k);
        c.uv_moved.push_back(c.uv_forward[i]);
      }
    }
    if (!c.uv_moved.empty()) {
      // Backwards from where each track went, with no hint of where it came from.
      cv::calcOpticalFlowPyrLK(c.next_pyramid, c.pyramid, c.uv_moved, c.uv_back, c.status, c.lk_error, window,
                               options_.pyramid_levels, criteria, 0, kMinEigenvalue);
    }
    const float fb2 = static_cast<float>(options_.forward_backward_px * options_.forward_backward_px);
    c.bearing_prev.clear();
    c.bearing_cur.clear();
    std::size_t kept = 0;
    for (std::size_t j = 0; j < c.candidate.size(); ++j) {
      const int i = c.candidate[j];
      const cv::Point2f d = c.uv_back[j] - c.uv[i];
      if (!c.status[j] || d.x * d.x + d.y * d.y > fb2) {
        reject(i, Rejection::forward_backward);
        continue;
      }
      Vec3 b_prev, b_cur;
      if (!c.camera.unproject(Vec2(c.uv[i].x, c.uv[i].y), &b_prev) ||
          !c.camera.unproject(Vec2(c.uv_moved[j].x, c.uv_moved[j].y), &b_cur)) {
        reject(i, Rejection::left_image);
        continue;
      }
      c.candidate[kept] = i;
      c.uv_moved[kept] = c.uv_moved[j];
      ++kept;
      c.bearing_prev.push_back(b_prev);
      c.bearing_cur.push_back(b_cur);
    }
    c.candidate.resize(kept);
    c.uv_moved.resize(kept);
    EssentialRansacOptions ro;
    ro.threshold_rad = options_.ransac_angle_deg * std::numbers::pi / 180.0;
    std::mt19937 rng(kRansacSeed ^ static_cast<std::uint32_t>(frame_index_ * 7919 + cam));
    essential_ransac(c.bearing_prev, c.bearing_cur, ro, rng, &c.inlier);
    for (std::size_t j = 0; j < kept; ++j) {
      const int i = c.candidate[j];
      if (!c.inlier[j]) {
        reject(i, Rejection::ransac);
      } else if (!c.top_up.claim(c.uv_moved[j])) {  // oldest first: candidates ascend by id
        reject(i, Rejection::crowded);
      } else {
        c.uv_kept.push_back(c.uv_moved[j]);
        c.ids_kept.push_back(c.ids[i]);
      }
    }
  }
  c.uv.swap(c.uv_kept);
  c.ids.swap(c.ids_kept);
  c.tracking_s = seconds_since(t0);

  // 6. Top-up.
  t0 = Clock::now();
  c.top_up.detect(image, &c.uv_new);
  c.detection_s = seconds_since(t0);
  std::swap(c.pyramid, c.next_pyramid);
  c.have_image = true;
}

void KltTracker::reset() {
  for (const std::unique_ptr<CameraTracker>& c : cameras_) {
    c->have_image = false;
    c->uv.clear();
    c->ids.clear();
  }
}

void KltTracker::process(TimeNs /*t_ns*/, const std::vector<cv::Mat>& images, const Transform& /*T_world_body*/,
                         FrontendOutput* out) {
  *out = FrontendOutput{};
  ++counters_.frames;
  const int n = static_cast<int>(cameras_.size());
  static const cv::Mat kNone;
  auto image_of = [&](int k) -> const cv::Mat& { return k < static_cast<int>(images.size()) ? images[k] : kNone; };
  bool any = false;
  for (int k = 0; k < n; ++k) any = any || usable(image_of(k), cameras_[k]->camera);
  if (!any) {
    ++counters_.frames_without_images;
    ++frame_index_;
    return;
  }
  auto run = [&](int k) {
    try {
      process_camera(k, image_of(k));
    } catch (...) {
      cameras_[k]->error = std::current_exception();
    }
  };
  const int workers = options_.threads == 0 ? n : std::min(options_.threads, n);
  if (workers <= 1) {
    for (int k = 0; k < n; ++k) run(k);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      pool.emplace_back([&, w] {
        for (int k = w; k < n; k += workers) run(k);
      });
    }
    for (std::thread& t : pool) t.join();
  }
  for (const auto& c : cameras_) {
    if (c->error) std::rethrow_exception(std::exchange(c->error, nullptr));
  }

  // Merge in camera order; new tracks get their ids here.
  for (int k = 0; k < n; ++k) {
    CameraTracker& c = *cameras_[k];
    if (!c.present) continue;
    for (std::size_t i = 0; i < c.ids.size(); ++i) {
      out->observations.push_back({k, c.ids[i], Vec2(c.uv[i].x, c.uv[i].y)});
    }
    out->tracked += static_cast<int>(c.ids.size());
    out->dropped.insert(out->dropped.end(), c.dropped.begin(), c.dropped.end());
    counters_.dropped_failures += static_cast<long>(c.dropped.size());
    for (int r = 0; r < kRejectionCount; ++r) counters_.rejected[r] += c.rejected[r];
    for (const cv::Point2f& p : c.uv_new) {
      const int id = next_id_++;
      c.ids.push_back(id);
      c.uv.push_back(p);
      out->created.push_back(id);
      out->observations.push_back({k, id, Vec2(p.x, p.y)});
    }
    out->seconds.pyramid += c.pyramid_s;
    out->seconds.tracking += c.tracking_s;
    out->seconds.detection += c.detection_s;
  }
  std::sort(out->observations.begin(), out->observations.end(),
            [](const PixelObservation& a, const PixelObservation& b) { return a.id < b.id; });
  std::sort(out->dropped.begin(), out->dropped.end());
  counters_.observations += out->tracked;
  ++frame_index_;
}

void KltTracker::point_states(std::vector<PointState>* out) const {
  out->clear();
  for (int k = 0; k < static_cast<int>(cameras_.size()); ++k) {
    for (const int id : cameras_[k]->ids) {
      PointState p;
      p.id = id;
      p.cam = k;
      out->push_back(p);
    }
  }
  std::sort(out->begin(), out->end(), [](const PointState& a, const PointState& b) { return a.id < b.id; });
}

}  // namespace sb::frontend
