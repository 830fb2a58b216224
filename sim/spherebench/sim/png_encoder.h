// A small PNG encoder for the simulator's output images: 8-bit gray (colour type 0) and 8-bit BGR
// (written as RGB, colour type 2), no interlace. Every row uses the "Up" filter and zlib compresses
// at level 1 with Huffman-only coding. On a default-scenario frame (640×480 gray) this measured
// 2.2 ms and 99 kB, against 4.5 ms and 93 kB for cv::imencode at its fastest setting, so it is
// the simulator's choice for the per-frame images. Any PNG reader decodes the files (the tests
// read them back with cv::imread); the bytes depend only on the image and the zlib version.
// The buffer is reused across calls: no per-frame allocation once it has grown.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace sb::sim {

class PngEncoder {
 public:
  // Encodes a CV_8UC1 or CV_8UC3 (BGR) image; throws std::invalid_argument for other types or an
  // empty image. The returned view stays valid until the next call.
  const std::vector<std::uint8_t>& encode(const cv::Mat& image);

 private:
  std::vector<std::uint8_t> filtered_, out_;
};

}  // namespace sb::sim
