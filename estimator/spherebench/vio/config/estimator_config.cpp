#include "spherebench/vio/config/estimator_config.h"

#include <cstdio>
#include <numbers>
#include <set>
#include <sstream>

#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_reader.h"

namespace sb {
namespace {

constexpr int kMaxPanoramaPx = 16384;

std::string fmt(double v) { return format_shortest(v); }
std::string shown(const YamlNode& n) { return n.shown(); }

bool open_section(const YamlNode& node, std::initializer_list<std::string_view> allowed) {
  return node.open_section(allowed);
}

int int_in(const YamlNode& n, int lo, int hi) { return n.as_int_in(lo, hi); }

int int_at_least(const YamlNode& n, int lo) {
  const int v = n.as_int();
  if (v < lo) n.fail("expected an integer >= " + std::to_string(lo) + ", got " + shown(n));
  return v;
}

double degrees_in(const YamlNode& n, double hi) {
  const double v = n.as_double();
  if (!(v > 0.0 && v <= hi)) n.fail("expected a value in (0, " + fmt(hi) + "] degrees, got " + shown(n));
  return v;
}

void parse_panorama(const YamlNode& node, PanoramaConfig& c) {
  if (!open_section(node, {"radius_m", "fov_h_deg", "fov_v_deg", "width_px", "height_px", "T_body_pano"})) {
    return;
  }
  if (node.has("radius_m")) {
    const YamlNode n = node.child("radius_m");
    const double v = n.as_double();
    if (!(v > 0.0)) n.fail("expected a radius > 0 metres, got " + shown(n));
    c.radius_m = v;
  }
  if (node.has("fov_h_deg")) c.fov_h_deg = degrees_in(node.child("fov_h_deg"), 360.0);
  if (node.has("fov_v_deg")) c.fov_v_deg = degrees_in(node.child("fov_v_deg"), 180.0);
  if (node.has("width_px")) c.width_px = int_in(node.child("width_px"), 1, kMaxPanoramaPx);
  if (node.has("height_px")) c.height_px = int_in(node.child("height_px"), 1, kMaxPanoramaPx);
  if (node.has("T_body_pano")) {
    const YamlNode n = node.child("T_body_pano");
    c.T_body_pano = checked_rigid_transform(n.as_matrix4(), n);
  }
}

void parse_features(const YamlNode& node, FeatureConfig& c) {
  if (!open_section(node, {"fast_threshold", "cell_px", "max_per_cell", "border_px"})) return;
  if (node.has("fast_threshold")) c.fast_threshold = int_in(node.child("fast_threshold"), 1, 255);
  if (node.has("cell_px")) c.cell_px = int_at_least(node.child("cell_px"), 4);
  if (node.has("max_per_cell")) c.max_per_cell = int_at_least(node.child("max_per_cell"), 1);
  if (node.has("border_px")) c.border_px = int_at_least(node.child("border_px"), 0);
}

double positive(const YamlNode& n, const std::string& what) {
  const double v = n.as_double();
  if (!(v > 0.0)) n.fail("expected " + what + " > 0, got " + shown(n));
  return v;
}

bool boolean(const YamlNode& n) {
  const std::string v = n.as_string();
  if (v == "true") return true;
  if (v == "false") return false;
  n.fail("expected true or false, got " + shown(n));
  return false;
}

void parse_eskf(const YamlNode& node, EskfConfig& c) {
  if (!open_section(node, {"window", "policy", "residual", "pixel_sigma_px", "chi2_probability",
                           "post_update_outlier_sigma", "min_parallax_deg", "min_depth_m", "max_depth_m",
                           "triangulation_outlier_sigma", "max_landmarks_per_update", "max_imu_step_s",
                           "max_imu_gap_s", "imu_gap_gyro_noise", "imu_gap_accel_noise", "gravity_mps2",
                           "estimate_time_offset", "time_offset_sigma_s", "rolling_shutter"})) {
    return;
  }
  if (node.has("estimate_time_offset")) c.estimate_time_offset = boolean(node.child("estimate_time_offset"));
  if (node.has("rolling_shutter")) c.rolling_shutter = boolean(node.child("rolling_shutter"));
  if (node.has("time_offset_sigma_s")) {
    c.time_offset_sigma_s = positive(node.child("time_offset_sigma_s"), "a standard deviation (s)");
  }
  if (node.has("window")) c.window = int_in(node.child("window"), 2, 32);
  if (node.has("policy")) {
    const YamlNode n = node.child("policy");
    const std::string v = n.as_string();
    if (v == "once") {
      c.policy = eskf::ObservationPolicy::once;
    } else if (v == "window") {
      c.policy = eskf::ObservationPolicy::window;
    } else {
      n.fail("expected once or window, got " + shown(n));
    }
  }
  if (node.has("residual")) {
    const YamlNode n = node.child("residual");
    const std::string v = n.as_string();
    if (v == "bearing_3d") {
      c.residual = eskf::ResidualForm::bearing_3d;
    } else if (v == "tangent_2d") {
      c.residual = eskf::ResidualForm::tangent_2d;
    } else {
      n.fail("expected bearing_3d or tangent_2d, got " + shown(n));
    }
  }
  if (node.has("pixel_sigma_px")) c.pixel_sigma_px = positive(node.child("pixel_sigma_px"), "a pixel sigma");
  if (node.has("chi2_probability")) {
    const YamlNode n = node.child("chi2_probability");
    const double v = n.as_double();
    if (!(v > 0.0 && v < 1.0)) n.fail("expected a probability in (0, 1), got " + shown(n));
    c.chi2_probability = v;
  }
  if (node.has("post_update_outlier_sigma")) {
    c.post_update_outlier_sigma = positive(node.child("post_update_outlier_sigma"), "a threshold in sigmas");
  }
  if (node.has("min_parallax_deg")) {
    const YamlNode n = node.child("min_parallax_deg");
    const double v = n.as_double();
    if (!(v >= 0.0 && v < 90.0)) n.fail("expected an angle in [0, 90) degrees, got " + shown(n));
    c.triangulation.min_parallax_rad = v * std::numbers::pi / 180.0;
  }
  if (node.has("min_depth_m")) c.triangulation.min_depth_m = positive(node.child("min_depth_m"), "a depth");
  if (node.has("max_depth_m")) c.triangulation.max_depth_m = positive(node.child("max_depth_m"), "a depth");
  if (c.triangulation.max_depth_m <= c.triangulation.min_depth_m) {
    node.fail("expected max_depth_m > min_depth_m, got " + fmt(c.triangulation.max_depth_m) + " <= " +
              fmt(c.triangulation.min_depth_m));
  }
  if (node.has("triangulation_outlier_sigma")) {
    c.triangulation.outlier_sigma = positive(node.child("triangulation_outlier_sigma"), "a threshold in sigmas");
  }
  if (node.has("max_landmarks_per_update")) {
    c.max_landmarks_per_update = int_at_least(node.child("max_landmarks_per_update"), 0);
  }
  if (node.has("max_imu_step_s")) c.propagation.max_step_s = positive(node.child("max_imu_step_s"), "a step");
  if (node.has("max_imu_gap_s")) c.propagation.max_gap_s = positive(node.child("max_imu_gap_s"), "a gap length");
  if (node.has("imu_gap_gyro_noise")) {
    const YamlNode n = node.child("imu_gap_gyro_noise");
    const double v = n.as_double();
    if (!(v >= 0.0)) n.fail("expected a noise density >= 0 (rad/s/sqrt(Hz)), got " + shown(n));
    c.propagation.gap_gyro_noise_radps_per_rthz = v;
  }
  if (node.has("imu_gap_accel_noise")) {
    const YamlNode n = node.child("imu_gap_accel_noise");
    const double v = n.as_double();
    if (!(v >= 0.0)) n.fail("expected a noise density >= 0 (m/s^2/sqrt(Hz)), got " + shown(n));
    c.propagation.gap_accel_noise_mps2_per_rthz = v;
  }
  if (node.has("gravity_mps2")) {
    c.propagation.gravity_world = Vec3(0.0, 0.0, -positive(node.child("gravity_mps2"), "gravity"));
  }
}


// The klt_ keys of the frontend section (its keys were checked by parse_frontend).
void parse_klt(const YamlNode& node, frontend::KltOptions& k) {
  if (node.has("klt_window_px")) k.window_px = int_in(node.child("klt_window_px"), 3, 101);
  if (node.has("klt_pyramid_levels")) k.pyramid_levels = int_in(node.child("klt_pyramid_levels"), 0, 8);
  if (node.has("klt_max_iterations")) k.max_iterations = int_in(node.child("klt_max_iterations"), 1, 1000);
  if (node.has("klt_epsilon")) k.epsilon = positive(node.child("klt_epsilon"), "a step in pixels");
  if (node.has("klt_max_features_per_camera")) {
    k.max_features_per_camera = int_in(node.child("klt_max_features_per_camera"), 1, 100000);
  }
  if (node.has("klt_grid_cells")) k.grid_cells = int_in(node.child("klt_grid_cells"), 1, 64);
  if (node.has("klt_fast_threshold")) k.fast_threshold = int_in(node.child("klt_fast_threshold"), 1, 255);
  if (node.has("klt_min_distance_px")) {
    const YamlNode n = node.child("klt_min_distance_px");
    const double v = n.as_double();
    if (!(v >= 1.0 && v <= 1000.0)) n.fail("expected a distance in [1, 1000] pixels, got " + shown(n));
    k.min_distance_px = v;
  }
  if (node.has("klt_forward_backward_px")) {
    k.forward_backward_px = positive(node.child("klt_forward_backward_px"), "a distance in pixels");
  }
  if (node.has("klt_ransac_angle_deg")) {
    const YamlNode n = node.child("klt_ransac_angle_deg");
    const double v = n.as_double();
    if (!(v > 0.0 && v < 90.0)) n.fail("expected an angle in (0, 90) degrees, got " + shown(n));
    k.ransac_angle_deg = v;
  }
  if (node.has("klt_threads")) k.threads = int_in(node.child("klt_threads"), 0, 64);
}

void parse_frontend(const YamlNode& node, FrontendConfig& config) {
  if (!open_section(node, {"kind", "pyramid_levels", "cell_px", "max_features", "max_features_per_camera", "max_failures",
                           "max_elevation_deg", "multi_camera", "verify_gate_px", "withhold_span_px", "keyframe_min_tracked", "keyframe_min_angle_deg", "min_depth_m",
                           "max_depth_m", "epipolar_step_px", "epipolar_max_steps", "max_mean_sq_diff",
                           "pixel_error", "clahe", "range_filter", "align_max_iterations", "align_converged_step_px",
                           "align_max_shift_px", "align_estimate_gain", "align_coarse_levels",
                           "seed_convergence_fraction", "klt_window_px", "klt_pyramid_levels",
                           "klt_max_iterations", "klt_epsilon", "klt_max_features_per_camera", "klt_grid_cells",
                           "klt_fast_threshold", "klt_min_distance_px", "klt_forward_backward_px",
                           "klt_ransac_angle_deg", "klt_threads"})) {
    return;
  }
  if (node.has("kind")) {
    const YamlNode n = node.child("kind");
    const std::string v = n.as_string();
    if (v == "hofa") {
      config.kind = FrontendKind::hofa;
    } else if (v == "klt") {
      config.kind = FrontendKind::klt;
    } else {
      n.fail("expected hofa or klt, got " + shown(n));
    }
  }
  frontend::HofaOptions& c = config.hofa;
  if (node.has("pyramid_levels")) c.pyramid_levels = int_in(node.child("pyramid_levels"), 1, 8);
  if (node.has("cell_px")) c.cell_px = int_at_least(node.child("cell_px"), 8);
  if (node.has("max_features")) c.max_features = int_at_least(node.child("max_features"), 1);
  if (node.has("max_features_per_camera")) {
    c.max_features_per_camera = int_at_least(node.child("max_features_per_camera"), 1);
  }
  if (node.has("max_failures")) c.max_failures = int_at_least(node.child("max_failures"), 0);
  if (node.has("max_elevation_deg")) {
    const YamlNode n = node.child("max_elevation_deg");
    const double v = n.as_double();
    if (!(v > 0.0 && v <= 90.0)) n.fail("expected an angle in (0, 90] degrees, got " + shown(n));
    c.max_elevation_deg = v;
  }
  if (node.has("multi_camera")) c.multi_camera = boolean(node.child("multi_camera"));
  if (node.has("verify_gate_px")) c.verify_gate_px = positive(node.child("verify_gate_px"), "a distance in px");
  if (node.has("withhold_span_px")) c.withhold_span_px = positive(node.child("withhold_span_px"), "a length in px");
  if (node.has("keyframe_min_tracked")) c.keyframe_min_tracked = int_at_least(node.child("keyframe_min_tracked"), 0);
  if (node.has("keyframe_min_angle_deg")) {
    c.keyframe_min_angle_deg = positive(node.child("keyframe_min_angle_deg"), "an angle in degrees");
  }
  if (node.has("min_depth_m")) c.min_depth_m = positive(node.child("min_depth_m"), "a depth");
  if (node.has("max_depth_m")) c.max_depth_m = positive(node.child("max_depth_m"), "a depth");
  if (c.max_depth_m <= c.min_depth_m) {
    node.fail("expected max_depth_m > min_depth_m, got " + fmt(c.max_depth_m) + " <= " + fmt(c.min_depth_m));
  }
  if (node.has("epipolar_step_px")) c.epipolar_step_px = positive(node.child("epipolar_step_px"), "a step");
  if (node.has("epipolar_max_steps")) c.epipolar_max_steps = int_at_least(node.child("epipolar_max_steps"), 1);
  if (node.has("max_mean_sq_diff")) {
    c.max_mean_sq_diff = positive(node.child("max_mean_sq_diff"), "a mean squared difference (gray^2)");
  }
  if (node.has("pixel_error")) c.pixel_error = positive(node.child("pixel_error"), "a pixel error");
  if (node.has("clahe")) c.clahe = boolean(node.child("clahe"));
  if (node.has("range_filter")) c.range_filter = boolean(node.child("range_filter"));
  if (node.has("align_max_iterations")) c.align.max_iterations = int_in(node.child("align_max_iterations"), 1, 100);
  if (node.has("align_converged_step_px")) {
    c.align.converged_step_px = positive(node.child("align_converged_step_px"), "a step");
  }
  if (node.has("align_max_shift_px")) c.align.max_shift_px = positive(node.child("align_max_shift_px"), "a shift");
  if (node.has("align_estimate_gain")) c.align.estimate_gain = boolean(node.child("align_estimate_gain"));
  if (node.has("align_coarse_levels")) c.align.coarse_levels = int_in(node.child("align_coarse_levels"), 0, 7);
  if (node.has("seed_convergence_fraction")) {
    const YamlNode n = node.child("seed_convergence_fraction");
    const double v = n.as_double();
    if (!(v > 0.0 && v < 1.0)) n.fail("expected a fraction in (0, 1), got " + shown(n));
    c.depth_filter.convergence_fraction = v;
  }
  parse_klt(node, config.klt);
}

void parse_health(const YamlNode& node, HealthConfig& c) {
  if (!open_section(node, {"min_observations", "lost_frames", "max_rejected_fraction", "min_tested", "reinitialize"})) {
    return;
  }
  if (node.has("min_observations")) c.min_observations = int_in(node.child("min_observations"), 0, 1'000'000);
  if (node.has("lost_frames")) c.lost_frames = int_in(node.child("lost_frames"), 1, 1'000'000);
  if (node.has("max_rejected_fraction")) {
    const YamlNode n = node.child("max_rejected_fraction");
    const double v = n.as_double();
    if (!(v > 0.0 && v <= 1.0)) n.fail("expected a fraction in (0, 1], got " + shown(n));
    c.max_rejected_fraction = v;
  }
  if (node.has("min_tested")) c.min_tested = int_in(node.child("min_tested"), 1, 1'000'000);
  if (node.has("reinitialize")) c.reinitialize = boolean(node.child("reinitialize"));
}

void parse_init(const YamlNode& node, eskf::StaticInitOptions& c, eskf::DynamicInitOptions& d) {
  if (!open_section(node, {"window_s", "block_s", "max_accel_std_mps2", "max_gyro_std_radps", "accel_bias_prior_mps2",
                           "dynamic_window_s", "dynamic_min_frames", "dynamic_min_landmarks",
                           "dynamic_min_observations", "dynamic_max_residual_deg"})) {
    return;
  }
  if (node.has("dynamic_window_s")) d.window_s = positive(node.child("dynamic_window_s"), "a duration (s)");
  if (node.has("dynamic_min_frames")) d.min_frames = int_in(node.child("dynamic_min_frames"), 3, 100'000);
  if (node.has("dynamic_min_landmarks")) d.min_landmarks = int_in(node.child("dynamic_min_landmarks"), 1, 1'000'000);
  if (node.has("dynamic_max_residual_deg")) {
    d.max_residual_deg = positive(node.child("dynamic_max_residual_deg"), "an angle (deg)");
  }
  if (node.has("dynamic_min_observations")) {
    d.min_observations = int_in(node.child("dynamic_min_observations"), 2, 100'000);
  }
  if (node.has("window_s")) c.window_s = positive(node.child("window_s"), "a duration (s)");
  if (node.has("block_s")) c.block_s = positive(node.child("block_s"), "a duration (s)");
  if (node.has("max_accel_std_mps2")) {
    c.max_accel_std_mps2 = positive(node.child("max_accel_std_mps2"), "a standard deviation (m/s^2)");
  }
  if (node.has("max_gyro_std_radps")) {
    c.max_gyro_std_radps = positive(node.child("max_gyro_std_radps"), "a standard deviation (rad/s)");
  }
  if (node.has("accel_bias_prior_mps2")) {
    c.accel_bias_prior_mps2 = positive(node.child("accel_bias_prior_mps2"), "a standard deviation (m/s^2)");
  }
  if (c.block_s * 4.0 > c.window_s) {
    node.fail("block_s " + format_shortest(c.block_s) + " must be at most a quarter of window_s " +
              format_shortest(c.window_s));
  }
}

void parse_zupt(const YamlNode& node, eskf::ZeroVelocityOptions& c) {
  if (!open_section(node, {"enabled", "span_s", "max_disparity_deg", "min_features", "sigma_mps"})) return;
  if (node.has("enabled")) c.enabled = boolean(node.child("enabled"));
  if (node.has("span_s")) c.span_s = positive(node.child("span_s"), "a duration (s)");
  if (node.has("max_disparity_deg")) c.max_disparity_deg = positive(node.child("max_disparity_deg"), "an angle (deg)");
  if (node.has("min_features")) c.min_features = int_in(node.child("min_features"), 1, 1'000'000);
  if (node.has("sigma_mps")) c.sigma_mps = positive(node.child("sigma_mps"), "a velocity (m/s)");
}

void parse_inputs(const YamlNode& node, InputsConfig& c) {
  if (!open_section(node, {"min_mid_tone_fraction", "gyro_range_radps", "accel_range_mps2"})) return;
  if (node.has("min_mid_tone_fraction")) {
    const YamlNode n = node.child("min_mid_tone_fraction");
    const double v = n.as_double();
    if (!(v >= 0.0 && v < 1.0)) n.fail("expected a fraction in [0, 1), got " + shown(n));
    c.min_mid_tone_fraction = v;
  }
  for (const char* key : {"gyro_range_radps", "accel_range_mps2"}) {
    if (!node.has(key)) continue;
    const YamlNode n = node.child(key);
    const double v = n.as_double();
    if (!(v >= 0.0)) n.fail("expected a sensor range >= 0 (0: unknown), got " + shown(n));
    (std::string_view(key) == "gyro_range_radps" ? c.gyro_range_radps : c.accel_range_mps2) = v;
  }
}

// Applies every key present in `root` over `c`.
void parse_into(const YamlNode& root, EstimatorConfig& c) {
  if (!root.raw().IsDefined() || root.raw().IsNull()) return;  // empty document: all defaults
  if (!open_section(root, {"panorama", "features", "eskf", "frontend", "health", "init", "zupt", "inputs"})) return;
  if (root.has("panorama")) parse_panorama(root.child("panorama"), c.panorama);
  if (root.has("features")) parse_features(root.child("features"), c.features);
  if (root.has("eskf")) parse_eskf(root.child("eskf"), c.eskf);
  if (root.has("frontend")) parse_frontend(root.child("frontend"), c.frontend);
  if (root.has("health")) parse_health(root.child("health"), c.health);
  if (root.has("init")) parse_init(root.child("init"), c.init, c.dynamic_init);
  if (root.has("zupt")) parse_zupt(root.child("zupt"), c.zupt);
  if (root.has("inputs")) parse_inputs(root.child("inputs"), c.inputs);
}

}  // namespace

PanoramaSpec PanoramaConfig::to_spec() const {
  PanoramaSpec s;
  s.radius_m = radius_m;
  // deg / 180 first, so that 360° and 180° give exactly 2π and π.
  s.fov_h_rad = fov_h_deg / 180.0 * std::numbers::pi;
  s.fov_v_rad = fov_v_deg / 180.0 * std::numbers::pi;
  s.width_px = width_px;
  s.height_px = height_px;
  s.T_body_pano = T_body_pano;
  return s;
}

bool operator==(const PanoramaConfig& a, const PanoramaConfig& b) {
  if (a.T_body_pano.has_value() != b.T_body_pano.has_value()) return false;
  if (a.T_body_pano && !(a.T_body_pano->matrix() == b.T_body_pano->matrix())) return false;
  return a.radius_m == b.radius_m && a.fov_h_deg == b.fov_h_deg && a.fov_v_deg == b.fov_v_deg &&
         a.width_px == b.width_px && a.height_px == b.height_px;
}

bool operator==(const EstimatorConfig& a, const EstimatorConfig& b) {
  return a.panorama == b.panorama && a.features == b.features && a.eskf == b.eskf && a.frontend == b.frontend &&
         a.health == b.health && a.init == b.init && a.dynamic_init == b.dynamic_init && a.zupt == b.zupt &&
         a.inputs == b.inputs;
}

std::string_view to_string(FrontendKind kind) { return kind == FrontendKind::klt ? "klt" : "hofa"; }

frontend::HofaOptions EstimatorConfig::hofa_options() const {
  frontend::HofaOptions o = frontend.hofa;
  o.detector = features;
  return o;
}

EstimatorConfig parse_estimator_config(const std::string& text, const std::string& source) {
  EstimatorConfig c;
  parse_into(parse_yaml(text, source), c);
  return c;
}

EstimatorConfig load_estimator_config(const std::filesystem::path& file) {
  return parse_estimator_config(read_text_file(file), file.string());
}

std::string format_estimator_config(const EstimatorConfig& config) {
  const PanoramaConfig& p = config.panorama;
  const FeatureConfig& f = config.features;
  std::ostringstream os;
  os << "# SphereBench estimator configuration (resolved; doubles shortest round-trip).\n"
     << "panorama:\n"
     << "  radius_m: " << fmt(p.radius_m) << "\n"
     << "  fov_h_deg: " << fmt(p.fov_h_deg) << "\n"
     << "  fov_v_deg: " << fmt(p.fov_v_deg) << "\n"
     << "  width_px: " << p.width_px << "\n"
     << "  height_px: " << p.height_px << "\n";
  if (p.T_body_pano) {
    const Mat4& T = p.T_body_pano->matrix();
    os << "  T_body_pano:\n";
    for (int r = 0; r < 4; ++r) {
      os << "    - [" << fmt(T(r, 0)) << ", " << fmt(T(r, 1)) << ", " << fmt(T(r, 2)) << ", "
         << fmt(T(r, 3)) << "]\n";
    }
  } else {
    os << "  # T_body_pano unset: the panorama frame is at the body origin, oriented like cam0.\n";
  }
  os << "features:\n"
     << "  fast_threshold: " << f.fast_threshold << "\n"
     << "  cell_px: " << f.cell_px << "\n"
     << "  max_per_cell: " << f.max_per_cell << "\n"
     << "  border_px: " << f.border_px << "\n";
  const EskfConfig& e = config.eskf;
  os << "eskf:\n"
     << "  window: " << e.window << "\n"
     << "  policy: " << (e.policy == eskf::ObservationPolicy::once ? "once" : "window") << "\n"
     << "  residual: " << (e.residual == eskf::ResidualForm::bearing_3d ? "bearing_3d" : "tangent_2d") << "\n"
     << "  pixel_sigma_px: " << fmt(e.pixel_sigma_px) << "\n"
     << "  chi2_probability: " << fmt(e.chi2_probability) << "\n"
     << "  post_update_outlier_sigma: " << fmt(e.post_update_outlier_sigma) << "\n"
     << "  min_parallax_deg: " << fmt(e.triangulation.min_parallax_rad * 180.0 / std::numbers::pi) << "\n"
     << "  min_depth_m: " << fmt(e.triangulation.min_depth_m) << "\n"
     << "  max_depth_m: " << fmt(e.triangulation.max_depth_m) << "\n"
     << "  triangulation_outlier_sigma: " << fmt(e.triangulation.outlier_sigma) << "\n"
     << "  max_landmarks_per_update: " << e.max_landmarks_per_update << "\n"
     << "  max_imu_step_s: " << fmt(e.propagation.max_step_s) << "\n"
     << "  max_imu_gap_s: " << fmt(e.propagation.max_gap_s) << "\n"
     << "  imu_gap_gyro_noise: " << fmt(e.propagation.gap_gyro_noise_radps_per_rthz) << "\n"
     << "  imu_gap_accel_noise: " << fmt(e.propagation.gap_accel_noise_mps2_per_rthz) << "\n"
     << "  gravity_mps2: " << fmt(-e.propagation.gravity_world.z()) << "\n"
     << "  estimate_time_offset: " << (e.estimate_time_offset ? "true" : "false") << "\n"
     << "  time_offset_sigma_s: " << fmt(e.time_offset_sigma_s) << "\n"
     << "  rolling_shutter: " << (e.rolling_shutter ? "true" : "false") << "\n";
  const frontend::HofaOptions& h = config.frontend.hofa;
  os << "frontend:\n"
     << "  kind: " << to_string(config.frontend.kind) << "\n"
     << "  pyramid_levels: " << h.pyramid_levels << "\n"
     << "  cell_px: " << h.cell_px << "\n"
     << "  max_features: " << h.max_features << "\n"
     << "  max_features_per_camera: " << h.max_features_per_camera << "\n"
     << "  max_failures: " << h.max_failures << "\n"
     << "  max_elevation_deg: " << fmt(h.max_elevation_deg) << "\n"
     << "  multi_camera: " << (h.multi_camera ? "true" : "false") << "\n"
     << "  verify_gate_px: " << fmt(h.verify_gate_px) << "\n"
     << "  withhold_span_px: " << fmt(h.withhold_span_px) << "\n"
     << "  keyframe_min_tracked: " << h.keyframe_min_tracked << "\n"
     << "  keyframe_min_angle_deg: " << fmt(h.keyframe_min_angle_deg) << "\n"
     << "  min_depth_m: " << fmt(h.min_depth_m) << "\n"
     << "  max_depth_m: " << fmt(h.max_depth_m) << "\n"
     << "  epipolar_step_px: " << fmt(h.epipolar_step_px) << "\n"
     << "  epipolar_max_steps: " << h.epipolar_max_steps << "\n"
     << "  max_mean_sq_diff: " << fmt(h.max_mean_sq_diff) << "\n"
     << "  pixel_error: " << fmt(h.pixel_error) << "\n"
     << "  clahe: " << (h.clahe ? "true" : "false") << "\n"
     << "  range_filter: " << (h.range_filter ? "true" : "false") << "\n"
     << "  align_max_iterations: " << h.align.max_iterations << "\n"
     << "  align_converged_step_px: " << fmt(h.align.converged_step_px) << "\n"
     << "  align_max_shift_px: " << fmt(h.align.max_shift_px) << "\n"
     << "  align_estimate_gain: " << (h.align.estimate_gain ? "true" : "false") << "\n"
     << "  align_coarse_levels: " << h.align.coarse_levels << "\n"
     << "  seed_convergence_fraction: " << fmt(h.depth_filter.convergence_fraction) << "\n";
  const frontend::KltOptions& k = config.frontend.klt;
  os << "  klt_window_px: " << k.window_px << "\n"
     << "  klt_pyramid_levels: " << k.pyramid_levels << "\n"
     << "  klt_max_iterations: " << k.max_iterations << "\n"
     << "  klt_epsilon: " << fmt(k.epsilon) << "\n"
     << "  klt_max_features_per_camera: " << k.max_features_per_camera << "\n"
     << "  klt_grid_cells: " << k.grid_cells << "\n"
     << "  klt_fast_threshold: " << k.fast_threshold << "\n"
     << "  klt_min_distance_px: " << fmt(k.min_distance_px) << "\n"
     << "  klt_forward_backward_px: " << fmt(k.forward_backward_px) << "\n"
     << "  klt_ransac_angle_deg: " << fmt(k.ransac_angle_deg) << "\n"
     << "  klt_threads: " << k.threads << "\n";
  os << "health:\n"
     << "  min_observations: " << config.health.min_observations << "\n"
     << "  lost_frames: " << config.health.lost_frames << "\n"
     << "  max_rejected_fraction: " << fmt(config.health.max_rejected_fraction) << "\n"
     << "  min_tested: " << config.health.min_tested << "\n"
     << "  reinitialize: " << (config.health.reinitialize ? "true" : "false") << "\n";
  const eskf::StaticInitOptions& in = config.init;
  os << "init:\n"
     << "  window_s: " << fmt(in.window_s) << "\n"
     << "  block_s: " << fmt(in.block_s) << "\n"
     << "  max_accel_std_mps2: " << fmt(in.max_accel_std_mps2) << "\n"
     << "  max_gyro_std_radps: " << fmt(in.max_gyro_std_radps) << "\n"
     << "  accel_bias_prior_mps2: " << fmt(in.accel_bias_prior_mps2) << "\n"
     << "  dynamic_window_s: " << fmt(config.dynamic_init.window_s) << "\n"
     << "  dynamic_min_frames: " << config.dynamic_init.min_frames << "\n"
     << "  dynamic_min_landmarks: " << config.dynamic_init.min_landmarks << "\n"
     << "  dynamic_min_observations: " << config.dynamic_init.min_observations << "\n"
     << "  dynamic_max_residual_deg: " << fmt(config.dynamic_init.max_residual_deg) << "\n";
  const eskf::ZeroVelocityOptions& z = config.zupt;
  os << "zupt:\n"
     << "  enabled: " << (z.enabled ? "true" : "false") << "\n"
     << "  span_s: " << fmt(z.span_s) << "\n"
     << "  max_disparity_deg: " << fmt(z.max_disparity_deg) << "\n"
     << "  min_features: " << z.min_features << "\n"
     << "  sigma_mps: " << fmt(z.sigma_mps) << "\n";
  os << "inputs:\n"
     << "  min_mid_tone_fraction: " << fmt(config.inputs.min_mid_tone_fraction) << "\n"
     << "  gyro_range_radps: " << fmt(config.inputs.gyro_range_radps) << "\n"
     << "  accel_range_mps2: " << fmt(config.inputs.accel_range_mps2) << "\n";
  return os.str();
}

void apply_override(EstimatorConfig& config, std::string_view assignment) {
  static const std::string kSource = "command line";
  std::string shown_arg(1, '\'');  // not "'" + std::string(...): GCC 12 -Wrestrict false positive
  shown_arg.append(assignment).push_back('\'');
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw InputError(kSource + ": " + shown_arg + ": expected section.key=value, e.g. panorama.width_px=1024");
  }
  const std::string key(trim_blanks(assignment.substr(0, eq)));
  const std::string value(trim_blanks(assignment.substr(eq + 1)));
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size() ||
      key.find('.', dot + 1) != std::string::npos) {
    throw InputError(kSource + ": " + shown_arg +
                     ": expected a key of the form section.key (e.g. panorama.width_px), got '" + key + "'");
  }
  if (value.empty()) throw InputError(kSource + ": " + key + ": expected a value after '='");
  YAML::Node value_node;
  try {
    value_node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError(kSource + ": " + key + ": malformed value '" + value +
                     "' (expected a YAML scalar or flow list): " + e.msg);
  }
  YAML::Node root(YAML::NodeType::Map);
  YAML::Node section(YAML::NodeType::Map);
  section[key.substr(dot + 1)] = value_node;
  root[key.substr(0, dot)] = section;
  EstimatorConfig updated = config;
  parse_into(YamlNode(root, kSource, ""), updated);
  config = updated;
}

EstimatorConfig resolve_estimator_config(const std::filesystem::path& file,
                                         const std::vector<std::string>& overrides) {
  EstimatorConfig config = file.empty() ? EstimatorConfig{} : load_estimator_config(file);
  for (const std::string& o : overrides) apply_override(config, o);
  return config;
}

}  // namespace sb
