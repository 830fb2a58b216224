// Deterministic, counter-based random numbers for the simulator. Every random value is a pure
// function of (seed, stream, index, lane): sample k of stream s never depends on other streams or
// on how many values were drawn before, so adding a camera never changes the IMU noise, a range of
// samples can be generated in any order or in chunks, and any sample is O(1) to reach.
//
// The algorithm is in estimator/common/counter_rng.h (shared with the estimator's tools):
//
//   mix(z):  z += 0x9E3779B97F4A7C15
//            z  = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9
//            z  = (z ^ (z >> 27)) * 0x94D049BB133111EB
//            return z ^ (z >> 31)                          (the SplitMix64 output function)
//
//   counter_hash(seed, stream, index, lane) = mix(mix(mix(mix(seed) ^ stream) ^ index) ^ lane)
//
//   uniform_open01(bits) = ((bits >> 12) + 0.5) · 2^-52   ∈ [2^-53, 1 − 2^-53]: exact, never 0 or 1
//
//   standard_normal(seed, stream, index, axis)                      (Box–Muller, cosine branch)
//     u1 = uniform_open01(counter_hash(seed, stream, index, 2·axis))
//     u2 = uniform_open01(counter_hash(seed, stream, index, 2·axis + 1))
//     return sqrt(−2·ln u1) · cos(2π·u2)
//
// The integer stream is exact on every platform. The normals go through std::log, std::sqrt and
// std::cos: sqrt is correctly rounded by IEEE 754; log and cos are within 1 ulp in glibc (the
// Debian 12 target), so other C libraries may differ in the last bit, never more. No standard
// library distribution (std::normal_distribution differs between libstdc++ and libc++) is used.
//
// Stream ids. One stream per sensor, all keyed by the same scenario seed; `index` is the sample
// (or frame) number, `axis` separates the values drawn for one sample:
//   kStreamGyro  = 1    gyroscope:     axis 0–2 white noise x, y, z; axis 3–5 bias random walk
//   kStreamAccel = 2    accelerometer: axis 0–2 white noise x, y, z; axis 3–5 bias random walk
//   10–99               other simulator randomness (kStreamLandmarks = 10: map generation,
//                       kStreamCalibrationPerturbation = 11: perturbed calibration,
//                       kStreamFrameJitter = 12: frame-time jitter, index = frame number,
//                       axis = camera)
//   100 + k             camera k (k < 100): pixel / image noise, index = frame number, axis free
//                       for the camera's own layout (e.g. 2·feature + coordinate)
#pragma once

#include <cstdint>

#include "spherebench/core/common/counter_rng.h"

namespace sb::sim {

inline constexpr std::uint64_t kStreamGyro = 1;
inline constexpr std::uint64_t kStreamAccel = 2;
inline constexpr std::uint64_t kStreamLandmarks = 10;
inline constexpr std::uint64_t kStreamCalibrationPerturbation = 11;
inline constexpr std::uint64_t kStreamFrameJitter = 12;
inline constexpr std::uint64_t kStreamCameraBase = 100;

// The stream of camera k (0 ≤ k < 100).
constexpr std::uint64_t camera_stream(std::uint64_t k) { return kStreamCameraBase + k; }

using sb::counter_hash;
using sb::NormalStream;
using sb::splitmix64_mix;
using sb::standard_normal;
using sb::uniform_open01;

}  // namespace sb::sim
