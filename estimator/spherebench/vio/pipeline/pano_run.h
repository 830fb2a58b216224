// `spherebench pano` as one call: one frame of an EuRoC/ASL dataset through the front half of the
// estimator — the USPM panorama, FAST features on it, cross-camera matching and triangulation —
// with every output of pano_outputs.h written to one folder.
//
// The rig is the given Kalibr camchain file or preset, else DATASET/camchain-imucam.yaml when it
// exists, else the EuRoC mav0/camK/sensor.yaml files. Frames are the timestamps every camera has;
// the frame is chosen by index among them or by exact timestamp. Bad input (configuration, rig,
// dataset, a frame that does not exist) is an InputError naming the file or the valid range.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/vio/pipeline/pano_outputs.h"

namespace sb::vio {

struct PanoRunOptions {
  std::filesystem::path dataset_dir;   // the folder holding mav0/
  std::filesystem::path output_dir;    // created
  std::size_t frame_index = 0;         // among the timestamps all cameras share
  std::optional<TimeNs> t_ns;          // the frame with exactly this timestamp instead
  std::string rig;                     // camchain file or preset name; empty: the dataset's own
  std::filesystem::path config_file;   // empty: the built-in defaults
  std::vector<std::string> overrides;  // `section.key=value`, applied after config_file, in order
};

// Receives each warning about the dataset (rows skipped for missing images, unmatched timestamps…).
using PanoWarning = std::function<void(const std::string& warning)>;

// The summary line (format_pano_summary) goes to `summary`.
PanoFrameSummary run_pano(const PanoRunOptions& options, const PanoWarning& warn, std::ostream& summary);

}  // namespace sb::vio
