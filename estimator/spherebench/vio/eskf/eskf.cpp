#include "spherebench/vio/eskf/eskf.h"

#include <algorithm>
#include <set>
#include <string>

#include <Eigen/Cholesky>

#include "spherebench/core/common/chi2.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/geometry/so3.h"

namespace sb::eskf {

TriangulationOptions landmark_triangulation_defaults() {
  TriangulationOptions o;
  o.outlier_sigma = 5.0;
  o.chi2_gate_probability = 1.0;
  return o;
}

bool operator==(const EskfOptions& a, const EskfOptions& b) {
  const TriangulationOptions &ta = a.triangulation, &tb = b.triangulation;
  return a.window == b.window && a.policy == b.policy && a.residual == b.residual &&
         a.pixel_sigma_px == b.pixel_sigma_px && a.chi2_probability == b.chi2_probability &&
         a.post_update_outlier_sigma == b.post_update_outlier_sigma && ta.min_parallax_rad == tb.min_parallax_rad &&
         ta.min_depth_m == tb.min_depth_m && ta.max_depth_m == tb.max_depth_m && ta.outlier_sigma == tb.outlier_sigma &&
         ta.max_iterations == tb.max_iterations && ta.step_tolerance == tb.step_tolerance &&
         ta.max_step_halvings == tb.max_step_halvings && ta.chi2_gate_probability == tb.chi2_gate_probability &&
         a.max_landmarks_per_update == b.max_landmarks_per_update &&
         a.eigen_rel_eps == b.eigen_rel_eps && a.propagation.max_step_s == b.propagation.max_step_s &&
         a.propagation.max_gap_s == b.propagation.max_gap_s &&
         a.estimate_time_offset == b.estimate_time_offset && a.time_offset_sigma_s == b.time_offset_sigma_s &&
         a.rolling_shutter == b.rolling_shutter &&
         a.propagation.gap_gyro_noise_radps_per_rthz == b.propagation.gap_gyro_noise_radps_per_rthz &&
         a.propagation.gap_accel_noise_mps2_per_rthz == b.propagation.gap_accel_noise_mps2_per_rthz &&
         a.propagation.gravity_world == b.propagation.gravity_world;
}

Eskf::Eskf(const Rig& rig, const ImuNoise& imu_noise, const EskfOptions& options)
    : rig_(rig), options_(options), propagator_(imu_noise, options.propagation) {
  if (rig.cameras.empty()) throw InputError("eskf: the rig has no cameras");
  if (options_.window < 2 || options_.window > 32) throw InputError("eskf: window must be 2 to 32 clones");
  if (!(options_.pixel_sigma_px > 0.0)) throw InputError("eskf: pixel_sigma_px must be > 0");
  if (!(options_.chi2_probability > 0.0 && options_.chi2_probability < 1.0)) {
    throw InputError("eskf: chi2_probability must be in (0, 1)");
  }
  for (const RigCamera& c : rig.cameras) {
    T_body_cam_.push_back(c.T_body_cam());
    camera_dt_s_.push_back(c.timeshift_cam_imu_s - rig.cameras[0].timeshift_cam_imu_s);
  }
}

void Eskf::initialize(const ImuState& x, const Mat15& P0) {
  x_ = x;
  const int n = clone_base();
  P_ = MatX::Zero(n, n);
  P_.topLeftCorner<15, 15>() = 0.5 * (P0 + P0.transpose());
  // A re-initialisation keeps the offset learnt so far, with its prior σ again.
  if (options_.estimate_time_offset) P_(kImuDim, kImuDim) = options_.time_offset_sigma_s * options_.time_offset_sigma_s;
  clones_.clear();
  tracks_.clear();
  map_.clear();
  initialized_ = true;
}

void Eskf::add_imu(const ImuSample& sample) {
  const long duplicates = imu_.duplicates_skipped(), non_finite = imu_.non_finite_skipped();
  imu_.add(sample);
  stats_.propagation.duplicates_skipped += imu_.duplicates_skipped() - duplicates;
  stats_.propagation.non_finite_skipped += imu_.non_finite_skipped() - non_finite;
}

void Eskf::propagate_to(TimeNs t_ns) {
  if (t_ns == x_.t_ns) return;
  Mat15 Phi, Qd;
  x_ = propagator_.propagate(x_, imu_, t_ns, &Phi, &Qd, &stats_.propagation);
  const int n = static_cast<int>(P_.rows());
  P_.topLeftCorner<15, 15>() = Phi * P_.topLeftCorner<15, 15>() * Phi.transpose() + Qd;
  if (n > kImuDim) {
    P_.topRightCorner(kImuDim, n - kImuDim) = Phi * P_.topRightCorner(kImuDim, n - kImuDim);
    P_.bottomLeftCorner(n - kImuDim, kImuDim) = P_.topRightCorner(kImuDim, n - kImuDim).transpose();
  }
  P_ = 0.5 * (P_ + P_.transpose());
  imu_.discard_before(t_ns);
}

void Eskf::augment(TimeNs t_ns) {
  const int n = static_cast<int>(P_.rows());
  MatX P(n + kCloneDim, n + kCloneDim);
  P.topLeftCorner(n, n) = P_;
  Vec3 gyro, accel;
  imu_.reading_at(t_ns, &gyro, &accel);
  const Vec3 omega_body = gyro - x_.gyro_bias;
  if (!options_.estimate_time_offset) {
    P.topRightCorner(n, kCloneDim) = P_.leftCols(kCloneDim);  // [δθ, δp] of the IMU are columns 0–5
    P.bottomLeftCorner(kCloneDim, n) = P_.topRows(kCloneDim);
    P.bottomRightCorner(kCloneDim, kCloneDim) = P_.topLeftCorner(kCloneDim, kCloneDim);
    P_ = std::move(P);
    clones_.push_back({frame_counter_, t_ns, x_.R_world_body, x_.p_world, omega_body, x_.v_world});
    return;
  }
  // The clone is the pose at t + td (imu_state.h pose_at_offset), its rows of P through J.
  const PoseAtOffset c = pose_at_offset(x_, omega_body, time_offset_s_);
  // J covers [δx, δtd], the first 16 rows of the state: J P over the whole state, J P Jᵀ its corner.
  const MatX JP = c.J * P_.topRows(kImuDim + 1);
  P.bottomLeftCorner(kCloneDim, n) = JP;
  P.topRightCorner(n, kCloneDim) = JP.transpose();
  P.bottomRightCorner(kCloneDim, kCloneDim) = JP.leftCols(kImuDim + 1) * c.J.transpose();
  P_ = std::move(P);
  clones_.push_back({frame_counter_, t_ns, c.R_world_body, c.p_world, omega_body, x_.v_world});
}

ShiftedPose Eskf::observation_pose(const TrackObservation& o) const {
  const Clone& c = clones_[static_cast<std::size_t>(slot_of(o.frame))];
  if (o.row_dt_s == 0.0) return {c.R_world_body, c.p_world, Mat3::Identity()};
  return shift_pose(c.R_world_body, c.p_world, c.omega_body, c.v_world, o.row_dt_s);
}

double Eskf::time_offset_sigma_s() const {
  return options_.estimate_time_offset && P_.rows() > kImuDim ? std::sqrt(P_(kImuDim, kImuDim)) : 0.0;
}

void Eskf::marginalize_oldest() {
  const int n = static_cast<int>(P_.rows());
  const int base = clone_base();
  const int keep = n - base - kCloneDim;
  MatX P(n - kCloneDim, n - kCloneDim);
  P.topLeftCorner(base, base) = P_.topLeftCorner(base, base);
  P.topRightCorner(base, keep) = P_.topRightCorner(base, keep);
  P.bottomLeftCorner(keep, base) = P_.bottomLeftCorner(keep, base);
  P.bottomRightCorner(keep, keep) = P_.bottomRightCorner(keep, keep);
  P_ = std::move(P);
  const long frame = clones_.front().frame;
  clones_.pop_front();
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    auto& obs = it->second.observations;
    obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const TrackObservation& o) { return o.frame == frame; }),
              obs.end());
    it = obs.empty() ? tracks_.erase(it) : std::next(it);
  }
}

int Eskf::slot_of(long frame) const {
  for (std::size_t i = 0; i < clones_.size(); ++i) {
    if (clones_[i].frame == frame) return static_cast<int>(i);
  }
  return -1;
}

void Eskf::inject(const VecX& dx) {
  x_ = boxplus(x_, dx.head<15>());
  if (options_.estimate_time_offset) time_offset_s_ += dx[kImuDim];
  for (std::size_t i = 0; i < clones_.size(); ++i) {
    const auto d = dx.segment<6>(clone_base() + kCloneDim * static_cast<int>(i));
    clones_[i].R_world_body = clones_[i].R_world_body * so3_exp(d.head<3>());
    clones_[i].p_world += d.tail<3>();
  }
}

const ImuState& Eskf::predict(TimeNs t_ns) {
  check_frame_time(t_ns);
  propagate_to(t_ns);
  return x_;
}

FrameResult Eskf::process_frame(TimeNs t_ns, const std::vector<PixelObservation>& observations) {
  check_frame_time(t_ns);
  FrameResult result;
  ++stats_.frames;
  propagate_to(t_ns);
  const long frame = frame_counter_;
  augment(t_ns);
  ++frame_counter_;
  add_observations(frame, t_ns, observations);
  const std::vector<int> selected = select_landmarks(frame);
  const FrameSystem system = linearize_and_gate(selected, &result);
  update(system, &result);
  retire_tracks(selected, frame);
  while (static_cast<int>(clones_.size()) > options_.window) marginalize_oldest();
  add_to_stats(result);
  return result;
}

bool Eskf::update_zero_velocity(double sigma_mps, double* chi2_out) {
  if (!initialized_) throw std::logic_error("Eskf::update_zero_velocity before initialize");
  if (!(sigma_mps > 0.0)) throw InputError("eskf: the zero-velocity update needs a positive sigma");
  const Eigen::Index n = P_.rows();
  const Vec3 r = -x_.v_world;  // z − h(x) with z = 0
  const Mat3 S = P_.block<3, 3>(kVel, kVel) + sigma_mps * sigma_mps * Mat3::Identity();
  const Eigen::LDLT<Mat3> S_ldlt(S);
  const double chi2 = r.dot(S_ldlt.solve(r));
  if (chi2_out) *chi2_out = chi2;
  if (chi2_threshold_.size() <= 3) {
    for (std::size_t d = chi2_threshold_.size(); d <= 3; ++d) {
      chi2_threshold_.push_back(d == 0 ? 0.0 : chi2_quantile(options_.chi2_probability, static_cast<double>(d)));
    }
  }
  if (chi2 > chi2_threshold_[3]) {
    ++stats_.zero_velocity_rejected;
    return false;
  }
  const MatX PHt = P_.middleCols<3>(kVel);                       // P Hᵀ (n × 3)
  const MatX K = S_ldlt.solve(PHt.transpose()).transpose();       // P Hᵀ S⁻¹
  VecX dx = K * r;
  // Joseph form, (I − KH) P (I − KH)ᵀ + K R Kᵀ, with H selecting the velocity columns.
  MatX IKH = MatX::Identity(n, n);
  IKH.middleCols<3>(kVel) -= K;
  P_ = IKH * P_ * IKH.transpose() + (sigma_mps * sigma_mps) * K * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  inject(dx);
  ++stats_.zero_velocity_updates;
  return true;
}

void Eskf::check_frame_time(TimeNs t_ns) const {
  if (!initialized_) throw std::logic_error("Eskf::process_frame before initialize");
  if (t_ns < x_.t_ns) {
    throw InputError("eskf: frame at t_ns " + std::to_string(t_ns) + " is before the filter time " +
                     std::to_string(x_.t_ns));
  }
  if (imu_.empty() || t_ns > imu_.last_ns()) {
    throw InputError("eskf: no IMU samples up to the frame at t_ns " + std::to_string(t_ns) +
                     (imu_.empty() ? std::string(" (none buffered)")
                                   : " (the last buffered one is at " + std::to_string(imu_.last_ns()) + ")"));
  }
}

// Pixels → bearing observations of their tracks (pixel σ through the camera's own Jacobian).
void Eskf::add_observations(long frame, TimeNs t_ns, const std::vector<PixelObservation>& observations) {
  for (const PixelObservation& o : observations) {
    if (o.cam < 0 || o.cam >= static_cast<int>(rig_.cameras.size())) {
      throw InputError("eskf: observation of landmark " + std::to_string(o.id) + " names camera " +
                       std::to_string(o.cam) + ", but the rig has " + std::to_string(rig_.cameras.size()));
    }
    BearingObservation b;
    if (!make_bearing_observation(rig_.cameras[static_cast<std::size_t>(o.cam)].camera, o.cam, o.uv_px,
                                  options_.pixel_sigma_px, &b)) {
      ++stats_.pixels_not_lifted;
      continue;
    }
    // Row 0 at the camera's own time (its clock's shift beyond cam0's); a row's time is its
    // (continuous) pixel row times the line delay.
    const std::optional<double>& line_delay_s = rig_.cameras[static_cast<std::size_t>(o.cam)].line_delay_s;
    const double row_dt_s = camera_dt_s_[static_cast<std::size_t>(o.cam)] +
                            (options_.rolling_shutter && line_delay_s ? o.uv_px.y() * *line_delay_s : 0.0);
    Track& t = tracks_[o.id];
    t.observations.push_back({frame, t_ns, b, row_dt_s});
    t.last_frame = frame;
  }
}

// The landmarks that update now, by the observation policy, in id order.
std::vector<int> Eskf::select_landmarks(long frame) const {
  const bool window_full = static_cast<int>(clones_.size()) > options_.window;
  const long oldest = clones_.front().frame;
  std::vector<int> selected;
  for (const auto& [id, track] : tracks_) {
    // Observations are appended frame by frame: two frames iff the first and last differ.
    if (track.observations.empty() || track.observations.front().frame == track.observations.back().frame) continue;
    const bool observed_now = track.last_frame == frame;
    if (options_.policy == ObservationPolicy::window) {
      if (observed_now) selected.push_back(id);
    } else {
      const bool ends = !observed_now;
      const bool about_to_lose = window_full && track.observations.front().frame == oldest;
      if (ends || about_to_lose) selected.push_back(id);
    }
  }
  if (options_.max_landmarks_per_update > 0 &&
      static_cast<int>(selected.size()) > options_.max_landmarks_per_update) {
    selected.resize(static_cast<std::size_t>(options_.max_landmarks_per_update));
  }
  return selected;
}

// Triangulate each selected landmark from its window bearings, linearise, eliminate it (Schur),
// gate it on the marginal of its own clones and accumulate the accepted ones.
Eskf::FrameSystem Eskf::linearize_and_gate(const std::vector<int>& selected, FrameResult* result) {
  const int nc = static_cast<int>(clones_.size());
  const int nx = kCloneDim * nc;
  FrameSystem sys_out;
  sys_out.A = MatX::Zero(nx, nx);
  sys_out.b = VecX::Zero(nx);
  const MatX P_cc = P_.bottomRightCorner(nx, nx);
  std::map<std::uint64_t, MatX> P_ss_inv;  // inverse marginal covariance per clone subset (bit mask)
  std::vector<TriangulationObservation> rays;
  std::vector<std::uint8_t> inlier;
  MatX chi2_workspace;
  for (const int id : selected) {
    Track& track = tracks_[id];
    rays.clear();
    for (const TrackObservation& o : track.observations) {
      const ShiftedPose c = observation_pose(o);
      const Transform& T_bc = T_body_cam_[static_cast<std::size_t>(o.bearing.cam)];
      TriangulationObservation& ray = rays.emplace_back();
      ray.T_ref_cam.linear() = c.R_world_body * T_bc.linear();
      ray.T_ref_cam.translation() = c.p_world + c.R_world_body * T_bc.translation();
      ray.bearing_cam = o.bearing.z_cam;
      // Isotropic at the observation's mean angular σ, not its full J Σ Jᵀ: weighting the
      // linearisation point in the update's own metric fits it to the same noise the update then
      // sees, and the 20-seed NEES test measures the filter over-confident that way (15-dof time
      // average 16.9 against an upper bound of 16.4; 15.7 with this weighting).
      ray.bearing_cov = o.bearing.sigma_rad * o.bearing.sigma_rad *
                        (Mat3::Identity() - o.bearing.z_cam * o.bearing.z_cam.transpose());
    }
    const auto known = map_.find(id);
    const Vec3* guess = options_.policy == ObservationPolicy::window && known != map_.end() ? &known->second.p_world
                                                                                            : nullptr;
    inlier.resize(rays.size());
    const TriangulationResult tri = triangulate(rays, options_.triangulation, inlier, guess);
    if (!tri.ok()) {
      ++result->landmarks_untriangulated;
      continue;
    }
    const Vec3 p_world = tri.point_ref;
    LandmarkSystem sys;
    sys.id = id;
    sys.p_world = p_world;
    std::vector<std::size_t> used;
    long first_frame = -1;
    bool two_frames = false;
    for (std::size_t i = 0; i < track.observations.size(); ++i) {
      const TrackObservation& o = track.observations[i];
      if (!inlier[i]) {
        result->rejected.push_back({o.t_ns, o.bearing.cam, id});
        continue;
      }
      const int slot = slot_of(o.frame);
      const ShiftedPose c = observation_pose(o);
      WhitenedResidual w;
      if (!whitened_residual(o.bearing, options_.residual, c.R_world_body, c.p_world,
                             T_body_cam_[static_cast<std::size_t>(o.bearing.cam)], p_world, &w)) {
        continue;
      }
      // Back to the clone's attitude error (the row's is exp(−[ω dt]×) δθ; δp is the same).
      if (o.row_dt_s != 0.0) w.H_pose.leftCols<3>() = (w.H_pose.leftCols<3>() * c.dtheta_dtheta).eval();
      sys.clone.push_back(slot);
      sys.rows.push_back(w);
      used.push_back(i);
      if (first_frame < 0) first_frame = o.frame;
      two_frames = two_frames || o.frame != first_frame;
    }
    if (!two_frames) {
      ++result->landmarks_untriangulated;
      continue;
    }
    if (pool_.size() <= sys_out.accepted) pool_.resize(sys_out.accepted + 1);
    EliminatedLandmark& e = pool_[sys_out.accepted];
    if (!eliminate_landmark(sys, nc, &e)) {
      ++result->landmarks_untriangulated;
      continue;
    }
    if (static_cast<std::size_t>(e.dof) >= chi2_threshold_.size()) {
      for (std::size_t d = chi2_threshold_.size(); d <= static_cast<std::size_t>(e.dof); ++d) {
        chi2_threshold_.push_back(d == 0 ? 0.0 : chi2_quantile(options_.chi2_probability, static_cast<double>(d)));
      }
    }
    // The gate on the marginal of the landmark's own clones (inverse cached per clone subset).
    std::uint64_t mask = 0;
    for (const int slot : e.slots) mask |= std::uint64_t{1} << slot;
    auto cached = P_ss_inv.find(mask);
    if (cached == P_ss_inv.end()) {
      const MatX P_ss = gather_slots(P_cc, e.slots);
      cached = P_ss_inv.emplace(mask, P_ss.llt().solve(MatX::Identity(P_ss.rows(), P_ss.cols()))).first;
    }
    const double chi2 = landmark_chi2_on_slots(e, cached->second, &chi2_workspace);
    if (e.dof > 0 && chi2 > chi2_threshold_[static_cast<std::size_t>(e.dof)]) {
      ++result->landmarks_rejected_chi2;
      for (const std::size_t i : used) {
        result->rejected.push_back({track.observations[i].t_ns, track.observations[i].bearing.cam, id});
      }
      if (options_.policy == ObservationPolicy::window) {
        // Do not re-try the same observations every frame.
        track.observations.clear();
      }
      continue;
    }
    accumulate(e, &sys_out.A, &sys_out.b);
    result->observations_used += static_cast<int>(used.size());
    ++sys_out.accepted;
    sys_out.used_observations.push_back(std::move(used));
  }
  result->landmarks_used = static_cast<int>(sys_out.accepted);
  return sys_out;
}

// The EKF update from the equivalent measurement of A′, b′ (schur_update.h), then the landmarks'
// back-substitution into the map and the post-update outlier check.
void Eskf::update(const FrameSystem& system, FrameResult* result) {
  if (system.accepted == 0) return;
  const EquivalentMeasurement m = equivalent_measurement(system.A, system.b, options_.eigen_rel_eps);
  result->update_rank = m.rank;
  if (m.rank == 0) return;
  const int nx = static_cast<int>(system.A.rows());
  const VecX dx = joseph_update(m, clone_base(), &P_);
  inject(dx);
  ++stats_.updates;
  const VecX dx_c = dx.tail(nx);
  const MatX P_cc = P_.bottomRightCorner(nx, nx);
  for (std::size_t j = 0; j < system.accepted; ++j) {
    const EliminatedLandmark& lm = pool_[j];
    LandmarkEstimate est;
    back_substitute(lm, dx_c, P_cc, &est.p_world, &est.cov);
    map_[lm.id] = est;
    reject_post_update_outliers(j, system.used_observations[j], result);
  }
}

// The paper's post-update angular threshold: observations of landmark pool_[landmark] whose angle
// to the updated point exceeds post_update_outlier_sigma·σ are reported (and, in `window` mode,
// dropped from the track).
void Eskf::reject_post_update_outliers(std::size_t landmark, const std::vector<std::size_t>& used,
                                       FrameResult* result) {
  const EliminatedLandmark& lm = pool_[landmark];
  const Vec3& p_world = map_[lm.id].p_world;
  Track& track = tracks_[lm.id];
  std::vector<bool> drop(track.observations.size(), false);
  for (const std::size_t i : used) {
    const TrackObservation& o = track.observations[i];
    const ShiftedPose c = observation_pose(o);
    Vec3 p_body, p_cam;
    predict_point_cam(c.R_world_body, c.p_world, T_body_cam_[static_cast<std::size_t>(o.bearing.cam)], p_world,
                      &p_body, &p_cam);
    const double angle = std::atan2(o.bearing.z_cam.cross(p_cam).norm(), o.bearing.z_cam.dot(p_cam));
    if (angle > options_.post_update_outlier_sigma * o.bearing.sigma_rad) {
      drop[i] = true;
      result->rejected.push_back({o.t_ns, o.bearing.cam, lm.id});
    }
  }
  if (options_.policy == ObservationPolicy::window) {
    std::vector<TrackObservation> kept;
    for (std::size_t i = 0; i < track.observations.size(); ++i) {
      if (!drop[i]) kept.push_back(track.observations[i]);
    }
    track.observations = std::move(kept);
  }
}

// `once`: every selected track has now been used (or refused), so its observations are spent;
// `window`: tracks not seen in this frame cannot be used any more.
void Eskf::retire_tracks(const std::vector<int>& selected, long frame) {
  if (options_.policy == ObservationPolicy::once) {
    for (const int id : selected) tracks_.erase(id);
    return;
  }
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = it->second.last_frame != frame ? tracks_.erase(it) : std::next(it);
  }
}

void Eskf::add_to_stats(const FrameResult& result) {
  stats_.landmarks_used += result.landmarks_used;
  stats_.observations_used += result.observations_used;
  stats_.landmarks_rejected_chi2 += result.landmarks_rejected_chi2;
  stats_.observations_rejected += static_cast<long>(result.rejected.size());
}

}  // namespace sb::eskf
