// libFuzzer target: the estimator configuration reader, sb::parse_estimator_config
// (vio/config/estimator_config.h), on the input as configuration text. Seeds:
// scenarios/estimator_default.yaml (every key at its default).
//
// Oracle: estimator_config.h promises format -> parse is exact, so an accepted configuration,
// formatted and parsed again, must compare equal (operator==) and format to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/vio/config/estimator_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sb::fuzz::as_text(data, size);
  sb::EstimatorConfig config;
  try {
    config = sb::parse_estimator_config(text, "fuzz.yaml");
  } catch (const sb::InputError&) {
    return 0;
  }
  const std::string first = sb::format_estimator_config(config);
  sb::EstimatorConfig again;
  try {
    again = sb::parse_estimator_config(first, "formatted.yaml");
  } catch (const sb::InputError& e) {
    sb::fuzz::broken("estimator_config", std::string("the formatted configuration does not read back: ") +
                                             e.what() + "\n--- formatted:\n" + first);
  }
  if (!(again == config)) {
    sb::fuzz::broken("estimator_config", "format -> parse does not give an equal configuration:\n" + first);
  }
  sb::fuzz::expect_same_text("estimator_config", "format(parse(format(config)))", first,
                             sb::format_estimator_config(again));
  return 0;
}
