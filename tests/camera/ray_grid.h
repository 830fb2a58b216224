// Grids of rays and the pixels they land on, for comparing camera models with references.
#pragma once

#include <cmath>
#include <numbers>

#include "spherebench/core/common/types.h"

namespace sb::test {

// Unit ray at off-axis angle theta and azimuth psi (camera frame: z along the optical axis).
inline Vec3 ray(double theta, double psi) {
  return Vec3(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
}

// Rings of rays from the optical axis out to theta_max (inclusive), `azimuths` per ring, every
// other ring turned by half a step; fn(ray, theta, index) with a running index.
template <typename Fn>
void for_each_ray(double theta_max, int rings, int azimuths, Fn fn) {
  int index = 0;
  for (int i = 0; i <= rings; ++i) {
    const double theta = theta_max * i / rings;
    for (int j = 0; j < (i == 0 ? 1 : azimuths); ++j) {
      const double psi = 2.0 * std::numbers::pi * (j + 0.5 * (i % 2)) / azimuths;
      fn(ray(theta, psi), theta, index++);
    }
  }
}

// The largest off-axis angle for which `valid(ray)` holds on every one of 16 azimuths, by
// bisection on [0, π] to 1e-12 rad. `valid` must hold on the axis and fail beyond its limit.
template <typename Valid>
double domain_limit_rad(Valid valid) {
  auto all = [&](double theta) {
    for (int j = 0; j < 16; ++j) {
      if (!valid(ray(theta, 2.0 * std::numbers::pi * j / 16))) return false;
    }
    return true;
  };
  if (all(std::numbers::pi)) return std::numbers::pi;
  double lo = 0.0, hi = std::numbers::pi;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (all(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace sb::test
