// libFuzzer target: the Kalibr imu.yaml reader, sb::parse_kalibr_imu (kalibr_io.h), on the input as
// imu.yaml text (keys at top level or under imu0). Seeds: rigs/*/imu.yaml and the TUM-VI Kalibr IMU
// chain in ../shared.
//
// Oracle: for an accepted input, format_kalibr_imu's text reads back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/kalibr_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sb::fuzz::as_text(data, size);
  sb::ImuNoise imu;
  try {
    imu = sb::parse_kalibr_imu(text, "fuzz.yaml");
  } catch (const sb::InputError&) {
    return 0;
  }
  const std::string first = sb::format_kalibr_imu(imu);
  std::string second;
  try {
    second = sb::format_kalibr_imu(sb::parse_kalibr_imu(first, "formatted.yaml"));
  } catch (const sb::InputError& e) {
    sb::fuzz::broken("kalibr_imu", std::string("the formatted IMU does not read back: ") + e.what() +
                                       "\n--- formatted:\n" + first);
  }
  sb::fuzz::expect_same_text("kalibr_imu", "format(parse(format(imu)))", first, second);
  return 0;
}
