#include "spherebench/sim/png_encoder.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include <zlib.h>

namespace sb::sim {
namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

// Appends a chunk whose data is out[data_begin, end) after a reserved length + type header.
void close_chunk(std::vector<std::uint8_t>& out, std::size_t type_begin) {
  const std::size_t length = out.size() - type_begin - 4;
  for (int i = 0; i < 4; ++i) out[type_begin - 4 + static_cast<std::size_t>(i)] =
      static_cast<std::uint8_t>(length >> (24 - 8 * i));
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), out.data() + type_begin, static_cast<uInt>(length + 4));
  put_u32(out, static_cast<std::uint32_t>(crc));
}

void open_chunk(std::vector<std::uint8_t>& out, const char* type, std::size_t* type_begin) {
  put_u32(out, 0);  // length, filled in by close_chunk
  *type_begin = out.size();
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(type[i]));
}

}  // namespace

const std::vector<std::uint8_t>& PngEncoder::encode(const cv::Mat& image) {
  if (image.empty() || (image.type() != CV_8UC1 && image.type() != CV_8UC3)) {
    throw std::invalid_argument("PngEncoder: expected a non-empty CV_8UC1 or CV_8UC3 image, got type " +
                                std::to_string(image.type()));
  }
  const int w = image.cols, h = image.rows, channels = image.channels();
  const std::size_t row_bytes = static_cast<std::size_t>(w) * static_cast<std::size_t>(channels);
  // Filtered scanlines: a filter-type byte (2 = Up) then the byte-wise difference to the row above
  // (the row above the first one is zeros); colour rows are reordered BGR → RGB first.
  filtered_.resize((row_bytes + 1) * static_cast<std::size_t>(h));
  for (int r = 0; r < h; ++r) {
    std::uint8_t* dst = &filtered_[(row_bytes + 1) * static_cast<std::size_t>(r)];
    const std::uint8_t* src = image.ptr<std::uint8_t>(r);
    const std::uint8_t* up = r > 0 ? image.ptr<std::uint8_t>(r - 1) : nullptr;
    dst[0] = 2;
    ++dst;
    if (channels == 1) {
      if (up == nullptr) {
        std::memcpy(dst, src, row_bytes);
      } else {
        for (std::size_t c = 0; c < row_bytes; ++c) dst[c] = static_cast<std::uint8_t>(src[c] - up[c]);
      }
    } else {
      for (std::size_t c = 0; c < row_bytes; c += 3) {
        for (int k = 0; k < 3; ++k) {
          const std::size_t s = c + 2 - static_cast<std::size_t>(k);  // B G R → R G B
          dst[c + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(src[s] - (up ? up[s] : 0));
        }
      }
    }
  }

  out_.clear();
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (const std::uint8_t b : kSignature) out_.push_back(b);
  std::size_t type_begin = 0;
  open_chunk(out_, "IHDR", &type_begin);
  put_u32(out_, static_cast<std::uint32_t>(w));
  put_u32(out_, static_cast<std::uint32_t>(h));
  out_.push_back(8);                            // bit depth
  out_.push_back(channels == 1 ? 0 : 2);        // colour type: gray or RGB
  out_.push_back(0);                            // compression: deflate
  out_.push_back(0);                            // filter method 0 (five filter types)
  out_.push_back(0);                            // no interlace
  close_chunk(out_, type_begin);

  open_chunk(out_, "IDAT", &type_begin);
  const std::size_t data_begin = out_.size();
  const uLong bound = compressBound(static_cast<uLong>(filtered_.size()));
  out_.resize(data_begin + bound);
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, 15, 9, Z_HUFFMAN_ONLY) != Z_OK) {
    throw std::runtime_error("PngEncoder: deflateInit2 failed");
  }
  z.next_in = filtered_.data();
  z.avail_in = static_cast<uInt>(filtered_.size());
  z.next_out = out_.data() + data_begin;
  z.avail_out = static_cast<uInt>(bound);
  const int rc = deflate(&z, Z_FINISH);
  const std::size_t written = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("PngEncoder: deflate did not finish");
  out_.resize(data_begin + written);
  close_chunk(out_, type_begin);

  open_chunk(out_, "IEND", &type_begin);
  close_chunk(out_, type_begin);
  return out_;
}

}  // namespace sb::sim
