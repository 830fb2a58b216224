#include "spherebench/vio/panorama/inverse_depth_range.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sb {
namespace {

constexpr double kPi = std::numbers::pi;

// A horizontal part at most this fraction of the 3-D norm counts as vertical (no azimuth).
constexpr double kVerticalRatio = 1e-12;

// Split points closer than this fraction of the domain's width are one split point.
constexpr double kSplitMergeFraction = 1e-12;

// 2-D cross product a × b (z-component), in the (z, x) coordinates of horizontal_part.
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("inverse_depth_ranges_in_arc: " + what);
}

}  // namespace

double wrap_angle(double angle_rad) {
  double r = std::remainder(angle_rad, 2.0 * kPi);  // [−π, π]
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

double azimuth(const Vec3& v_pano) { return std::atan2(v_pano.x(), v_pano.z()); }

Vec2 horizontal_part(const Vec3& v_pano) { return Vec2(v_pano.z(), v_pano.x()); }

Vec2 azimuth_direction(double azimuth_rad) {
  return Vec2(std::cos(azimuth_rad), std::sin(azimuth_rad));
}

bool is_full_circle(const AzimuthArc& arc) { return arc.half_width_rad >= kPi; }

bool azimuth_in_arc(double azimuth_rad, const AzimuthArc& arc) {
  if (is_full_circle(arc)) return true;
  return std::abs(wrap_angle(azimuth_rad - arc.centre_rad)) <= arc.half_width_rad;
}

bool direction_in_arc(const Vec3& v_pano, const AzimuthArc& arc) {
  if (is_full_circle(arc)) return true;
  const double horizontal = horizontal_part(v_pano).norm();
  if (!(horizontal > kVerticalRatio * v_pano.norm())) return false;  // vertical or zero
  return azimuth_in_arc(azimuth(v_pano), arc);
}

Vec3 direction_from_camj(const Vec3& bearing_pano, const Vec3& p_pano_camk, const Vec3& p_pano_camj,
                         double inv_depth) {
  return bearing_pano + inv_depth * (p_pano_camk - p_pano_camj);
}

std::optional<double> ray_crossing(const Vec2& e, const Vec2& w0, const Vec2& dw) {
  const double c_dw = cross2(e, dw);
  if (c_dw == 0.0) return std::nullopt;  // the line runs parallel to the ray's line
  const double rho = -cross2(e, w0) / c_dw;
  if (!std::isfinite(rho)) return std::nullopt;
  if (!(e.dot(w0 + rho * dw) > 0.0)) return std::nullopt;  // the opposite ray, or the origin
  return rho;
}

std::vector<InverseDepthInterval> inverse_depth_ranges_in_arc(
    const Vec3& bearing_pano, const Vec3& p_pano_camk, const Vec3& p_pano_camj,
    const AzimuthArc& arc_camj, double inv_depth_min, double inv_depth_max) {
  require(bearing_pano.allFinite() && std::abs(bearing_pano.norm() - 1.0) <= 1e-6,
          "bearing_pano must be a finite unit vector");
  require(p_pano_camk.allFinite() && p_pano_camj.allFinite(), "camera centres must be finite");
  require(std::isfinite(arc_camj.centre_rad) && !std::isnan(arc_camj.half_width_rad) &&
              arc_camj.half_width_rad >= 0.0,
          "arc needs a finite centre and a half-width >= 0");
  require(std::isfinite(inv_depth_min) && std::isfinite(inv_depth_max) && inv_depth_min >= 0.0 &&
              inv_depth_max >= inv_depth_min,
          "inverse-depth domain needs 0 <= inv_depth_min <= inv_depth_max, finite; got [" +
              std::to_string(inv_depth_min) + ", " + std::to_string(inv_depth_max) + "]");

  const InverseDepthInterval domain{inv_depth_min, inv_depth_max};
  if (is_full_circle(arc_camj)) return {domain};

  const Vec3 baseline = p_pano_camk - p_pano_camj;
  auto inside_at = [&](double rho) {
    return direction_in_arc(direction_from_camj(bearing_pano, p_pano_camk, p_pano_camj, rho),
                            arc_camj);
  };
  if (inv_depth_min == inv_depth_max) {
    if (inside_at(inv_depth_min)) return {domain};
    return {};
  }

  // Split the domain where the classification can change: the two arc boundaries, and the ρ where
  // the horizontal part of w comes closest to the origin (where ψ jumps by π when the line passes
  // through it, and which also stands in for a crossing lost to rounding right next to it). Extra
  // split points are harmless: every piece is classified by its own midpoint.
  const Vec2 w0 = horizontal_part(bearing_pano);
  const Vec2 dw = horizontal_part(baseline);
  std::vector<double> splits{inv_depth_min, inv_depth_max};
  auto add_split = [&](double rho) {
    if (rho > inv_depth_min && rho < inv_depth_max) splits.push_back(rho);
  };
  for (double sign : {-1.0, 1.0}) {
    const double boundary = arc_camj.centre_rad + sign * arc_camj.half_width_rad;
    if (const auto rho = ray_crossing(azimuth_direction(boundary), w0, dw)) add_split(*rho);
  }
  const double dw2 = dw.squaredNorm();
  if (dw2 > 0.0) add_split(-w0.dot(dw) / dw2);
  std::sort(splits.begin(), splits.end());
  // Split points closer than rounding apart (the same crossing found twice, or a crossing next to
  // the closest approach) would leave a sliver whose midpoint classification is noise: merge them.
  const double merge = kSplitMergeFraction * (inv_depth_max - inv_depth_min);
  std::vector<double> kept{splits.front()};
  for (std::size_t i = 1; i < splits.size(); ++i) {
    if (splits[i] - kept.back() > merge) {
      kept.push_back(splits[i]);
    } else if (i + 1 == splits.size()) {
      kept.back() = splits[i];  // the domain end stays exact (never replaces min: merge < width)
    }
  }
  splits = std::move(kept);

  std::vector<InverseDepthInterval> out;
  for (std::size_t i = 0; i + 1 < splits.size(); ++i) {
    const double a = splits[i], b = splits[i + 1];
    if (!inside_at(0.5 * (a + b))) continue;
    if (!out.empty() && out.back().max == a) {
      out.back().max = b;  // adjacent pieces inside: one interval
    } else {
      out.push_back({a, b});
    }
  }
  return out;
}

std::optional<InverseDepthInterval> hull(const std::vector<InverseDepthInterval>& ranges) {
  if (ranges.empty()) return std::nullopt;
  return InverseDepthInterval{ranges.front().min, ranges.back().max};
}

std::optional<InverseDepthInterval> inverse_depth_hull_in_arc(
    const Vec3& bearing_pano, const Vec3& p_pano_camk, const Vec3& p_pano_camj,
    const AzimuthArc& arc_camj, double inv_depth_min, double inv_depth_max) {
  return hull(inverse_depth_ranges_in_arc(bearing_pano, p_pano_camk, p_pano_camj, arc_camj,
                                          inv_depth_min, inv_depth_max));
}

AzimuthArc azimuth_arc_of_camera(const Mat3& R_pano_camj, double horizontal_fov_rad) {
  if (!(std::isfinite(horizontal_fov_rad) && horizontal_fov_rad > 0.0)) {
    throw std::invalid_argument("azimuth_arc_of_camera: horizontal_fov_rad must be > 0 and finite");
  }
  const Vec3 axis_pano = R_pano_camj * Vec3::UnitZ();
  if (!(horizontal_part(axis_pano).norm() > kVerticalRatio * axis_pano.norm())) {
    throw std::invalid_argument(
        "azimuth_arc_of_camera: the optical axis is vertical in P and has no azimuth");
  }
  return AzimuthArc{azimuth(axis_pano), std::min(0.5 * horizontal_fov_rad, kPi)};
}

}  // namespace sb
