#include "spherebench/vio/triangulation/cross_camera_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "spherebench/vio/panorama/inverse_depth_range.h"

namespace sb {
namespace {


// Zero-mean SSD per pixel of two equally sized float patches, with b's contrast scaled to a's
// (gain g = σa/σb clamped to [1/max_gain, max_gain]): cameras differ in exposure, and a gain
// change scales the zero-mean patch. The score stays in gray² of a; max_gain 1 is plain ZMSSD.
double gain_compensated_zmssd(const cv::Mat& a, const cv::Mat& b, double max_gain) {
  const double n = static_cast<double>(a.total());
  double sa = 0.0, sb = 0.0, saa = 0.0, sbb = 0.0;
  for (int r = 0; r < a.rows; ++r) {
    const float* pa = a.ptr<float>(r);
    const float* pb = b.ptr<float>(r);
    for (int c = 0; c < a.cols; ++c) {
      sa += pa[c];
      sb += pb[c];
      saa += static_cast<double>(pa[c]) * pa[c];
      sbb += static_cast<double>(pb[c]) * pb[c];
    }
  }
  const double ma = sa / n, mb = sb / n;
  const double va = std::max(saa / n - ma * ma, 0.0), vb = std::max(sbb / n - mb * mb, 0.0);
  double g = vb > 1e-9 ? std::sqrt(va / vb) : 1.0;
  g = std::clamp(g, 1.0 / max_gain, max_gain);
  double s = 0.0;
  for (int r = 0; r < a.rows; ++r) {
    const float* pa = a.ptr<float>(r);
    const float* pb = b.ptr<float>(r);
    for (int c = 0; c < a.cols; ++c) {
      const double d = (pa[c] - ma) - g * (pb[c] - mb);
      s += d * d;
    }
  }
  return s / n;
}

// Offset of the minimum of a parabola through (−1, s0), (0, s1), (1, s2), in [−0.5, 0.5].
// The best score is a unique minimum: below `ratio` × the lowest score more than 2 samples away
// (true when there is none, or ratio ≥ 1).
bool unique_minimum(const std::vector<double>& score, std::size_t best, double ratio) {
  if (ratio >= 1.0) return true;
  double second = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (i + 2 < best || i > best + 2) second = std::min(second, score[i]);
  }
  return !(score[best] >= ratio * second);
}

double parabola_offset(double s0, double s1, double s2) {
  const double den = s0 - 2.0 * s1 + s2;
  if (!(den > 0.0)) return 0.0;
  return std::clamp(0.5 * (s0 - s2) / den, -0.5, 0.5);
}

}  // namespace

Vec2 RectifiedPair::pixel_of(const Vec3& d) const {
  const Vec3 n = d.normalized();
  const double beta = std::asin(std::clamp(n.x(), -1.0, 1.0));
  const double alpha = std::atan2(n.y(), n.z());
  return Vec2((beta - beta_min) * px_per_rad, (alpha - alpha_min) * px_per_rad);
}

Vec3 RectifiedPair::direction_of(const Vec2& px) const {
  const double beta = beta_min + px.x() / px_per_rad, alpha = alpha_min + px.y() / px_per_rad;
  return Vec3(std::sin(beta), std::cos(beta) * std::sin(alpha), std::cos(beta) * std::cos(alpha));
}

CrossCameraMatcher::CrossCameraMatcher(const Rig& rig, const Uspm& uspm, const MatcherOptions& options)
    : rig_(rig), uspm_(uspm), options_(options) {
  const int n = uspm.num_cameras();
  pair_index_.assign(static_cast<std::size_t>(n * n), -1);
  const double parallel_cos = std::cos(options.parallel_axes_deg * std::numbers::pi / 180.0);
  const int margin = options.patch_radius_px + 2;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const Transform& Ta = uspm.T_pano_cam(a);
      const Transform& Tb = uspm.T_pano_cam(b);
      const Vec3 za = Ta.linear().col(2), zb = Tb.linear().col(2);
      const Vec3 baseline = Tb.translation() - Ta.translation();
      if (za.dot(zb) >= parallel_cos || baseline.norm() < 1e-9) continue;  // raw search (or none)
      RectifiedPair p;
      p.cam_a = a;
      p.cam_b = b;
      const Vec3 x = baseline.normalized();
      Vec3 z = za + zb - x * x.dot(za + zb);
      if (z.norm() < 1e-9) z = x.unitOrthogonal();
      z.normalize();
      p.R_pano_rect.col(0) = x;
      p.R_pano_rect.col(1) = z.cross(x);
      p.R_pano_rect.col(2) = z;
      p.px_per_rad = std::min(rig.cameras[a].camera.pixels_per_radian(), rig.cameras[b].camera.pixels_per_radian());
      // The directions both cameras see, on a 0.5° grid, bound the rectified images.
      double a_lo = 1e9, a_hi = -1e9, b_lo = 1e9, b_hi = -1e9;
      const double step = 0.5 * std::numbers::pi / 180.0;
      p.alpha_min = p.beta_min = 0.0;
      for (double be = -0.5 * std::numbers::pi; be <= 0.5 * std::numbers::pi; be += step) {
        for (double al = -std::numbers::pi; al < std::numbers::pi; al += step) {
          const Vec3 d_pano = p.R_pano_rect *
                              Vec3(std::sin(be), std::cos(be) * std::sin(al), std::cos(be) * std::cos(al));
          Vec2 uv;
          if (!rig.cameras[a].camera.project_to_image(Ta.linear().transpose() * d_pano, &uv)) continue;
          if (!rig.cameras[b].camera.project_to_image(Tb.linear().transpose() * d_pano, &uv)) continue;
          a_lo = std::min(a_lo, al);
          a_hi = std::max(a_hi, al);
          b_lo = std::min(b_lo, be);
          b_hi = std::max(b_hi, be);
        }
      }
      if (a_lo > a_hi) continue;  // no common view
      p.alpha_min = a_lo - margin / p.px_per_rad;
      p.beta_min = b_lo - margin / p.px_per_rad;
      p.width = std::min(4096, static_cast<int>(std::ceil((b_hi - b_lo) * p.px_per_rad)) + 2 * margin + 1);
      p.height = std::min(4096, static_cast<int>(std::ceil((a_hi - a_lo) * p.px_per_rad)) + 2 * margin + 1);
      for (int side = 0; side < 2; ++side) {
        const int cam = side == 0 ? a : b;
        const Mat3 R_cam_rect = uspm.T_cam_pano(cam).linear() * p.R_pano_rect;
        cv::Mat mx(p.height, p.width, CV_32FC1), my(p.height, p.width, CV_32FC1);
        for (int row = 0; row < p.height; ++row) {
          for (int col = 0; col < p.width; ++col) {
            Vec2 uv;
            const bool ok = rig.cameras[cam].camera.project_to_image(R_cam_rect * p.direction_of(Vec2(col, row)), &uv);
            mx.at<float>(row, col) = ok ? static_cast<float>(uv.x()) : -16.0f;
            my.at<float>(row, col) = ok ? static_cast<float>(uv.y()) : -16.0f;
          }
        }
        cv::convertMaps(mx, my, p.map_xy[side], p.map_frac[side], CV_16SC2);
        p.image[side] = cv::Mat::zeros(p.height, p.width, CV_8UC1);
      }
      pair_index_[a * n + b] = pair_index_[b * n + a] = static_cast<int>(pairs_.size());
      pairs_.push_back(std::move(p));
    }
  }
}

int CrossCameraMatcher::rectified_pair_index(int a, int b) const {
  return pair_index_[static_cast<std::size_t>(a * uspm_.num_cameras() + b)];
}

void CrossCameraMatcher::set_images(const std::vector<cv::Mat>& images) {
  if (static_cast<int>(images.size()) != uspm_.num_cameras()) {
    throw std::invalid_argument("CrossCameraMatcher: expected one image per camera");
  }
  for (std::size_t k = 0; k < images.size(); ++k) {
    if (images[k].type() != CV_8UC1) throw std::invalid_argument("CrossCameraMatcher: images must be CV_8UC1");
  }
  images_ = images;
  cv::parallel_for_(cv::Range(0, static_cast<int>(pairs_.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      RectifiedPair& p = pairs_[i];
      for (int side = 0; side < 2; ++side) {
        cv::remap(images_[side == 0 ? p.cam_a : p.cam_b], p.image[side], p.map_xy[side], p.map_frac[side],
                  cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      }
    }
  });
}

bool CrossCameraMatcher::search_raw(int k, int j, const Vec3& b_pano, const Vec2& uv_k, double rho_lo,
                                    double rho_hi, bool verify, FeatureMatch* out) const {
  const int R = options_.patch_radius_px;
  const cv::Size psize(2 * R + 1, 2 * R + 1);
  const Camera& cam_j = rig_.cameras[j].camera;
  const Vec3 dC = uspm_.T_pano_cam(k).translation() - uspm_.T_pano_cam(j).translation();
  const Mat3 R_j = uspm_.T_cam_pano(j).linear();
  auto uv_at = [&](double rho, Vec2* uv) {
    return cam_j.project_to_image(R_j * (b_pano + rho * dC), uv) && uv->x() >= R && uv->y() >= R &&
           uv->x() <= cam_j.width_px() - 1 - R && uv->y() <= cam_j.height_px() - 1 - R;
  };
  // Sample the curve about every pixel: a coarse pass in ρ, subdivided by the pixel distance.
  constexpr int kCoarse = 64;
  std::vector<double> rho_s;
  std::vector<Vec2> uv_s;
  Vec2 uv_prev(0.0, 0.0);
  double rho_prev = rho_lo;
  bool prev_ok = false;
  for (int i = 0; i <= kCoarse; ++i) {
    const double rho = rho_lo + (rho_hi - rho_lo) * i / kCoarse;
    Vec2 uv;
    const bool ok = uv_at(rho, &uv);
    if (ok && prev_ok) {
      const int steps = std::max(1, static_cast<int>(std::ceil((uv - uv_prev).norm())));
      for (int s = 1; s <= steps; ++s) {
        const double r = rho_prev + (rho - rho_prev) * s / steps;
        Vec2 uv_fine;
        if (uv_at(r, &uv_fine)) {
          rho_s.push_back(r);
          uv_s.push_back(uv_fine);
        }
      }
    } else if (ok) {
      rho_s.push_back(rho);
      uv_s.push_back(uv);
    }
    prev_ok = ok;
    uv_prev = uv;
    rho_prev = rho;
  }
  if (uv_s.size() < 3) return false;
  cv::Mat ref, cand;
  cv::getRectSubPix(images_[k], psize, cv::Point2f(static_cast<float>(uv_k.x()), static_cast<float>(uv_k.y())), ref, CV_32F);
  std::vector<double> score(uv_s.size());
  std::size_t best = 0;
  for (std::size_t i = 0; i < uv_s.size(); ++i) {
    cv::getRectSubPix(images_[j], psize, cv::Point2f(static_cast<float>(uv_s[i].x()), static_cast<float>(uv_s[i].y())), cand, CV_32F);
    score[i] = gain_compensated_zmssd(ref, cand, options_.max_gain);
    if (score[i] < score[best]) best = i;
  }
  if (best == 0 || best + 1 == uv_s.size() || !(score[best] < options_.max_mean_sq_diff)) return false;
  if (verify && !unique_minimum(score, best, options_.max_score_ratio)) return false;
  const double t = parabola_offset(score[best - 1], score[best], score[best + 1]);
  const double rho = t >= 0.0 ? rho_s[best] + t * (rho_s[best + 1] - rho_s[best])
                              : rho_s[best] + t * (rho_s[best] - rho_s[best - 1]);
  if (!uv_at(rho, &out->uv_px)) return false;
  if (verify && options_.forward_backward_px > 0.0) {
    // Back from the match along camera k's curve over the whole depth domain.
    Vec3 b_j;
    if (!rig_.cameras[j].camera.unproject(out->uv_px, &b_j)) return false;
    FeatureMatch back;
    if (!search_raw(j, k, uspm_.T_pano_cam(j).linear() * b_j, out->uv_px, 1.0 / options_.max_depth_m,
                    1.0 / options_.min_depth_m, false, &back) ||
        (back.uv_px - uv_k).norm() > options_.forward_backward_px) {
      return false;
    }
  }
  out->cam = j;
  out->mean_sq_diff = score[best];
  out->rectified = false;
  return true;
}

bool CrossCameraMatcher::search_rectified(const RectifiedPair& p, int k, int j, const Vec3& b_pano,
                                          double rho_lo, double rho_hi, FeatureMatch* out) const {
  const int R = options_.patch_radius_px;
  const int side_k = k == p.cam_a ? 0 : 1, side_j = 1 - side_k;
  const Mat3 R_rect_pano = p.R_pano_rect.transpose();
  const Vec3 dC = uspm_.T_pano_cam(k).translation() - uspm_.T_pano_cam(j).translation();
  const Vec2 px_k = p.pixel_of(R_rect_pano * b_pano);
  const double row = px_k.y();
  if (px_k.x() < R || row < R || px_k.x() > p.width - 1 - R || row > p.height - 1 - R) return false;
  const double c_a = p.pixel_of(R_rect_pano * (b_pano + rho_lo * dC)).x();
  const double c_b = p.pixel_of(R_rect_pano * (b_pano + rho_hi * dC)).x();
  const int c0 = std::max(R, static_cast<int>(std::floor(std::min(c_a, c_b))));
  const int c1 = std::min(p.width - 1 - R, static_cast<int>(std::ceil(std::max(c_a, c_b))));
  if (c1 - c0 < 2) return false;
  cv::Mat ref, strip;
  const cv::Size psize(2 * R + 1, 2 * R + 1);
  cv::getRectSubPix(p.image[side_k], psize, cv::Point2f(static_cast<float>(px_k.x()), static_cast<float>(row)), ref, CV_32F);
  const int n = c1 - c0 + 1;
  cv::getRectSubPix(p.image[side_j], cv::Size(n + 2 * R, 2 * R + 1),
                    cv::Point2f(static_cast<float>(0.5 * (c0 + c1)), static_cast<float>(row)), strip, CV_32F);
  std::vector<double> score(static_cast<std::size_t>(n));
  int best = 0;
  for (int i = 0; i < n; ++i) {
    score[i] = gain_compensated_zmssd(ref, strip(cv::Rect(i, 0, 2 * R + 1, 2 * R + 1)), options_.max_gain);
    if (score[i] < score[best]) best = i;
  }
  if (best == 0 || best == n - 1 || !(score[best] < options_.max_mean_sq_diff)) return false;
  if (!unique_minimum(score, static_cast<std::size_t>(best), options_.max_score_ratio)) return false;
  const double col = c0 + best + parabola_offset(score[best - 1], score[best], score[best + 1]);
  if (options_.forward_backward_px > 0.0) {
    // Back from the match along the same row of camera k's rectified image, over a window as long
    // as the forward search on either side of the feature: the best must be the feature.
    cv::Mat ref_j, strip_k;
    cv::getRectSubPix(p.image[side_j], psize, cv::Point2f(static_cast<float>(col), static_cast<float>(row)), ref_j,
                      CV_32F);
    const int b0 = std::max(R, static_cast<int>(std::floor(px_k.x())) - n), b1 = std::min(p.width - 1 - R, static_cast<int>(std::ceil(px_k.x())) + n);
    if (b1 - b0 < 2) return false;
    const int m = b1 - b0 + 1;
    cv::getRectSubPix(p.image[side_k], cv::Size(m + 2 * R, 2 * R + 1),
                      cv::Point2f(static_cast<float>(0.5 * (b0 + b1)), static_cast<float>(row)), strip_k, CV_32F);
    int back = 0;
    std::vector<double> back_score(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) {
      back_score[i] = gain_compensated_zmssd(ref_j, strip_k(cv::Rect(i, 0, 2 * R + 1, 2 * R + 1)), options_.max_gain);
      if (back_score[i] < back_score[back]) back = i;
    }
    double back_col = b0 + back;
    if (back > 0 && back < m - 1) back_col += parabola_offset(back_score[back - 1], back_score[back], back_score[back + 1]);
    if (std::abs(back_col - px_k.x()) > options_.forward_backward_px) return false;
  }
  const Vec3 d_cam = uspm_.T_cam_pano(j).linear() * (p.R_pano_rect * p.direction_of(Vec2(col, row)));
  if (!rig_.cameras[j].camera.project_to_image(d_cam, &out->uv_px)) return false;
  out->cam = j;
  out->mean_sq_diff = score[best];
  out->rectified = true;
  return true;
}

void CrossCameraMatcher::match(const PanoFeatureSet& features, std::vector<TriangulatedFeature>* triangulated,
                               std::vector<FeatureMatch>* matches) const {
  triangulated->clear();
  matches->clear();
  if (images_.empty()) throw std::logic_error("CrossCameraMatcher::match before set_images");
  const int n_cams = uspm_.num_cameras();
  const int n_feat = static_cast<int>(features.features.size());
  std::vector<FeatureMatch> slots(static_cast<std::size_t>(n_feat) * n_cams);
  std::vector<int> counts(n_feat, 0);
  std::vector<TriangulatedFeature> results(n_feat);
  const double rho_lo = 1.0 / options_.max_depth_m, rho_hi = 1.0 / options_.min_depth_m;
  cv::parallel_for_(cv::Range(0, n_feat), [&](const cv::Range& range) {
    std::vector<TriangulationObservation> obs;
    for (int fi = range.start; fi < range.end; ++fi) {
      const PanoFeature& f = features.features[fi];
      if (f.num_views < 2) continue;
      const CameraView* ref = nullptr;
      for (int v = 0; v < f.num_views; ++v) {
        if (features.views[f.first_view + v].cam == f.source_cam) ref = &features.views[f.first_view + v];
      }
      if (ref == nullptr) continue;
      const int k = ref->cam;
      const Vec3 b_pano = uspm_.T_pano_cam(k).linear() * ref->bearing_cam;
      obs.clear();
      const auto ref_obs = observation_from_pixel(rig_.cameras[k].camera, uspm_.T_pano_cam(k), ref->uv_px,
                                                  options_.pixel_sigma_px);
      if (!ref_obs) continue;
      obs.push_back(*ref_obs);
      for (int v = 0; v < f.num_views; ++v) {
        const int j = features.views[f.first_view + v].cam;
        if (j == k) continue;
        double lo = rho_lo, hi = rho_hi;
        if (options_.range_filter) {
          try {
            const AzimuthArc arc = azimuth_arc_of_camera(uspm_.T_pano_cam(j).linear(),
                                                         rig_.cameras[j].camera.fov().horizontal_rad);
            const auto range_j = inverse_depth_hull_in_arc(b_pano, uspm_.T_pano_cam(k).translation(),
                                                           uspm_.T_pano_cam(j).translation(), arc, rho_lo, rho_hi);
            if (!range_j) continue;
            lo = range_j->min;
            hi = range_j->max;
          } catch (const std::invalid_argument&) {
            // Optical axis vertical in P: no azimuth arc, search the whole domain.
          }
        }
        FeatureMatch m;
        const int pi = rectified_pair_index(k, j);
        const bool found = pi >= 0 ? search_rectified(pairs_[pi], k, j, b_pano, lo, hi, &m)
                                   : search_raw(k, j, b_pano, ref->uv_px, lo, hi, true, &m);
        if (!found) continue;
        const auto o = observation_from_pixel(rig_.cameras[j].camera, uspm_.T_pano_cam(j), m.uv_px,
                                              options_.pixel_sigma_px);
        if (!o) continue;
        obs.push_back(*o);
        slots[static_cast<std::size_t>(fi) * n_cams + counts[fi]++] = m;
      }
      if (obs.size() < 2) {
        counts[fi] = 0;
        continue;
      }
      TriangulatedFeature& t = results[fi];
      t.feature = fi;
      t.ref_cam = k;
      t.ref_uv_px = ref->uv_px;
      t.result = triangulate(obs, options_.triangulation);
    }
  });
  for (int fi = 0; fi < n_feat; ++fi) {
    if (counts[fi] == 0) continue;
    TriangulatedFeature t = results[fi];
    t.first_match = static_cast<int>(matches->size());
    t.num_matches = counts[fi];
    for (int i = 0; i < counts[fi]; ++i) matches->push_back(slots[static_cast<std::size_t>(fi) * n_cams + i]);
    triangulated->push_back(t);
  }
}

}  // namespace sb
