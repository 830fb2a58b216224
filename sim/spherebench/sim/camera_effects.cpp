#include "spherebench/sim/camera_effects.h"

#include <cmath>
#include <sstream>
#include <type_traits>

#include "spherebench/core/io/number_text.h"
#include "spherebench/sim/scenario_fields.h"

namespace sb::sim {
namespace {

using fields::non_negative;
using fields::per_camera;
using fields::positive;

std::string fmt(double v) { return format_shortest(v); }

template <typename T, typename Get>
std::string list_of(const std::vector<CameraEffect>& cams, Get get) {
  std::string s = "[";
  for (std::size_t k = 0; k < cams.size(); ++k) {
    if (k) s += ", ";
    if constexpr (std::is_same_v<T, int>) {
      s += std::to_string(get(cams[k]));
    } else {
      s += fmt(get(cams[k]));
    }
  }
  return s + "]";
}

}  // namespace

double interpolate_gain(const std::vector<GainKey>& k, double t_s) {
  if (k.empty()) return 1.0;
  if (t_s <= k.front().t_s) return k.front().gain;
  if (t_s >= k.back().t_s) return k.back().gain;
  std::size_t i = 1;
  while (k[i].t_s < t_s) ++i;
  const double a = (t_s - k[i - 1].t_s) / (k[i].t_s - k[i - 1].t_s);
  return k[i - 1].gain + a * (k[i].gain - k[i - 1].gain);
}

std::vector<GainKey> parse_gain_schedule(const YamlNode& list) {
  std::vector<GainKey> out;
  for (const YamlNode& k : fields::map_items(list, "{t_s, gain}", {"t_s", "gain"})) {
    GainKey key;
    const YamlNode tn = k.child("t_s");
    key.t_s = non_negative(tn, "seconds");
    if (!out.empty() && !(key.t_s > out.back().t_s)) {
      tn.fail("expected strictly increasing t_s (greater than " + fmt(out.back().t_s) + " of the previous key), got " +
              tn.shown());
    }
    key.gain = positive(k.child("gain"), "(a gain)");
    out.push_back(key);
  }
  return out;
}

std::string format_gain_schedule(const std::vector<GainKey>& keys) {
  std::string s = "[";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    s += (i ? ", " : "");
    s += "{t_s: " + fmt(keys[i].t_s) + ", gain: " + fmt(keys[i].gain) + "}";
  }
  return s + "]";
}

CameraEffects default_camera_effects(const std::vector<RigTiming>& rig_cameras) {
  CameraEffects e;
  for (const RigTiming& r : rig_cameras) {
    CameraEffect c;
    c.timeshift_cam_imu_s = r.timeshift_cam_imu_s;
    c.line_delay_s = r.line_delay_s;
    e.cameras.push_back(c);
  }
  return e;
}

void parse_camera_effects(const YamlNode& node, int supersample, CameraEffects* effects) {
  if (!node.open_section({"timeshift_cam_imu_s", "frame_jitter_s", "exposure_s", "blur_samples", "line_delay_s",
                          "shutter_bands", "vignetting", "gain_schedules", "auto_exposure"})) {
    return;
  }
  std::vector<CameraEffect>& cams = effects->cameras;
  const std::size_t n = cams.size();
  auto each = [&](const char* key, auto read, auto assign) {
    if (!node.has(key)) return;
    const auto values = per_camera(node.child(key), n, read);
    for (std::size_t k = 0; k < n; ++k) assign(cams[k], values[k]);
  };
  each("timeshift_cam_imu_s", [](const YamlNode& v) {
    const double s = v.as_double();
    if (!(std::abs(s) <= 1.0)) v.fail("expected a clock offset in seconds within ±1 s, got " + v.shown());
    return s;
  }, [](CameraEffect& c, double v) { c.timeshift_cam_imu_s = v; });
  each("frame_jitter_s", [](const YamlNode& v) { return non_negative(v, "seconds"); },
       [](CameraEffect& c, double v) { c.frame_jitter_s = v; });
  each("exposure_s", [](const YamlNode& v) { return non_negative(v, "seconds"); },
       [](CameraEffect& c, double v) { c.exposure_s = v; });
  each("blur_samples", [](const YamlNode& v) {
    const int s = v.as_int_in(3, 63);
    if (s % 2 == 0) {
      v.fail("expected an odd number of sub-frames (the middle one lies at mid exposure and gives the "
             "depth), got " + v.shown());
    }
    return s;
  }, [](CameraEffect& c, int v) { c.blur_samples = v; });
  each("line_delay_s", [](const YamlNode& v) { return non_negative(v, "seconds"); },
       [](CameraEffect& c, double v) { c.line_delay_s = v; });
  each("shutter_bands", [](const YamlNode& v) { return v.as_int_in(1, 256); },
       [](CameraEffect& c, int v) { c.shutter_bands = v; });
  each("vignetting", [](const YamlNode& v) {
    const double k = v.as_double();
    if (!(k >= 0.0 && k <= 1.0)) v.fail("expected a falloff k in [0, 1] (V = 1 - k rho^2), got " + v.shown());
    return k;
  }, [](CameraEffect& c, double v) { c.vignetting = v; });
  if (node.has("gain_schedules")) {
    const YamlNode list = node.child("gain_schedules");
    if (!list.raw().IsSequence() || list.raw().size() != n) {
      list.fail("expected a list of one schedule per rig camera (" + std::to_string(n) +
                "), each a list of {t_s, gain} ([] for none), got " +
                (list.raw().IsSequence() ? "a list of " + std::to_string(list.raw().size()) : list.shown()));
    }
    for (std::size_t k = 0; k < n; ++k) cams[k].gain_schedule = parse_gain_schedule(fields::list_item(list, k));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const CameraEffect& c = cams[k];
    if (c.blurred() && supersample * supersample * c.blur_samples > 256) {
      node.child(node.has("blur_samples") ? "blur_samples" : "exposure_s")
          .fail("expected supersample² × blur_samples ≤ 256 (the renderer sums that many 8-bit samples per "
                "pixel in 16 bits), got " + std::to_string(supersample) + "² × " +
                std::to_string(c.blur_samples) + " for camera " + std::to_string(k));
    }
  }
  if (node.has("auto_exposure")) {
    const YamlNode a = node.child("auto_exposure");
    a.expect_map();
    a.open_section({"target_mean", "time_constant_s", "min_gain", "max_gain"});
    AutoExposure& ae = effects->auto_exposure;
    ae.enabled = true;
    if (a.has("target_mean")) {
      const YamlNode t = a.child("target_mean");
      ae.target_mean = t.as_double();
      if (!(ae.target_mean >= 1.0 && ae.target_mean <= 254.0)) {
        t.fail("expected a gray level in [1, 254], got " + t.shown());
      }
    }
    if (a.has("time_constant_s")) ae.time_constant_s = positive(a.child("time_constant_s"), "seconds");
    if (a.has("min_gain")) ae.min_gain = positive(a.child("min_gain"), "(a gain)");
    if (a.has("max_gain")) ae.max_gain = positive(a.child("max_gain"), "(a gain)");
    if (!(ae.max_gain >= ae.min_gain)) {
      a.child(a.has("max_gain") ? "max_gain" : "min_gain")
          .fail("expected max_gain (" + fmt(ae.max_gain) + ") >= min_gain (" + fmt(ae.min_gain) + ")");
    }
  }
}

std::string format_camera_effects(const CameraEffects& e) {
  const auto& c = e.cameras;
  std::ostringstream os;
  os << "cameras:\n"
     << "  timeshift_cam_imu_s: " << list_of<double>(c, [](const CameraEffect& x) { return x.timeshift_cam_imu_s; })
     << "\n"
     << "  frame_jitter_s: " << list_of<double>(c, [](const CameraEffect& x) { return x.frame_jitter_s; })
     << "\n"
     << "  exposure_s: " << list_of<double>(c, [](const CameraEffect& x) { return x.exposure_s; }) << "\n"
     << "  blur_samples: " << list_of<int>(c, [](const CameraEffect& x) { return x.blur_samples; }) << "\n"
     << "  line_delay_s: " << list_of<double>(c, [](const CameraEffect& x) { return x.line_delay_s; }) << "\n"
     << "  shutter_bands: " << list_of<int>(c, [](const CameraEffect& x) { return x.shutter_bands; }) << "\n"
     << "  vignetting: " << list_of<double>(c, [](const CameraEffect& x) { return x.vignetting; }) << "\n"
     << "  gain_schedules: [";
  for (std::size_t k = 0; k < c.size(); ++k) os << (k ? ", " : "") << format_gain_schedule(c[k].gain_schedule);
  os << "]\n";
  if (e.auto_exposure.enabled) {
    const AutoExposure& a = e.auto_exposure;
    os << "  auto_exposure: {target_mean: " << fmt(a.target_mean) << ", time_constant_s: " << fmt(a.time_constant_s)
       << ", min_gain: " << fmt(a.min_gain) << ", max_gain: " << fmt(a.max_gain) << "}\n";
  }
  return os.str();
}

}  // namespace sb::sim
