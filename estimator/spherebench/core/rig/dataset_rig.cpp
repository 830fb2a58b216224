#include "spherebench/core/rig/dataset_rig.h"

#include "spherebench/core/io/data_dirs.h"
#include "spherebench/core/rig/euroc_io.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"

namespace sb {

DatasetRig load_dataset_rig(const std::filesystem::path& dataset_dir, const std::string& rig_argument) {
  if (!rig_argument.empty()) {
    const std::filesystem::path file = resolve_rig_argument(find_data_dirs().rigs, rig_argument);
    return {load_kalibr_camchain(file), file};
  }
  const std::filesystem::path camchain = dataset_dir / "camchain-imucam.yaml";
  if (std::filesystem::is_regular_file(camchain)) return {load_kalibr_camchain(camchain), camchain};
  return {load_euroc_rig(dataset_dir), dataset_dir / "mav0"};
}

}  // namespace sb
