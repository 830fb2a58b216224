#include "spherebench/vio/pipeline/filter_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Cholesky>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb::vio {
namespace {

// Three significant digits, for figures in messages.
std::string sig3(double v) { return format_significant(v, 3); }

// A start from the data at frame `first` (static, dynamic or auto; not truth). The dynamic
// initialisation's window — its frames' observations and the time their source took — is left in
// `window`, even when the initialisation then fails: the filter takes those frames as they are.
struct DataStart {
  eskf::ImuState state;
  eskf::Mat15 P0 = eskf::Mat15::Zero();
  std::string choice;  // how and why
  bool at_rest = false;  // the static initialisation started it
};

DataStart start_from_data(const FilterInputs& in, const std::vector<TimeNs>& frame_t_ns, std::size_t first,
                          InitMode mode, const ObservationSource& source, const eskf::EskfOptions& filter_options,
                          const VioRunOptions& run_options, std::vector<eskf::DynamicInitFrame>* window,
                          std::vector<double>* window_seconds) {
  using clock = std::chrono::steady_clock;
  window->clear();
  window_seconds->clear();
  const TimeNs t0 = frame_t_ns[first];
  DataStart out;
  eskf::StaticInitOptions o = run_options.static_init;
  o.gravity_mps2 = -filter_options.propagation.gravity_world.z();
  const std::string prefix = mode == InitMode::auto_select ? "auto: " : "";
  std::string not_static;  // why the stillness test failed, when it ran
  if (mode != InitMode::dynamic) {
    try {
      const eskf::StaticInitResult init = eskf::static_initialize(in.imu, t0, in.imu_noise, o, in.imu_source);
      out.state = init.state;
      out.P0 = init.P0;
      out.at_rest = true;
      out.choice = prefix + "static: at rest over the " + (first == 0 ? "first " : "next ") + format_shortest(o.window_s) + " s (" +
                   std::to_string(init.samples) + " IMU samples; the " + format_shortest(o.block_s) +
                   " s means spread by " + sig3(init.accel_std_mps2) + " m/s^2 and " + sig3(init.gyro_std_radps) +
                   " rad/s, limits " + format_shortest(o.max_accel_std_mps2) + " and " +
                   format_shortest(o.max_gyro_std_radps) + "; raw sd " + sig3(init.accel_raw_std_mps2) +
                   " m/s^2 and " + sig3(init.gyro_raw_std_radps) + " rad/s)";
      return out;
    } catch (const InputError& e) {
      if (mode != InitMode::auto_select) throw;
      const std::string what = e.what();
      not_static = what.substr(0, what.find(" — "));
    }
  }
  // The window's observations, from the initialisation's own source when there is one (an image
  // front-end that needs no pose), else the run's source (truth tracks).
  eskf::DynamicInitOptions d = run_options.dynamic_init;
  d.gravity_mps2 = o.gravity_mps2;
  const auto window_ns = static_cast<TimeNs>(std::llround(d.window_s * 1e9));
  const ObservationSource& init_source = run_options.init_source ? run_options.init_source : source;
  const eskf::ImuState no_prediction;
  for (std::size_t i = first; i < frame_t_ns.size() && frame_t_ns[i] - t0 <= window_ns; ++i) {
    eskf::DynamicInitFrame f;
    f.t_ns = frame_t_ns[i];
    const auto a = clock::now();
    init_source(i, f.t_ns, no_prediction, &f.observations);
    window_seconds->push_back(std::chrono::duration<double>(clock::now() - a).count());
    window->push_back(std::move(f));
  }
  eskf::DynamicInitResult init;
  try {
    init = eskf::dynamic_initialize(in.imu, *window, in.rig, in.imu_noise, d, in.imu_source);
  } catch (const InputError& e) {
    if (not_static.empty()) throw;
    throw InputError(not_static + ", and " + e.what() + " [init auto: neither initialisation could start]");
  }
  out.state = init.state;
  out.P0 = init.P0;
  out.choice = prefix + "dynamic: " + (not_static.empty() ? "" : "not at rest (" + not_static + "); ") +
               "visual-inertial alignment over the " + (first == 0 ? "first " : "next ") + format_shortest(d.window_s) + " s (" +
               std::to_string(init.frames) + " frames, " + std::to_string(init.landmarks) + " landmarks, " +
               std::to_string(init.observations) + " observations; gravity " +
               sig3(init.gravity_norm_unconstrained_mps2) + " m/s^2 before scaling, residual " +
               sig3(init.residual_rms_deg) + " deg; speed " + sig3(init.state.v_world.norm()) + " m/s)";
  return out;
}

// The re-initialised state keeps the gauge: position and yaw continue from the IMU's dead
// reckoning `predicted` (a fresh start cannot know them: they are unobservable), roll, pitch and
// velocity come from the initialisation `fresh` (in its own world, yaw and position 0).
// P0: the initialisation's, with the position covariance and the world-yaw variance carried over
// from `P_predicted` (their correlations with the rest are dropped).
void keep_gauge(const eskf::ImuState& predicted, const eskf::Mat15& P_predicted, DataStart* fresh) {
  const Mat3 R_rel = predicted.R_world_body * fresh->state.R_world_body.transpose();
  const Mat3 R_yaw = Eigen::AngleAxisd(std::atan2(R_rel(1, 0), R_rel(0, 0)), Vec3::UnitZ()).toRotationMatrix();
  fresh->state.R_world_body = R_yaw * fresh->state.R_world_body;
  fresh->state.v_world = R_yaw * fresh->state.v_world;
  fresh->state.p_world = predicted.p_world;
  fresh->state.t_ns = predicted.t_ns;
  // The biases are the filter's best knowledge (the dynamic alignment does not estimate them; at
  // rest the accelerometer's cannot be told from a tilt), but with the initialisation's prior
  // covariance, so that an estimate a fault corrupted can converge again. At rest the gyro bias is
  // the static initialisation's direct measurement.
  fresh->state.accel_bias = predicted.accel_bias;
  if (!fresh->at_rest) fresh->state.gyro_bias = predicted.gyro_bias;
  fresh->P0.block<3, 3>(eskf::kPos, eskf::kPos) += P_predicted.block<3, 3>(eskf::kPos, eskf::kPos);
  // Right perturbation: a world-yaw error δψ is the body error δθ = R_wbᵀ e_z δψ.
  const Vec3 z_of_pred = predicted.R_world_body.transpose() * Vec3::UnitZ();
  const double var_yaw = z_of_pred.dot(P_predicted.block<3, 3>(eskf::kTheta, eskf::kTheta) * z_of_pred);
  const Vec3 z_body = fresh->state.R_world_body.transpose() * Vec3::UnitZ();
  fresh->P0.block<3, 3>(eskf::kTheta, eskf::kTheta) += var_yaw * z_body * z_body.transpose();
}

}  // namespace

eskf::ImuState truth_state_at(const std::vector<GroundTruthState>& gt, TimeNs t, const std::string& source) {
  if (gt.empty() || t < gt.front().t_ns || t > gt.back().t_ns) {
    throw InputError(source + ": no ground truth at t_ns " + std::to_string(t) + " (it covers [" +
                     (gt.empty() ? std::string("none") : std::to_string(gt.front().t_ns) + ", " +
                                                         std::to_string(gt.back().t_ns)) +
                     "])");
  }
  auto it = std::lower_bound(gt.begin(), gt.end(), t, [](const GroundTruthState& g, TimeNs v) { return g.t_ns < v; });
  const GroundTruthState& b = *it;
  const GroundTruthState& a = it == gt.begin() ? b : *(it - 1);
  const double w = b.t_ns == a.t_ns ? 1.0 : static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  eskf::ImuState x;
  x.t_ns = t;
  x.R_world_body = a.q_world_body.normalized().slerp(w, b.q_world_body.normalized()).toRotationMatrix();
  x.p_world = (1 - w) * a.p_world + w * b.p_world;
  x.v_world = (1 - w) * a.v_world + w * b.v_world;
  x.accel_bias = (1 - w) * a.accel_bias + w * b.accel_bias;
  x.gyro_bias = (1 - w) * a.gyro_bias + w * b.gyro_bias;
  return x;
}

namespace {

// The filter's start: from the ground truth (init truth) or from the data (static, dynamic or
// auto: its window's frames kept for the run), and the truth → filter world gauge (the yaw and
// translation of the first pose).
void initialize_filter(const FilterInputs& in, const std::vector<TimeNs>& frame_t_ns, const ObservationSource& source,
                       const eskf::EskfOptions& filter_options, const VioRunOptions& run_options, eskf::Eskf* filter,
                       VioRunResult* out, std::vector<eskf::DynamicInitFrame>* window,
                       std::vector<double>* window_seconds) {
  const std::string& gt_source = in.gt_source;
  const TimeNs t0 = frame_t_ns.front();
  out->has_truth = !in.ground_truth.empty();
  if (!out->has_truth && run_options.init == InitMode::truth) {
    throw InputError(gt_source + ": missing or empty, and init truth starts the filter from the ground truth "
                     "(use init static)");
  }
  if (run_options.init == InitMode::truth) {
    const eskf::ImuState g0 = truth_state_at(in.ground_truth, t0, gt_source);
    if (!g0.v_world.allFinite() || !g0.gyro_bias.allFinite() || !g0.accel_bias.allFinite()) {
      throw InputError(gt_source + ": the ground truth has poses only (no velocities or biases), and init truth "
                       "starts the filter from the whole state; use init static or auto");
    }
    eskf::Vec15 sd;
    sd << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-3, 1e-3, 1e-3;
    filter->initialize(truth_state_at(in.ground_truth, t0, gt_source), sd.array().square().matrix().asDiagonal());
    out->init_choice = "truth: the ground truth at the first frame";
  } else {
    const DataStart init = start_from_data(in, frame_t_ns, 0, run_options.init, source, filter_options, run_options,
                                           window, window_seconds);
    filter->initialize(init.state, init.P0);
    const eskf::ImuState& start = init.state;
    out->init_choice = init.choice;
    // Truth → filter world: the yaw and translation of the first pose (the gauge).
    if (out->has_truth) {
      const eskf::ImuState g0 = truth_state_at(in.ground_truth, t0, gt_source);
      const Mat3 R = start.R_world_body * g0.R_world_body.transpose();
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      out->T_filter_truth.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
      out->T_filter_truth.translation() = start.p_world - out->T_filter_truth.linear() * g0.p_world;
    }
  }
}

// The frame's truth in the filter's world, the errors against it and their NEES.
void compare_with_truth(const FilterInputs& in, const Transform& T_filter_truth, VioFrameRecord* r) {
  eskf::ImuState g = truth_state_at(in.ground_truth, r->t_ns, in.gt_source);
  g.R_world_body = T_filter_truth.linear() * g.R_world_body;
  g.p_world = T_filter_truth * g.p_world;
  g.v_world = T_filter_truth.linear() * g.v_world;
  r->truth = g;
  const eskf::Vec15 e = eskf::boxminus(g, r->state);
  r->nees_theta = eskf::block_nees(e, r->P, eskf::kTheta, 3);
  r->nees_pos = eskf::block_nees(e, r->P, eskf::kPos, 3);
  r->nees_full = e.dot(r->P.ldlt().solve(e));
  r->err_pos_m = e.segment<3>(eskf::kPos).norm();
  r->err_theta_rad = e.segment<3>(eskf::kTheta).norm();
}

}  // namespace

VioRunResult run_filter(const FilterInputs& in, const std::vector<TimeNs>& frame_t_ns,
                        const ObservationSource& source, const eskf::EskfOptions& filter_options,
                        const VioRunOptions& run_options, const VioProgress& progress,
                        const FrameObserver& on_frame) {
  using clock = std::chrono::steady_clock;
  const std::vector<ImuSample>& imu = in.imu;
  VioRunResult out;
  if (frame_t_ns.empty()) return out;
  // The dynamic initialisation's window: its frames' observations, handed to the filter as they are.
  std::vector<eskf::DynamicInitFrame> window;
  std::vector<double> window_seconds;
  eskf::Eskf filter(in.rig, in.imu_noise, filter_options);
  initialize_filter(in, frame_t_ns, source, filter_options, run_options, &filter, &out, &window, &window_seconds);
  // IMU lookahead: the cubic interpolation uses two samples past the frame.
  TimeNs period = 5'000'000;
  if (imu.size() > 2) period = imu[imu.size() / 2 + 1].t_ns - imu[imu.size() / 2].t_ns;
  std::size_t next = 0;
  std::vector<PixelObservation> observations;
  std::size_t window_first = 0;             // the frame the window's observations start at
  bool reinitialize = false;                // tracking was lost at lost_t_ns: re-initialise now
  TimeNs lost_t_ns = 0;
  bool retry_after_window = false;          // a re-initialisation failed: try again after its window
  eskf::ZeroVelocityDetector stillness(in.rig, run_options.zero_velocity);
  for (std::size_t i = 0; i < frame_t_ns.size(); ++i) {
    const TimeNs t = frame_t_ns[i];
    // Two samples past the frame time for the cubic interpolation: normally within two periods,
    // after a gap the first two after it (the frame is then propagated across the gap).
    const auto after_frame =
        std::upper_bound(imu.begin(), imu.end(), t, [](TimeNs v, const ImuSample& s) { return v < s.t_ns; });
    const std::size_t needed = static_cast<std::size_t>(after_frame - imu.begin()) + 2;
    while (next < imu.size() && (imu[next].t_ns <= t + 2 * period || next < needed)) {
      filter.add_imu(imu[next++]);
    }
    if (imu.empty() || imu.back().t_ns < t) break;  // the IMU ends before this frame
    VioFrameRecord r;
    r.t_ns = t;
    auto a = clock::now();
    if (reinitialize) {
      // Tracking was lost at the last frame: a fresh start from here, the gauge kept.
      ReinitializationEvent event;
      event.requested_t_ns = lost_t_ns;
      event.t_ns = t;
      const eskf::ImuState dead_reckoned = filter.predict(t);
      const eskf::Mat15 P_dead_reckoned = filter.imu_covariance();
      window_first = i;
      try {
        DataStart fresh = start_from_data(in, frame_t_ns, i, InitMode::auto_select, source, filter_options,
                                          run_options, &window, &window_seconds);
        keep_gauge(dead_reckoned, P_dead_reckoned, &fresh);
        filter.initialize(fresh.state, fresh.P0);
        event.succeeded = true;
        event.how = fresh.choice;
      } catch (const InputError& e) {
        // The filter carries on with the IMU and the window's observations; the next try follows
        // the window (a try without one — nothing left to look at — ends the attempts).
        event.how = e.what();
        retry_after_window = !window.empty();
      }
      out.reinitializations.push_back(std::move(event));
      reinitialize = false;
    }
    const eskf::ImuState predicted = filter.predict(t);
    r.seconds = std::chrono::duration<double>(clock::now() - a).count();
    a = clock::now();
    observations.clear();
    if (i >= window_first && i - window_first < window.size()) {
      observations = window[i - window_first].observations;
      r.source_seconds = window_seconds[i - window_first];
      if (retry_after_window && i + 1 - window_first == window.size()) {
        retry_after_window = false;
        reinitialize = true;  // lost_t_ns stays the loss's
      }
    } else {
      source(i, t, predicted, &observations);
      r.source_seconds = std::chrono::duration<double>(clock::now() - a).count();
    }
    r.observations = static_cast<int>(observations.size());
    a = clock::now();
    r.result = filter.process_frame(t, observations);
    if (run_options.zero_velocity.enabled) {
      r.stillness = stillness.observe(t, observations);
      if (r.stillness.still) {
        r.zero_velocity = filter.update_zero_velocity(run_options.zero_velocity.sigma_mps, &r.zero_velocity_chi2);
      }
    }
    r.seconds += std::chrono::duration<double>(clock::now() - a).count();
    r.state = filter.state();
    r.time_offset_s = filter.time_offset_s();
    r.time_offset_sigma_s = filter.time_offset_sigma_s();
    r.P = filter.imu_covariance();
    if (out.has_truth) {
      compare_with_truth(in, out.T_filter_truth, &r);
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      r.nees_theta = r.nees_pos = r.nees_full = r.err_pos_m = r.err_theta_rad = nan;
    }
    if (on_frame && on_frame(i, r) && !reinitialize && !retry_after_window) {
      reinitialize = true;
      lost_t_ns = t;
    }
    out.frames.push_back(std::move(r));
    if (progress) progress(i + 1, frame_t_ns.size());
  }
  out.stats = filter.stats();
  return out;
}

}  // namespace sb::vio
