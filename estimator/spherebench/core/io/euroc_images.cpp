#include "spherebench/core/io/euroc_images.h"

#include <cstdint>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string_view>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_table.h"
#include "spherebench/core/rig/euroc_io.h"

namespace sb {
namespace {

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "8-bit unsigned";
    case CV_8S: return "8-bit signed";
    case CV_16U: return "16-bit unsigned";
    case CV_16S: return "16-bit signed";
    case CV_32S: return "32-bit integer";
    case CV_32F: return "32-bit float";
    case CV_64F: return "64-bit float";
    default: return "depth " + std::to_string(depth);
  }
}

}  // namespace

EurocCameraStream::EurocCameraStream(const std::filesystem::path& camera_dir, RepeatedStamps repeats)
    : csv_(camera_dir / "data.csv") {
  TextTableReader csv(csv_, "the image list of an EuRoC/ASL camera folder: '#timestamp [ns],filename' rows");
  const std::filesystem::path data_dir = camera_dir / "data";
  std::error_code ec;
  while (csv.next(FieldSeparator::comma)) {
    csv.expect_fields(2, "timestamp_ns, filename");
    const TimeNs t = csv.timestamp_ns(0);
    const std::string_view name = csv.field(1);
    if (name.empty()) csv.fail("expected a non-empty image filename after the timestamp");
    if (!csv.admit(t, repeats)) continue;
    ++rows_listed_;
    std::filesystem::path file = data_dir / std::string(name);
    if (!std::filesystem::is_regular_file(file, ec)) {
      warnings_.push_back(csv_.string() + ": line " + std::to_string(csv.line()) + ": image file " +
                          file.string() + " not found; row skipped");
      continue;
    }
    entries_.push_back(EurocImageEntry{t, std::move(file), csv.line()});
  }
  report_ = csv.report();
  for (std::string& w : read_warnings(report_)) warnings_.push_back(std::move(w));
  if (rows_listed_ == 0) {
    throw InputError(csv_.string() + ": no image rows (expected 't_ns,filename' rows after the header)");
  }
}

EurocFrames::EurocFrames(const std::filesystem::path& dataset, const Rig& rig, RepeatedStamps repeats,
                         int min_cameras) {
  if (rig.cameras.empty()) throw InputError(dataset.string() + ": the rig has no cameras");
  const std::filesystem::path mav0 = resolve_mav0(dataset);
  const std::size_t n = rig.cameras.size();
  for (std::size_t k = 0; k < n; ++k) {
    // The rig camera's label names its folder (Kalibr's cam0, cam1, … are EuRoC's), so a subset
    // of a rig reads its own cameras' folders.
    const std::string label = rig.cameras[k].label.empty() ? "cam" + std::to_string(k) : rig.cameras[k].label;
    const std::filesystem::path dir = mav0 / label;
    if (!std::filesystem::is_directory(dir)) {
      throw InputError(dir.string() + ": camera folder not found (the rig has " + std::to_string(n) +
                       " cameras; camera " + std::to_string(k) + " is labelled '" + label + "')");
    }
    streams_.emplace_back(dir, repeats);
    cameras_.push_back(CameraInfo{label, rig.cameras[k].camera.width_px(),
                                  rig.cameras[k].camera.height_px(), false});
    const auto& w = streams_.back().warnings();
    warnings_.insert(warnings_.end(), w.begin(), w.end());
  }

  // The union of the (sorted, strictly increasing) timestamp lists, keeping the stamps at which at
  // least min_cameras cameras have an image: advance a cursor per camera.
  const std::size_t need = min_cameras == 0 ? n : std::min<std::size_t>(static_cast<std::size_t>(min_cameras), n);
  std::vector<std::size_t> pos(n, 0), matched(n, 0);
  absent_.assign(n, 0);
  for (;;) {
    bool any = false;
    TimeNs t_min = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto& e = streams_[k].entries();
      if (pos[k] >= e.size()) continue;
      t_min = any ? std::min(t_min, e[pos[k]].t_ns) : e[pos[k]].t_ns;
      any = true;
    }
    if (!any) break;
    std::size_t present = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto& e = streams_[k].entries();
      present += pos[k] < e.size() && e[pos[k]].t_ns == t_min;
    }
    const bool keep = present >= need;
    if (keep) t_ns_.push_back(t_min);
    for (std::size_t k = 0; k < n; ++k) {
      const auto& e = streams_[k].entries();
      const bool here = pos[k] < e.size() && e[pos[k]].t_ns == t_min;
      if (keep) {
        files_.push_back(here ? e[pos[k]].file : std::filesystem::path());
        if (here) ++matched[k];
        else ++absent_[k];
      }
      if (here) ++pos[k];
    }
  }
  unmatched_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    unmatched_[k] = streams_[k].entries().size() - matched[k];
    if (unmatched_[k] > 0) {
      warnings_.push_back(streams_[k].csv_file().string() + ": " + std::to_string(unmatched_[k]) +
                          " timestamp(s) not present in enough cameras (" + std::to_string(need) + " of " +
                          std::to_string(n) + "); dropped from the synchronised frames");
    }
    if (absent_[k] > 0) {
      warnings_.push_back(streams_[k].csv_file().string() + ": " + std::to_string(absent_[k]) +
                          " synchronised frame(s) without an image of " + cameras_[k].label +
                          " (not listed, or the file is missing); those frames go on with the other cameras");
    }
  }
  if (t_ns_.empty()) {
    std::string msg = mav0.string() + ": no timestamp is common to " + std::to_string(need) + " of the " +
                      std::to_string(n) + " cameras (expected identical t_ns in every camK/data.csv);";
    for (std::size_t k = 0; k < n; ++k) {
      msg += " " + cameras_[k].label + " has " + std::to_string(streams_[k].entries().size()) + " images";
      msg += k + 1 < n ? "," : "";
    }
    throw InputError(msg);
  }
}

const std::filesystem::path& EurocFrames::image_file(std::size_t frame, int cam) const {
  if (frame >= size() || cam < 0 || cam >= num_cameras()) {
    throw std::out_of_range("EurocFrames::image_file: frame or camera index out of range");
  }
  return files_[frame * streams_.size() + static_cast<std::size_t>(cam)];
}

std::optional<std::size_t> EurocFrames::find(TimeNs t) const {
  const auto it = std::lower_bound(t_ns_.begin(), t_ns_.end(), t);
  if (it == t_ns_.end() || *it != t) return std::nullopt;
  return static_cast<std::size_t>(it - t_ns_.begin());
}

std::optional<std::size_t> EurocFrames::find_nearest(TimeNs t, TimeNs tolerance_ns) const {
  if (tolerance_ns < 0) throw std::invalid_argument("EurocFrames::find_nearest: tolerance_ns < 0");
  const auto it = std::lower_bound(t_ns_.begin(), t_ns_.end(), t);
  std::optional<std::size_t> best;
  TimeNs best_d = 0;
  // The earlier candidate first, so that a tie keeps it.
  if (it != t_ns_.begin()) {
    const auto i = static_cast<std::size_t>(it - t_ns_.begin()) - 1;
    best = i;
    best_d = t - t_ns_[i];
  }
  if (it != t_ns_.end()) {
    const TimeNs d = *it - t;
    if (!best || d < best_d) {
      best = static_cast<std::size_t>(it - t_ns_.begin());
      best_d = d;
    }
  }
  if (!best || best_d > tolerance_ns) return std::nullopt;
  return best;
}

void EurocFrames::load(std::size_t frame, std::vector<cv::Mat>& images) {
  if (frame >= size()) {
    throw std::out_of_range("EurocFrames::load: frame " + std::to_string(frame) + " of " +
                            std::to_string(size()));
  }
  const std::size_t n = streams_.size();
  images.resize(n);
  buffers_.resize(n);
  errors_.assign(n, std::string());
  converted_.assign(n, 0);
  // The cameras decode in parallel, each into its own slot; errors and warnings are then taken in
  // camera order, so what is reported does not depend on the thread count.
  cv::parallel_for_(cv::Range(0, static_cast<int>(n)), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      const std::filesystem::path& file = files_[frame * n + static_cast<std::size_t>(k)];
      if (file.empty()) {
        images[static_cast<std::size_t>(k)].release();  // no image of this camera in this frame
        continue;
      }
      try {
        converted_[static_cast<std::size_t>(k)] =
            decode(files_[frame * n + static_cast<std::size_t>(k)], cameras_[static_cast<std::size_t>(k)],
                   buffers_[static_cast<std::size_t>(k)], images[static_cast<std::size_t>(k)]);
      } catch (const InputError& e) {
        errors_[static_cast<std::size_t>(k)] = e.what();
      }
    }
  });
  for (std::size_t k = 0; k < n; ++k) {
    if (!errors_[k].empty()) throw InputError(errors_[k]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    CameraInfo& cam = cameras_[k];
    if (converted_[k] == 0 || cam.warned_conversion) continue;
    const std::string what = converted_[k] == kSixteenBit
                                 ? "image is 16-bit; scaled to 8 bits (value >> 8)"
                                 : "image has " + std::to_string(converted_[k]) + " channels; converted to gray";
    warnings_.push_back(files_[frame * n + k].string() + ": " + cam.label + ": " + what + " (further images of " +
                        cam.label + " are converted without a warning)");
    cam.warned_conversion = true;
  }
}

int EurocFrames::decode(const std::filesystem::path& file, const CameraInfo& cam, std::vector<unsigned char>& buffer,
                        cv::Mat& image) {
  const std::string where = file.string() + ": " + cam.label + ": ";
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(where + "cannot open image file for reading");
    in.seekg(0, std::ios::end);
    const std::streamoff bytes = in.tellg();
    in.seekg(0, std::ios::beg);
    if (bytes <= 0) throw InputError(where + "image file is empty (expected an 8-bit grayscale image)");
    buffer.resize(static_cast<std::size_t>(bytes));
    if (!in.read(reinterpret_cast<char*>(buffer.data()), bytes)) {
      throw InputError(where + "cannot read image file");
    }
  }
  // Decoded into a fresh Mat, not straight into `image`: imdecode(buf, flags, &dst) leaves dst
  // untouched (the previous frame's pixels) when no decoder accepts the bytes or the header is
  // bad, and returns dst, so such a failure would go unnoticed.
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(where + "cannot decode image (expected a readable 8-bit grayscale image): " + e.what());
  }
  if (decoded.empty()) {
    throw InputError(where + "cannot decode image: corrupt or not an image file (expected a readable "
                             "8-bit grayscale image, e.g. PNG)");
  }
  const bool sixteen_bit_gray = decoded.depth() == CV_16U && decoded.channels() == 1;
  if (decoded.depth() != CV_8U && !sixteen_bit_gray) {
    throw InputError(where + "image is " + depth_name(decoded.depth()) + " with " +
                     std::to_string(decoded.channels()) + " channel(s), expected 8-bit grayscale (or 16-bit "
                     "grayscale, scaled to 8 bits)");
  }
  if (decoded.channels() != 1 && decoded.channels() != 3 && decoded.channels() != 4) {
    throw InputError(where + "image has " + std::to_string(decoded.channels()) +
                     " channels, expected 1 (8-bit grayscale)");
  }
  if (decoded.cols != cam.width_px || decoded.rows != cam.height_px) {
    std::ostringstream os;
    os << where << "image is " << decoded.cols << "x" << decoded.rows << " px, expected " << cam.width_px << "x"
       << cam.height_px << " (the rig's " << cam.label << " resolution)";
    throw InputError(os.str());
  }
  // Into the caller's Mat: create / copyTo / cvtColor reuse its buffer when size and type match.
  if (sixteen_bit_gray) {
    image.create(decoded.rows, decoded.cols, CV_8UC1);
    for (int r = 0; r < decoded.rows; ++r) {
      const auto* src = decoded.ptr<std::uint16_t>(r);
      auto* dst = image.ptr<std::uint8_t>(r);
      for (int c = 0; c < decoded.cols; ++c) dst[c] = static_cast<std::uint8_t>(src[c] >> 8);
    }
    return kSixteenBit;
  }
  if (decoded.channels() == 1) {
    decoded.copyTo(image);
    return 0;
  }
  cv::cvtColor(decoded, image, decoded.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  return decoded.channels();
}

}  // namespace sb
