// libFuzzer target: the simulator scenario reader, sb::sim::parse_scenario (sim/scenario.h), on the
// input as scenario text, read as if it were a file in the source tree's scenarios/ folder (so the
// shipped scenarios' relative paths resolve as they do for users) with the preset names and scenes
// resolving in the source tree's rigs/ and models/. Seeds: scenarios/*.yaml and the scenario files
// of scenarios/studies/.
//
// Oracle: the resolved scenario's echo (format_scenario_echo, what sim.yaml records) is documented
// to be accepted by parse_scenario again and to reload the same values bit for bit, so the echo of
// the reloaded echo must equal the echo.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/sim/scenario.h"

namespace {

const sb::sim::ScenarioDirs& dirs() {
  static const sb::sim::ScenarioDirs d{std::filesystem::path(SPHEREBENCH_SOURCE_DIR) / "rigs",
                                       std::filesystem::path(SPHEREBENCH_SOURCE_DIR) / "models"};
  return d;
}

const std::filesystem::path& base_dir() {
  static const std::filesystem::path d = std::filesystem::path(SPHEREBENCH_SOURCE_DIR) / "scenarios";
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sb::fuzz::as_text(data, size);
  const std::string source = "fuzz.yaml";
  sb::sim::Scenario scenario;
  try {
    scenario = sb::sim::parse_scenario(text, source, base_dir(), dirs());
  } catch (const sb::InputError&) {
    return 0;
  }
  const std::string first = sb::sim::format_scenario_echo(scenario, "fuzz");
  std::string second;
  try {
    second = sb::sim::format_scenario_echo(sb::sim::parse_scenario(first, source, base_dir(), dirs()), "fuzz");
  } catch (const sb::InputError& e) {
    sb::fuzz::broken("scenario", std::string("the echo does not read back: ") + e.what() + "\n--- echo:\n" + first);
  }
  sb::fuzz::expect_same_text("scenario", "echo(parse(echo(scenario)))", first, second);
  return 0;
}
