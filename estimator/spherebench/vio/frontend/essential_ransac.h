// Outlier rejection for two views of one camera by RANSAC on the essential matrix, fitted on unit
// bearings (Camera::unproject) rather than on normalised image points, so that it holds for any
// field of view, beyond 180 degrees included (a bearing with z <= 0 has no normalised point).
//
// Model: bearing_cur^T E bearing_prev = 0, E = [t]x R. A hypothesis is the linear 8-point fit
// (the null vector of the 8 x 9 system, from the 9 x 9 normal matrix), projected onto the
// essential matrices (singular values 1, 1, 0). A pair is an inlier when both bearings lie within
// `threshold_rad` of the epipolar plane the other one defines: asin(|b . E a| / |E a|) and
// asin(|a . E^T b| / |E^T b|). The iteration count adapts to the best inlier ratio for
// `confidence`; the best set is refitted on all its inliers once (kept if it holds no fewer).
// Under pure rotation E is any [t]x R: the fit picks one of that family, which still separates
// pairs that do not follow R from those that do, within the threshold.
//
// Deterministic: samples are drawn from the caller's std::mt19937 (its sequence is fixed by the
// standard) by index modulo n, ties in the inlier count keep the earlier hypothesis.
#pragma once

#include <cstdint>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "spherebench/core/common/types.h"

namespace sb::frontend {

struct EssentialRansacOptions {
  double threshold_rad = 0.25 * std::numbers::pi / 180.0;  // KltOptions::ransac_angle_deg's default
  double confidence = 0.999;
  int max_iterations = 200;
  // Below this many pairs no consensus is meaningful: every pair is kept (inlier).
  int min_points = 10;
};

struct EssentialRansacResult {
  int inliers = 0;
  int iterations = 0;
  bool ran = false;  // false: fewer than min_points pairs, all kept
  Mat3 E = Mat3::Zero();
};

// `prev[i]` and `cur[i]` are unit bearings of pair i; `inlier` is resized to their count and set
// to 1 for inliers. Allocates nothing beyond `inlier`'s growth.
EssentialRansacResult essential_ransac(std::span<const Vec3> prev, std::span<const Vec3> cur,
                                       const EssentialRansacOptions& options, std::mt19937& rng,
                                       std::vector<std::uint8_t>* inlier);

// The angular residual of one pair under E (radians): the larger of the two bearings' angles to
// the epipolar plane of the other.
double epipolar_angle_rad(const Mat3& E, const Vec3& prev, const Vec3& cur);

}  // namespace sb::frontend
