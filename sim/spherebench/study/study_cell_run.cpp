#include "spherebench/study/study_cell_run.h"

#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_file.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/io/yaml_writer.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "spherebench/sim/sim_run.h"
#include "spherebench/vio/pipeline/coverage_outputs.h"
#include "spherebench/vio/pipeline/track_run.h"
#include "spherebench/vio/pipeline/vio_run.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

using Metrics = std::vector<std::pair<std::string, std::string>>;

void add(Metrics& m, const std::string& key, double v) { m.emplace_back(key, format_shortest(v)); }
void add(Metrics& m, const std::string& key, long v) { m.emplace_back(key, std::to_string(v)); }

std::string metrics_yaml(const Metrics& m) {
  std::string s;
  for (const auto& [k, v] : m) s += k + ": " + v + "\n";
  return s;
}

std::string timing_yaml(const CellTiming& t) {
  std::string s = "seconds: " + format_shortest(t.seconds) + "\n";
  if (t.frame_median_ms >= 0.0) {
    s += "frame_median_ms: " + format_shortest(t.frame_median_ms) + "\nfrontend_median_ms: " +
         format_shortest(t.frontend_median_ms) + "\nfilter_median_ms: " + format_shortest(t.filter_median_ms) + "\n";
  }
  return s;
}

Metrics run_coverage_cell(const StudyConfig& study, const StudyRig& rig, const fs::path& dir) {
  std::ostringstream summary;
  const vio::CoverageRun run = vio::run_coverage(rig.loaded, rig.name, {}, study.coverage_options, dir, summary);
  write_text_file(dir / "summary.txt", summary.str());
  Metrics m;
  add(m, "horizon_fraction", run.map.horizon_fraction);
  add(m, "horizon_triangulated_deg", run.map.horizon_fraction * 360.0);
  add(m, "horizon_median_depth_sigma_m", run.map.horizon_median_depth_sigma_m);
  add(m, "sphere_fraction", run.map.sphere_fraction);
  add(m, "sphere_seen_fraction", run.map.sphere_seen_fraction);
  return m;
}

Metrics run_sequence_cell(const CellRunContext& ctx, const StudyCell& cell, const fs::path& dir) {
  const StudyConfig& study = *ctx.study;
  const StudyRig& rig = study.rigs[cell.rig];
  const StudyScenario& entry = study.scenarios[cell.scenario];
  const DataDirs data = find_data_dirs();
  sim::ScenarioDirs dirs;
  dirs.rigs_dir = data.rigs;
  dirs.models_dir = data.models;
  sim::Scenario scenario = sim::load_scenario(entry.file, dirs);
  // The study's rig (all its cameras) and seed; the scenario's IMU stays, so that rigs compared
  // on a scenario share its IMU; the estimator reads no mask or colour images, and depth only
  // for a track variant's truth errors.
  scenario.seed = cell.seed;
  sim::use_rig(scenario, rig.full);
  scenario.rig_preset.clear();
  scenario.rig_file = dir / "rig-camchain.yaml";
  write_text_file(scenario.rig_file, format_kalibr_camchain(rig.full));
  scenario.imu_explicit = true;
  scenario.output.masks = scenario.output.rgb = false;
  scenario.output.depth = study.needs_depth();  // the track variants' truth
  const fs::path seq = dir / "seq";
  fs::remove_all(seq);
  const sim::GenerationStats stats =
      sim::generate_sequence(scenario, seq, sim::software_versions(ctx.program.empty() ? "spherebench" : ctx.program));
  std::ostringstream summary;
  summary << "sequence: " << entry.name << " (" << entry.file.string() << ") with rig " << rig.name << ", seed "
          << cell.seed << ": " << stats.frames << " frames, " << stats.images << " images, " << stats.imu_samples
          << " IMU samples, " << stats.observations << " observations; " << format_significant(stats.seconds_total, 3)
          << " s\n";
  write_text_file(dir / "summary.txt", summary.str());
  Metrics m;
  add(m, "frames", static_cast<long>(stats.frames));
  add(m, "images", static_cast<long>(stats.images));
  add(m, "imu_samples", stats.imu_samples);
  add(m, "landmarks", static_cast<long>(stats.landmarks));
  add(m, "observations", stats.observations);
  return m;
}

void add_estimate(Metrics& m, const vio::VioRunFigures& f, long tracking_loss, long reinitializations) {
  add(m, "frames", static_cast<long>(f.frames));
  add(m, "ate_rmse_m", f.ate_rmse_m);
  add(m, "final_position_error_m", f.final_position_error_m);
  add(m, "final_orientation_error_deg", f.final_orientation_error_deg);
  add(m, "mean_nees_orientation", f.mean_nees_orientation);
  add(m, "mean_nees_position", f.mean_nees_position);
  add(m, "mean_nees_full", f.mean_nees_full);
  add(m, "mean_observations", f.mean_observations);
  add(m, "tracking_loss_events", tracking_loss);
  add(m, "reinitializations", reinitializations);
}

// The front-end alone on the truth poses: its errors against the rendered depth, how many young
// observations stray, and whether every camera keeps contributing.
void add_track(Metrics& m, const vio::TrackRunResult& r) {
  add(m, "frames", static_cast<long>(r.frames));
  add(m, "mean_observations", r.frames ? static_cast<double>(r.counters.observations) / static_cast<double>(r.frames) : 0.0);
  const vio::TrackTruthFigures& t = *r.truth;
  add(m, "track_median_px", t.median_px);
  add(m, "track_p95_px", t.p95_px);
  add(m, "track_max_px", t.max_px);
  add(m, "track_observations", t.observations);
  add(m, "young_observations", t.observations_young);
  add(m, "young_over_2px_fraction",
      t.observations_young ? static_cast<double>(t.young_over_2px) / static_cast<double>(t.observations_young) : 0.0);
  add(m, "points_without_depth_fraction",
      t.points + t.points_without_depth
          ? static_cast<double>(t.points_without_depth) / static_cast<double>(t.points + t.points_without_depth)
          : 0.0);
  // A camera fades when it had observations early (100 or more in the first quarter of the frames)
  // and has fewer than a tenth of them in the last; silent when it never observed anything.
  long fading = 0, silent = 0;
  for (const std::array<long, 4>& q : r.camera_observations_by_quarter) {
    fading += (q[0] >= 100 && 10 * q[3] < q[0]) ? 1 : 0;
    silent += (q[0] + q[1] + q[2] + q[3] == 0) ? 1 : 0;
  }
  add(m, "cameras_fading", fading);
  add(m, "cameras_silent", silent);
}

Metrics run_estimator_cell(const CellRunContext& ctx, const StudyCell& cell, const fs::path& dir, CellTiming* timing) {
  const StudyConfig& study = *ctx.study;
  const StudyCell& sequence = (*ctx.cells)[cell.sequence];
  const CellResult seq = read_cell(ctx.output_dir, sequence);
  if (!seq.ok) {
    throw InputError("its sequence cell " + sequence.id + (seq.missing ? " has not finished" : " failed: " + seq.error));
  }
  const StudyRig& rig = study.rigs[cell.rig];
  const StudyVariant& v = study.variants[cell.variant];
  const fs::path seq_dir = cell_dir(ctx.output_dir, sequence) / "seq";
  std::ostringstream summary, warnings;
  Metrics m;
  const fs::path out = dir / "vio";
  fs::remove_all(out);
  long reinit = 0;
  if (v.mode == VariantMode::images) {
    vio::ImageVioOptions o;
    o.dataset_dir = seq_dir;
    o.output_dir = out;
    o.cameras = rig.cameras;
    o.overrides = v.overrides;
    const vio::ImageVioResult r = vio::run_image_vio(o, {}, summary, warnings);
    for (const vio::ReinitializationEvent& e : r.run.reinitializations) reinit += e.succeeded ? 1 : 0;
    add_estimate(m, r.figures, static_cast<long>(r.tracking_loss.size()), reinit);
    timing->frame_median_ms = r.figures.total_median_ms;
    timing->frontend_median_ms = r.figures.source_median_ms;
    timing->filter_median_ms = r.figures.time_median_ms;
  } else if (v.mode == VariantMode::track) {
    vio::TrackRunOptions o;
    o.dataset_dir = seq_dir;
    o.output_dir = out;
    o.overrides = v.overrides;
    o.overlay_every = 0;
    o.poses = vio::PoseSource::truth;
    const vio::TrackRunResult r = vio::run_track(o, {}, summary, warnings);
    if (!r.truth) throw InputError("sequence " + seq_dir.string() + " has no rendered depth for the truth errors");
    add_track(m, r);
    timing->frame_median_ms = timing->frontend_median_ms = r.stage_ms_median[5];
    timing->filter_median_ms = 0.0;
  } else {
    vio::TruthVioOptions o;
    o.sequence_dir = seq_dir;
    o.output_dir = out;
    o.cameras = rig.cameras;
    o.overrides = v.overrides;
    o.pixel_sigma_px = v.pixel_sigma_px;
    o.seed = cell.seed;
    const vio::TruthVioResult r = vio::run_truth_vio(o, {}, summary, warnings);
    for (const vio::ReinitializationEvent& e : r.run.reinitializations) reinit += e.succeeded ? 1 : 0;
    add_estimate(m, r.figures, 0, reinit);
    timing->frame_median_ms = r.figures.total_median_ms;
    timing->frontend_median_ms = r.figures.source_median_ms;
    timing->filter_median_ms = r.figures.time_median_ms;
  }
  write_text_file(dir / "summary.txt", summary.str());
  write_text_file(dir / "warnings.txt", warnings.str());
  return m;
}

Metrics parse_metrics(const fs::path& file) {
  const YamlNode y = load_yaml_file(file);
  if (!y.raw().IsMap()) y.fail("expected a mapping of metric: value");
  Metrics m;
  for (const std::string& k : y.keys()) m.emplace_back(k, y.child(k).as_string());
  return m;
}

CellTiming parse_timing(const fs::path& file) {
  CellTiming t;
  if (!fs::is_regular_file(file)) return t;
  const YamlNode y = load_yaml_file(file);
  if (y.has("seconds")) t.seconds = y.child("seconds").as_double();
  if (y.has("frame_median_ms")) t.frame_median_ms = y.child("frame_median_ms").as_double();
  if (y.has("frontend_median_ms")) t.frontend_median_ms = y.child("frontend_median_ms").as_double();
  if (y.has("filter_median_ms")) t.filter_median_ms = y.child("filter_median_ms").as_double();
  return t;
}

}  // namespace

double CellResult::metric(const std::string& key) const {
  for (const auto& [k, v] : metrics) {
    if (k == key) {
      const std::optional<double> d = parse_double(v);
      return d ? *d : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const std::string& CellResult::metric_text(const std::string& key) const {
  static const std::string kNone;
  for (const auto& [k, v] : metrics) {
    if (k == key) return v;
  }
  return kNone;
}

CellResult read_cell(const fs::path& output_dir, const StudyCell& cell) {
  CellResult c;
  c.id = cell.id;
  c.cell = cell;
  const fs::path dir = cell_dir(output_dir, cell);
  if (read_text_file_or_empty(dir / "inputs.yaml") != cell.inputs) {
    c.missing = true;
    c.error = "not run with the study's current inputs";
    return c;
  }
  const std::string status = read_text_file_or_empty(dir / "cell.yaml");
  if (status == "status: ok\n") {
    try {
      c.metrics = parse_metrics(dir / "metrics.yaml");
      c.timing = parse_timing(dir / "timing.yaml");
      c.ok = true;
    } catch (const InputError& e) {
      c.error = e.what();
      c.missing = true;
    }
    return c;
  }
  if (status.rfind("status: failed", 0) == 0) {
    try {
      c.error = parse_yaml(status, (dir / "cell.yaml").string()).child("error").as_string();
    } catch (const InputError& e) {
      c.error = e.what();
    }
    return c;
  }
  c.missing = true;
  c.error = "not finished";
  return c;
}

CellResult run_cell(const CellRunContext& ctx, std::size_t index) {
  const StudyCell& cell = (*ctx.cells)[index];
  if (!ctx.force) {
    CellResult before = read_cell(ctx.output_dir, cell);
    if (before.ok) {
      before.skipped = true;
      return before;
    }
  }
  CellResult c;
  c.id = cell.id;
  c.cell = cell;
  const fs::path dir = cell_dir(ctx.output_dir, cell);
  const auto start = std::chrono::steady_clock::now();
  try {
    fs::create_directories(dir);
    fs::remove(dir / "cell.yaml");
    fs::remove(dir / "metrics.yaml");
    fs::remove(dir / "timing.yaml");
    write_text_file(dir / "inputs.yaml", cell.inputs);
    switch (cell.kind) {
      case CellKind::coverage: c.metrics = run_coverage_cell(*ctx.study, ctx.study->rigs[cell.rig], dir); break;
      case CellKind::sequence: c.metrics = run_sequence_cell(ctx, cell, dir); break;
      case CellKind::estimator: c.metrics = run_estimator_cell(ctx, cell, dir, &c.timing); break;
    }
    c.timing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_text_file(dir / "metrics.yaml", metrics_yaml(c.metrics));
    write_text_file(dir / "timing.yaml", timing_yaml(c.timing));
    write_text_file(dir / "cell.yaml", "status: ok\n");
    // What the results are built from: the texts just written, read back.
    c.metrics = parse_metrics(dir / "metrics.yaml");
    c.ok = true;
  } catch (const std::exception& e) {
    c.ok = false;
    c.metrics.clear();
    c.error = e.what();
    c.timing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    try {
      write_text_file(dir / "cell.yaml", "status: failed\nerror: " + yaml_quoted(c.error) + "\n");
    } catch (const std::exception&) {
      // The folder itself is unwritable: the error stays in the result.
    }
  }
  return c;
}

}  // namespace sb::study
