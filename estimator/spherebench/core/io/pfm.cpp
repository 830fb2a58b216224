#include "spherebench/core/io/pfm.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb {

void write_pfm(const std::filesystem::path& file, const cv::Mat& image) {
  if (image.type() != CV_32FC1 || image.empty()) {
    throw std::invalid_argument("write_pfm: expected a non-empty CV_32FC1 image for " + file.string());
  }
  std::string out = "Pf\n" + std::to_string(image.cols) + " " + std::to_string(image.rows) + "\n-1\n";
  const std::size_t header = out.size();
  const std::size_t row_bytes = static_cast<std::size_t>(image.cols) * 4;
  out.resize(header + row_bytes * static_cast<std::size_t>(image.rows));
  char* dst = out.data() + header;
  for (int r = image.rows - 1; r >= 0; --r) {
    const float* src = image.ptr<float>(r);
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(dst, src, row_bytes);
    } else {
      for (int c = 0; c < image.cols; ++c) {
        const std::uint32_t u = std::bit_cast<std::uint32_t>(src[c]);
        for (int b = 0; b < 4; ++b) dst[4 * c + b] = static_cast<char>((u >> (8 * b)) & 0xffu);
      }
    }
    dst += row_bytes;
  }
  std::ofstream f(file, std::ios::binary);
  if (!f) throw InputError(file.string() + ": cannot open file for writing");
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  f.close();
  if (!f) throw InputError(file.string() + ": write failed");
}

cv::Mat read_pfm(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string() + ": file not found");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file for reading");
  std::ostringstream os;
  os << in.rdbuf();
  const std::string bytes = os.str();
  const std::string where = file.string() + ": ";
  // Header: three whitespace-separated tokens after the magic, then exactly one whitespace byte.
  std::size_t pos = 0;
  auto is_space = [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
  auto token = [&](const char* what) {
    while (pos < bytes.size() && is_space(bytes[pos])) ++pos;
    const std::size_t start = pos;
    while (pos < bytes.size() && !is_space(bytes[pos])) ++pos;
    if (start == pos) throw InputError(where + "truncated PFM header (expected " + what + ")");
    return bytes.substr(start, pos - start);
  };
  const std::string magic = token("'Pf'");
  if (magic == "PF") throw InputError(where + "colour PFM ('PF') not supported, expected a one-channel 'Pf' map");
  if (magic != "Pf") throw InputError(where + "not a PFM file (expected the magic 'Pf', got '" + magic.substr(0, 8) + "')");
  auto positive_int = [&](const char* what) {
    const std::string t = token(what);
    const std::optional<int> v = parse_integer<int>(t);
    if (!v || *v <= 0) {
      throw InputError(where + "bad PFM header: expected a positive integer " + what + ", got '" + t + "'");
    }
    return *v;
  };
  const int width = positive_int("width");
  const int height = positive_int("height");
  const std::string scale_text = token("scale");
  const std::optional<double> parsed_scale = parse_double(scale_text);
  if (!parsed_scale || *parsed_scale == 0.0 || !std::isfinite(*parsed_scale)) {
    throw InputError(where + "bad PFM header: expected a non-zero scale (negative: little-endian), got '" +
                     scale_text + "'");
  }
  const double scale = *parsed_scale;
  if (pos >= bytes.size() || !is_space(bytes[pos])) throw InputError(where + "truncated PFM header");
  ++pos;
  const std::size_t row_bytes = static_cast<std::size_t>(width) * 4;
  const std::size_t expected = row_bytes * static_cast<std::size_t>(height);
  if (bytes.size() - pos != expected) {
    throw InputError(where + "PFM data is " + std::to_string(bytes.size() - pos) + " bytes, expected " +
                     std::to_string(expected) + " (" + std::to_string(width) + "x" + std::to_string(height) +
                     " float32)");
  }
  const bool little = scale < 0.0;
  cv::Mat image(height, width, CV_32FC1);
  const char* src = bytes.data() + pos;
  for (int r = height - 1; r >= 0; --r) {
    float* dst = image.ptr<float>(r);
    if (little == (std::endian::native == std::endian::little)) {
      std::memcpy(dst, src, row_bytes);
    } else {
      for (int c = 0; c < width; ++c) {
        std::uint32_t u = 0;
        for (int b = 0; b < 4; ++b) {
          const auto byte = static_cast<std::uint32_t>(static_cast<unsigned char>(src[4 * c + b]));
          u |= little ? byte << (8 * b) : byte << (8 * (3 - b));
        }
        dst[c] = std::bit_cast<float>(u);
      }
    }
    src += row_bytes;
  }
  return image;
}

}  // namespace sb
