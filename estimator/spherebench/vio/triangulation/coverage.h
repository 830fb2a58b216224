// Static triangulation coverage of a rig (the Sphere-VIO paper's coverage figure): for directions
// on the sphere around the body origin, whether a point depth_m away along the direction can be
// triangulated across the rig's cameras — it projects into the images of at least two of them and
// the project's triangulator (triangulate.h) accepts their exact pixels with its parallax gate —
// and the depth σ it predicts there from pixel_sigma_px through each camera's own Jacobian.
//
// Frames: the rig frame R has its z axis up and its x axis along cam0's optical axis projected on
// the horizontal plane; "up" is the opposite of the mean of the cameras' image-down (y) axes in the
// body (all shipped rigs mount their cameras upright), or CoverageOptions::up_body when given.
// Directions are azimuth (about up, from x towards y, in [−180°, 180°)) and elevation (from the
// horizontal plane, in [−90°, 90°]). The sphere grid is equirectangular: columns of cell_deg in
// azimuth, rows of cell_deg in elevation from +90° down, each direction at its cell's centre;
// fractions of the sphere weight each cell by its solid angle. The horizontal circle is sampled
// every horizon_step_deg at elevation 0.
//
// Deterministic; each direction allocates nothing (fixed-size observations).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/triangulation/triangulate.h"

namespace sb {

struct CoverageOptions {
  double depth_m = 3.0;               // of the points, from the body origin
  double pixel_sigma_px = 1.0;        // feature noise, through each camera's Jacobian
  double min_parallax_deg = 0.1;      // the triangulator's parallax gate (the filter uses 1°)
  double cell_deg = 1.0;              // sphere grid cell; 180 / cell_deg must be an integer
  double horizon_step_deg = 0.1;      // horizontal-circle sampling; 360 / step must be an integer
  std::optional<Vec3> up_body;        // default: from the cameras' image-down axes
};

struct CoverageMap {
  int width = 0, height = 0;           // cells in azimuth and elevation (row 0 at +90°)
  std::vector<float> depth_sigma_m;    // per cell, row-major; NaN where not triangulated
  std::vector<std::uint8_t> cameras_seeing;  // per cell: how many cameras see the point
  double sphere_fraction = 0.0;        // of the solid angle triangulated
  double sphere_seen_fraction = 0.0;   // of the solid angle seen by at least one camera
  double horizon_fraction = 0.0;       // of the horizontal circle triangulated
  double horizon_median_depth_sigma_m = 0.0;  // over the triangulated horizon samples (NaN: none)
  // Camera pairs: the solid-angle fraction both see (diagonal: each camera alone), and the
  // horizon both see in degrees.
  Eigen::MatrixXd overlap_sphere;
  Eigen::MatrixXd overlap_horizon_deg;
  Mat3 R_body_rig = Mat3::Identity();  // the rig frame's axes in the body
};

// One direction (rig frame, unit): the cameras that see the point, whether it is triangulated, and
// the predicted depth σ (NaN when not).
struct CoveragePoint {
  int cameras_seeing = 0;
  bool triangulated = false;
  double depth_sigma_m = 0.0;
};
CoveragePoint coverage_at(const Rig& rig, const Mat3& R_body_rig, const Vec3& direction_rig,
                          const CoverageOptions& options);

// The rig frame's axes in the body (columns x, y, z = forward, left, up); InputError when cam0's
// axis is vertical or the cameras' down axes cancel out (then give up_body).
Mat3 coverage_rig_frame(const Rig& rig, const std::optional<Vec3>& up_body);

// InputError for options out of range (depth ≤ 0, σ ≤ 0, grid steps not dividing 180° / 360°).
CoverageMap compute_coverage(const Rig& rig, const CoverageOptions& options);

// The unit direction (rig frame) of azimuth and elevation in radians.
Vec3 coverage_direction(double azimuth_rad, double elevation_rad);

}  // namespace sb
