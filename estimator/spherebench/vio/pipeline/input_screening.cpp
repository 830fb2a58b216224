#include "spherebench/vio/pipeline/input_screening.h"

#include <cmath>
#include <ostream>
#include <utility>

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

int min_cameras_per_frame(int n_cameras) { return (n_cameras + 1) / 2; }

std::vector<std::string> camera_labels(const Rig& rig) {
  std::vector<std::string> labels;
  for (const RigCamera& c : rig.cameras) labels.push_back(c.label);
  return labels;
}

FrameScreening::FrameScreening(EurocFrames& frames, double min_mid_tone_fraction, std::string who,
                               std::vector<std::string> labels)
    : frames_(frames),
      min_mid_tone_fraction_(min_mid_tone_fraction),
      who_(std::move(who)),
      labels_(std::move(labels)),
      screened_(frames.size(), 0),
      black_(static_cast<std::size_t>(frames.num_cameras()), 0),
      saturated_(static_cast<std::size_t>(frames.num_cameras()), 0) {}

void FrameScreening::load(std::size_t frame, std::vector<cv::Mat>& images, std::ostream& warnings) {
  frames_.load(frame, images);
  for (int k = 0; k < frames_.num_cameras(); ++k) {
    cv::Mat& img = images[static_cast<std::size_t>(k)];
    const ImageContent c = screen_image(img, min_mid_tone_fraction_);
    if (c == ImageContent::usable) continue;
    if (!screened_[frame]) {
      ++(c == ImageContent::black ? black_ : saturated_)[static_cast<std::size_t>(k)];
      warnings << who_ << ": warning: " << frames_.image_file(frame, k).string() << ": "
               << (c == ImageContent::black ? "black" : "saturated")
               << " image (fewer than inputs.min_mid_tone_fraction of its pixels at mid tones); " << label(k)
               << " is absent from this frame\n";
    }
    img.release();
  }
  screened_[frame] = 1;
}

std::string FrameScreening::label(int cam) const {
  const auto k = static_cast<std::size_t>(cam);
  return k < labels_.size() ? labels_[k] : "cam" + std::to_string(cam);
}

std::vector<CameraInputCounts> FrameScreening::counts() const {
  std::vector<CameraInputCounts> out(static_cast<std::size_t>(frames_.num_cameras()));
  for (int k = 0; k < frames_.num_cameras(); ++k) {
    CameraInputCounts& c = out[static_cast<std::size_t>(k)];
    c.label = label(k);
    c.rows_listed = static_cast<long>(frames_.stream(k).rows_listed());
    c.missing_files = static_cast<long>(frames_.stream(k).missing_files());
    c.absent_frames = static_cast<long>(frames_.absent(k));
    c.black_frames = black_[static_cast<std::size_t>(k)];
    c.saturated_frames = saturated_[static_cast<std::size_t>(k)];
  }
  return out;
}

std::vector<std::string> format_camera_counts(const std::vector<CameraInputCounts>& counts) {
  std::vector<std::string> parts;
  for (const CameraInputCounts& c : counts) {
    std::vector<std::string> cam;
    if (c.missing_files > 0) cam.push_back(std::to_string(c.missing_files) + " missing files");
    if (c.absent_frames > 0) cam.push_back(std::to_string(c.absent_frames) + " frames absent");
    if (c.black_frames > 0) cam.push_back(std::to_string(c.black_frames) + " black");
    if (c.saturated_frames > 0) cam.push_back(std::to_string(c.saturated_frames) + " saturated");
    if (cam.empty()) continue;
    std::string p = c.label + ":";
    for (std::size_t i = 0; i < cam.size(); ++i) p += (i ? ", " : " ") + cam[i];
    parts.push_back(p);
  }
  return parts;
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
