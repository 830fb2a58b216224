#include "spherebench/core/rig/rig_presets.h"

#include "spherebench/core/common/error.h"

namespace sb {

const std::vector<std::string>& rig_preset_names() {
  static const std::vector<std::string> names = {"euroc_stereo",         "tumvi_stereo",
                                                 "hilti2022_alphasense", "quad_fisheye_omni",
                                                 "seeker_omni4",         "hetero_mix",
                                                 "updown_mix"};
  return names;
}

namespace {
void check_name(const std::string& name) {
  for (const std::string& n : rig_preset_names()) {
    if (n == name) return;
  }
  std::string msg = "unknown rig preset '" + name + "', expected one of:";
  for (const std::string& n : rig_preset_names()) msg += " " + n;
  throw InputError(msg);
}
}  // namespace

std::filesystem::path rig_preset_camchain(const std::filesystem::path& rigs_dir,
                                          const std::string& name) {
  check_name(name);
  return rigs_dir / name / "camchain-imucam.yaml";
}

std::filesystem::path rig_preset_imu(const std::filesystem::path& rigs_dir, const std::string& name) {
  check_name(name);
  return rigs_dir / name / "imu.yaml";
}

std::filesystem::path resolve_rig_argument(const std::filesystem::path& rigs_dir,
                                           const std::string& argument) {
  if (std::filesystem::is_regular_file(argument)) return argument;
  if (argument.find('/') != std::string::npos || argument.ends_with(".yaml")) {
    throw InputError(argument + ": file not found");
  }
  return rig_preset_camchain(rigs_dir, argument);
}

}  // namespace sb
