// Adaptive inverse-depth range of a new feature: the inverse depths for which the point would lie
// inside another camera's horizontal field of view (Sphere-VIO, HOFA, eqs. tan_theta and
// fov_constraint).
//
// Conventions: T_a_b maps b-coordinates into a; P is the panorama frame on the rig, +y down,
// azimuth θ = atan2(x, z) about the P y-axis (eq. spherical_angles). A feature seen by camera k
// has unit bearing bearing_pano = R_pano_camk · bearing_camk; at inverse depth ρ (1/m, depth along
// that bearing) the point is X(ρ) = p_pano_camk + bearing_pano/ρ. Seen from camera j's centre its
// direction is proportional to w(ρ) = bearing_pano + ρ·(p_pano_camk − p_pano_camj) (we multiplied
// X − p_pano_camj by ρ > 0, which keeps the direction) and its azimuth is ψ(ρ) = atan2(w_x, w_z).
// Eq. tan_theta writes the same with camera j at the panorama origin: it is ours with
// p_pano_camj = 0; we use camera j's own centre, which is exact. Eq. fov_constraint then compares
// tan ψ with the tangents of the FOV limits, which is only valid while everything stays inside
// ±90° of the z-axis (tan has period π: a point behind the camera passes, and an arc straddling
// ±180° is inverted). We implement the intent with angular intervals instead — no tangents: the
// horizontal part of w moves along a straight line as ρ grows, so ψ is monotone in ρ and crosses
// each arc boundary at most once, where cross(e_Θ, w(ρ)) = 0 is linear in ρ. The result is exact,
// in closed form. Directions with no horizontal part (straight up or down in P, or the point at
// camera j's centre) have no azimuth: they are outside every arc except the full circle.
#pragma once

#include <optional>
#include <vector>

#include "spherebench/core/common/types.h"

namespace sb {

// A horizontal field of view as an arc of azimuths in P: every azimuth ψ with
// |wrap(ψ − centre_rad)| ≤ half_width_rad. half_width_rad may exceed π/2; at π (or more) the arc is
// the full circle and every direction, vertical ones included, is inside.
struct AzimuthArc {
  double centre_rad = 0.0;
  double half_width_rad = 0.0;
};

// A closed interval of inverse depths [min, max] (1/m; 0 means infinity).
struct InverseDepthInterval {
  double min = 0.0;
  double max = 0.0;

  double length() const { return max - min; }
  bool contains(double rho) const { return rho >= min && rho <= max; }
};

// ---- Small pieces of the math, exposed so they can be tested on their own. ----

// Angle wrapped to (−π, π].
double wrap_angle(double angle_rad);

// Azimuth in P of a direction: atan2(x, z). Meaningless (0) for a vertical direction.
double azimuth(const Vec3& v_pano);

// The horizontal part of a direction as a 2-D vector (z, x): its polar angle is the azimuth.
Vec2 horizontal_part(const Vec3& v_pano);

// The 2-D unit vector (cos θ, sin θ) of azimuth θ, in the same (z, x) coordinates.
Vec2 azimuth_direction(double azimuth_rad);

// True when the arc covers the whole circle (half-width ≥ π).
bool is_full_circle(const AzimuthArc& arc);

// Wrap-safe, closed test: |wrap(ψ − centre)| ≤ half-width, or the arc is the full circle.
bool azimuth_in_arc(double azimuth_rad, const AzimuthArc& arc);

// Whether a 3-D direction in P lies inside the arc. A direction whose horizontal part is
// negligible against its norm (≤ 1e-12 of it: straight up or down in P), or the zero vector, has no
// azimuth and is outside unless the arc is the full circle.
bool direction_in_arc(const Vec3& v_pano, const AzimuthArc& arc);

// w(ρ) = bearing_pano + ρ·(p_pano_camk − p_pano_camj): proportional (factor ρ > 0) to the direction
// from camera j's centre to the point at inverse depth ρ along camera k's bearing.
Vec3 direction_from_camj(const Vec3& bearing_pano, const Vec3& p_pano_camk, const Vec3& p_pano_camj,
                         double inv_depth);

// The ρ at which the 2-D line w(ρ) = w0 + ρ·dw meets the ray of unit direction e (not the opposite
// ray): the root of cross(e, w0) + ρ·cross(e, dw) = 0, kept only if dot(e, w(ρ)) > 0. Empty when
// the line is parallel to the ray or meets only the opposite ray. ρ may be any real number.
std::optional<double> ray_crossing(const Vec2& e, const Vec2& w0, const Vec2& dw);

// ---- The range. ----

// The set of inverse depths ρ in [inv_depth_min, inv_depth_max] for which the point
// X(ρ) = p_pano_camk + bearing_pano/ρ lies inside camera j's azimuth arc seen from camera j's
// centre, as sorted, disjoint, closed intervals. bearing_pano must be a unit vector (so that ρ is
// the inverse depth along it); 0 ≤ inv_depth_min ≤ inv_depth_max, finite; otherwise
// std::invalid_argument.
//
// The result is empty, one interval, or two. Two happen only when the arc is wider than π: over
// ρ ≥ 0 the azimuth sweeps monotonically through less than π (from bearing_pano's azimuth towards
// the baseline's), so it can enter and leave the arc's complement — then narrower than π — and be
// inside before and after it. An arc of width ≤ π is convex in azimuth and the sweep meets it in
// one piece.
//
// Degenerate cases: zero horizontal baseline — ψ is constant, so the result is all of the domain
// or nothing. Horizontal baseline along the horizontal bearing — ψ is constant too; against it, the
// line passes through the origin: ψ is constant on each side of the ρ where the point's horizontal
// direction from camera j vanishes and flips by π there. Vertical directions follow
// direction_in_arc. Intervals are the closures of
// the pieces found inside: an endpoint may be a boundary point (on an arc edge, or the isolated
// point where the direction is undefined), and isolated single points are not reported, except when
// the domain itself is a single point. Split points closer than 1e-12 of the domain's width are
// merged (rounding level), so no piece narrower than that is resolved.
std::vector<InverseDepthInterval> inverse_depth_ranges_in_arc(
    const Vec3& bearing_pano, const Vec3& p_pano_camk, const Vec3& p_pano_camj,
    const AzimuthArc& arc_camj, double inv_depth_min, double inv_depth_max);

// Smallest interval containing all of `ranges` (assumed sorted, as returned above); empty when
// `ranges` is.
std::optional<InverseDepthInterval> hull(const std::vector<InverseDepthInterval>& ranges);

// hull(inverse_depth_ranges_in_arc(...)): one [min, max] search range, as eq. fov_constraint gives.
std::optional<InverseDepthInterval> inverse_depth_hull_in_arc(
    const Vec3& bearing_pano, const Vec3& p_pano_camk, const Vec3& p_pano_camj,
    const AzimuthArc& arc_camj, double inv_depth_min, double inv_depth_max);

// Camera j's horizontal field of view as an azimuth arc in P, as the paper takes it from the
// camera: centre = azimuth of R_pano_camj·(0, 0, 1) (the optical axis), half-width =
// horizontal_fov_rad/2 capped at π. horizontal_fov_rad is the full extent (> 0, may exceed π for
// fisheyes). Throws std::invalid_argument for a non-positive or non-finite FOV, or an optical axis
// vertical in P (no azimuth).
AzimuthArc azimuth_arc_of_camera(const Mat3& R_pano_camj, double horizontal_fov_rad);

}  // namespace sb
