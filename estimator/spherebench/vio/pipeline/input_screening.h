// Screening a recording's inputs before they reach the estimator, with what was found counted:
// camera images that carry no texture (black or saturated frames: a covered lens, a flash, a
// failed exposure) and IMU readings at the sensor's range (saturated; the true value is unknown).
// The policy (config/estimator_config.h InputsConfig): a screened-out image is absent from its
// frame (the front-end goes on with the other cameras); a saturated IMU sample (its true reading
// is unknown, and using the clipped value turns the estimate by the clipped rate) is removed, so
// that the filter bridges it as an IMU gap with its covariance grown (eskf.max_imu_gap_s and the
// gap noise), and counted.
// The camera policy of the image modes (vio, track): a frame goes on when at least half of the
// rig's cameras have an image there (min_cameras_per_frame); FrameScreening loads frames through
// EurocFrames, screens their images and counts, per camera, what the recording held and lacked.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "spherebench/core/common/measurements.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/rig.h"

namespace sb::vio {

enum class ImageContent { usable, black, saturated };

// An 8-bit gray image with fewer than min_mid_tone_fraction of its pixels in [4, 251] is black
// (mean < 128) or saturated (mean ≥ 128); with min_mid_tone_fraction 0, every image is usable.
ImageContent screen_image(const cv::Mat& gray8, double min_mid_tone_fraction);

// Half of the cameras, rounded up (1 of 1, 1 of 2, 2 of 3, 2 of 4).
int min_cameras_per_frame(int n_cameras);

// Per camera, what the recording held and what the screening took out.
struct CameraInputCounts {
  std::string label;
  long rows_listed = 0;     // data.csv rows with their own timestamp
  long missing_files = 0;   // listed without an image file
  long absent_frames = 0;   // synchronised frames without an image of this camera
  long black_frames = 0, saturated_frames = 0;  // screened out (then absent from their frame)
};

// Loads frames with their black and saturated images released (absent from the frame; the
// front-end goes on with the other cameras). Each frame's screened-out images are counted and
// warned about once ("<who>: warning: <file>: black image ..."), however often it is loaded.
// The rig's camera labels, in order (what FrameScreening names the cameras by).
std::vector<std::string> camera_labels(const Rig& rig);

class FrameScreening {
 public:
  // `labels` names the cameras in the warnings and counts; `who` starts each warning.
  FrameScreening(EurocFrames& frames, double min_mid_tone_fraction, std::string who, std::vector<std::string> labels);
  void load(std::size_t frame, std::vector<cv::Mat>& images, std::ostream& warnings);
  // The counts, the reader's (rows, missing files, absent frames) with the screening's.
  std::vector<CameraInputCounts> counts() const;

 private:
  std::string label(int cam) const;
  EurocFrames& frames_;
  double min_mid_tone_fraction_;
  std::string who_;
  std::vector<std::string> labels_;
  std::vector<char> screened_;
  std::vector<long> black_, saturated_;
};

// "cam1: 1 missing files, 6 frames absent, 1 black" for each camera with anything to say.
std::vector<std::string> format_camera_counts(const std::vector<CameraInputCounts>& counts);

struct ImuSaturation {
  long samples = 0;       // readings with any axis at or beyond its range
  TimeNs first_t_ns = 0;  // the first of them
};
// Removes the samples with any axis at or beyond its range; ranges ≤ 0 are unknown and not checked.
ImuSaturation remove_saturated_imu(std::vector<ImuSample>* imu, double gyro_range_radps, double accel_range_mps2);

}  // namespace sb::vio
