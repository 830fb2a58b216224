// libFuzzer target: the PFM depth-map reader, sb::read_pfm (core/io/pfm.h), on the input written as
// a .pfm file. Seeds: tiny hand-made maps in tests/fuzz/seeds/pfm/ (both byte orders, a NaN, the
// writer's exact header "Pf\n<w> <h>\n-1\n", a colour "PF" map to be refused).
//
// Oracles (pfm.h): the result is a non-empty CV_32FC1 image; write_pfm then read_pfm gives it back
// bit for bit, NaN payloads included.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <opencv2/core.hpp>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/pfm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr const char* kTarget = "pfm";
  static const std::filesystem::path file = sb::fuzz::scratch() / "depth.pfm";
  static const std::filesystem::path written = sb::fuzz::scratch() / "written.pfm";
  sb::fuzz::write_file(file, data, size);
  cv::Mat image;
  try {
    image = sb::read_pfm(file);
  } catch (const sb::InputError&) {
    return 0;
  }
  sb::fuzz::check(!image.empty() && image.type() == CV_32FC1 && image.isContinuous(), kTarget,
                  "read_pfm returned an empty, non-float or non-continuous image");
  sb::write_pfm(written, image);
  cv::Mat again;
  try {
    again = sb::read_pfm(written);
  } catch (const sb::InputError& e) {
    sb::fuzz::broken(kTarget, std::string("the written map does not read back: ") + e.what());
  }
  sb::fuzz::check(again.rows == image.rows && again.cols == image.cols && again.type() == CV_32FC1, kTarget,
                  "size or type changes on write -> read");
  sb::fuzz::check(std::memcmp(again.ptr(), image.ptr(), image.total() * image.elemSize()) == 0, kTarget,
                  "pixels change on write -> read");
  return 0;
}
