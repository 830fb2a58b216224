// Helpers shared by the rig tests: loading presets, bitwise comparison of rigs and IMU models, and
// checking that an InputError names what it should (per-test temporary files: support/temp_files.h).
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/core/rig/rig_presets.h"
#include "support/temp_files.h"
#include "support/test_paths.h"

namespace sb::test {

inline Rig load_preset_rig(const std::string& name) {
  return load_kalibr_camchain(rig_preset_camchain(rigs_dir(), name));
}
inline ImuNoise load_preset_imu(const std::string& name) {
  return load_kalibr_imu(rig_preset_imu(rigs_dir(), name));
}

// Bitwise equality of doubles (distinguishes -0.0 from 0.0, unlike ==).
inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

namespace detail {
inline void compare(std::ostringstream& diff, const std::string& what, double a, double b) {
  if (!same_bits(a, b)) {
    diff.precision(17);
    diff << "  " << what << ": " << a << " vs " << b << "\n";
  }
}
inline void compare(std::ostringstream& diff, const std::string& what, const std::vector<double>& a,
                    const std::vector<double>& b) {
  if (a.size() != b.size()) {
    diff << "  " << what << ": " << a.size() << " vs " << b.size() << " values\n";
    return;
  }
  for (std::size_t i = 0; i < a.size(); ++i) compare(diff, what + "[" + std::to_string(i) + "]", a[i], b[i]);
}
}  // namespace detail

// Every field of two rigs, bit for bit; the failure message lists each difference.
inline ::testing::AssertionResult rigs_bitwise_equal(const Rig& a, const Rig& b) {
  std::ostringstream diff;
  if (a.cameras.size() != b.cameras.size()) {
    return ::testing::AssertionFailure()
           << a.cameras.size() << " vs " << b.cameras.size() << " cameras";
  }
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    const RigCamera& ca = a.cameras[i];
    const RigCamera& cb = b.cameras[i];
    const std::string c = "cam" + std::to_string(i);
    if (ca.label != cb.label) diff << "  " << c << " label: " << ca.label << " vs " << cb.label << "\n";
    if (ca.camera.model_name() != cb.camera.model_name()) {
      diff << "  " << c << " model: " << ca.camera.model_name() << " vs " << cb.camera.model_name() << "\n";
    }
    detail::compare(diff, c + " intrinsics", ca.camera.intrinsics(), cb.camera.intrinsics());
    detail::compare(diff, c + " distortion", ca.camera.distortion(), cb.camera.distortion());
    if (ca.camera.width_px() != cb.camera.width_px() || ca.camera.height_px() != cb.camera.height_px()) {
      diff << "  " << c << " resolution: " << ca.camera.width_px() << "x" << ca.camera.height_px()
           << " vs " << cb.camera.width_px() << "x" << cb.camera.height_px() << "\n";
    }
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k) {
        detail::compare(diff, c + " T_cam_imu(" + std::to_string(r) + "," + std::to_string(k) + ")",
                        ca.T_cam_imu.matrix()(r, k), cb.T_cam_imu.matrix()(r, k));
      }
    }
    detail::compare(diff, c + " timeshift_cam_imu", ca.timeshift_cam_imu_s, cb.timeshift_cam_imu_s);
    if (ca.overlaps != cb.overlaps) diff << "  " << c << " cam_overlaps differ\n";
    if (ca.line_delay_s != cb.line_delay_s) diff << "  " << c << " line_delay differs\n";
    if (ca.rostopic != cb.rostopic) {
      diff << "  " << c << " rostopic: " << ca.rostopic << " vs " << cb.rostopic << "\n";
    }
  }
  if (diff.str().empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "rigs differ:\n" << diff.str();
}

inline ::testing::AssertionResult imus_bitwise_equal(const ImuNoise& a, const ImuNoise& b) {
  std::ostringstream diff;
  detail::compare(diff, "accelerometer_noise_density", a.accel_white_mps2_per_rthz, b.accel_white_mps2_per_rthz);
  detail::compare(diff, "accelerometer_random_walk", a.accel_walk_mps3_per_rthz, b.accel_walk_mps3_per_rthz);
  detail::compare(diff, "gyroscope_noise_density", a.gyro_white_radps_per_rthz, b.gyro_white_radps_per_rthz);
  detail::compare(diff, "gyroscope_random_walk", a.gyro_walk_radps2_per_rthz, b.gyro_walk_radps2_per_rthz);
  detail::compare(diff, "update_rate", a.rate_hz, b.rate_hz);
  if (a.rostopic != b.rostopic) diff << "  rostopic: " << a.rostopic << " vs " << b.rostopic << "\n";
  if (diff.str().empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "IMU models differ:\n" << diff.str();
}

// Runs `fn`; succeeds when it throws sb::InputError whose what() contains every one of `parts`.
// The failure message always shows the full error text.
template <typename Fn>
::testing::AssertionResult throws_input_error_containing(Fn&& fn,
                                                         std::initializer_list<std::string_view> parts) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    std::string missing;
    for (std::string_view p : parts) {
      if (msg.find(p) == std::string::npos) missing += " '" + std::string(p) + "'";
    }
    if (missing.empty()) return ::testing::AssertionSuccess() << "message: " << msg;
    return ::testing::AssertionFailure() << "InputError message lacks" << missing << "\n  message: " << msg;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "expected sb::InputError, got another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "expected sb::InputError, nothing was thrown";
}

}  // namespace sb::test
