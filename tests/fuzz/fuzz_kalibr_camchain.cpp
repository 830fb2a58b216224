// libFuzzer target: the Kalibr camchain reader, sb::parse_kalibr_camchain (kalibr_io.h), on the
// input as camchain text (what load_kalibr_camchain reads from a file). Seeds: rigs/*/camchain-
// imucam.yaml and the TUM-VI Kalibr chain in ../shared.
//
// Oracle beyond "no crash, no sanitizer report, only InputError": kalibr_io.h promises that
// write -> read is exact, so for an accepted input the formatted rig must read back and format to
// the same text (format(parse(format(rig))) == format(rig)).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/rig/kalibr_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sb::fuzz::as_text(data, size);
  sb::Rig rig;
  try {
    rig = sb::parse_kalibr_camchain(text, "fuzz.yaml");
  } catch (const sb::InputError&) {
    return 0;
  }
  const std::string first = sb::format_kalibr_camchain(rig);
  std::string second;
  try {
    second = sb::format_kalibr_camchain(sb::parse_kalibr_camchain(first, "formatted.yaml"));
  } catch (const sb::InputError& e) {
    sb::fuzz::broken("kalibr_camchain", std::string("the formatted rig does not read back: ") + e.what() +
                                            "\n--- formatted:\n" + first);
  }
  sb::fuzz::expect_same_text("kalibr_camchain", "format(parse(format(rig)))", first, second);
  return 0;
}
