// libFuzzer target: the EuRoC/ASL IMU calibration reader, sb::load_euroc_imu (euroc_io.h), which
// reads DATASET/mav0/imu0/sensor.yaml; the input is written there in a scratch dataset folder.
// Seeds: ../shared's mav0/imu0/sensor.yaml (and the other sensor.yaml files).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/euroc_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dataset = sb::fuzz::scratch() / "dataset";
  sb::fuzz::write_file(dataset / "mav0" / "imu0" / "sensor.yaml", data, size);
  try {
    const sb::ImuNoise imu = sb::load_euroc_imu(dataset);
    (void)imu;
  } catch (const sb::InputError&) {
  }
  return 0;
}
