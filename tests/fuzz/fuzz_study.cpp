// libFuzzer target: the rig-study reader, sb::study::load_study (study/study_config.h), on the input
// written as a study file in a scratch folder that also holds links to the shipped scenario files
// of scenarios/studies/ (room.yaml, corridor.yaml, hall.yaml), so that the shipped studies'
// relative `file:` entries resolve as in the source tree; presets resolve in the source tree's
// rigs/. Seeds: the study files of scenarios/studies/.
//
// Oracles (study_config.h): an accepted study has at least one rig, unique rig names, each rig's
// loaded cameras a subset of its full rig, and seeds and variants exactly when it has scenarios.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <system_error>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/study/study_config.h"

namespace {

constexpr const char* kTarget = "study";

const std::filesystem::path& study_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = sb::fuzz::scratch() / "studies";
    std::filesystem::create_directories(d);
    const std::filesystem::path shipped = std::filesystem::path(SPHEREBENCH_SOURCE_DIR) / "scenarios" / "studies";
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(shipped, ec)) {
      if (entry.path().extension() == ".yaml") {
        std::filesystem::create_symlink(entry.path(), d / entry.path().filename());
      }
    }
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path rigs = std::filesystem::path(SPHEREBENCH_SOURCE_DIR) / "rigs";
  // Not a name of the shipped files, which the study folder links.
  static const std::filesystem::path file = study_dir() / "fuzz_study.yml";
  sb::fuzz::write_file(file, data, size);
  sb::study::StudyConfig study;
  try {
    study = sb::study::load_study(file, rigs);
  } catch (const sb::InputError&) {
    return 0;
  }
  sb::fuzz::check(!study.rigs.empty(), kTarget, "a study without rigs");
  std::set<std::string> names;
  for (const sb::study::StudyRig& r : study.rigs) {
    sb::fuzz::check(names.insert(r.name).second, kTarget, "rig name repeated: " + r.name);
    sb::fuzz::check(!r.full.cameras.empty(), kTarget, "a rig without cameras: " + r.name);
    sb::fuzz::check(r.loaded.cameras.size() <= r.full.cameras.size(), kTarget, "subset larger than its rig: " + r.name);
    sb::fuzz::check(r.cameras.empty() || r.cameras.size() == r.loaded.cameras.size(), kTarget,
                    "camera subset size differs from the loaded rig: " + r.name);
  }
  sb::fuzz::check(study.scenarios.empty() == study.seeds.empty() && study.scenarios.empty() == study.variants.empty(),
                  kTarget, "seeds or variants without scenarios, or scenarios without them");
  return 0;
}
