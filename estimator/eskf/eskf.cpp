#include "eskf/eskf.h"

#include <algorithm>
#include <set>
#include <string>

#include <Eigen/Cholesky>

#include "common/chi2.h"
#include "common/error.h"
#include "geometry/so3.h"

namespace sb::eskf {

bool operator==(const EskfOptions& a, const EskfOptions& b) {
  const RayTriangulationOptions &ta = a.triangulation, &tb = b.triangulation;
  return a.window == b.window && a.policy == b.policy && a.residual == b.residual &&
         a.pixel_sigma_px == b.pixel_sigma_px && a.chi2_probability == b.chi2_probability &&
         a.post_update_outlier_sigma == b.post_update_outlier_sigma && ta.min_parallax_deg == tb.min_parallax_deg &&
         ta.min_depth_m == tb.min_depth_m && ta.max_depth_m == tb.max_depth_m && ta.outlier_sigma == tb.outlier_sigma &&
         ta.iterations == tb.iterations && a.max_landmarks_per_update == b.max_landmarks_per_update &&
         a.eigen_rel_eps == b.eigen_rel_eps && a.propagation.max_step_s == b.propagation.max_step_s &&
         a.propagation.gravity_world == b.propagation.gravity_world;
}

Eskf::Eskf(const Rig& rig, const ImuNoise& imu_noise, const EskfOptions& options)
    : rig_(rig), options_(options), propagator_(imu_noise, options.propagation) {
  if (rig.cameras.empty()) throw InputError("eskf: the rig has no cameras");
  if (options_.window < 2) throw InputError("eskf: window must be at least 2 clones");
  if (!(options_.pixel_sigma_px > 0.0)) throw InputError("eskf: pixel_sigma_px must be > 0");
  if (!(options_.chi2_probability > 0.0 && options_.chi2_probability < 1.0)) {
    throw InputError("eskf: chi2_probability must be in (0, 1)");
  }
  for (const RigCamera& c : rig.cameras) T_body_cam_.push_back(c.T_body_cam());
}

void Eskf::initialize(const ImuState& x, const Mat15& P0) {
  x_ = x;
  P_ = P0;
  P_ = 0.5 * (P_ + P_.transpose());
  clones_.clear();
  tracks_.clear();
  map_.clear();
  initialized_ = true;
}

void Eskf::add_imu(const ImuSample& sample) {
  const long before = imu_.duplicates_skipped();
  imu_.add(sample);
  stats_.propagation.duplicates_skipped += imu_.duplicates_skipped() - before;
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
  P.topRightCorner(n, kCloneDim) = P_.leftCols(kCloneDim);  // [δθ, δp] of the IMU are columns 0–5
  P.bottomLeftCorner(kCloneDim, n) = P_.topRows(kCloneDim);
  P.bottomRightCorner(kCloneDim, kCloneDim) = P_.topLeftCorner(kCloneDim, kCloneDim);
  P_ = std::move(P);
  clones_.push_back({frame_counter_, t_ns, x_.R_world_body, x_.p_world});
}

void Eskf::marginalize_oldest() {
  const int n = static_cast<int>(P_.rows());
  const int keep = n - kImuDim - kCloneDim;
  MatX P(n - kCloneDim, n - kCloneDim);
  P.topLeftCorner(kImuDim, kImuDim) = P_.topLeftCorner(kImuDim, kImuDim);
  P.topRightCorner(kImuDim, keep) = P_.topRightCorner(kImuDim, keep);
  P.bottomLeftCorner(keep, kImuDim) = P_.bottomLeftCorner(keep, kImuDim);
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
  for (std::size_t i = 0; i < clones_.size(); ++i) {
    const auto d = dx.segment<6>(kImuDim + kCloneDim * static_cast<int>(i));
    clones_[i].R_world_body = clones_[i].R_world_body * so3_exp(d.head<3>());
    clones_[i].p_world += d.tail<3>();
  }
}

FrameResult Eskf::process_frame(TimeNs t_ns, const std::vector<PixelObservation>& observations) {
  if (!initialized_) throw std::logic_error("Eskf::process_frame before initialize");
  if (t_ns < x_.t_ns) {
    throw InputError("eskf: frame at t_ns " + std::to_string(t_ns) + " is before the filter time " +
                     std::to_string(x_.t_ns));
  }
  if (imu_.empty() || t_ns > imu_.last_ns()) {
    throw InputError("eskf: no IMU samples up to the frame at t_ns " + std::to_string(t_ns));
  }
  FrameResult result;
  ++stats_.frames;
  propagate_to(t_ns);
  const long frame = frame_counter_;
  augment(t_ns);
  ++frame_counter_;

  // Observations → tracks.
  std::set<int> seen_now;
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
    Track& t = tracks_[o.id];
    t.observations.push_back({frame, t_ns, b});
    t.last_frame = frame;
    seen_now.insert(o.id);
  }

  // Which landmarks update now.
  const bool window_full = static_cast<int>(clones_.size()) > options_.window;
  const long oldest = clones_.front().frame;
  std::vector<int> selected;
  for (const auto& [id, track] : tracks_) {
    std::set<long> frames;
    for (const TrackObservation& o : track.observations) frames.insert(o.frame);
    if (frames.size() < 2) continue;
    const bool observed_now = seen_now.count(id) > 0;
    if (options_.policy == ObservationPolicy::window) {
      if (observed_now) selected.push_back(id);
    } else {
      const bool ends = !observed_now;
      const bool about_to_lose = window_full && *frames.begin() == oldest;
      if (ends || about_to_lose) selected.push_back(id);
    }
  }
  if (options_.max_landmarks_per_update > 0 &&
      static_cast<int>(selected.size()) > options_.max_landmarks_per_update) {
    selected.resize(static_cast<std::size_t>(options_.max_landmarks_per_update));
  }

  // Linearise, gate, accumulate.
  const int nc = static_cast<int>(clones_.size());
  const int nx = kCloneDim * nc;
  MatX P_cc = P_.bottomRightCorner(nx, nx);
  const Eigen::LDLT<MatX> P_cc_ldlt(P_cc);
  const MatX P_cc_inv = P_cc_ldlt.solve(MatX::Identity(nx, nx));
  MatX A = MatX::Zero(nx, nx);
  VecX b = VecX::Zero(nx);
  std::vector<EliminatedLandmark> accepted;
  std::vector<std::vector<std::size_t>> accepted_obs;  // indices into the track's observations
  std::vector<Ray> rays;
  std::vector<bool> inlier;
  for (const int id : selected) {
    Track& track = tracks_[id];
    rays.clear();
    for (const TrackObservation& o : track.observations) {
      const Clone& c = clones_[static_cast<std::size_t>(slot_of(o.frame))];
      const Transform& T_bc = T_body_cam_[static_cast<std::size_t>(o.bearing.cam)];
      rays.push_back({c.p_world + c.R_world_body * T_bc.translation(), c.R_world_body * T_bc.linear(),
                      o.bearing.z_cam, o.bearing.sigma_rad});
    }
    Vec3 p_world;
    const auto known = map_.find(id);
    const Vec3* guess = options_.policy == ObservationPolicy::window && known != map_.end() ? &known->second.p_world
                                                                                            : nullptr;
    if (!triangulate_rays(rays, options_.triangulation, &p_world, &inlier, guess)) {
      ++result.landmarks_untriangulated;
      continue;
    }
    LandmarkSystem sys;
    sys.id = id;
    sys.p_world = p_world;
    std::vector<std::size_t> used;
    std::set<long> used_frames;
    for (std::size_t i = 0; i < track.observations.size(); ++i) {
      const TrackObservation& o = track.observations[i];
      if (!inlier[i]) {
        result.rejected.push_back({o.t_ns, o.bearing.cam, id});
        continue;
      }
      const int slot = slot_of(o.frame);
      const Clone& c = clones_[static_cast<std::size_t>(slot)];
      WhitenedResidual w;
      if (!whitened_residual(o.bearing, options_.residual, c.R_world_body, c.p_world,
                             T_body_cam_[static_cast<std::size_t>(o.bearing.cam)], p_world, &w)) {
        continue;
      }
      sys.clone.push_back(slot);
      sys.rows.push_back(w);
      used.push_back(i);
      used_frames.insert(o.frame);
    }
    if (used_frames.size() < 2) {
      ++result.landmarks_untriangulated;
      continue;
    }
    EliminatedLandmark e;
    if (!eliminate_landmark(sys, nc, &e)) {
      ++result.landmarks_untriangulated;
      continue;
    }
    if (static_cast<std::size_t>(e.dof) >= chi2_threshold_.size()) {
      for (std::size_t d = chi2_threshold_.size(); d <= static_cast<std::size_t>(e.dof); ++d) {
        chi2_threshold_.push_back(d == 0 ? 0.0 : chi2_quantile(options_.chi2_probability, static_cast<double>(d)));
      }
    }
    const double chi2 = landmark_chi2(e, P_cc_inv);
    if (e.dof > 0 && chi2 > chi2_threshold_[static_cast<std::size_t>(e.dof)]) {
      ++result.landmarks_rejected_chi2;
      for (const std::size_t i : used) {
        result.rejected.push_back({track.observations[i].t_ns, track.observations[i].bearing.cam, id});
      }
      if (options_.policy == ObservationPolicy::window) {
        // Do not re-try the same observations every frame.
        track.observations.clear();
      }
      continue;
    }
    A += e.A_reduced;
    b += e.b_reduced;
    result.observations_used += static_cast<int>(used.size());
    accepted.push_back(std::move(e));
    accepted_obs.push_back(std::move(used));
  }
  result.landmarks_used = static_cast<int>(accepted.size());

  // The update.
  if (!accepted.empty()) {
    const EquivalentMeasurement m = equivalent_measurement(A, b, options_.eigen_rel_eps);
    result.update_rank = m.rank;
    if (m.rank > 0) {
      const VecX dx = joseph_update(m, kImuDim, &P_);
      inject(dx);
      ++stats_.updates;
      const VecX dx_c = dx.tail(nx);
      P_cc = P_.bottomRightCorner(nx, nx);
      for (std::size_t j = 0; j < accepted.size(); ++j) {
        LandmarkEstimate est;
        back_substitute(accepted[j], dx_c, P_cc, &est.p_world, &est.cov);
        map_[accepted[j].id] = est;
        // The paper's post-update angular threshold.
        Track& track = tracks_[accepted[j].id];
        std::vector<bool> drop(track.observations.size(), false);
        for (const std::size_t i : accepted_obs[j]) {
          const TrackObservation& o = track.observations[i];
          const Clone& c = clones_[static_cast<std::size_t>(slot_of(o.frame))];
          Vec3 p_body, p_cam;
          predict_point_cam(c.R_world_body, c.p_world, T_body_cam_[static_cast<std::size_t>(o.bearing.cam)],
                            est.p_world, &p_body, &p_cam);
          const double angle = std::atan2(o.bearing.z_cam.cross(p_cam).norm(), o.bearing.z_cam.dot(p_cam));
          if (angle > options_.post_update_outlier_sigma * o.bearing.sigma_rad) {
            drop[i] = true;
            result.rejected.push_back({o.t_ns, o.bearing.cam, accepted[j].id});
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
    }
  }
  // `once`: every selected track has now been used (or refused); its observations are spent.
  if (options_.policy == ObservationPolicy::once) {
    for (const int id : selected) tracks_.erase(id);
  }
  // Tracks neither seen now nor usable any more.
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = (it->second.last_frame != frame && options_.policy == ObservationPolicy::window) ? tracks_.erase(it)
                                                                                          : std::next(it);
  }
  while (static_cast<int>(clones_.size()) > options_.window) marginalize_oldest();

  stats_.landmarks_used += result.landmarks_used;
  stats_.observations_used += result.observations_used;
  stats_.landmarks_rejected_chi2 += result.landmarks_rejected_chi2;
  stats_.observations_rejected += static_cast<long>(result.rejected.size());
  return result;
}

}  // namespace sb::eskf
