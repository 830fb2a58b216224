#include "spherebench/core/rig/dataset_rig.h"

#include <algorithm>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"

namespace sb {

namespace {

namespace fs = std::filesystem;

// mav0/cam0, mav0/cam1, … up to the first one missing.
int camera_folders(const fs::path& dataset_dir) {
  const fs::path mav0 = fs::is_directory(dataset_dir / "mav0") ? dataset_dir / "mav0" : dataset_dir;
  int n = 0;
  while (fs::is_directory(mav0 / ("cam" + std::to_string(n)))) ++n;
  return n;
}

DatasetRig load(const fs::path& dataset_dir, const std::string& rig_argument) {
  if (!rig_argument.empty()) {
    const fs::path file = resolve_rig_argument(find_data_dirs().rigs, rig_argument);
    return {load_kalibr_camchain(file), file};
  }
  const fs::path camchain = dataset_dir / "camchain-imucam.yaml";
  if (fs::is_regular_file(camchain)) return {load_kalibr_camchain(camchain), camchain};
  return {load_euroc_rig(dataset_dir), dataset_dir / "mav0"};
}

}  // namespace

DatasetRig load_dataset_rig(const fs::path& dataset_dir, const std::string& rig_argument) {
  DatasetRig r = load(dataset_dir, rig_argument);
  const int folders = camera_folders(dataset_dir);
  const int cameras = static_cast<int>(r.rig.cameras.size());
  if (folders != cameras) {
    throw InputError(r.source.string() + ": the rig has " + std::to_string(cameras) + " cameras, but " +
                     dataset_dir.string() + " has " + std::to_string(folders) + " camera folders" +
                     (folders > 0 ? " (mav0/cam0 … mav0/cam" + std::to_string(folders - 1) + ")" : std::string()) +
                     "; pass --rig with the dataset's calibration (and --cameras to use some of them)");
  }
  return r;
}

ImuNoise load_dataset_imu(const std::filesystem::path& dataset_dir, const std::filesystem::path& imu_file) {
  if (!imu_file.empty()) return load_kalibr_imu(imu_file);
  if (std::filesystem::is_regular_file(dataset_dir / "imu.yaml")) return load_kalibr_imu(dataset_dir / "imu.yaml");
  return load_euroc_imu(dataset_dir);
}

Rig select_cameras(const Rig& rig, const std::vector<int>& indices, const std::string& what) {
  if (indices.empty()) return rig;
  const int n = static_cast<int>(rig.cameras.size());
  std::vector<int> new_index(static_cast<std::size_t>(n), -1);
  Rig out;
  for (const int k : indices) {
    if (k < 0 || k >= n) {
      throw InputError(what + ": camera " + std::to_string(k) + " is not in the rig (it has cameras 0 … " +
                       std::to_string(n - 1) + ")");
    }
    if (new_index[static_cast<std::size_t>(k)] >= 0) throw InputError(what + ": camera " + std::to_string(k) + " is listed twice");
    new_index[static_cast<std::size_t>(k)] = static_cast<int>(out.cameras.size());
    out.cameras.push_back(rig.cameras[static_cast<std::size_t>(k)]);
  }
  for (RigCamera& c : out.cameras) {
    std::vector<int> overlaps;
    for (const int o : c.overlaps) {
      if (o >= 0 && o < n && new_index[static_cast<std::size_t>(o)] >= 0) overlaps.push_back(new_index[static_cast<std::size_t>(o)]);
    }
    c.overlaps = overlaps;
  }
  return out;
}

std::vector<int> parse_camera_list(const std::string& text, const std::string& what) {
  std::vector<int> out;
  std::size_t at = 0;
  const auto fail = [&] {
    throw InputError(what + ": expected camera indices separated by commas (e.g. 0,1), got '" + text + "'");
  };
  if (text.empty()) fail();
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    if (item.empty() || item.size() > 4 || item.find_first_not_of("0123456789") != std::string::npos) fail();
    out.push_back(std::stoi(item));
    at = comma + 1;
  }
  return out;
}

}  // namespace sb
