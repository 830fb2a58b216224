#include "spherebench/sim/scenario.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/core/io/yaml_writer.h"
#include "spherebench/sim/scenario_fields.h"

namespace sb::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kMinWaypoints = 4;

std::string fmt(double v) { return format_shortest(v); }
std::string shown(const YamlNode& n) { return n.shown(); }

std::string quoted(const std::string& s) { return yaml_quoted(s); }

bool open_section(const YamlNode& node, std::initializer_list<std::string_view> allowed) {
  return node.open_section(allowed);
}

using fields::as_bool;
using fields::as_uint64;
using fields::list_item;
using fields::non_negative;
using fields::positive;

int int_in(const YamlNode& n, int lo, int hi) { return n.as_int_in(lo, hi); }

// [x, y, z]; with `min_zero` every entry must be >= 0.
Vec3 vec3(const YamlNode& n, const char* what, bool min_zero = false) {
  if (!n.raw().IsSequence()) n.fail(std::string("expected a list of 3 numbers ") + what + ", got " + shown(n));
  const std::vector<double> v = n.as_double_list();
  if (v.size() != 3) {
    n.fail(std::string("expected a list of 3 numbers ") + what + ", got " + std::to_string(v.size()) +
           " values");
  }
  if (min_zero) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(v[i] >= 0.0)) n.fail(std::string("expected 3 values >= 0 ") + what + ", got " + fmt(v[i]) +
                                 " at index " + std::to_string(i));
    }
  }
  return Vec3(v[0], v[1], v[2]);
}


void check_rate(const YamlNode& n, double rate, TimeNs* period) {
  if (!exact_period_ns(rate, period)) {
    n.fail("expected a rate whose period 1e9 / rate is a whole number of nanoseconds (e.g. 10, 20, "
           "40, 200, 400 Hz), got " + shown(n) + " (period " + fmt(1e9 / rate) + " ns)");
  }
}

bool is_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::filesystem::path relative_to(const std::filesystem::path& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : base_dir / path;
}

const char* kind_name(TrajectorySpec::Kind k) {
  switch (k) {
    case TrajectorySpec::Kind::kCircle: return "circle";
    case TrajectorySpec::Kind::kFigure8: return "figure8";
    case TrajectorySpec::Kind::kLissajous: return "lissajous";
    case TrajectorySpec::Kind::kWaypoints: return "waypoints";
  }
  return "?";
}

void parse_rig(const YamlNode& root, const std::filesystem::path& base_dir, const ScenarioDirs& dirs,
               Scenario& s) {
  const YamlNode rig_node = root.child("rig");
  const std::string arg = rig_node.as_string();
  const bool looks_like_file = arg.find('/') != std::string::npos || arg.ends_with(".yaml") ||
                               arg.ends_with(".yml");
  if (looks_like_file) {
    s.rig_file = relative_to(base_dir, arg);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s.rig_file, ec)) {
      rig_node.fail("Kalibr camchain file " + s.rig_file.string() +
                    " not found (expected a rig preset name or a camchain path relative to the "
                    "scenario file)");
    }
  } else {
    bool known = false;
    for (const std::string& n : rig_preset_names()) known = known || n == arg;
    if (!known) {
      std::string msg = "unknown rig preset '" + arg + "', expected one of:";
      for (const std::string& n : rig_preset_names()) msg += " " + n;
      rig_node.fail(msg + " (or a Kalibr camchain path ending in .yaml)");
    }
    s.rig_preset = arg;
    s.rig_file = rig_preset_camchain(dirs.rigs_dir, arg);
  }
  s.rig = load_kalibr_camchain(s.rig_file);

  if (root.has("imu")) {
    const YamlNode imu_node = root.child("imu");
    s.imu_file = relative_to(base_dir, imu_node.as_string());
    s.imu_explicit = true;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s.imu_file, ec)) {
      imu_node.fail("Kalibr imu.yaml " + s.imu_file.string() +
                    " not found (expected a path relative to the scenario file)");
    }
  } else if (!s.rig_preset.empty()) {
    s.imu_file = rig_preset_imu(dirs.rigs_dir, s.rig_preset);
  } else {
    s.imu_file = s.rig_file.parent_path() / "imu.yaml";
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s.imu_file, ec)) {
      root.fail("imu: missing required field 'imu' (rig names a camchain file and there is no " +
                s.imu_file.string() + " beside it; expected a Kalibr imu.yaml path)");
    }
  }
  s.imu = load_kalibr_imu(s.imu_file);
}

void parse_waypoints(const YamlNode& list, TrajectorySpec& t) {
  if (!list.raw().IsSequence()) {
    list.fail("expected a list of waypoints {t_s, p_m: [x, y, z], rpy_deg: [roll, pitch, yaw]}, got " +
              shown(list));
  }
  if (list.raw().size() < static_cast<std::size_t>(kMinWaypoints)) {
    list.fail("expected at least " + std::to_string(kMinWaypoints) + " waypoints, got " +
              std::to_string(list.raw().size()));
  }
  t.waypoints.clear();
  for (std::size_t i = 0; i < list.raw().size(); ++i) {
    const YamlNode w = list_item(list, i);
    w.expect_map();
    open_section(w, {"t_s", "p_m", "rpy_deg", "rpy_rad"});
    TrajectorySpec::Waypoint wp;
    const YamlNode tn = w.child("t_s");
    wp.t_s = tn.as_double();
    if (i == 0 && wp.t_s != 0.0) {
      tn.fail("expected 0 for the first waypoint (t_s counts from the start of the motion), got " +
              shown(tn));
    }
    if (i > 0 && !(wp.t_s > t.waypoints.back().t_s)) {
      tn.fail("expected strictly increasing t_s (greater than " + fmt(t.waypoints.back().t_s) +
              " of the previous waypoint), got " + shown(tn));
    }
    wp.p_world_m = vec3(w.child("p_m"), "[x, y, z] in metres");
    if (w.has("rpy_deg") && w.has("rpy_rad")) w.fail("expected rpy_deg or rpy_rad, not both");
    if (w.has("rpy_rad")) {
      wp.rpy_rad = vec3(w.child("rpy_rad"), "[roll, pitch, yaw] in radians");
    } else {
      wp.rpy_rad = vec3(w.child("rpy_deg"), "[roll, pitch, yaw] in degrees") * kDegToRad;
    }
    t.waypoints.push_back(wp);
  }
  t.duration_s = t.waypoints.back().t_s;
}

void parse_trajectory(const YamlNode& node, TrajectorySpec& t) {
  node.expect_map();
  open_section(node, {"kind", "duration_s", "static_start_s", "centre_m", "amplitude_m", "frequency_hz",
                      "phase_rad", "attitude_amplitude_deg", "attitude_amplitude_rad", "attitude_frequency_hz",
                      "waypoints"});
  const YamlNode kind = node.child("kind");
  const std::string k = kind.as_string();
  if (k == "circle") t.kind = TrajectorySpec::Kind::kCircle;
  else if (k == "figure8") t.kind = TrajectorySpec::Kind::kFigure8;
  else if (k == "lissajous") t.kind = TrajectorySpec::Kind::kLissajous;
  else if (k == "waypoints") t.kind = TrajectorySpec::Kind::kWaypoints;
  else kind.fail("expected one of: circle figure8 lissajous waypoints, got " + shown(kind));

  if (node.has("static_start_s")) t.static_start_s = non_negative(node.child("static_start_s"), "seconds");

  if (t.kind == TrajectorySpec::Kind::kWaypoints) {
    for (const char* key : {"duration_s", "centre_m", "amplitude_m", "frequency_hz", "phase_rad",
                            "attitude_amplitude_deg", "attitude_amplitude_rad", "attitude_frequency_hz"}) {
      if (node.has(key)) {
        node.child(key).fail(std::string("not used with kind: waypoints (expected only kind, "
                                         "static_start_s and waypoints; the duration is the last t_s)"));
      }
    }
    parse_waypoints(node.child("waypoints"), t);
    return;
  }
  if (node.has("waypoints")) {
    node.child("waypoints").fail(std::string("only used with kind: waypoints, not with kind: ") + k);
  }
  if (node.has("duration_s")) t.duration_s = positive(node.child("duration_s"), "seconds");
  if (node.has("centre_m")) t.centre_m = vec3(node.child("centre_m"), "[x, y, z] in metres");
  if (node.has("amplitude_m")) t.amplitude_m = vec3(node.child("amplitude_m"), "[x, y, z] in metres", true);
  if (node.has("frequency_hz")) t.frequency_hz = vec3(node.child("frequency_hz"), "[x, y, z] in Hz", true);
  if (node.has("phase_rad")) t.phase_rad = vec3(node.child("phase_rad"), "[x, y, z] in radians");
  if (node.has("attitude_amplitude_deg") && node.has("attitude_amplitude_rad")) {
    node.child("attitude_amplitude_rad").fail("expected attitude_amplitude_deg or attitude_amplitude_rad, not both");
  }
  if (node.has("attitude_amplitude_deg")) {
    t.attitude_amplitude_rad =
        vec3(node.child("attitude_amplitude_deg"), "[roll, pitch, yaw] in degrees", true) * kDegToRad;
  }
  if (node.has("attitude_amplitude_rad")) {
    t.attitude_amplitude_rad = vec3(node.child("attitude_amplitude_rad"), "[roll, pitch, yaw] in radians", true);
  }
  if (node.has("attitude_frequency_hz")) {
    t.attitude_frequency_hz =
        vec3(node.child("attitude_frequency_hz"), "[roll, pitch, yaw] in Hz", true);
  }
}

void parse_render(const YamlNode& node, std::size_t n_cameras, RenderSettings& r) {
  if (!open_section(node, {"supersample", "brightness", "brightness_schedule", "camera_gains"})) return;
  if (node.has("supersample")) r.supersample = int_in(node.child("supersample"), 1, 4);
  if (node.has("brightness")) r.brightness = positive(node.child("brightness"), "(a gain)");
  if (node.has("brightness_schedule")) r.brightness_schedule = parse_gain_schedule(node.child("brightness_schedule"));
  if (node.has("camera_gains")) {
    const YamlNode list = node.child("camera_gains");
    if (!list.raw().IsSequence()) list.fail("expected a list of one gain > 0 per camera, got " + shown(list));
    r.camera_gains.clear();
    for (std::size_t i = 0; i < list.raw().size(); ++i) {
      r.camera_gains.push_back(positive(list_item(list, i), "(a gain)"));
    }
    if (!r.camera_gains.empty() && r.camera_gains.size() != n_cameras) {
      list.fail("expected one gain per rig camera (" + std::to_string(n_cameras) + "), got " +
                std::to_string(r.camera_gains.size()));
    }
  }
}

void parse_noise(const YamlNode& node, NoiseSettings& n) {
  if (!open_section(node, {"pixel_sigma_px", "imu"})) return;
  if (node.has("pixel_sigma_px")) n.pixel_sigma_px = non_negative(node.child("pixel_sigma_px"), "pixels");
  if (node.has("imu")) n.imu = as_bool(node.child("imu"));
}

void parse_landmarks(const YamlNode& node, LandmarkSettings& l) {
  if (!open_section(node, {"count", "min_depth_m", "max_depth_m"})) return;
  if (node.has("count")) l.count = int_in(node.child("count"), 0, 10'000'000);
  if (node.has("min_depth_m")) l.min_depth_m = positive(node.child("min_depth_m"), "metres");
  if (node.has("max_depth_m")) l.max_depth_m = positive(node.child("max_depth_m"), "metres");
  if (!(l.max_depth_m > l.min_depth_m)) {
    const YamlNode where = node.has("max_depth_m") ? node.child("max_depth_m") : node.child("min_depth_m");
    where.fail("expected max_depth_m (" + fmt(l.max_depth_m) + ") > min_depth_m (" + fmt(l.min_depth_m) + ")");
  }
}

void parse_output(const YamlNode& node, OutputSettings& o) {
  if (!open_section(node, {"images", "depth", "masks", "rgb"})) return;
  if (node.has("images")) o.images = as_bool(node.child("images"));
  if (node.has("depth")) o.depth = as_bool(node.child("depth"));
  if (node.has("masks")) o.masks = as_bool(node.child("masks"));
  if (node.has("rgb")) o.rgb = as_bool(node.child("rgb"));
}

}  // namespace

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> names = {"room", "corridor", "hall", "tiles", "plain"};
  return names;
}

bool is_scene_name(const std::string& name) {
  for (const std::string& n : scene_names()) {
    if (n == name) return true;
  }
  return false;
}

std::filesystem::path scene_model_file(const std::filesystem::path& models_dir, const std::string& name) {
  if (!is_scene_name(name)) {
    std::string msg = "unknown scene '" + name + "', expected one of:";
    for (const std::string& n : scene_names()) msg += " " + n;
    throw InputError(msg);
  }
  return models_dir / (name + ".xml");
}

bool exact_period_ns(double rate_hz, TimeNs* period_ns) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz) || rate_hz > 1e9) return false;
  const double p = 1e9 / rate_hz;
  if (p != std::floor(p) || 1e9 / p != rate_hz) return false;
  *period_ns = static_cast<TimeNs>(p);
  return true;
}

double camera_gain(const RenderSettings& render, std::size_t cam) {
  return render.camera_gains.empty() ? 1.0 : render.camera_gains.at(cam);
}

double brightness_at(const RenderSettings& render, double t_s) {
  return render.brightness * interpolate_gain(render.brightness_schedule, t_s);
}

Scenario parse_scenario(const std::string& text, const std::string& source,
                        const std::filesystem::path& base_dir, const ScenarioDirs& dirs) {
  const YamlNode root = parse_yaml(text, source);
  if (!root.raw().IsMap()) root.fail("expected a scenario: a YAML mapping with keys name, scene, rig, trajectory, …");
  open_section(root, {"name", "seed", "scene", "rig", "imu", "camera_rate_hz", "imu_rate_hz", "trajectory",
                      "render", "noise", "landmarks", "output", "software", "clearance_m", "cameras", "faults"});
  Scenario s;
  s.source = source;
  {
    const YamlNode n = root.child("name");
    s.name = n.as_string();
    if (!is_name(s.name)) {
      n.fail("expected a non-empty name of letters, digits, '_', '-' and '.' (it names output folders), got " +
             shown(n));
    }
  }
  if (root.has("seed")) s.seed = as_uint64(root.child("seed"));
  {
    const YamlNode n = root.child("scene");
    s.scene = n.as_string();
    if (!is_scene_name(s.scene)) {
      std::string msg = "unknown scene '" + s.scene + "', expected one of:";
      for (const std::string& name : scene_names()) msg += " " + name;
      n.fail(msg);
    }
    s.scene_file = scene_model_file(dirs.models_dir, s.scene);
  }
  if (root.has("software")) root.child("software").as_string();  // informational only

  parse_rig(root, base_dir, dirs, s);

  if (root.has("camera_rate_hz")) {
    const YamlNode n = root.child("camera_rate_hz");
    s.camera_rate_hz = positive(n, "Hz");
    check_rate(n, s.camera_rate_hz, &s.camera_period_ns);
  } else {
    s.camera_rate_hz = 20.0;
    s.camera_period_ns = 50'000'000;
  }
  if (root.has("imu_rate_hz")) {
    const YamlNode n = root.child("imu_rate_hz");
    s.imu_rate_hz = positive(n, "Hz");
    check_rate(n, s.imu_rate_hz, &s.imu_period_ns);
  } else {
    s.imu_rate_hz = s.imu.rate_hz;
    if (!exact_period_ns(s.imu_rate_hz, &s.imu_period_ns)) {
      root.fail("imu_rate_hz: not given, and the update_rate " + fmt(s.imu_rate_hz) + " Hz of " +
                s.imu_file.string() + " does not give a whole number of nanoseconds per sample "
                "(expected imu_rate_hz with 1e9 / rate an integer, e.g. 200)");
    }
  }
  s.imu.rate_hz = s.imu_rate_hz;

  parse_trajectory(root.child("trajectory"), s.trajectory);
  if (root.has("clearance_m")) s.clearance_m = non_negative(root.child("clearance_m"), "m");
  if (root.has("render")) parse_render(root.child("render"), s.rig.cameras.size(), s.render);
  if (root.has("noise")) parse_noise(root.child("noise"), s.noise);
  if (root.has("landmarks")) parse_landmarks(root.child("landmarks"), s.landmarks);
  if (root.has("output")) parse_output(root.child("output"), s.output);

  std::vector<RigTiming> timing;
  for (const RigCamera& c : s.rig.cameras) timing.push_back({c.timeshift_cam_imu_s, c.line_delay_s.value_or(0.0)});
  s.effects = default_camera_effects(timing);
  s.effects_explicit = root.has("cameras");
  if (s.effects_explicit) parse_camera_effects(root.child("cameras"), s.render.supersample, &s.effects);
  // The rig as the dataset's camchain describes it: the scenario's clock offsets and line delays.
  for (std::size_t k = 0; k < s.rig.cameras.size(); ++k) {
    s.rig.cameras[k].timeshift_cam_imu_s = s.effects.cameras[k].timeshift_cam_imu_s;
    const double d = s.effects.cameras[k].line_delay_s;
    s.rig.cameras[k].line_delay_s = d > 0.0 ? std::optional<double>(d) : std::nullopt;
  }
  if (root.has("faults")) parse_faults(root.child("faults"), s.rig.cameras.size(), &s.faults);
  return s;
}

void use_rig(Scenario& s, const Rig& rig) {
  const std::size_t n = rig.cameras.size();
  const auto refuse = [&](const std::string& key, std::size_t own) {
    throw InputError(s.source + ": " + key + ": set for the scenario's " + std::to_string(own) +
                     " cameras, expected none when another rig (" + std::to_string(n) + " cameras) flies it");
  };
  if (s.effects_explicit && s.effects.cameras.size() != n) refuse("cameras", s.effects.cameras.size());
  if (!s.render.camera_gains.empty() && s.render.camera_gains.size() != n) refuse("render.camera_gains", s.render.camera_gains.size());
  for (const CameraFaults& f : s.faults.cameras) {
    if (f.camera < 0 || static_cast<std::size_t>(f.camera) >= n) refuse("faults.cameras", s.rig.cameras.size());
  }
  s.rig = rig;
  if (!s.effects_explicit) {
    std::vector<RigTiming> timing;
    for (const RigCamera& c : rig.cameras) timing.push_back({c.timeshift_cam_imu_s, c.line_delay_s.value_or(0.0)});
    s.effects = default_camera_effects(timing);
  }
}

Scenario load_scenario(const std::filesystem::path& file, const ScenarioDirs& dirs) {
  const std::string text = read_text_file(file);
  std::filesystem::path base = file.parent_path();
  if (base.empty()) base = ".";
  return parse_scenario(text, file.string(), base, dirs);
}

std::string format_scenario_echo(const Scenario& s, const std::string& software_versions) {
  auto v3 = [](const Vec3& v) {
    std::string out = "[";  // built by appending: GCC 12 warns (-Wrestrict) on "literal" + string&&
    out += fmt(v.x());
    out += ", ";
    out += fmt(v.y());
    out += ", ";
    out += fmt(v.z());
    return out + "]";
  };
  auto b = [](bool x) { return x ? "true" : "false"; };
  std::ostringstream os;
  os << "# SphereBench resolved scenario (written by the simulator; doubles shortest round-trip).\n"
     << "# source: " << s.source << "\n"
     << "# scene file: " << s.scene_file.string() << "\n"
     << "# rig file: " << s.rig_file.string() << "\n"
     << "# imu file: " << s.imu_file.string() << "\n"
     << "# camera period: " << s.camera_period_ns << " ns; imu period: " << s.imu_period_ns << " ns\n"
     << "name: " << quoted(s.name) << "\n"
     << "seed: " << s.seed << "\n"
     << "software: " << quoted(software_versions) << "\n"
     << "scene: " << s.scene << "\n"
     << "rig: " << quoted(s.rig_preset.empty() ? std::filesystem::absolute(s.rig_file).string() : s.rig_preset)
     << "\n";
  if (s.imu_explicit || s.rig_preset.empty()) {
    os << "imu: " << quoted(std::filesystem::absolute(s.imu_file).string()) << "\n";
  }
  os << "camera_rate_hz: " << fmt(s.camera_rate_hz) << "\n"
     << "imu_rate_hz: " << fmt(s.imu_rate_hz) << "\n"
     << "clearance_m: " << fmt(s.clearance_m) << "\n";
  const TrajectorySpec& t = s.trajectory;
  os << "trajectory:\n"
     << "  kind: " << kind_name(t.kind) << "\n"
     << "  static_start_s: " << fmt(t.static_start_s) << "\n";
  if (t.kind == TrajectorySpec::Kind::kWaypoints) {
    os << "  # duration_s: " << fmt(t.duration_s) << " (the last t_s)\n"
       << "  waypoints:\n";
    for (const TrajectorySpec::Waypoint& w : t.waypoints) {
      os << "    - {t_s: " << fmt(w.t_s) << ", p_m: " << v3(w.p_world_m)
         << ", rpy_rad: " << v3(w.rpy_rad) << "}\n";
    }
  } else {
    os << "  duration_s: " << fmt(t.duration_s) << "\n"
       << "  centre_m: " << v3(t.centre_m) << "\n"
       << "  amplitude_m: " << v3(t.amplitude_m) << "\n"
       << "  frequency_hz: " << v3(t.frequency_hz) << "\n"
       << "  phase_rad: " << v3(t.phase_rad) << "\n"
       << "  attitude_amplitude_rad: " << v3(t.attitude_amplitude_rad) << "\n"
       << "  attitude_frequency_hz: " << v3(t.attitude_frequency_hz) << "\n";
  }
  os << "render:\n"
     << "  supersample: " << s.render.supersample << "\n"
     << "  brightness: " << fmt(s.render.brightness) << "\n";
  if (s.render.brightness_schedule.empty()) {
    os << "  brightness_schedule: []\n";
  } else {
    os << "  brightness_schedule:\n";
    for (const BrightnessKey& k : s.render.brightness_schedule) {
      os << "    - {t_s: " << fmt(k.t_s) << ", gain: " << fmt(k.gain) << "}\n";
    }
  }
  os << "  camera_gains: [";
  for (std::size_t k = 0; k < s.render.camera_gains.size(); ++k) {
    os << (k ? ", " : "") << fmt(s.render.camera_gains[k]);
  }
  os << "]\n";
  os << "noise:\n"
     << "  pixel_sigma_px: " << fmt(s.noise.pixel_sigma_px) << "\n"
     << "  imu: " << b(s.noise.imu) << "\n"
     << "landmarks:\n"
     << "  count: " << s.landmarks.count << "\n"
     << "  min_depth_m: " << fmt(s.landmarks.min_depth_m) << "\n"
     << "  max_depth_m: " << fmt(s.landmarks.max_depth_m) << "\n"
     << "output:\n"
     << "  images: " << b(s.output.images) << "\n"
     << "  depth: " << b(s.output.depth) << "\n"
     << "  masks: " << b(s.output.masks) << "\n"
     << "  rgb: " << b(s.output.rgb) << "\n"
     << format_camera_effects(s.effects) << format_faults(s.faults);
  return os.str();
}

}  // namespace sb::sim
