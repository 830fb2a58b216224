// The depth filter of new features (SVO 2.0 after Vogiatzis & Hernández 2011): each seed is a
// Gaussian × Beta posterior over its inverse range ρ = 1/r (r the distance along its unit bearing
// from the reference camera centre) and its inlier ratio. A measurement z of ρ (from a match in a
// later frame) is either an inlier, z ~ N(ρ, τ²), or an outlier, uniform over the seed's initial
// inverse-range interval. Parameters: μ, σ² (the Gaussian), a, b (the Beta: a/(a+b) the expected
// inlier ratio).
//
// Conventions: inverse ranges in 1/m; τ comes from a 1 px angular error turned into inverse range
// by the law of sines (inverse_range_tau); the seed starts from the HOFA interval (paper §III-B,
// inverse_depth_range.h) or from a cross-camera triangulation.
#pragma once

#include "spherebench/core/common/types.h"
#include "spherebench/vio/panorama/inverse_depth_range.h"

namespace sb::frontend {

struct Seed {
  double mu = 0.0;          // mean inverse range, 1/m
  double sigma2 = 0.0;      // its variance, 1/m²
  double a = 10.0, b = 10.0;
  double rho_min = 0.0;     // the initial interval [rho_min, rho_max]: support of the outlier density
  double rho_max = 0.0;
  int updates = 0, failures = 0;

  double rho_range() const { return rho_max - rho_min; }
  double sigma() const;
  double inlier_ratio() const { return a / (a + b); }
};

struct DepthFilterOptions {
  double init_a = 10.0, init_b = 10.0;   // SVO's Beta prior
  double convergence_fraction = 1.0 / 200.0;  // converged when σ < fraction × interval width (SVO)

  friend bool operator==(const DepthFilterOptions&, const DepthFilterOptions&) = default;
};

// A seed spread over the interval: μ at its centre, σ = width/6 (the interval is ±3σ), SVO's
// initialisation. The interval must have max > min ≥ 0.
Seed seed_from_interval(const InverseDepthInterval& range, const DepthFilterOptions& options);

// A seed from a triangulated inverse range and its standard deviation (cross-camera
// triangulation); the interval is kept as the outlier support (widened to contain rho).
Seed seed_from_triangulation(double rho, double sigma_rho, const InverseDepthInterval& range,
                             const DepthFilterOptions& options);

// One measurement z (1/m) with inlier standard deviation tau (1/m): the Vogiatzis update of μ, σ²,
// a, b (moment matching of the Gaussian × Beta posterior).
void update_seed(double z, double tau, Seed* seed);

// A failed match: one more outlier vote (b + 1).
void record_failure(Seed* seed);

bool is_converged(const Seed& seed, const DepthFilterOptions& options);
// μ ≤ 0 (behind the camera or at infinity beyond), or μ outside twice the interval: the match
// history is inconsistent, the seed should be dropped.
bool is_diverged(const Seed& seed);

// The inverse-range standard deviation of one measurement: the ray along bearing_ref at range
// range_m from the reference camera centre, seen from a camera centre displaced by t_ref_cur (in
// the reference frame), is triangulated with its other ray turned by angle_error_rad (law of
// sines); τ_r is that range change and τ = ½(1/(r − τ_r) − 1/(r + τ_r)). +∞ (no depth
// information: skip the update) when the baseline is zero or along the ray, or when the angular
// error reaches the parallax (the turned ray no longer meets the reference ray in front, or
// r − τ_r ≤ 0).
double inverse_range_tau(const Vec3& bearing_ref, const Vec3& t_ref_cur, double range_m, double angle_error_rad);

}  // namespace sb::frontend
