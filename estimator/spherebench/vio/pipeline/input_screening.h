// Screening a recording's inputs before they reach the estimator, with what was found counted:
// camera images that carry no texture (black or saturated frames: a covered lens, a flash, a
// failed exposure) and IMU readings at the sensor's range (saturated; the true value is unknown).
// The policy (config/estimator_config.h InputsConfig): a screened-out image is absent from its
// frame (the front-end goes on with the other cameras); a saturated IMU sample (its true reading
// is unknown, and using the clipped value turns the estimate by the clipped rate) is removed, so
// that the filter bridges it as an IMU gap with its covariance grown (eskf.max_imu_gap_s and the
// gap noise), and counted.
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

#include "spherebench/core/common/measurements.h"

namespace sb::vio {

enum class ImageContent { usable, black, saturated };

// An 8-bit gray image with fewer than min_mid_tone_fraction of its pixels in [4, 251] is black
// (mean < 128) or saturated (mean ≥ 128); with min_mid_tone_fraction 0, every image is usable.
ImageContent screen_image(const cv::Mat& gray8, double min_mid_tone_fraction);

struct ImuSaturation {
  long samples = 0;       // readings with any axis at or beyond its range
  TimeNs first_t_ns = 0;  // the first of them
};
// Removes the samples with any axis at or beyond its range; ranges ≤ 0 are unknown and not checked.
ImuSaturation remove_saturated_imu(std::vector<ImuSample>* imu, double gyro_range_radps, double accel_range_mps2);

}  // namespace sb::vio
