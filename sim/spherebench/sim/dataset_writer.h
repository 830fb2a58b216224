// Writing a simulated sequence as an EuRoC/ASL dataset plus Kalibr calibration and truth extras.
//
// Layout under the output folder `root`:
//   mav0/camK/data/<t_ns>.png       8-bit mono PNG (png_encoder.h: Up filter, zlib level 1 Huffman-only; deterministic)
//   mav0/camK/data.csv              "#timestamp [ns],filename"
//   mav0/camK/sensor.yaml           EuRoC: T_BS = T_imu_cam (for T_cam_imu = [R, t] written as
//                                   [Rᵀ, −R⁻¹t], so that the EuRoC reader's rigid inverse gives
//                                   T_cam_imu back: R exactly, t to rounding), rate_hz, resolution,
//                                   camera_model,
//                                   intrinsics, distortion_model, distortion_coefficients (radtan
//                                   as EuRoC's "radial-tangential"; other models by their Kalibr
//                                   names and Kalibr parameter order, which `comment` says)
//   mav0/camK/depth/<t_ns>.pfm      range along the ray in metres, float32 (see write_pfm)
//   mav0/camK/mask/<t_ns>.png       validity mask, 8-bit (non-zero = valid pixel)
//   mav0/camK/tracks.csv            "# t_ns, id, u [px], v [px]": truth observations
//   mav0/camK/frames_truth.csv      per frame: "# t_ns, t_capture_ns, exposure_ns, line_delay_ns,
//                                   gain, fault" (the true capture instant of row 0 on the IMU
//                                   clock, the exposure, the rolling-shutter line delay, the
//                                   intensity gain applied, the injected fault or none;
//                                   camera_effects.h, faults.h)
//   mav0/imu0/data.csv              EuRoC header, gyro first: the measured (noisy) IMU
//   mav0/imu0/truth.csv             the same columns, noise- and bias-free
//   mav0/imu0/sensor.yaml           T_BS = I, rate_hz and the four Kalibr noise densities
//   mav0/state_groundtruth_estimate0/data.csv   EuRoC 17 columns (true biases included),
//                                   quaternion w first with w ≥ 0; sensor.yaml with T_BS = I
//   mav0/body.yaml                  a comment naming the simulator
//   landmarks.csv                   "# id, x [m], y [m], z [m]" in the world frame
//   faults.csv                      "# sensor, kind, t_ns, detail": the injected faults (faults.h)
//   camchain-imucam.yaml, imu.yaml  Kalibr, from the rig (save_kalibr_camchain / save_kalibr_imu)
//   sim.yaml                        the resolved scenario echo passed to finish()
// Every double is printed shortest round-trip and every timestamp as an integer, so the readers in
// estimator/io/euroc_csv.h and estimator/rig/ give back exactly what was written; the same
// inputs give byte-identical files. Files are written through buffered streams (no per-row flush).
//
// Misuse (wrong image type or size, a camera index out of range, timestamps that do not increase,
// non-finite numbers, a non-unit quaternion, writing after finish()) throws std::invalid_argument
// or std::logic_error; a file that cannot be created or written throws InputError naming it.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "spherebench/core/common/types.h"
#include "spherebench/core/io/pfm.h"  // write_pfm, read_pfm (depth maps)
#include "spherebench/sim/png_encoder.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/motion/motion_types.h"
#include "spherebench/sim/faults.h"

namespace sb::sim {

// One row of camK/frames_truth.csv.
struct FrameTruth {
  TimeNs t_ns = 0;          // the stamp (data.csv)
  TimeNs t_capture_ns = 0;  // mid exposure of row 0 on the IMU clock
  TimeNs exposure_ns = 0;
  double line_delay_ns = 0.0;
  double gain = 1.0;
  FrameFault fault = FrameFault::none;
};

class DatasetWriter {
 public:
  // Creates `root` (which must not exist or be an empty folder) and the EuRoC folders of every rig
  // camera, imu0 and state_groundtruth_estimate0, with the CSV headers. `imu.rate_hz` is the rate
  // the IMU data is written at.
  DatasetWriter(const std::filesystem::path& root, const Rig& rig, const ImuNoise& imu,
                double camera_rate_hz);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // One image of camera `cam` (CV_8UC1 at the rig camera's resolution) at t_ns (strictly
  // increasing per camera). `range_m` (CV_32FC1) and `valid_mask` (CV_8UC1) of the same size are
  // optional; nullptr writes none.
  void write_camera_frame(int cam, TimeNs t_ns, const cv::Mat& gray8, const cv::Mat* range_m = nullptr,
                          const cv::Mat* valid_mask = nullptr, const cv::Mat* bgr8 = nullptr);
  // A row of camK/data.csv whose image file is absent (a dropped frame); t_ns as for frames.
  void write_camera_row_without_file(int cam, TimeNs t_ns);
  // One row of camK/frames_truth.csv (t_ns non-decreasing per camera).
  void write_frame_truth(int cam, const FrameTruth& truth);
  // Appends IMU rows: `measured` to imu0/data.csv and `truth` to imu0/truth.csv; both the same
  // length with the same timestamps, strictly increasing (also across calls).
  void write_imu(const std::vector<ImuSample>& measured, const std::vector<ImuSample>& truth);
  // The faulty logger's rows: `logged` goes to imu0/data.csv exactly as given (repeated or
  // decreasing stamps and nan readings included; faults.h), `truth` (checked as in write_imu) to
  // imu0/truth.csv.
  void write_imu_logged(const std::vector<ImuSample>& logged, const std::vector<ImuSample>& truth);
  // faults.csv (once, before finish()).
  void write_faults(const std::vector<FaultEvent>& events);
  // Appends ground-truth rows (timestamps strictly increasing, also across calls).
  void write_ground_truth(const std::vector<GroundTruthState>& states);
  // Appends landmarks; ids unique over the whole file.
  void write_landmarks(const std::vector<int>& ids, const std::vector<Vec3>& p_world);
  // One truth observation; per camera, t_ns non-decreasing and an id at most once per t_ns.
  void write_track(int cam, TimeNs t_ns, int id, const Vec2& uv_px);
  // Closes the CSVs and writes the sensor.yaml files, body.yaml, the Kalibr files and sim.yaml.
  // Nothing may be written afterwards.
  void finish(const std::string& scenario_echo);

  const std::filesystem::path& root() const { return root_; }

 private:
  struct CameraOut {
    std::filesystem::path dir;  // mav0/camK
    std::ofstream data_csv;
    std::ofstream tracks_csv;
    std::ofstream frames_truth_csv;
    bool has_frame = false;
    TimeNs last_frame_ns = 0;
    bool has_track = false;
    TimeNs last_track_ns = 0;
    std::unordered_set<int> track_ids;  // ids at last_track_ns
    bool depth_dir = false, mask_dir = false, rgb_dir = false;
  };

  CameraOut& camera(int cam);
  void check_open() const;
  void write_camera_sensor_yaml(std::size_t k) const;

  std::filesystem::path root_, mav0_;
  Rig rig_;
  ImuNoise imu_;
  double camera_rate_hz_ = 0.0;
  PngEncoder png_;
  std::vector<std::unique_ptr<CameraOut>> cameras_;
  std::ofstream imu_csv_, imu_truth_csv_, gt_csv_, landmarks_csv_;
  bool has_imu_ = false, has_gt_ = false;
  TimeNs last_imu_ns_ = 0, last_gt_ns_ = 0;
  std::unordered_set<int> landmark_ids_;
  bool finished_ = false;
  std::string line_;  // reused row buffer
};

}  // namespace sb::sim
