// Helpers of the evaluation tests: a smooth 3-D test trajectory with varying attitude, a
// deterministic Gaussian generator (SplitMix64 + Box–Muller, identical on every platform, unlike
// std::normal_distribution), and rigid/similarity transforms to apply to trajectories.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "spherebench/core/geometry/so3.h"
#include "spherebench/eval/trajectory.h"

namespace sb::test {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in (0, 1]: 53 random bits, never 0 (Box–Muller takes its logarithm).
  double uniform() { return static_cast<double>((next() >> 11) + 1) * 0x1.0p-53; }
  // Standard normal by Box–Muller (the second variate of each pair is kept for the next call).
  double gaussian() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * 3.14159265358979323846 * uniform();
    spare_ = r * std::sin(phi);
    have_spare_ = true;
    return r * std::cos(phi);
  }
  Vec3 gaussian3() {
    const double x = gaussian(), y = gaussian();
    return Vec3(x, y, gaussian());
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

inline Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
inline Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// A 3-D Lissajous path (about 6 × 4 × 1 m) with yaw, pitch and roll all varying: `n` poses,
// `dt_ns` apart from t = 1e9 ns.
inline std::vector<eval::StampedPose> lissajous_trajectory(int n = 401, TimeNs dt_ns = 50000000) {
  std::vector<eval::StampedPose> out;
  for (int k = 0; k < n; ++k) {
    const double t = k * static_cast<double>(dt_ns) * 1e-9;
    eval::StampedPose p;
    p.t_ns = 1000000000 + k * dt_ns;
    p.T_world_body.translation() = Vec3(3.0 * std::cos(0.5 * t), 2.0 * std::sin(0.7 * t), 1.0 + 0.5 * std::sin(0.3 * t));
    p.T_world_body.linear() = rot_z(0.4 * t) * rot_y(0.2 * std::sin(t)) * rot_x(0.1 * std::cos(0.5 * t));
    out.push_back(p);
  }
  return out;
}

// p ↦ s·R·p + t and R_world_body ↦ R·R_world_body on every pose.
inline std::vector<eval::StampedPose> transformed(const std::vector<eval::StampedPose>& poses, const Mat3& R,
                                                  const Vec3& t, double scale = 1.0) {
  std::vector<eval::StampedPose> out = poses;
  for (eval::StampedPose& p : out) {
    p.T_world_body.translation() = scale * (R * p.T_world_body.translation()) + t;
    p.T_world_body.linear() = R * p.T_world_body.linear();
  }
  return out;
}

// Largest absolute entry of A − B.
inline double max_abs_diff(const Mat3& A, const Mat3& B) { return (A - B).cwiseAbs().maxCoeff(); }

}  // namespace sb::test
