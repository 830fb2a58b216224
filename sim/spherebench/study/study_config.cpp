#include "spherebench/study/study_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <set>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/rig/dataset_rig.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/random_rig.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/core/rig/ring_rig.h"

namespace sb::study {
namespace {

bool is_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

std::string name_of(const YamlNode& n) {
  const std::string s = n.as_string();
  if (!is_name(s)) n.fail("expected a name of letters, digits, '_' and '-', got " + n.shown());
  return s;
}

YamlNode item(const YamlNode& list, std::size_t i) {
  return YamlNode(list.raw()[i], list.source(), list.path() + "[" + std::to_string(i) + "]");
}

void parse_coverage(const YamlNode& node, CoverageOptions& o) {
  if (!node.open_section({"depth_m", "pixel_sigma_px", "min_parallax_deg"})) return;
  if (node.has("depth_m")) o.depth_m = node.child("depth_m").as_positive_double();
  if (node.has("pixel_sigma_px")) o.pixel_sigma_px = node.child("pixel_sigma_px").as_positive_double();
  if (node.has("min_parallax_deg")) {
    const YamlNode n = node.child("min_parallax_deg");
    const double v = n.as_double();
    if (!(v >= 0.0 && v < 90.0)) n.fail("expected an angle in [0, 90) degrees, got " + n.shown());
    o.min_parallax_deg = v;
  }
}

int int_in(const YamlNode& n, int lo, int hi) { return n.as_int_in(lo, hi); }

double degrees(const YamlNode& n, double lo, double hi, bool lo_open, bool hi_open) {
  const double v = n.as_double();
  const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) {
    n.fail(std::string("expected an angle in ") + (lo_open ? "(" : "[") + format_shortest(lo) + ", " +
           format_shortest(hi) + (hi_open ? ")" : "]") + " degrees, got " + n.shown());
  }
  return v;
}

RingRigSpec parse_ring(const YamlNode& node) {
  if (!node.raw().IsMap()) node.fail("expected a mapping of ring rig keys, got " + node.shown());
  node.open_section({"cameras", "yaw_spacing_deg", "tilt_deg", "fov_deg", "radius_m", "width_px", "height_px"});
  RingRigSpec s;
  if (node.has("cameras")) s.cameras = int_in(node.child("cameras"), 1, 16);
  s.yaw_spacing_deg = 360.0 / s.cameras;
  if (node.has("yaw_spacing_deg")) s.yaw_spacing_deg = degrees(node.child("yaw_spacing_deg"), 0, 360, true, false);
  if (node.has("tilt_deg")) s.tilt_deg = degrees(node.child("tilt_deg"), -90, 90, true, true);
  if (node.has("fov_deg")) s.fov_deg = degrees(node.child("fov_deg"), 0, 360, true, true);
  if (node.has("radius_m")) {
    const YamlNode n = node.child("radius_m");
    s.radius_m = n.as_double();
    if (!(s.radius_m >= 0.0)) n.fail("expected a distance >= 0 m, got " + n.shown());
  }
  if (node.has("width_px")) s.width_px = int_in(node.child("width_px"), 16, 8192);
  if (node.has("height_px")) s.height_px = int_in(node.child("height_px"), 16, 8192);
  return s;
}

std::string ring_text(const RingRigSpec& s) {
  return "ring: {cameras: " + std::to_string(s.cameras) + ", yaw_spacing_deg: " + format_shortest(s.yaw_spacing_deg) +
         ", tilt_deg: " + format_shortest(s.tilt_deg) + ", fov_deg: " + format_shortest(s.fov_deg) +
         ", radius_m: " + format_shortest(s.radius_m) + ", width_px: " + std::to_string(s.width_px) +
         ", height_px: " + std::to_string(s.height_px) + "}";
}

std::uint64_t parse_seed(const YamlNode& n) {
  if (n.raw().IsScalar()) {
    if (const std::optional<std::uint64_t> v = parse_integer<std::uint64_t>(n.raw().Scalar())) return *v;
  }
  n.fail("expected a non-negative integer below 2^64, got " + n.shown());
}

RandomRigSpec parse_random(const YamlNode& node) {
  if (!node.raw().IsMap()) node.fail("expected a mapping of random rig keys (seed, ...), got " + node.shown());
  node.open_section({"seed", "min_cameras", "max_cameras", "min_baseline_m", "max_baseline_m", "min_width_px",
                     "max_width_px"});
  RandomRigSpec s;
  s.seed = parse_seed(node.child("seed"));
  if (node.has("min_cameras")) s.min_cameras = int_in(node.child("min_cameras"), 1, 16);
  if (node.has("max_cameras")) s.max_cameras = int_in(node.child("max_cameras"), s.min_cameras, 16);
  s.max_cameras = std::max(s.max_cameras, s.min_cameras);
  if (node.has("min_baseline_m")) s.min_baseline_m = node.child("min_baseline_m").as_positive_double();
  if (node.has("max_baseline_m")) s.max_baseline_m = node.child("max_baseline_m").as_positive_double();
  if (node.has("min_width_px")) s.min_width_px = int_in(node.child("min_width_px"), 64, 4096);
  if (node.has("max_width_px")) s.max_width_px = int_in(node.child("max_width_px"), s.min_width_px, 4096);
  s.max_width_px = std::max(s.max_width_px, s.min_width_px);
  return s;
}

std::string random_text(const RandomRigSpec& s) {
  return "random: {seed: " + std::to_string(s.seed) + ", min_cameras: " + std::to_string(s.min_cameras) +
         ", max_cameras: " + std::to_string(s.max_cameras) + ", min_baseline_m: " + format_shortest(s.min_baseline_m) +
         ", max_baseline_m: " + format_shortest(s.max_baseline_m) + ", min_width_px: " + std::to_string(s.min_width_px) +
         ", max_width_px: " + std::to_string(s.max_width_px) + "}";
}

StudyRig parse_rig(const YamlNode& node, const std::filesystem::path& study_dir, const std::filesystem::path& rigs_dir) {
  if (!node.raw().IsMap()) node.fail("expected a mapping with name and rig (or ring, or random), got " + node.shown());
  node.open_section({"name", "rig", "ring", "random", "cameras"});
  StudyRig r;
  r.name = name_of(node.child("name"));
  if (int(node.has("rig")) + int(node.has("ring")) + int(node.has("random")) != 1) {
    node.fail("expected one of rig (a file or preset), ring (parametric) and random (a seeded random rig)");
  }
  Rig full;
  if (node.has("random")) {
    const YamlNode n = node.child("random");
    const RandomRigSpec spec = parse_random(n);
    r.rig = random_text(spec);
    try {
      full = make_random_rig(spec);
    } catch (const InputError& e) {
      n.fail(e.what());
    }
    // The generated rig itself, so that a cell's inputs change with the generator, not only the spec.
    r.definition = r.rig + "\n" + format_kalibr_camchain(full);
  } else if (node.has("ring")) {
    const RingRigSpec spec = parse_ring(node.child("ring"));
    r.definition = ring_text(spec);
    r.rig = r.definition;
    full = make_ring_rig(spec);
  } else {
    const YamlNode rig = node.child("rig");
    r.rig = rig.as_string();
    const std::filesystem::path as_file = study_dir / r.rig;
    if (std::filesystem::is_regular_file(as_file)) {
      r.camchain = as_file;
    } else {
      try {
        r.camchain = resolve_rig_argument(rigs_dir, r.rig);
      } catch (const InputError& e) {
        rig.fail(std::string("expected a rig preset or a Kalibr camchain file: ") + e.what());
      }
    }
    r.definition = read_text_file(r.camchain);
    full = load_kalibr_camchain(r.camchain);
  }
  r.full = full;
  r.loaded = full;
  if (node.has("cameras")) {
    const YamlNode cams = node.child("cameras");
    if (!cams.raw().IsSequence()) cams.fail("expected a list of camera indices, got " + cams.shown());
    r.cameras = cams.as_int_list();
    try {
      r.loaded = select_cameras(full, r.cameras, cams.source() + ": " + cams.path());
    } catch (const InputError& e) {
      cams.fail(e.what());
    }
  }
  return r;
}

StudyScenario parse_scenario_entry(const YamlNode& node, const std::filesystem::path& study_dir) {
  if (!node.raw().IsMap()) node.fail("expected a mapping with name and file, got " + node.shown());
  node.open_section({"name", "file"});
  StudyScenario s;
  s.name = name_of(node.child("name"));
  const YamlNode file = node.child("file");
  s.file = study_dir / file.as_string();
  if (!std::filesystem::is_regular_file(s.file)) {
    file.fail("expected a scenario file (relative to the study file), " + s.file.string() + " does not exist");
  }
  s.text = read_text_file(s.file);
  return s;
}

StudyVariant parse_variant(const YamlNode& node) {
  if (!node.raw().IsMap()) node.fail("expected a mapping with name and mode, got " + node.shown());
  node.open_section({"name", "mode", "set", "pixel_sigma_px"});
  StudyVariant v;
  v.name = name_of(node.child("name"));
  const YamlNode mode = node.child("mode");
  const std::string m = mode.as_string();
  if (m == "images") v.mode = VariantMode::images;
  else if (m == "truth_features") v.mode = VariantMode::truth_features;
  else if (m == "track") v.mode = VariantMode::track;
  else mode.fail("expected images, truth_features or track, got " + mode.shown());
  if (node.has("set")) {
    const YamlNode set = node.child("set");
    if (!set.raw().IsSequence()) set.fail("expected a list of section.key=value overrides, got " + set.shown());
    for (std::size_t i = 0; i < set.raw().size(); ++i) {
      const YamlNode o = item(set, i);
      const std::string text = o.as_string();
      const std::size_t eq = text.find('=');
      const std::size_t dot = text.find('.');
      if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq) {
        o.fail("expected section.key=value (as vio --set), got " + o.shown());
      }
      v.overrides.push_back(text);
    }
  }
  if (node.has("pixel_sigma_px")) {
    const YamlNode n = node.child("pixel_sigma_px");
    if (v.mode != VariantMode::truth_features) n.fail("pixel_sigma_px: only with mode truth_features");
    const double sigma = n.as_double();
    if (!(sigma >= 0.0 && std::isfinite(sigma))) n.fail("expected a pixel noise >= 0 px, got " + n.shown());
    v.pixel_sigma_px = sigma;
  }
  return v;
}

}  // namespace

const char* variant_mode_name(VariantMode mode) {
  switch (mode) {
    case VariantMode::images: return "images";
    case VariantMode::truth_features: return "truth_features";
    case VariantMode::track: return "track";
  }
  return "?";
}

bool StudyConfig::needs_depth() const {
  for (const StudyVariant& v : variants) {
    if (v.mode == VariantMode::track) return true;
  }
  return false;
}

StudyConfig load_study(const std::filesystem::path& file, const std::filesystem::path& rigs_dir) {
  const YamlNode root = load_yaml_file(file);
  StudyConfig c;
  c.file = file;
  if (!root.raw().IsMap()) root.fail("expected a study: a mapping with name, rigs and what to compute");
  root.open_section({"name", "coverage", "rigs", "scenarios", "seeds", "variants", "ratios"});
  c.name = name_of(root.child("name"));
  if (root.has("coverage")) {
    c.coverage = true;
    parse_coverage(root.child("coverage"), c.coverage_options);
  }
  const YamlNode rigs = root.child("rigs");
  if (!rigs.raw().IsSequence() || rigs.raw().size() == 0) rigs.fail("expected a list of at least one rig");
  std::set<std::string> names;
  for (std::size_t i = 0; i < rigs.raw().size(); ++i) {
    const YamlNode n = item(rigs, i);
    StudyRig r = parse_rig(n, file.parent_path(), rigs_dir);
    if (!names.insert(r.name).second) n.child("name").fail("expected a unique rig name, '" + r.name + "' is repeated");
    c.rigs.push_back(std::move(r));
  }
  if (root.has("scenarios")) {
    const YamlNode list = root.child("scenarios");
    if (!list.raw().IsSequence() || list.raw().size() == 0) list.fail("expected a list of at least one scenario");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list.raw().size(); ++i) {
      const YamlNode n = item(list, i);
      StudyScenario s = parse_scenario_entry(n, file.parent_path());
      if (!seen.insert(s.name).second) n.child("name").fail("expected a unique scenario name, '" + s.name + "' is repeated");
      c.scenarios.push_back(std::move(s));
    }
  }
  if (root.has("seeds")) {
    const YamlNode list = root.child("seeds");
    if (c.scenarios.empty()) list.fail("seeds: only with scenarios");
    if (!list.raw().IsSequence() || list.raw().size() == 0) list.fail("expected a list of at least one seed");
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < list.raw().size(); ++i) {
      const YamlNode n = item(list, i);
      const std::uint64_t seed = parse_seed(n);
      if (!seen.insert(seed).second) n.fail("expected distinct seeds, " + std::to_string(seed) + " is repeated");
      c.seeds.push_back(seed);
    }
  } else if (!c.scenarios.empty()) {
    c.seeds = {1};
  }
  if (root.has("variants")) {
    const YamlNode list = root.child("variants");
    if (c.scenarios.empty()) list.fail("variants: only with scenarios (the sequences they run on)");
    if (!list.raw().IsSequence() || list.raw().size() == 0) list.fail("expected a list of at least one variant");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list.raw().size(); ++i) {
      const YamlNode n = item(list, i);
      StudyVariant v = parse_variant(n);
      if (!seen.insert(v.name).second) n.child("name").fail("expected a unique variant name, '" + v.name + "' is repeated");
      c.variants.push_back(std::move(v));
    }
  } else if (!c.scenarios.empty()) {
    root.fail("scenarios: expected a variants list too (the estimator runs to compare on the sequences)");
  }
  if (c.needs_depth()) {
    for (std::size_t i = 0; i < c.rigs.size(); ++i) {
      if (!c.rigs[i].cameras.empty()) {
        item(rigs, i).child("cameras").fail("a track variant runs on every camera of a sequence: expected no camera subset");
      }
    }
  }
  if (root.has("ratios")) {
    const YamlNode list = root.child("ratios");
    if (c.scenarios.empty()) list.fail("ratios: only with scenarios (they compare the rigs' ATE)");
    if (!list.raw().IsSequence() || list.raw().size() == 0) list.fail("expected a list of at least one ratio");
    std::set<std::string> seen;
    const auto rig_index = [&c](const YamlNode& n) {
      const std::string name = n.as_string();
      for (std::size_t r = 0; r < c.rigs.size(); ++r) {
        if (c.rigs[r].name == name) return r;
      }
      n.fail("expected the name of one of the study's rigs, got " + n.shown());
    };
    for (std::size_t i = 0; i < list.raw().size(); ++i) {
      const YamlNode n = item(list, i);
      if (!n.raw().IsMap()) n.fail("expected a mapping with name, rig and baseline, got " + n.shown());
      n.open_section({"name", "rig", "baseline"});
      StudyRatio q;
      q.name = name_of(n.child("name"));
      if (!seen.insert(q.name).second) n.child("name").fail("expected a unique ratio name, '" + q.name + "' is repeated");
      q.rig = rig_index(n.child("rig"));
      q.baseline = rig_index(n.child("baseline"));
      if (q.rig == q.baseline) n.child("baseline").fail("expected a rig other than rig");
      c.ratios.push_back(q);
    }
  }
  if (!c.coverage && c.scenarios.empty()) {
    root.fail("the study asks for nothing: expected a coverage section or scenarios with variants");
  }
  return c;
}

}  // namespace sb::study
