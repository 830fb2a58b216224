#include "spherebench/vio/frontend/hofa_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "spherebench/vio/frontend/image_pyramid.h"
#include "spherebench/vio/frontend/patch_warp.h"
#include "spherebench/vio/triangulation/triangulate.h"

namespace sb::frontend {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Rejection rejection_of(AlignStatus s) {
  switch (s) {
    case AlignStatus::left_image: return Rejection::left_image;
    case AlignStatus::moved_too_far: return Rejection::moved_too_far;
    case AlignStatus::no_patch: return Rejection::no_patch;
    case AlignStatus::degenerate: return Rejection::degenerate;
    default: return Rejection::not_converged;
  }
}

// Mean-removed SSD between the 8×8 interior of a warped reference patch and the current image
// around uv (level 0, bilinear).
double zmssd(const BorderPatch& ref, const cv::Mat& image, const Vec2& uv, bool wrap_u) {
  Patch cur;
  double mean_ref = 0.0, mean_cur = 0.0;
  for (int i = 0; i < kPatchSize; ++i) {
    for (int j = 0; j < kPatchSize; ++j) {
      cur[i * kPatchSize + j] = sample_bilinear(image, uv.x() + (j - kPatchHalf), uv.y() + (i - kPatchHalf), wrap_u);
      mean_cur += cur[i * kPatchSize + j];
      mean_ref += ref[(i + 1) * kBorderPatchSize + j + 1];
    }
  }
  mean_ref /= kPatchArea;
  mean_cur /= kPatchArea;
  double ssd = 0.0;
  for (int i = 0; i < kPatchSize; ++i) {
    for (int j = 0; j < kPatchSize; ++j) {
      const double d = (cur[i * kPatchSize + j] - mean_cur) - (ref[(i + 1) * kBorderPatchSize + j + 1] - mean_ref);
      ssd += d * d;
    }
  }
  return ssd;
}

// The triangulator as the depth filter uses it: no parallax gate (a small parallax comes back as
// a large σ, or as kInsufficientParallax when the rays are parallel), no χ² gate (the filter's
// outlier model judges), depths within twice the seed interval either way.
TriangulationOptions seed_triangulation(const HofaOptions& o) {
  TriangulationOptions t;
  t.min_parallax_rad = 1e-5;
  t.min_depth_m = 0.5 * o.min_depth_m;
  t.max_depth_m = 2.0 * o.max_depth_m;
  t.chi2_gate_probability = 1.0;
  return t;
}

}  // namespace

HofaTracker::HofaTracker(const Rig& rig, const PanoramaSpec& panorama, const HofaOptions& options)
    : rig_(rig),
      options_(options),
      uspm_(rig, panorama),
      stitcher_(rig, uspm_, CV_8UC1),
      matcher_(rig, uspm_, [&] {
        MatcherOptions m;
        m.min_depth_m = options.min_depth_m;
        m.max_depth_m = options.max_depth_m;
        m.range_filter = options.range_filter;
        return m;
      }()) {
  geometry_ = std::make_unique<PanoGeometry>(rig_, uspm_, stitcher_.source_camera());
  grid_cols_ = (stitcher_.width_px() + options_.cell_px - 1) / options_.cell_px;
  grid_rows_ = (stitcher_.height_px() + options_.cell_px - 1) / options_.cell_px;
  cell_taken_.assign(static_cast<std::size_t>(grid_cols_) * grid_rows_, 0);
}

namespace {
// Radius of the reference crops kept per point, per level: the 10×10 border patch warped by up to
// 2.5× of scale change fits.
constexpr int kCropRadiusPx = 12;
}  // namespace

Vec3 HofaTracker::point_world(const Point& p) const {
  return p.T_world_pano_ref * geometry_->point(p.ray_ref, 1.0 / p.seed.mu);
}

bool HofaTracker::map_ref_to_cur(const Transform& T_world_pano_ref, double range_m, const Transform& T_pano_world,
                                 const Vec2& uv_ref, Vec2* uv_cur) const {
  PanoRay ray;
  if (!geometry_->lift(uv_ref, &ray)) return false;
  PanoProjection proj;
  if (!geometry_->project(T_pano_world * (T_world_pano_ref * geometry_->point(ray, range_m)), &proj)) return false;
  Vec2 uv = proj.uv_pano;
  // Keep the warp continuous across the wrap: the unwrapped u nearest the reference.
  if (geometry_->wraps()) {
    const double w = stitcher_.width_px();
    uv.x() -= w * std::round((uv.x() - uv_ref.x()) / w);
  }
  *uv_cur = uv;
  return true;
}

bool HofaTracker::spans_one_camera(const Vec2& uv, int cam) const {
  const double h = kBorderPatchHalf + 1.0;
  for (const Vec2& d : {Vec2(-h, -h), Vec2(h, -h), Vec2(-h, h), Vec2(h, h)}) {
    if (geometry_->source_at(uv + d) != cam) return false;
  }
  return true;
}

bool HofaTracker::near_pole(const Vec2& uv) const {
  const Vec3 n = uspm_.direction_from_pixel(geometry_->wrap(uv));
  return std::abs(std::asin(std::clamp(n.y(), -1.0, 1.0))) > options_.max_elevation_deg * std::numbers::pi / 180.0;
}

void HofaTracker::reject(Point* p, Rejection why, bool counts_as_failure) {
  ++counters_.rejected[static_cast<int>(why)];
  if (counts_as_failure) ++p->failures;
}

bool HofaTracker::measure_seed(const Point& p, const Transform& T_world_pano, double* z, double* tau,
                               Rejection* why) const {
  const Transform T_pano_world = T_world_pano.inverse();
  const Seed& s = p.seed;
  const double rho_lo = std::max({s.rho_min, s.mu - 2.0 * s.sigma(), 1e-3});
  const double rho_hi = std::min(s.rho_max, s.mu + 2.0 * s.sigma());
  const Transform T_world_camref = p.T_world_pano_ref * uspm_.T_pano_cam(p.ray_ref.cam);
  const ReferenceView ref{p.ref_crops, p.ref_origins, false};
  auto pixel_at = [&](double rho, Vec2* uv) {
    PanoProjection proj;
    if (!geometry_->project(T_pano_world * (T_world_camref * (p.ray_ref.bearing_cam / rho)), &proj)) return false;
    *uv = proj.uv_pano;
    return true;
  };
  // The reference patch warped for the current view at the seed's mean range.
  const auto map = [&](const Vec2& uv, Vec2* out) {
    return map_ref_to_cur(p.T_world_pano_ref, 1.0 / s.mu, T_pano_world, uv, out);
  };
  const std::optional<Mat2> A = affine_from_map(map, p.uv_ref, 5.0);
  BorderPatch patch;
  if (!A || !warp_reference(ref, p.uv_ref, *A, 0, &patch)) {
    *why = Rejection::no_patch;
    return false;
  }
  // Curve length from a coarse pass, then samples evenly in ρ about epipolar_step_px apart.
  Vec2 a, b;
  double length = 0.0;
  bool have_prev = false;
  for (int i = 0; i <= 16; ++i) {
    const double rho = rho_lo + (rho_hi - rho_lo) * i / 16.0;
    if (!pixel_at(rho, &b)) continue;
    if (have_prev) {
      Vec2 d = b - a;
      if (geometry_->wraps()) d.x() -= stitcher_.width_px() * std::round(d.x() / stitcher_.width_px());
      length += d.norm();
    }
    a = b;
    have_prev = true;
  }
  const int steps = std::clamp(static_cast<int>(std::ceil(length / options_.epipolar_step_px)), 1,
                               options_.epipolar_max_steps);
  double best = std::numeric_limits<double>::infinity();
  Vec2 best_uv = Vec2::Zero();
  for (int i = 0; i <= steps; ++i) {
    const double rho = rho_lo + (rho_hi - rho_lo) * i / steps;
    Vec2 uv;
    if (!pixel_at(rho, &uv) || !patch_inside(pyramid_[0], uv, kPatchSize, geometry_->wraps())) continue;
    const double score = zmssd(patch, pyramid_[0], uv, geometry_->wraps());
    if (score < best) {
      best = score;
      best_uv = uv;
    }
  }
  if (!(best / kPatchArea < options_.max_mean_sq_diff)) {
    *why = Rejection::epipolar_no_match;
    return false;
  }
  const AlignResult r = align_pyramid(pyramid_, geometry_->wraps(), ref, p.uv_ref, *A, best_uv, options_.align);
  if (!r.ok()) {
    *why = rejection_of(r.status);
    return false;
  }
  PanoRay ray_cur;
  if (!geometry_->lift(r.uv_px, &ray_cur)) {
    *why = Rejection::not_visible;
    return false;
  }
  if (!seed_measurement(p, T_world_cam(T_world_pano, ray_cur.cam), ray_cur.bearing_cam, z, tau)) {
    *why = Rejection::triangulation;
    return false;
  }
  return true;
}

bool HofaTracker::seed_measurement(const Point& p, const Transform& T_world_camcur, const Vec3& bearing_cam, double* z,
                                   double* tau) const {
  const Transform T_world_camref = p.T_world_pano_ref * uspm_.T_pano_cam(p.ray_ref.cam);
  const double sigma_rad = options_.pixel_error * geometry_->pixel_angle_rad();
  const std::array<TriangulationObservation, 2> obs = {
      TriangulationObservation::with_angular_sigma(T_world_camref, p.ray_ref.bearing_cam, sigma_rad),
      TriangulationObservation::with_angular_sigma(T_world_camcur, bearing_cam, sigma_rad)};
  const TriangulationOptions topt = seed_triangulation(options_);
  const TriangulationResult t = triangulate(obs, topt);
  if (t.status == TriangulationStatus::kInsufficientParallax) {
    *tau = std::numeric_limits<double>::infinity();  // no depth information in this frame
    return true;
  }
  if (!t.ok()) return false;
  *z = t.inverse_depth;
  const Vec3 t_ref_cur = T_world_camref.inverse() * T_world_camcur.translation();
  *tau = inverse_range_tau(p.ray_ref.bearing_cam, t_ref_cur, 1.0 / p.seed.mu, sigma_rad);
  return true;
}

void HofaTracker::seed_range_bounds(const Seed& s, double* r_near, double* r_far) const {
  const double rho_hi = std::min(s.rho_max, s.mu + 2.0 * s.sigma());
  const double rho_lo = std::max({s.rho_min, s.mu - 2.0 * s.sigma(), 1e-3});
  *r_near = 1.0 / std::max(rho_hi, rho_lo);
  *r_far = 1.0 / rho_lo;
}

double HofaTracker::segment_distance(const Transform& T_world_src, const Vec3& bearing, double r_near, double r_far,
                                     int cam, const Transform& T_world_camcur, const Vec2& uv, double* span) const {
  // Samples evenly in inverse range (where the curve's pixels are about evenly spread), joined by
  // straight pieces: 12 pieces keep a fisheye's curvature over a segment well below a pixel.
  constexpr int kPieces = 12;
  const Camera& camera = rig_.cameras[cam].camera;
  const Transform T_cur_src = T_world_camcur.inverse() * T_world_src;
  double best = std::numeric_limits<double>::infinity(), length = 0.0;
  Vec2 prev = Vec2::Zero();
  bool have_prev = false;
  for (int i = 0; i <= kPieces; ++i) {
    const double rho = 1.0 / r_far + (1.0 / r_near - 1.0 / r_far) * i / kPieces;
    Vec2 q;
    if (!camera.project(T_cur_src * (bearing / rho), &q)) {
      have_prev = false;
      continue;
    }
    if (!have_prev) {
      best = std::min(best, (uv - q).norm());
    } else {
      const Vec2 d = q - prev;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0.0 ? std::clamp((uv - prev).dot(d) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, (uv - (prev + t * d)).norm());
      length += std::sqrt(l2);
    }
    prev = q;
    have_prev = true;
  }
  *span = length;
  return best;
}

bool HofaTracker::align_in_camera(const Point& p, const Transform& T_world_pano, int cam, const Vec2& guess, Vec2* uv,
                                  Rejection* why) const {
  const Camera& ref_camera = rig_.cameras[p.ray_ref.cam].camera;
  const Camera& cur_camera = rig_.cameras[cam].camera;
  const Transform T_cur_ref =
      T_world_cam(T_world_pano, cam).inverse() * (p.T_world_pano_ref * uspm_.T_pano_cam(p.ray_ref.cam));
  const double range_m = 1.0 / p.seed.mu;
  const auto map = [&](const Vec2& uv_ref, Vec2* out) {
    Vec3 b;
    return ref_camera.unproject(uv_ref, &b) && cur_camera.project(T_cur_ref * (range_m * b), out);
  };
  const std::optional<Mat2> A = affine_from_map(map, p.uv_ref_cam, 5.0);
  if (!A) {
    *why = Rejection::no_patch;
    return false;
  }
  const AlignResult r = align_pyramid(camera_pyramids_[cam], false, {p.cam_crops, p.cam_origins, false}, p.uv_ref_cam,
                                      *A, guess, options_.align);
  if (!r.ok()) {
    *why = rejection_of(r.status);
    return false;
  }
  if (!cur_camera.in_image(r.uv_px)) {
    *why = Rejection::left_image;
    return false;
  }
  *uv = r.uv_px;
  return true;
}

void HofaTracker::update_seeds(const Transform& T_world_pano) {
  // Measured in parallel, each seed into its own slot; applied in point order, so the result does
  // not depend on the thread count.
  struct Attempt {
    enum class Kind { none, skipped, failed, measured } kind = Kind::none;
    Rejection why = Rejection::not_visible;
    double z = 0.0, tau = 0.0;
  };
  std::vector<Attempt> attempts(points_.size());
  pano_measured_.assign(points_.size(), 0);
  const Transform T_pano_world = T_world_pano.inverse();
  cv::parallel_for_(cv::Range(0, static_cast<int>(points_.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const Point& p = points_[i];
      Attempt& a = attempts[i];
      if (p.landmark) continue;
      // Pure rotation (or rest) since the reference carries no depth: neither update nor failure.
      const Vec3 c_ref = (p.T_world_pano_ref * uspm_.T_pano_cam(p.ray_ref.cam)).translation();
      const Vec3 c_cur = (T_world_pano * uspm_.T_pano_cam(p.ray_ref.cam)).translation();
      PanoProjection proj;
      if ((c_cur - c_ref).norm() < 0.01 / p.seed.mu) {
        a.kind = Attempt::Kind::skipped;
      } else if (options_.multi_camera && (near_pole(p.uv_ref) || (geometry_->project(T_pano_world * point_world(p), &proj) &&
                                                                 near_pole(proj.uv_pano)))) {
        // Near a pole the panorama is not searched: the anchor in the source camera's image
        // measures the seed after tracking (track()).
        continue;
      } else if (!measure_seed(p, T_world_pano, &a.z, &a.tau, &a.why)) {
        a.kind = Attempt::Kind::failed;
      } else if (!std::isfinite(a.tau) || !(a.tau > 0.0)) {
        a.kind = Attempt::Kind::skipped;  // no parallax yet: nothing learnt
      } else {
        a.kind = Attempt::Kind::measured;
      }
    }
  });
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Attempt& a = attempts[i];
    switch (a.kind) {
      case Attempt::Kind::none: break;
      case Attempt::Kind::skipped: ++counters_.seed_updates_skipped; break;
      case Attempt::Kind::failed:
        ++counters_.rejected[static_cast<int>(a.why)];
        ++counters_.seed_update_failures;
        record_failure(&points_[i].seed);
        break;
      case Attempt::Kind::measured:
        update_seed(a.z, a.tau, &points_[i].seed);
        ++counters_.seed_updates;
        break;
    }
    pano_measured_[i] = a.kind == Attempt::Kind::none ? 0 : 1;
  }
}

HofaTracker::TrackAttempt HofaTracker::attempt_track(const Point& p, const Transform& T_world_pano,
                                                     bool pano_measured, CameraAttempt* cameras) const {
  const Transform T_pano_world = T_world_pano.inverse();
  TrackAttempt a;
  PanoProjection proj;
  const Vec3 p_world = point_world(p);
  if (!geometry_->project(T_pano_world * p_world, &proj)) return a;  // not visible
  if (!camera_present_[proj.cam]) {
    a.counts_as_failure = false;  // hidden by a missing image, not a failure
    return a;
  }
  const bool pole = near_pole(proj.uv_pano);
  if (pole && !options_.multi_camera) {
    a.why = Rejection::pole;
    return a;
  }
  const int cu = std::clamp(static_cast<int>((proj.uv_pano.x() + 0.5) / options_.cell_px), 0, grid_cols_ - 1);
  const int cv = std::clamp(static_cast<int>((proj.uv_pano.y() + 0.5) / options_.cell_px), 0, grid_rows_ - 1);
  a.cell = cv * grid_cols_ + cu;
  // Against the first (keyframe) view: never the previous frame, so alignment errors do not add up.
  const bool seam = !spans_one_camera(proj.uv_pano, proj.cam) || !spans_one_camera(p.uv_ref, p.ray_ref.cam);
  bool raw_anchor = false;
  if (!pole && !seam) {
    if (!align_on_panorama(p, T_pano_world, proj.uv_pano, &a)) return a;
  } else if (!options_.multi_camera) {
    a.why = Rejection::seam;
    return a;
  } else {
    // The panorama is not aligned on here: the source camera's own image is the anchor.
    Rejection why = Rejection::not_visible;
    if (!align_in_camera(p, T_world_pano, proj.cam, proj.uv_cam, &a.uv_cam, &why)) {
      a.why = why;
      return a;
    }
    a.uv_pano = proj.uv_pano;
    a.cam = proj.cam;
    raw_anchor = true;
  }
  Vec3 bearing_anchor;
  if (!rig_.cameras[a.cam].camera.unproject(a.uv_cam, &bearing_anchor)) {
    a.why = Rejection::not_visible;
    return a;
  }
  const Transform T_world_anchor = T_world_cam(T_world_pano, a.cam);
  const Transform T_world_camref = p.T_world_pano_ref * uspm_.T_pano_cam(p.ray_ref.cam);
  double r_near = 0.0, r_far = 0.0;
  seed_range_bounds(p.seed, &r_near, &r_far);
  // A seed's anchor must lie on its reference ray's epipolar segment.
  if (!p.landmark) {
    double span = 0.0;
    const double d =
        segment_distance(T_world_camref, p.ray_ref.bearing_cam, r_near, r_far, a.cam, T_world_anchor, a.uv_cam, &span);
    if (!(d <= options_.verify_gate_px)) {
      a.why = Rejection::unverified;
      return a;
    }
    a.emit = span <= options_.withhold_span_px;
    // Off the panorama's epipolar search, the anchor is the seed's measurement in this frame.
    if (raw_anchor && !pano_measured) {
      const Vec3 c_ref = T_world_camref.translation(), c_cur = T_world_anchor.translation();
      if ((c_cur - c_ref).norm() >= 0.01 / p.seed.mu &&
          seed_measurement(p, T_world_anchor, bearing_anchor, &a.z, &a.tau) && std::isfinite(a.tau) && a.tau > 0.0) {
        a.measured = true;
      }
    }
  }
  a.ok = true;
  if (options_.multi_camera) observe_in_other_cameras(p, T_world_pano, a, bearing_anchor, cameras);
  return a;
}

bool HofaTracker::align_on_panorama(const Point& p, const Transform& T_pano_world, const Vec2& uv_guess,
                                    TrackAttempt* a) const {
  const auto map = [&](const Vec2& uv, Vec2* o) {
    return map_ref_to_cur(p.T_world_pano_ref, 1.0 / p.seed.mu, T_pano_world, uv, o);
  };
  const std::optional<Mat2> A = affine_from_map(map, p.uv_ref, 5.0);
  if (!A) {
    a->why = Rejection::no_patch;
    return false;
  }
  const AlignResult r = align_pyramid(pyramid_, geometry_->wraps(), {p.ref_crops, p.ref_origins, false}, p.uv_ref, *A,
                                      uv_guess, options_.align);
  if (!r.ok()) {
    a->why = rejection_of(r.status);
    return false;
  }
  PanoRay ray;
  if (!geometry_->lift(r.uv_px, &ray) || !camera_present_[ray.cam] ||
      !rig_.cameras[ray.cam].camera.project(ray.bearing_cam, &a->uv_cam)) {
    a->why = Rejection::not_visible;
    return false;
  }
  a->uv_pano = r.uv_px;
  a->cam = ray.cam;
  return true;
}

void HofaTracker::observe_in_other_cameras(const Point& p, const Transform& T_world_pano, const TrackAttempt& a,
                                           const Vec3& bearing_anchor, CameraAttempt* cameras) const {
  const int n_cams = static_cast<int>(rig_.cameras.size());
  const Transform T_world_anchor = T_world_cam(T_world_pano, a.cam);
  const Transform T_world_camref = p.T_world_pano_ref * uspm_.T_pano_cam(p.ray_ref.cam);
  double r_near = 0.0, r_far = 0.0;
  seed_range_bounds(p.seed, &r_near, &r_far);
  // The anchor ray at the predicted range as the guess, aligned in each camera's image, verified
  // against the anchor ray's segment.
  const double range_anchor = (point_world(p) - T_world_anchor.translation()).norm();
  const Vec3 x_guess = T_world_anchor * (range_anchor * bearing_anchor);
  const Vec3 x_near = T_world_camref * (r_near * p.ray_ref.bearing_cam);
  const Vec3 x_far = T_world_camref * (r_far * p.ray_ref.bearing_cam);
  const double a_near = std::max((x_near - T_world_anchor.translation()).norm(), 1e-3);
  const double a_far = std::max((x_far - T_world_anchor.translation()).norm(), a_near);
  for (int k = 0; k < n_cams; ++k) {
    CameraAttempt& c = cameras[k];
    c = CameraAttempt{};
    if (k == a.cam || !camera_present_[k]) continue;
    const Transform T_world_k = T_world_cam(T_world_pano, k);
    const Camera& camera = rig_.cameras[k].camera;
    Vec2 guess;
    const Vec3 x_k = T_world_k.inverse() * x_guess;
    if (!camera.project(x_k, &guess)) continue;
    // The patch and a pyramid level's border inside the image.
    constexpr double kMarginPx = 8.0;
    if (guess.x() < kMarginPx || guess.y() < kMarginPx || guess.x() > camera.width_px() - 1.0 - kMarginPx ||
        guess.y() > camera.height_px() - 1.0 - kMarginPx) {
      continue;
    }
    c.tried = true;
    if (!align_in_camera(p, T_world_pano, k, guess, &c.uv_cam, &c.why)) continue;
    double span = 0.0;
    const double d = segment_distance(T_world_anchor, bearing_anchor, a_near, a_far, k, T_world_k, c.uv_cam, &span);
    if (!(d <= options_.verify_gate_px)) {
      c.why = Rejection::unverified;
      continue;
    }
    c.ok = true;
    // Handed on only when the range pins the pixel and the point's depth is known from a
    // triangulation or its converged filter: a seed started from the depth interval may have
    // settled on a wrong depth whose short segment a wrong match then fits; its other cameras'
    // observations feed its depth filter until it converges.
    c.emit = span <= options_.withhold_span_px && (p.landmark || p.from_triangulation);
    Vec3 b;
    if (!p.landmark && camera.unproject(c.uv_cam, &b) &&
        (T_world_k.translation() - T_world_camref.translation()).norm() >= 0.01 / p.seed.mu &&
        seed_measurement(p, T_world_k, b, &c.z, &c.tau) && std::isfinite(c.tau) && c.tau > 0.0) {
      c.measured = true;
    }
  }
}

void HofaTracker::track(const Transform& T_world_pano, FrontendOutput* out) {
  std::fill(cell_taken_.begin(), cell_taken_.end(), 0);
  const std::size_t n_cams = rig_.cameras.size();
  // Every point predicted and aligned in parallel into its own slot …
  std::vector<TrackAttempt> attempts(points_.size());
  camera_attempts_.assign(points_.size() * n_cams, CameraAttempt{});
  if (pano_measured_.size() != points_.size()) pano_measured_.assign(points_.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(points_.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      attempts[i] = attempt_track(points_[i], T_world_pano, pano_measured_[i] != 0, &camera_attempts_[i * n_cams]);
    }
  });
  // … then one point per grid cell in priority order: landmarks, then seeds by increasing
  // σ/width (converged first), ties by id. A point whose cell is taken waits for a later frame.
  std::vector<int> order(points_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto certainty = [&](const Point& p) { return p.landmark ? -1.0 : p.seed.sigma() / p.seed.rho_range(); };
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double ca = certainty(points_[a]), cb = certainty(points_[b]);
    return ca != cb ? ca < cb : points_[a].id < points_[b].id;
  });
  for (const int i : order) {
    Point& p = points_[i];
    const TrackAttempt& a = attempts[i];
    p.observed = false;
    if (a.cell < 0) {  // rejected before it had a cell
      reject(&p, a.why, a.counts_as_failure);
      continue;
    }
    if (cell_taken_[a.cell]) continue;
    if (!a.ok) {
      reject(&p, a.why, a.counts_as_failure);
      continue;
    }
    cell_taken_[a.cell] = 1;
    p.failures = 0;
    p.observed = true;
    p.uv_pano = a.uv_pano;
    p.observed_cam = a.cam;
    p.uv_cam = a.uv_cam;
    ++out->tracked;
    if (p.landmark || a.emit) {
      out->observations.push_back({a.cam, p.id, a.uv_cam});
    } else {
      ++counters_.withheld;
    }
    if (a.measured) {
      update_seed(a.z, a.tau, &p.seed);
      ++counters_.seed_updates;
    }
    for (std::size_t k = 0; k < n_cams; ++k) {
      const CameraAttempt& c = camera_attempts_[i * n_cams + k];
      if (!c.tried) continue;
      if (!c.ok) {
        ++counters_.rejected[static_cast<int>(c.why)];
        continue;
      }
      if (c.emit) {
        out->observations.push_back({static_cast<int>(k), p.id, c.uv_cam});
        ++counters_.cross_camera_observations;
      } else {
        ++counters_.withheld;
      }
      if (c.measured && !p.landmark) {
        update_seed(c.z, c.tau, &p.seed);
        ++counters_.cross_camera_seed_updates;
      }
    }
  }
  counters_.observations += static_cast<long>(out->observations.size());
}

TriangulationResult HofaTracker::triangulate_far(const TriangulatedFeature& t) const {
  const double sigma_rad = options_.pixel_error * geometry_->pixel_angle_rad();
  std::vector<TriangulationObservation> obs;
  Vec3 b;
  if (!rig_.cameras[t.ref_cam].camera.unproject(t.ref_uv_px, &b)) return {};
  obs.push_back(TriangulationObservation::with_angular_sigma(uspm_.T_pano_cam(t.ref_cam), b, sigma_rad));
  for (int i = 0; i < t.num_matches; ++i) {
    const FeatureMatch& m = matches_[static_cast<std::size_t>(t.first_match + i)];
    if (!rig_.cameras[m.cam].camera.unproject(m.uv_px, &b)) return {};
    obs.push_back(TriangulationObservation::with_angular_sigma(uspm_.T_pano_cam(m.cam), b, sigma_rad));
  }
  const TriangulationOptions topt = seed_triangulation(options_);
  return triangulate(obs, topt);
}

void HofaTracker::reset() {
  points_.clear();
  last_keyframe_.reset();
}

bool HofaTracker::need_keyframe(const Transform& T_world_pano, int tracked) const {
  if (!last_keyframe_ || tracked < options_.keyframe_min_tracked) return true;
  // Median change of the observed points' viewing angles since the last keyframe.
  std::vector<double> angles;
  for (const Point& p : points_) {
    if (!p.observed) continue;
    const Vec3 x = point_world(p);
    const Vec3 c_ref = (*last_keyframe_ * uspm_.T_pano_cam(p.observed_cam)).translation();
    const Vec3 c_cur = (T_world_pano * uspm_.T_pano_cam(p.observed_cam)).translation();
    const Vec3 a = (x - c_ref).normalized(), b = (x - c_cur).normalized();
    angles.push_back(std::atan2(a.cross(b).norm(), a.dot(b)));
  }
  if (angles.empty()) return true;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  return angles[angles.size() / 2] > options_.keyframe_min_angle_deg * std::numbers::pi / 180.0;
}

void HofaTracker::add_keyframe(const std::vector<cv::Mat>& images, const Transform& T_world_pano,
                               FrontendOutput* out) {
  last_keyframe_ = T_world_pano;
  ++counters_.keyframes;
  out->keyframe = true;

  // New points: FAST corners in cells no observed point holds, one per cell, off the poles and
  // seams, up to the budget alive: max_features_per_camera for each camera present, at most
  // max_features in all (a rig of more cameras holds more points). With multi_camera the corners
  // are taken in turn from each source camera (in the detector's order within one), and a camera
  // holding fewer than its share of the budget may add points beyond it: a camera whose view
  // changes fast (the floor under a downward camera) is not starved by slow ones (a far ceiling).
  detect_pano_features(pano_, stitcher_.mask(), stitcher_.source_camera(), uspm_, rig_, options_.detector, &detected_);
  const int n_cams = static_cast<int>(rig_.cameras.size());
  int alive = static_cast<int>(points_.size());
  std::vector<int> alive_in(n_cams, 0);
  for (const Point& p : points_) ++alive_in[p.observed_cam];
  const int n_present = static_cast<int>(std::count(camera_present_.begin(), camera_present_.end(), true));
  const int budget = std::min(options_.max_features, options_.max_features_per_camera * std::max(n_present, 1));
  const int share = budget / std::max(n_present, 1);
  std::vector<std::vector<int>> by_camera(n_cams);
  for (std::size_t i = 0; i < detected_.features.size(); ++i) {
    const PanoFeature& f = detected_.features[i];
    by_camera[options_.multi_camera ? f.source_cam : 0].push_back(static_cast<int>(i));
  }
  std::vector<std::size_t> next(n_cams, 0);
  PanoFeatureSet chosen;
  for (bool more = true; more;) {
    more = false;
    for (int k = 0; k < n_cams; ++k) {
      while (next[k] < by_camera[k].size()) {
        const PanoFeature& f = detected_.features[by_camera[k][next[k]++]];
        if (alive >= budget && !(options_.multi_camera && alive_in[f.source_cam] < share)) continue;
        // Near the poles a point is tracked in its source camera's image (multi_camera), so
        // corners there become points too; on a seam the reference patch would mix two cameras.
        if (!camera_present_[f.source_cam] || (near_pole(f.uv_pano) && !options_.multi_camera) ||
            !spans_one_camera(f.uv_pano, f.source_cam)) {
          continue;
        }
        const int cu = std::clamp(static_cast<int>((f.uv_pano.x() + 0.5) / options_.cell_px), 0, grid_cols_ - 1);
        const int cv = std::clamp(static_cast<int>((f.uv_pano.y() + 0.5) / options_.cell_px), 0, grid_rows_ - 1);
        char& taken = cell_taken_[static_cast<std::size_t>(cv) * grid_cols_ + cu];
        if (taken) continue;
        taken = 1;
        PanoFeature g = f;
        g.first_view = static_cast<int>(chosen.views.size());
        for (int v = 0; v < f.num_views; ++v) chosen.views.push_back(detected_.views[f.first_view + v]);
        chosen.features.push_back(g);
        ++alive;
        ++alive_in[f.source_cam];
        more = true;
        break;  // the next camera's turn
      }
    }
  }
  // Depth from the other cameras where they see the point.
  std::vector<double> rho(chosen.features.size(), 0.0), sigma(chosen.features.size(), 0.0);
  if (!chosen.features.empty() && rig_.cameras.size() > 1) {
    std::vector<cv::Mat> present(images.size());
    for (std::size_t k = 0; k < images.size(); ++k) {
      present[k] = camera_present_[k] ? images[k]
                                      : cv::Mat::zeros(rig_.cameras[k].camera.height_px(),
                                                       rig_.cameras[k].camera.width_px(), CV_8UC1);
    }
    matcher_.set_images(present);
    matcher_.match(chosen, &triangulated_, &matches_);
    for (const TriangulatedFeature& t : triangulated_) {
      TriangulationResult r = t.result;
      if (!r.ok() && r.status == TriangulationStatus::kInsufficientParallax && t.num_matches > 0) {
        // A verified match whose rays are too parallel for the matcher's parallax gate is a far
        // point: triangulated again without the gate, its inverse range comes with an honest σ
        // (large against ρ), where the depth interval would start it at 0.6 m.
        r = triangulate_far(t);
      }
      if (!r.ok() || !(r.inverse_depth > 0.0)) continue;
      rho[t.feature] = r.inverse_depth;
      // A wrong cross-camera match can pass the matcher's gates: σ is kept at least 10 % of ρ so
      // that the seed's epipolar search still checks it.
      sigma[t.feature] = std::max(r.inverse_depth_sigma, 0.1 * r.inverse_depth);
    }
  }
  const InverseDepthInterval interval{1.0 / options_.max_depth_m, 1.0 / options_.min_depth_m};
  for (std::size_t i = 0; i < chosen.features.size(); ++i) {
    const PanoFeature& f = chosen.features[i];
    Point p;
    p.id = next_point_id_++;
    p.T_world_pano_ref = T_world_pano;
    p.uv_ref = f.uv_pano;
    if (!geometry_->lift(f.uv_pano, &p.ray_ref)) continue;
    crop_reference(pyramid_, f.uv_pano, kCropRadiusPx, geometry_->wraps(), &p.ref_crops, &p.ref_origins);
    if (options_.multi_camera) {
      if (!rig_.cameras[p.ray_ref.cam].camera.project(p.ray_ref.bearing_cam, &p.uv_ref_cam)) continue;
      crop_reference(camera_pyramids_[p.ray_ref.cam], p.uv_ref_cam, kCropRadiusPx, false, &p.cam_crops,
                     &p.cam_origins);
    }
    if (rho[i] > 0.0) {
      p.seed = seed_from_triangulation(rho[i], sigma[i], interval, options_.depth_filter);
      p.from_triangulation = true;
      ++counters_.seeds_from_triangulation;
    } else {
      p.seed = seed_from_interval(interval, options_.depth_filter);
      ++counters_.seeds_from_interval;
    }
    ++counters_.seeds_created;
    p.observed = true;
    p.uv_pano = f.uv_pano;
    p.observed_cam = p.ray_ref.cam;
    Vec2 uv_cam;
    if (rig_.cameras[p.ray_ref.cam].camera.project(p.ray_ref.bearing_cam, &uv_cam)) {
      p.uv_cam = uv_cam;
      out->observations.push_back({p.ray_ref.cam, p.id, uv_cam});
    }
    out->created.push_back(p.id);
    points_.push_back(std::move(p));
  }
}

void HofaTracker::process(TimeNs /*t_ns*/, const std::vector<cv::Mat>& images, const Transform& T_world_body,
                          FrontendOutput* out) {
  *out = FrontendOutput{};
  ++counters_.frames;
  const Transform T_world_pano = T_world_body * uspm_.T_body_pano();
  // 1. Panorama and pyramid.
  auto t0 = Clock::now();
  camera_present_.assign(rig_.cameras.size(), false);
  bool any = false;
  for (std::size_t k = 0; k < rig_.cameras.size(); ++k) {
    cv::Mat slot = stitcher_.camera_slot(static_cast<int>(k));
    const bool ok = k < images.size() && !images[k].empty() && images[k].size() == slot.size() &&
                    images[k].type() == CV_8UC1;
    camera_present_[k] = ok;
    any = any || ok;
    if (!ok) {
      slot.setTo(0);
    } else if (options_.clahe) {
      cv::createCLAHE(2.0, cv::Size(8, 8))->apply(images[k], slot);
    } else {
      images[k].copyTo(slot);
    }
  }
  if (!any) {
    ++counters_.frames_without_images;
    return;
  }
  stitcher_.stitch(pano_);
  out->seconds.panorama = seconds_since(t0);
  t0 = Clock::now();
  build_pyramid(pano_, options_.pyramid_levels, &pyramid_);
  if (options_.multi_camera) {
    camera_pyramids_.resize(rig_.cameras.size());
    for (std::size_t k = 0; k < rig_.cameras.size(); ++k) {
      if (camera_present_[k]) {
        build_pyramid(stitcher_.camera_slot(static_cast<int>(k)), options_.pyramid_levels, &camera_pyramids_[k]);
      } else {
        camera_pyramids_[k].clear();
      }
    }
  }
  out->seconds.pyramid = seconds_since(t0);
  // 2. Seeds, 3. tracking.
  t0 = Clock::now();
  update_seeds(T_world_pano);
  out->seconds.seeds = seconds_since(t0);
  t0 = Clock::now();
  track(T_world_pano, out);
  out->seconds.tracking = seconds_since(t0);
  // 4. Keyframe and new points.
  t0 = Clock::now();
  if (need_keyframe(T_world_pano, out->tracked)) add_keyframe(images, T_world_pano, out);
  out->seconds.detection = seconds_since(t0);
  // 5. Convergence, divergence, failures.
  std::vector<Point> kept;
  kept.reserve(points_.size());
  for (Point& p : points_) {
    bool drop = false;
    if (p.failures > options_.max_failures) {
      ++counters_.dropped_failures;
      drop = true;
    } else if (!p.landmark && is_diverged(p.seed)) {
      ++counters_.dropped_diverged;
      drop = true;
    }
    if (drop) {
      out->dropped.push_back(p.id);
      continue;
    }
    if (!p.landmark && is_converged(p.seed, options_.depth_filter)) {
      p.landmark = true;
      ++counters_.seeds_converged;
    }
    kept.push_back(std::move(p));
  }
  points_.swap(kept);
  for (const Point& p : points_) (p.landmark ? out->landmarks : out->seeds) += 1;
  std::sort(out->observations.begin(), out->observations.end(),
            [](const PixelObservation& a, const PixelObservation& b) { return a.id != b.id ? a.id < b.id : a.cam < b.cam; });
}

void HofaTracker::point_states(std::vector<PointState>* out) const {
  out->clear();
  for (const Point& p : points_) {
    out->push_back({.id = p.id,
                    .cam = p.ray_ref.cam,
                    .has_seed = true,
                    .landmark = p.landmark,
                    .from_triangulation = p.from_triangulation,
                    .seed = p.seed});
  }
}

std::vector<HofaTracker::PointView> HofaTracker::points() const {
  std::vector<PointView> v;
  for (const Point& p : points_) {
    v.push_back({p.id, p.landmark, p.from_triangulation, p.T_world_pano_ref, p.uv_ref, p.ray_ref, p.seed, p.uv_pano,
                 p.observed});
  }
  return v;
}

}  // namespace sb::frontend
