// Multi-view triangulation of one landmark from bearings seen by pose clones (the filter's
// linearisation point). Linear least squares on the rays, Σ (I − d dᵀ)(p − c) = 0, then
// Gauss–Newton on the angular residuals z − ẑ weighted by each observation's σ. Observations whose
// angular residual exceeds `outlier_sigma`·σ are dropped one at a time (worst first) and the point
// re-estimated; the result is rejected when fewer than two rays remain, when the rays' largest
// pairwise angle is below min_parallax_deg, or when the point is not in front of every ray within
// [min_depth_m, max_depth_m].
#pragma once

#include <vector>

#include "spherebench/core/common/types.h"

namespace sb::eskf {

struct Ray {
  Vec3 origin_world = Vec3::Zero();
  Mat3 R_world_cam = Mat3::Identity();
  Vec3 z_cam = Vec3::UnitZ();  // unit bearing
  double sigma_rad = 1e-3;
};

struct RayTriangulationOptions {
  double min_parallax_deg = 1.0;
  double min_depth_m = 0.1;
  double max_depth_m = 200.0;
  double outlier_sigma = 5.0;
  int iterations = 6;
};

// On success *p_world is the point and `inlier` (same size as rays) marks the rays kept.
bool triangulate_rays(const std::vector<Ray>& rays, const RayTriangulationOptions& options, Vec3* p_world,
                      std::vector<bool>* inlier, const Vec3* initial_guess = nullptr);

}  // namespace sb::eskf
