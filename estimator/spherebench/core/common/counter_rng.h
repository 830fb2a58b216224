// Deterministic, counter-based random numbers (the simulator's noise, the filter tests' and the
// `vio --truth-features` pixel noise). Every random value is a pure
// function of (seed, stream, index, lane): sample k of stream s never depends on other streams or
// on how many values were drawn before, so adding a camera never changes the IMU noise, a range of
// samples can be generated in any order or in chunks, and any sample is O(1) to reach.
//
// The exact algorithm (all arithmetic on uint64 wraps modulo 2^64):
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
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace sb {

constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// 64 random bits for (seed, stream, index, lane).
constexpr std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                                     std::uint64_t lane) {
  std::uint64_t h = splitmix64_mix(seed);
  h = splitmix64_mix(h ^ stream);
  h = splitmix64_mix(h ^ index);
  return splitmix64_mix(h ^ lane);
}

// The top 52 bits as a double in the open interval (0, 1): k + 0.5 needs 53 significant bits, so
// the value is exact (with 53 bits, 2^53 − 0.5 would round up to 1).
constexpr double uniform_open01(std::uint64_t bits) {
  return (static_cast<double>(bits >> 12) + 0.5) * 0x1p-52;
}

// One N(0, 1) value for (seed, stream, index, axis); see the header comment for the algorithm.
inline double standard_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                              std::uint64_t axis) {
  const double u1 = uniform_open01(counter_hash(seed, stream, index, 2 * axis));
  const double u2 = uniform_open01(counter_hash(seed, stream, index, 2 * axis + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// A (seed, stream) pair bound once:
// normal(index, axis) == standard_normal(seed, stream, index, axis).
class NormalStream {
 public:
  constexpr NormalStream(std::uint64_t seed, std::uint64_t stream) : seed_(seed), stream_(stream) {}
  double operator()(std::uint64_t index, std::uint64_t axis) const {
    return standard_normal(seed_, stream_, index, axis);
  }
  constexpr std::uint64_t seed() const { return seed_; }
  constexpr std::uint64_t stream() const { return stream_; }

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
};

}  // namespace sb
