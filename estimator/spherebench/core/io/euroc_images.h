// Reading camera frames from an EuRoC/ASL dataset folder (mav0/camK/data.csv + mav0/camK/data/).
//
// data.csv: lines starting with '#' are headers/comments (EuRoC: "#timestamp [ns],filename"),
// blank lines are ignored, CRLF line ends and spaces around fields are tolerated. Every other line
// must be "t_ns,filename": exactly two fields, t_ns a non-negative integer (int64 ns), a non-empty
// filename (relative to camK/data/). Timestamps must increase; a row repeating the previous
// timestamp is skipped (the first row of each timestamp kept), counted in report() and summarised
// in one warning, or is an error under RepeatedStamps::refuse (read_report.h). Any violation is an
// InputError "<data.csv>: line N: <what was expected>". A row whose image file does not exist is
// skipped and recorded as a warning (real recordings have such gaps: the EuRoC V1_01 slice lists
// 4 cam1 rows without a file); warnings are collected for the caller to print, never logged.
//
// EurocFrames synchronises the cameras: a frame is a timestamp at which at least `min_cameras`
// cameras have an image (0, the default: all of them), matched exactly (t_ns equality; EuRoC/ASL
// stereo and the SphereBench simulator write identical stamps for all cameras). A camera without
// an image at a kept frame (a dropped file, a dead span) is absent there: load() gives it an
// empty Mat, counted per camera (absent()) and summarised in one warning. A timestamp in too few
// cameras is dropped; the drops are counted per camera (unmatched()) and summarised likewise.
//
// Images are decoded with OpenCV's IMREAD_UNCHANGED (the file read into a reused byte buffer,
// cv::imdecode into a fresh Mat — decoding straight into an existing Mat cannot report a corrupt
// file, OpenCV then leaves the old pixels in place — then copied into the caller's Mat, whose
// buffer is reused). Accepted: 8-bit 1-channel. 8-bit 3-channel (BGR) or 4-channel (BGRA) images
// are converted to gray, and 16-bit 1-channel images (TUM-VI's `_16` exports) scaled to 8 bits by
// their high byte (value >> 8, as Basalt reads them; an 8-bit image stored as v·257 comes back
// exactly), each recorded as one warning per camera (the first time it happens);
// any other depth or channel count, an unreadable or corrupt file, or a size other than the rig
// camera's resolution is an InputError naming the camera, the file and what was expected.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "spherebench/core/common/types.h"
#include "spherebench/core/io/read_report.h"
#include "spherebench/core/rig/rig.h"

namespace sb {

struct EurocImageEntry {
  TimeNs t_ns = 0;
  std::filesystem::path file;  // camK/data/<filename>, as joined from the dataset path
  int line = 0;                // 1-based line in data.csv
};

// One camera's image list: mav0/camK/data.csv with the rows whose file exists.
class EurocCameraStream {
 public:
  // `camera_dir` is mav0/camK. Throws InputError on a missing or malformed data.csv.
  explicit EurocCameraStream(const std::filesystem::path& camera_dir,
                             RepeatedStamps repeats = RepeatedStamps::skip);

  const std::filesystem::path& csv_file() const { return csv_; }
  // The rows whose image exists, in file (= time) order.
  const std::vector<EurocImageEntry>& entries() const { return entries_; }
  // Rows of data.csv with their own timestamp (including those skipped for a missing file, not the
  // repeats of a timestamp).
  std::size_t rows_listed() const { return rows_listed_; }
  std::size_t missing_files() const { return rows_listed_ - entries_.size(); }
  // The rows skipped for a repeated timestamp.
  const ReadReport& report() const { return report_; }
  // One message per row skipped for a missing file, naming data.csv, the line and the file, then
  // one summarising the repeated timestamps (when there are any).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::filesystem::path csv_;
  std::vector<EurocImageEntry> entries_;
  std::size_t rows_listed_ = 0;
  ReadReport report_;
  std::vector<std::string> warnings_;
};

// The synchronised multi-camera frame index of a dataset.
class EurocFrames {
 public:
  // Reads mav0/<label>/data.csv for each rig camera (Kalibr labels cam0, cam1, …; an empty label is
  // camK for rig camera k); the rig gives the expected
  // image sizes. `dataset` may be the folder holding mav0/ or mav0/ itself. Throws InputError when
  // a camera folder or data.csv is missing or malformed, or when no timestamp has images in
  // min_cameras cameras. `repeats` applies to every camera's data.csv.
  EurocFrames(const std::filesystem::path& dataset, const Rig& rig, RepeatedStamps repeats = RepeatedStamps::skip,
              int min_cameras = 0);

  int num_cameras() const { return static_cast<int>(streams_.size()); }
  std::size_t size() const { return t_ns_.size(); }
  TimeNs t_ns(std::size_t frame) const { return t_ns_.at(frame); }
  const std::vector<TimeNs>& timestamps() const { return t_ns_; }
  // Empty when the camera is absent from the frame.
  const std::filesystem::path& image_file(std::size_t frame, int cam) const;

  // The frame with exactly this timestamp.
  std::optional<std::size_t> find(TimeNs t_ns) const;
  // The frame nearest to t_ns with |t − t_frame| ≤ tolerance_ns (inclusive); on a tie the earlier
  // frame. Nothing when no frame is that close (also outside the recording). tolerance_ns ≥ 0.
  std::optional<std::size_t> find_nearest(TimeNs t_ns, TimeNs tolerance_ns) const;

  // Decodes frame `frame` of every camera into images[0 … N-1] (resized to N), reusing the Mats'
  // buffers when size and type match — so a Mat shared with images[k] is overwritten; clone() to
  // keep a frame. Every image comes out CV_8UC1 at the rig camera's resolution (empty for a camera
  // absent from the frame), else InputError (after which the vector's contents are unspecified).
  void load(std::size_t frame, std::vector<cv::Mat>& images);

  const EurocCameraStream& stream(int cam) const { return streams_.at(cam); }
  // Rows of camera `cam` (with an existing file) whose timestamp is not in every camera.
  std::size_t unmatched(int cam) const { return unmatched_.at(cam); }
  // Kept frames without an image of camera `cam`.
  std::size_t absent(int cam) const { return absent_.at(cam); }
  // Everything worth telling the user, in order: per camera the missing files and the repeated
  // timestamps, then unmatched timestamps, colour images converted to gray (added by load()).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  struct CameraInfo {
    std::string label;  // camK
    int width_px = 0, height_px = 0;
    bool warned_conversion = false;
  };
  std::vector<EurocCameraStream> streams_;
  std::vector<CameraInfo> cameras_;
  std::vector<TimeNs> t_ns_;
  // files_[frame * N + cam]
  std::vector<std::filesystem::path> files_;
  std::vector<std::size_t> unmatched_;
  std::vector<std::size_t> absent_;
  std::vector<std::string> warnings_;
  static constexpr int kSixteenBit = 16;  // decode's code for an image scaled from 16 bits
  // Reads and decodes one image into `image` (8-bit gray); the channel count when it was converted
  // from colour, kSixteenBit when scaled from 16 bits, else 0. InputError naming the file and camera.
  static int decode(const std::filesystem::path& file, const CameraInfo& cam, std::vector<unsigned char>& buffer,
                    cv::Mat& image);
  std::vector<std::vector<unsigned char>> buffers_;  // file bytes per camera, reused across loads
  std::vector<std::string> errors_;                  // per camera, of the last load
  std::vector<int> converted_;                       // per camera, of the last load
};

}  // namespace sb
