// The sliding-window error-state Kalman filter of Sphere-VIO (the paper's §III-C): the
// SchurVINS state and IMU propagation, spherical bearing residuals from every camera of the rig,
// landmarks eliminated by a Schur complement before the EKF update.
//
// State: the IMU (imu_state.h: 15-dim error [δθ, δp, δv, δb_a, δb_g], right δθ) and a window of
// pose clones [δθ_i, δp_i], oldest first; covariance P is (15 + 6N)². Camera extrinsics are fixed
// (RigCamera::T_body_cam(), the nearest rigid transform of the calibration). Landmarks live outside
// the state: a map of world points with 3×3 covariances, filled by back-substitution.
//
// Per frame (process_frame): propagate the IMU to the frame time (RK4, Φ/Q_d; the cross-covariance
// with the clones by Φ), clone the pose (augmentation J = [I₆ 0]), lift each pixel to a bearing
// observation (pixel σ through the camera's own Jacobian), pick the landmarks to use (policy),
// triangulate each from its window bearings (outlier rays dropped), linearise, χ² gate per landmark
// (2 dof per observation − 3), accumulate the Schur system, update (schur_update.h), back-substitute
// the landmarks, drop observations whose post-update angular residual exceeds
// post_update_outlier_sigma·σ (the paper's threshold), then marginalise the oldest clone when the
// window is over N (the marginalisation rule: always the oldest — MSCKF style; SchurVINS' keyframe
// rule is not implemented).
// Observation policy: `once` uses each observation a single time — a track is used when it is no
// longer observed, or when its oldest observation's clone is about to be marginalised — which is the
// MSCKF; `window` re-stacks every window observation of each landmark seen in the frame (SchurVINS),
// re-using information and so over-confident by design (its NEES is reported as a diagnostic).
#pragma once

#include <deque>
#include <map>
#include <vector>

#include "spherebench/core/common/measurements.h"
#include "spherebench/vio/eskf/bearing_measurement.h"
#include "spherebench/vio/eskf/imu_propagator.h"
#include "spherebench/vio/eskf/schur_update.h"
#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/triangulation/triangulate.h"

namespace sb::eskf {

enum class ObservationPolicy { once, window };

// The filter's landmark initialisation: the shared triangulator with rays dropped at 5σ and without
// its χ² gate (the filter gates each landmark on its full marginal instead).
TriangulationOptions landmark_triangulation_defaults();

struct EskfOptions {
  int window = 4;                         // N pose clones (SchurVINS: 4)
  ObservationPolicy policy = ObservationPolicy::once;
  ResidualForm residual = ResidualForm::bearing_3d;
  double pixel_sigma_px = 1.0;            // measurement noise of a feature position
  double chi2_probability = 0.99;         // per-landmark gate: reject above this χ² quantile
  double post_update_outlier_sigma = 4.0; // the paper's post-update angular threshold, in σ
  TriangulationOptions triangulation = landmark_triangulation_defaults();  // in the world frame
  int max_landmarks_per_update = 0;       // 0: all; else the first ones by id
  double eigen_rel_eps = 1e-10;           // A' eigenvalues kept above this × λ_max
  PropagatorOptions propagation;
  // Online camera–IMU time offset (OpenVINS' calib_cam_timeoffset): one offset td of the rig's
  // images against the frame times the filter is given, in the state after the IMU error
  // (index 15, clones after it). A frame's clone is the pose at t + td: R exp(ω̂ td), p + v td, with
  // ω̂ = gyro(t) − b_g, and its augmentation Jacobian carries ∂clone/∂td = [ω̂; v]. Prior σ below.
  bool estimate_time_offset = false;
  double time_offset_sigma_s = 0.005;
  // Rolling-shutter-aware timing: an observation at row v of a camera whose calibration gives a
  // line delay d (RigCamera::line_delay_s, Kalibr's line_delay; row 0 at the frame time) is
  // predicted from its clone moved to v·d later (imu_state.h shift_pose, at the clone's bias-
  // corrected rate and velocity, held fixed: their errors over ≤ a readout time are second order).
  // Cameras without a line delay are global shutter either way.
  // Per-camera clocks: a frame's time is its stamp on the IMU clock by cam0's timeshift_cam_imu;
  // camera k's observations are predicted from the clone moved by its own shift's difference,
  // timeshift_k − timeshift_0 (Kalibr: t_imu = t_cam + shift), always, as the row time is.
  bool rolling_shutter = true;
};

bool operator==(const EskfOptions& a, const EskfOptions& b);

// One feature observation: camera `cam` sees landmark `id` at pixel uv.
using PixelObservation = sb::PixelObservation;  // common/measurements.h

struct ObservationRef {
  TimeNs t_ns = 0;
  int cam = 0;
  int id = 0;
};

struct FrameResult {
  int landmarks_used = 0;
  int observations_used = 0;
  int landmarks_rejected_chi2 = 0;
  int landmarks_untriangulated = 0;
  int update_rank = 0;
  std::vector<ObservationRef> rejected;  // outlier observations: χ²-rejected landmarks, dropped rays,
                                         // post-update threshold
};

struct EskfStats {
  long frames = 0;
  long updates = 0;                 // frames with a non-empty equivalent measurement
  long landmarks_used = 0;
  long observations_used = 0;
  long landmarks_rejected_chi2 = 0;
  long observations_rejected = 0;   // all outlier observations (see FrameResult::rejected)
  long pixels_not_lifted = 0;       // observations outside the camera model's domain
  long zero_velocity_updates = 0;   // zero-velocity pseudo-measurements applied …
  long zero_velocity_rejected = 0;  // … and refused by the χ² gate (the filter is sure it moves)
  PropagationStats propagation;
};

struct LandmarkEstimate {
  Vec3 p_world = Vec3::Zero();
  Mat3 cov = Mat3::Zero();
};

class Eskf {
 public:
  Eskf(const Rig& rig, const ImuNoise& imu_noise, const EskfOptions& options);

  // Starts the filter at x (x.t_ns) with covariance P0 of the IMU error state.
  void initialize(const ImuState& x, const Mat15& P0);
  bool initialized() const { return initialized_; }

  // Buffers an IMU sample (duplicates skipped and counted; see ImuBuffer::add).
  void add_imu(const ImuSample& sample);
  // Propagates state and covariance to the frame at t_ns and returns the IMU prediction there, the
  // pose an image front-end predicts its features from; process_frame at the same t_ns then
  // continues from it (the propagation is not repeated). Same checks as process_frame.
  const ImuState& predict(TimeNs t_ns);
  // Processes a frame at t_ns (cameras synchronised); needs IMU samples up to t_ns.
  FrameResult process_frame(TimeNs t_ns, const std::vector<PixelObservation>& observations);

  // The zero-velocity pseudo-measurement v_world = 0 with σ sigma_mps per axis (zero_velocity.h
  // decides when), after process_frame at the same time. H = ∂v/∂δx selects the velocity block
  // (v ⊞ δv = v + δv); χ² gated at chi2_probability with 3 dof against P_vv + σ²I, Joseph update.
  // Returns whether it was applied; fills chi2 when given.
  bool update_zero_velocity(double sigma_mps, double* chi2 = nullptr);

  const ImuState& state() const { return x_; }
  // The estimated time offset (0 unless estimate_time_offset) and its standard deviation.
  double time_offset_s() const { return time_offset_s_; }
  double time_offset_sigma_s() const;
  const MatX& covariance() const { return P_; }
  Mat15 imu_covariance() const { return P_.topLeftCorner<15, 15>(); }
  int num_clones() const { return static_cast<int>(clones_.size()); }
  const EskfStats& stats() const { return stats_; }
  const std::map<int, LandmarkEstimate>& landmarks() const { return map_; }
  const EskfOptions& options() const { return options_; }

 private:
  struct Clone {
    long frame = 0;
    TimeNs t_ns = 0;
    Mat3 R_world_body = Mat3::Identity();
    Vec3 p_world = Vec3::Zero();
    Vec3 omega_body = Vec3::Zero();  // bias-corrected rate and velocity at the clone's time, for
    Vec3 v_world = Vec3::Zero();     // rolling-shutter rows (not corrected by updates)
  };
  struct TrackObservation {
    long frame = 0;
    TimeNs t_ns = 0;
    BearingObservation bearing;
    double row_dt_s = 0.0;  // its camera's clock and row time after the clone's (0: cam0's clock, global shutter)
  };
  // The pose an observation was taken from: its clone, moved to its row's time.
  ShiftedPose observation_pose(const TrackObservation& o) const;
  struct Track {
    std::vector<TrackObservation> observations;
    long last_frame = -1;
  };

  // The Schur system of one frame: the landmarks accepted so far (pool_[0 … accepted)), the
  // observations each uses, and the accumulated A′, b′ over the clones.
  struct FrameSystem {
    MatX A;
    VecX b;
    std::size_t accepted = 0;
    std::vector<std::vector<std::size_t>> used_observations;
  };

  // The steps of process_frame, in order.
  void check_frame_time(TimeNs t_ns) const;
  void propagate_to(TimeNs t_ns);
  void augment(TimeNs t_ns);
  void add_observations(long frame, TimeNs t_ns, const std::vector<PixelObservation>& observations);
  std::vector<int> select_landmarks(long frame) const;
  FrameSystem linearize_and_gate(const std::vector<int>& selected, FrameResult* result);
  void update(const FrameSystem& system, FrameResult* result);
  void reject_post_update_outliers(std::size_t landmark, const std::vector<std::size_t>& used,
                                   FrameResult* result);
  void retire_tracks(const std::vector<int>& selected, long frame);
  void marginalize_oldest();
  void add_to_stats(const FrameResult& result);

  int slot_of(long frame) const;
  // First row of the clones in the error state: 15, or 16 with the time offset.
  int clone_base() const { return kImuDim + (options_.estimate_time_offset ? 1 : 0); }
  void inject(const VecX& dx);

  const Rig& rig_;
  EskfOptions options_;
  ImuPropagator propagator_;
  ImuBuffer imu_;
  bool initialized_ = false;
  ImuState x_;
  double time_offset_s_ = 0.0;
  MatX P_;
  std::deque<Clone> clones_;
  long frame_counter_ = 0;
  std::map<int, Track> tracks_;
  std::map<int, LandmarkEstimate> map_;
  std::vector<Transform> T_body_cam_;
  std::vector<double> camera_dt_s_;  // timeshift_k − timeshift_0 per camera
  std::vector<double> chi2_threshold_;  // by dof, filled on demand
  std::vector<EliminatedLandmark> pool_;  // reused across frames (no per-landmark allocation)
  EskfStats stats_;
};

}  // namespace sb::eskf
