// libFuzzer target: the EuRoC/ASL camera calibration reader, sb::load_euroc_camera (euroc_io.h),
// on the input written as a sensor.yaml file (the reader takes a path; there is no in-memory
// variant). Seeds: ../shared's mav0/cam0|cam1/sensor.yaml (and the other sensor.yaml files, which
// must be refused cleanly).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/euroc_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = sb::fuzz::scratch() / "sensor.yaml";
  sb::fuzz::write_file(file, data, size);
  try {
    const sb::RigCamera cam = sb::load_euroc_camera(file, "cam0");
    (void)cam;
  } catch (const sb::InputError&) {
  }
  return 0;
}
