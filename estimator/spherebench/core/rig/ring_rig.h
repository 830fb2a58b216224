// A parametric rig for what-if studies: `cameras` identical equidistant fisheyes (Kannala–Brandt
// with zero distortion, r = f·θ) on a horizontal ring around the body z axis (up), camera k at
// yaw k·yaw_spacing_deg from body x, radius_m out along its yaw, its optical axis tilted tilt_deg
// above the horizon and its image upright (image-down towards −z). f is chosen so that the image's
// width spans fov_deg horizontally: f = (width_px / 2) / (fov_deg / 2 in rad), centre at the
// image centre. Labels cam0 … camN−1, no time shift.
#pragma once

#include "spherebench/core/rig/rig.h"

namespace sb {

struct RingRigSpec {
  int cameras = 4;                // [1, 16]
  double yaw_spacing_deg = 90.0;  // (0, 360]
  double tilt_deg = 0.0;          // (−90, 90)
  double fov_deg = 200.0;         // (0, 360)
  double radius_m = 0.05;         // ≥ 0
  int width_px = 640, height_px = 480;  // [16, 8192]

  friend bool operator==(const RingRigSpec&, const RingRigSpec&) = default;
};

// InputError naming the field for a spec out of range.
Rig make_ring_rig(const RingRigSpec& spec);

}  // namespace sb
