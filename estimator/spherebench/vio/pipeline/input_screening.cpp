#include "spherebench/vio/pipeline/input_screening.h"

#include <cmath>

#include <opencv2/core.hpp>

namespace sb::vio {

ImageContent screen_image(const cv::Mat& gray8, double min_mid_tone_fraction) {
  if (min_mid_tone_fraction <= 0.0 || gray8.empty()) return ImageContent::usable;
  cv::Mat mid;
  cv::inRange(gray8, cv::Scalar(4), cv::Scalar(251), mid);
  const double fraction = static_cast<double>(cv::countNonZero(mid)) / static_cast<double>(gray8.total());
  if (fraction >= min_mid_tone_fraction) return ImageContent::usable;
  return cv::mean(gray8)[0] < 128.0 ? ImageContent::black : ImageContent::saturated;
}

ImuSaturation remove_saturated_imu(std::vector<ImuSample>* imu, double gyro_range_radps, double accel_range_mps2) {
  ImuSaturation out;
  if (gyro_range_radps <= 0.0 && accel_range_mps2 <= 0.0) return out;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < imu->size(); ++i) {
    const ImuSample& s = (*imu)[i];
    const bool gyro = gyro_range_radps > 0.0 && s.gyro_radps.cwiseAbs().maxCoeff() >= gyro_range_radps;
    const bool accel = accel_range_mps2 > 0.0 && s.accel_mps2.cwiseAbs().maxCoeff() >= accel_range_mps2;
    if (gyro || accel) {
      if (out.samples++ == 0) out.first_t_ns = s.t_ns;
      continue;
    }
    (*imu)[kept++] = s;
  }
  imu->resize(kept);
  return out;
}

}  // namespace sb::vio
