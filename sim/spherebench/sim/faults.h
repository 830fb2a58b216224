// Fault injection: what a scenario's `faults:` section asks the simulator to break, and how the
// broken rows and frames are written (faithfully: the files hold exactly what a faulty logger
// would have written). Every injected fault is listed in faults.csv at the dataset root:
//   "# sensor, kind, t_ns, detail"   e.g. "imu0,gap,5000000000,40 ms: 8 samples not written"
// Times in the section are seconds from the start of the sequence; a fault "at t" hits the first
// IMU sample, or the first frame of the camera, stamped at or after t.
//
// IMU (mav0/imu0/data.csv; imu0/truth.csv stays complete and clean):
//   duplicate_at_s: [t …]       the sample written twice, the second row a copy with the same stamp
//   out_of_order_at_s: [t …]    the sample and the next one written in swapped order
//   nan_at_s: [t …]             the sample's six readings written as nan
//   gaps: [{at_s, duration_s}]  the samples stamped in [at, at + duration) not written
//   saturation: {gyro_radps, accel_mps2}   every reading clipped to ±range per axis (0: no clip)
// Cameras, a list of {camera: k, …} (one entry per camera at most):
//   dropped_at_s: [t …]         the frame listed in data.csv, its image file absent
//   dead: [{from_s, to_s}]      no rows and no files for the frames stamped in [from, to]
//   black_at_s, saturated_at_s: [t …]   the image written all 0 / all 255
//   delay_s: d                  every frame of the camera captured d later than its stamp and the
//                               camchain say (an undeclared clock offset; frames_truth.csv has it)
// Frames that are dropped, dead, black or saturated carry no truth observations in tracks.csv.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/motion/motion_types.h"

namespace sb::sim {

struct TimeSpan {
  double from_s = 0.0, to_s = 0.0;
};

struct ImuGapFault {
  double at_s = 0.0, duration_s = 0.0;
};

struct ImuFaults {
  std::vector<double> duplicate_at_s, out_of_order_at_s, nan_at_s;
  std::vector<ImuGapFault> gaps;
  double gyro_range_radps = 0.0, accel_range_mps2 = 0.0;  // 0: no saturation
  bool any() const;
};

struct CameraFaults {
  int camera = 0;
  std::vector<double> dropped_at_s, black_at_s, saturated_at_s;
  std::vector<TimeSpan> dead;
  double delay_s = 0.0;
};

struct Faults {
  ImuFaults imu;
  std::vector<CameraFaults> cameras;  // sorted by camera, at most one entry each
  bool any() const;
  // The entry of camera k, nullptr when it has none.
  const CameraFaults* camera(int k) const;
};

void parse_faults(const YamlNode& node, std::size_t n_cameras, Faults* faults);
std::string format_faults(const Faults& faults);

// One line of faults.csv.
struct FaultEvent {
  std::string sensor;  // imu0, cam1, …
  std::string kind;    // duplicate, out_of_order, nan, gap, saturation, dropped, dead, black, saturated, delay
  TimeNs t_ns = 0;
  std::string detail;
};

// The measured IMU rows as the faulty logger writes them (order, repeats and nan included), and
// the events. `measured` is the clean stream (strictly increasing stamps, period_ns apart).
std::vector<ImuSample> apply_imu_faults(const std::vector<ImuSample>& measured, const ImuFaults& faults,
                                        std::vector<FaultEvent>* events);

// What happens to one camera frame.
enum class FrameFault { none, dropped, dead, black, saturated };
// The fault of camera k's frame stamped t_cam_ns (first at-or-after match of each listed time,
// given the camera's frame stamps `stamps_ns`, ascending).
std::vector<FrameFault> camera_frame_faults(const CameraFaults* faults, const std::vector<TimeNs>& stamps_ns);
const char* to_string(FrameFault f);

void write_faults_csv(const std::filesystem::path& file, const std::vector<FaultEvent>& events);

}  // namespace sb::sim
