// A seeded random rig for truth matrices: rigs nobody tuned the estimator on. The rig is a pure
// function of the spec (counter-based draws, core/common/counter_rng.h), so a seed names a rig
// on every machine.
//
// Each camera draws, independently:
//   model       one of the eight in kRandomRigModels, uniformly, with parameters drawn in ranges
//               like those of real calibrations (distortion redrawn until the projection is
//               one-to-one across the image, see below);
//   field       the horizontal field of view from the model's range (e.g. 60–110° for a pinhole,
//               150–250° for a double sphere, never beyond 95 % of the model's domain); the
//               focal length makes the image's width span it: f = (w/2) / r₁(fov/2), r₁ the
//               model's image radius at unit focal length; fy = fx, the principal point within
//               2 % of the image centre;
//   resolution  width uniform in [min_width_px, max_width_px] (a multiple of 8), height 3/4 of it
//               for the pinholes, 3/4 or equal to it for the fisheyes;
//   attitude    optical axis at yaw U[0°, 360°) and pitch straight up (+90°, probability 1/6),
//               straight down (−90°, 1/6) or U[−90°, 90°]; roll about the axis U[−180°, 180°);
//               image-down is world-down projected onto the image plane before the roll (for an
//               axis straight up or down: the yaw direction, pointing back);
//   position    uniform in a ball of radius R about the IMU, R log-uniform in
//               [min_baseline_m, max_baseline_m / 2], each camera redrawn until it is at least
//               min_baseline_m from every other, so every baseline lies in
//               [min_baseline_m, max_baseline_m].
// The camera count is uniform in [min_cameras, max_cameras]. Labels cam0 … camN−1, no time shift,
// global shutter.
// One-to-one check: along 16 azimuths, from the axis outwards in 0.25° steps up to the model's
// domain, the image radius must grow strictly until the ray leaves the image, and every pixel
// reached must lift back to its ray within 1e-9 rad; for the pinholes every corner and edge
// middle must lift too (no black border). A distortion that fails is redrawn (up to 32 times,
// then dropped).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "spherebench/core/rig/rig.h"

namespace sb {

// Kalibr camera_model-distortion_model names, as Camera::model_name() reports them.
inline constexpr std::array<std::string_view, 8> kRandomRigModels = {
    "pinhole-none", "pinhole-radtan", "pinhole-equi", "pinhole-fov",
    "omni-none",    "omni-radtan",    "ds-none",      "eucm-none"};

struct RandomRigSpec {
  std::uint64_t seed = 1;
  int min_cameras = 1, max_cameras = 6;             // 1 ≤ min ≤ max ≤ 16
  double min_baseline_m = 0.03;                     // > 0
  double max_baseline_m = 0.5;                      // ≥ 2 × min_baseline_m
  int min_width_px = 320, max_width_px = 1280;      // 64 ≤ min ≤ max ≤ 4096

  friend bool operator==(const RandomRigSpec&, const RandomRigSpec&) = default;
};

// InputError naming the field ("random rig: max_cameras: expected …") for a spec out of range.
Rig make_random_rig(const RandomRigSpec& spec);

// The one-to-one check above: whether the camera's image lifts onto its rays without a fold and,
// with `whole_image`, every pixel lifts (a perspective lens has no unliftable border: a camera
// model's domain ends where a radial distortion folds, which would leave such a lens black corners).
bool lens_is_one_to_one(const Camera& camera, bool whole_image);

}  // namespace sb
