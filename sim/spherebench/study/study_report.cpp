#include "spherebench/study/study_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_file.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/eval/plot.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* const kCoverageColumns[] = {"horizon_fraction", "horizon_triangulated_deg", "horizon_median_depth_sigma_m",
                                        "sphere_fraction", "sphere_seen_fraction"};
const char* const kRunColumns[] = {"frames",
                                   "images",
                                   "imu_samples",
                                   "landmarks",
                                   "observations",
                                   "ate_rmse_m",
                                   "final_position_error_m",
                                   "final_orientation_error_deg",
                                   "mean_nees_orientation",
                                   "mean_nees_position",
                                   "mean_nees_full",
                                   "mean_observations",
                                   "tracking_loss_events",
                                   "reinitializations",
                                   "track_median_px",
                                   "track_p95_px",
                                   "track_max_px",
                                   "track_observations",
                                   "young_observations",
                                   "young_over_2px_fraction",
                                   "points_without_depth_fraction",
                                   "cameras_fading",
                                   "cameras_silent"};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string status_of(const CellResult& c) { return c.ok ? "ok" : c.missing ? "missing" : "failed"; }

std::size_t camera_count(const StudyConfig& study, const StudyCell& cell) {
  const StudyRig& r = study.rigs[cell.rig];
  return cell.kind == CellKind::sequence ? r.full.cameras.size() : r.loaded.cameras.size();
}

// The columns every row has: the cell's inputs.
std::string input_fields(const StudyConfig& study, const CellResult& c) {
  const StudyCell& cell = c.cell;
  const StudyRig& rig = study.rigs[cell.rig];
  std::string cams;
  if (cell.kind != CellKind::sequence) {
    for (std::size_t i = 0; i < rig.cameras.size(); ++i) cams += (i ? " " : "") + std::to_string(rig.cameras[i]);
  }
  const bool run = cell.kind != CellKind::coverage;
  const bool est = cell.kind == CellKind::estimator;
  return csv_field(c.id) + "," + cell_kind_name(cell.kind) + "," + csv_field(rig.name) + "," + csv_field(rig.rig) + "," +
         cams + "," + std::to_string(camera_count(study, cell)) + "," +
         (run ? csv_field(study.scenarios[cell.scenario].name) : "") + "," + (run ? std::to_string(cell.seed) : "") + "," +
         (est ? csv_field(study.variants[cell.variant].name) : "") + "," +
         (est ? variant_mode_name(study.variants[cell.variant].mode) : "");
}

struct Spread {
  double mean = kNaN, min = kNaN, max = kNaN;
  std::size_t n = 0;
};

Spread spread(const std::vector<double>& v) {
  Spread s;
  for (const double x : v) {
    if (!std::isfinite(x)) continue;
    if (s.n == 0) {
      s.min = s.max = x;
      s.mean = 0.0;
    }
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
    s.mean += x;
    ++s.n;
  }
  if (s.n > 0) s.mean /= static_cast<double>(s.n);
  return s;
}

std::string sig(double v, int digits = 3) { return std::isfinite(v) ? format_significant(v, digits) : "-"; }
std::string pct(double fraction) { return format_significant(100.0 * fraction, 4); }

// Estimator cells of one scenario and variant, per rig (in study order), over the seeds.
struct RigRow {
  std::size_t rig = 0;
  std::vector<const CellResult*> cells;  // ok ones
  std::size_t failed = 0;
};

std::vector<RigRow> rig_rows(const StudyConfig& study, const std::vector<CellResult>& cells, std::size_t scenario,
                             std::size_t variant) {
  std::vector<RigRow> rows(study.rigs.size());
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r].rig = r;
  for (const CellResult& c : cells) {
    if (c.cell.kind != CellKind::estimator || c.cell.scenario != scenario || c.cell.variant != variant) continue;
    if (c.ok) rows[c.cell.rig].cells.push_back(&c);
    else ++rows[c.cell.rig].failed;
  }
  return rows;
}

std::vector<double> values(const std::vector<const CellResult*>& cells, const std::string& key) {
  std::vector<double> v;
  for (const CellResult* c : cells) v.push_back(c->metric(key));
  return v;
}

void coverage_section(std::ostringstream& md, const StudyConfig& study, const std::vector<CellResult>& cells) {
  const CoverageOptions& o = study.coverage_options;
  md << "## Static triangulation coverage\n\n"
     << "A point " << format_shortest(o.depth_m) << " m from the body origin, seen by two or more cameras and "
     << "triangulated from their exact pixels (parallax >= " << format_shortest(o.min_parallax_deg)
     << " deg); depth sigma from " << format_shortest(o.pixel_sigma_px)
     << " px. Ranked by the horizon triangulated, then the sphere.\n\n"
     << "| rank | rig | cameras | horizon triangulated | horizon median depth sigma | sphere triangulated | sphere seen | map |\n"
     << "|---:|---|---:|---:|---:|---:|---:|---|\n";
  std::vector<const CellResult*> ok;
  for (const CellResult& c : cells) {
    if (c.ok && c.cell.kind == CellKind::coverage) ok.push_back(&c);
  }
  std::stable_sort(ok.begin(), ok.end(), [](const CellResult* a, const CellResult* b) {
    if (a->metric("horizon_fraction") != b->metric("horizon_fraction")) {
      return a->metric("horizon_fraction") > b->metric("horizon_fraction");
    }
    return a->metric("sphere_fraction") > b->metric("sphere_fraction");
  });
  for (std::size_t i = 0; i < ok.size(); ++i) {
    const CellResult& c = *ok[i];
    const StudyRig& rig = study.rigs[c.cell.rig];
    md << "| " << i + 1 << " | " << rig.name << " | " << rig.loaded.cameras.size() << " | "
       << pct(c.metric("horizon_fraction")) << " % (" << format_significant(c.metric("horizon_fraction") * 360.0, 4)
       << " deg) | " << sig(c.metric("horizon_median_depth_sigma_m")) << " m | " << pct(c.metric("sphere_fraction"))
       << " % | " << pct(c.metric("sphere_seen_fraction")) << " % | [coverage.png](cells/" << c.id << "/coverage.png) |\n";
  }
  md << "\n";
}

void estimator_section(std::ostringstream& md, const StudyConfig& study, const std::vector<CellResult>& cells) {
  md << "## Estimator runs\n\n"
     << "Each rig flies each scenario with each seed (" << study.seeds.size()
     << " seeds); ATE RMSE against truth in the filter's world (no alignment). Ranked by the mean ATE; the "
     << "spread is the seeds' min-max. Time per frame (front-end + filter, median over the frames, the seeds' "
     << "mean) depends on the machine and on cells run at once (timing.csv). Plot: [ate.png](ate.png).\n\n";
  for (std::size_t v = 0; v < study.variants.size(); ++v) {
    const StudyVariant& variant = study.variants[v];
    if (variant.mode == VariantMode::track) continue;  // no estimate: the per-sequence table has it
    for (std::size_t s = 0; s < study.scenarios.size(); ++s) {
      md << "### " << study.scenarios[s].name << ", variant " << variant.name << " ("
         << variant_mode_name(variant.mode);
      for (const std::string& o : variant.overrides) md << ", " << o;
      md << ")\n\n| rank | rig | cameras | ATE mean | ATE min-max | seeds | mean NEES position (3) | "
            "mean NEES orientation (3) | tracking-loss events | time per frame |\n"
         << "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
      std::vector<RigRow> rows = rig_rows(study, cells, s, v);
      std::stable_sort(rows.begin(), rows.end(), [](const RigRow& a, const RigRow& b) {
        const double ma = spread(values(a.cells, "ate_rmse_m")).mean, mb = spread(values(b.cells, "ate_rmse_m")).mean;
        if (std::isfinite(ma) != std::isfinite(mb)) return std::isfinite(ma);
        return ma < mb;
      });
      std::size_t rank = 0;
      for (const RigRow& row : rows) {
        if (row.cells.empty() && row.failed == 0) continue;
        const StudyRig& rig = study.rigs[row.rig];
        const Spread ate = spread(values(row.cells, "ate_rmse_m"));
        const Spread loss = spread(values(row.cells, "tracking_loss_events"));
        std::vector<double> ms;
        for (const CellResult* c : row.cells) ms.push_back(c->timing.frame_median_ms >= 0 ? c->timing.frame_median_ms : kNaN);
        const Spread t = spread(ms);
        md << "| " << ++rank << " | " << rig.name << " | " << rig.loaded.cameras.size() << " | " << sig(ate.mean)
           << " m | " << sig(ate.min) << "-" << sig(ate.max) << " m | " << ate.n;
        if (row.failed) md << " (" << row.failed << " failed)";
        md << " | " << sig(spread(values(row.cells, "mean_nees_position")).mean) << " | "
           << sig(spread(values(row.cells, "mean_nees_orientation")).mean) << " | "
           << (loss.n ? format_shortest(loss.mean * static_cast<double>(loss.n)) : "-") << " | "
           << (t.n ? sig(t.mean) + " ms" : "-") << " |\n";
      }
      md << "\n";
    }
  }
}

// The first truth_features variant: the back-end alone, the reference of the image runs' ATE.
std::optional<std::size_t> reference_variant(const StudyConfig& study) {
  for (std::size_t v = 0; v < study.variants.size(); ++v) {
    if (study.variants[v].mode == VariantMode::truth_features) return v;
  }
  return std::nullopt;
}

using SequenceKey = std::tuple<std::size_t, std::size_t, std::uint64_t>;  // scenario, rig, seed

std::map<SequenceKey, std::map<std::size_t, const CellResult*>> by_sequence(const std::vector<CellResult>& cells) {
  std::map<SequenceKey, std::map<std::size_t, const CellResult*>> m;
  for (const CellResult& c : cells) {
    if (c.ok && c.cell.kind == CellKind::estimator) m[{c.cell.scenario, c.cell.rig, c.cell.seed}][c.cell.variant] = &c;
  }
  return m;
}

// ATE of an image variant over the reference variant's on the same sequence; NaN without one.
double ate_ratio(const std::map<std::size_t, const CellResult*>& runs, std::size_t variant,
                 std::optional<std::size_t> reference) {
  if (!reference) return kNaN;
  const auto a = runs.find(variant), b = runs.find(*reference);
  if (a == runs.end() || b == runs.end() || !(b->second->metric("ate_rmse_m") > 0.0)) return kNaN;
  return a->second->metric("ate_rmse_m") / b->second->metric("ate_rmse_m");
}

// One row per sequence with every variant's figures side by side: the truth matrix.
void sequence_section(std::ostringstream& md, const StudyConfig& study, const std::vector<CellResult>& cells) {
  const std::optional<std::size_t> reference = reference_variant(study);
  md << "## Per sequence\n\nEvery variant on each sequence (scenario, rig, seed). track: the front-end on the "
        "truth poses against the rendered depth: median and p95 error, the fraction of observations aged 1-5 "
        "frames off by more than 2 px, cameras fading (100+ observations in the first quarter of the frames, "
        "under a tenth of that in the last) and silent (none). images and truth_features: ATE RMSE and "
        "tracking-loss events";
  if (reference) md << "; ratio: ATE over " << study.variants[*reference].name << "'s on the same sequence";
  md << ". Plot: [matrix.png](matrix.png).\n\n| scenario | rig | cameras | seed |";
  std::string rule = "|---|---|---:|---:|";
  for (const StudyVariant& v : study.variants) {
    if (v.mode == VariantMode::track) {
      md << " " << v.name << " median | p95 | young > 2 px | fading / silent |";
      rule += "---:|---:|---:|---:|";
    } else {
      md << " " << v.name << " ATE | losses |";
      rule += "---:|---:|";
      if (v.mode == VariantMode::images && reference) {
        md << " ratio |";
        rule += "---:|";
      }
    }
  }
  md << "\n" << rule << "\n";
  for (const auto& [key, runs] : by_sequence(cells)) {
    const auto& [s, r, seed] = key;
    md << "| " << study.scenarios[s].name << " | " << study.rigs[r].name << " | " << study.rigs[r].loaded.cameras.size()
       << " | " << seed << " |";
    for (std::size_t v = 0; v < study.variants.size(); ++v) {
      const auto it = runs.find(v);
      const CellResult* c = it == runs.end() ? nullptr : it->second;
      const auto m = [&](const char* k) { return c ? c->metric(k) : kNaN; };
      if (study.variants[v].mode == VariantMode::track) {
        md << " " << sig(m("track_median_px")) << " px | " << sig(m("track_p95_px")) << " px | "
           << (c ? pct(m("young_over_2px_fraction")) + " %" : "-") << " | "
           << (c ? c->metric_text("cameras_fading") + " / " + c->metric_text("cameras_silent") : "-") << " |";
      } else {
        md << " " << (c ? sig(100.0 * m("ate_rmse_m")) + " cm" : "-") << " | " << (c ? c->metric_text("tracking_loss_events") : "-")
           << " |";
        if (study.variants[v].mode == VariantMode::images && reference) md << " " << sig(ate_ratio(runs, v, reference)) << " |";
      }
    }
    md << "\n";
  }
  md << "\n";
}

// The per-sequence figures as bars: each track variant's p95 error and each image variant's ATE
// ratio, grouped by scenario, one bar per rig and seed.
void write_matrix_plot(const StudyConfig& study, const std::vector<CellResult>& cells, const fs::path& file) {
  const std::optional<std::size_t> reference = reference_variant(study);
  std::vector<eval::BarPlot> panels;
  for (std::size_t v = 0; v < study.variants.size(); ++v) {
    const VariantMode mode = study.variants[v].mode;
    if (mode == VariantMode::truth_features || (mode == VariantMode::images && !reference)) continue;
    eval::BarPlot plot;
    plot.title = study.name + ", " + study.variants[v].name +
                 (mode == VariantMode::track ? ": track error p95 (px) per sequence"
                                             : ": ATE over " + study.variants[*reference].name + "'s per sequence");
    plot.y_label = mode == VariantMode::track ? "p95 (px)" : "ATE ratio";
    plot.height_px = 400;
    for (const auto& [key, runs] : by_sequence(cells)) {
      const auto& [s, r, seed] = key;
      const auto it = runs.find(v);
      if (it == runs.end()) continue;
      const double value = mode == VariantMode::track ? it->second->metric("track_p95_px") : ate_ratio(runs, v, reference);
      if (!std::isfinite(value)) continue;
      eval::Bar b;
      b.group = study.scenarios[s].name;
      b.series = study.rigs[r].name + (study.seeds.size() > 1 ? "/seed" + std::to_string(seed) : "");
      b.value = b.low = b.high = value;
      b.samples = {value};
      plot.bars.push_back(b);
    }
    if (!plot.bars.empty()) panels.push_back(plot);
  }
  // Wide enough for every scenario's label (about 100 px each); the panels share the width.
  for (eval::BarPlot& p : panels) p.width_px = std::max(960, 100 * static_cast<int>(study.scenarios.size()));
  if (!panels.empty()) eval::write_bar_plots_png(file, panels);
}

// ATE(rig) / ATE(baseline) per scenario, variant and seed.
void ratio_section(std::ostringstream& md, const StudyConfig& study, const std::vector<CellResult>& cells) {
  if (study.ratios.empty()) return;
  md << "## ATE ratios\n\nATE of the rig over the baseline's on the same sequence (scenario and seed), per "
        "variant; the spread is the min-max over the seeds.\n\n"
     << "| ratio | rig / baseline | variant | scenario | mean | min-max | pairs |\n|---|---|---|---|---:|---:|---:|\n";
  std::map<std::tuple<std::size_t, std::size_t, std::size_t, std::uint64_t>, double> ate;
  for (const CellResult& c : cells) {
    if (c.ok && c.cell.kind == CellKind::estimator) {
      ate[{c.cell.rig, c.cell.variant, c.cell.scenario, c.cell.seed}] = c.metric("ate_rmse_m");
    }
  }
  for (const StudyRatio& q : study.ratios) {
    for (std::size_t v = 0; v < study.variants.size(); ++v) {
      std::vector<double> all;
      for (std::size_t s = 0; s < study.scenarios.size(); ++s) {
        std::vector<double> r;
        for (const std::uint64_t seed : study.seeds) {
          const auto a = ate.find({q.rig, v, s, seed}), b = ate.find({q.baseline, v, s, seed});
          if (a != ate.end() && b != ate.end() && b->second > 0.0) r.push_back(a->second / b->second);
        }
        all.insert(all.end(), r.begin(), r.end());
        const Spread sp = spread(r);
        md << "| " << q.name << " | " << study.rigs[q.rig].name << " / " << study.rigs[q.baseline].name << " | "
           << study.variants[v].name << " | " << study.scenarios[s].name << " | " << sig(sp.mean) << " | "
           << sig(sp.min) << "-" << sig(sp.max) << " | " << sp.n << " |\n";
      }
      const Spread sp = spread(all);
      md << "| " << q.name << " | " << study.rigs[q.rig].name << " / " << study.rigs[q.baseline].name << " | "
         << study.variants[v].name << " | **all** | **" << sig(sp.mean) << "** | " << sig(sp.min) << "-"
         << sig(sp.max) << " | " << sp.n << " |\n";
    }
  }
  md << "\n";
}

// One panel per scenario (each its own scale: scenes differ by orders of magnitude).
void write_ate_plot(const StudyConfig& study, const std::vector<CellResult>& cells, const fs::path& file) {
  std::vector<eval::BarPlot> panels;
  for (std::size_t s = 0; s < study.scenarios.size(); ++s) {
    eval::BarPlot plot;
    plot.title = study.name + ", " + study.scenarios[s].name + ": ATE RMSE (bar: seeds' mean, whisker: min-max, o: each seed)";
    plot.y_label = "ATE RMSE (m)";
    plot.height_px = 400;
    for (std::size_t r = 0; r < study.rigs.size(); ++r) {
      for (std::size_t v = 0; v < study.variants.size(); ++v) {
        if (study.variants[v].mode == VariantMode::track) continue;  // no estimate
        std::vector<double> ate;
        for (const CellResult& c : cells) {
          if (c.ok && c.cell.kind == CellKind::estimator && c.cell.scenario == s && c.cell.rig == r && c.cell.variant == v) {
            ate.push_back(c.metric("ate_rmse_m"));
          }
        }
        if (ate.empty()) continue;
        const Spread sp = spread(ate);
        eval::Bar b;
        b.group = study.variants.size() > 1 ? study.variants[v].name : study.scenarios[s].name;
        b.series = study.rigs[r].name;
        b.value = sp.mean;
        b.low = sp.min;
        b.high = sp.max;
        b.samples = ate;
        plot.bars.push_back(b);
      }
    }
    // Grouped by variant: bars of one variant side by side.
    std::stable_sort(plot.bars.begin(), plot.bars.end(), [&](const eval::Bar& x, const eval::Bar& y) {
      const auto rank = [&](const std::string& g) {
        for (std::size_t v = 0; v < study.variants.size(); ++v) {
          if (study.variants[v].name == g) return v;
        }
        return std::size_t{0};
      };
      return rank(x.group) < rank(y.group);
    });
    if (!plot.bars.empty()) panels.push_back(plot);
  }
  if (!panels.empty()) eval::write_bar_plots_png(file, panels);
}

void write_time_plot(const StudyConfig& study, const std::vector<CellResult>& cells, const fs::path& file) {
  static const cv::Scalar kColours[] = {{180, 90, 30}, {40, 130, 230}, {60, 160, 60}, {50, 50, 200}, {170, 100, 150}};
  eval::LinePlot plot;
  plot.title = study.name + ": time per frame against camera count (frames' median, cells' mean)";
  plot.x_label = "cameras";
  plot.y_label = "front-end + filter per frame (ms)";
  for (std::size_t v = 0; v < study.variants.size(); ++v) {
    std::map<std::size_t, std::vector<double>> by_count;
    for (const CellResult& c : cells) {
      if (c.ok && c.cell.kind == CellKind::estimator && c.cell.variant == v && c.timing.frame_median_ms >= 0.0) {
        by_count[study.rigs[c.cell.rig].loaded.cameras.size()].push_back(c.timing.frame_median_ms);
      }
    }
    if (by_count.empty()) continue;
    eval::PlotSeries line;
    line.label = study.variants[v].name;
    line.colour_bgr = kColours[plot.series.size() % 5];
    for (const auto& [n, ms] : by_count) {
      line.x.push_back(static_cast<double>(n));
      line.y.push_back(spread(ms).mean);
    }
    plot.series.push_back(line);
  }
  double top = 0.0;
  for (const eval::PlotSeries& line : plot.series) {
    for (const double y : line.y) top = std::max(top, y);
  }
  plot.y_range = eval::PlotRange{0.0, top > 0.0 ? 1.15 * top : 1.0};  // from zero: costs compared as ratios
  if (!plot.series.empty()) eval::write_plot_png(file, plot);
}

}  // namespace

std::string format_results_csv(const StudyConfig& study, const std::vector<CellResult>& cells) {
  std::string s = "cell,kind,rig,rig_source,cameras,camera_count,scenario,seed,variant,mode,status,depth_m,pixel_sigma_px,"
                  "min_parallax_deg";
  for (const char* k : kCoverageColumns) s += std::string(",") + k;
  for (const char* k : kRunColumns) s += std::string(",") + k;
  s += ",error\n";
  const CoverageOptions& o = study.coverage_options;
  for (const CellResult& c : cells) {
    s += input_fields(study, c) + "," + status_of(c) + ",";
    if (c.cell.kind == CellKind::coverage) {
      s += format_shortest(o.depth_m) + "," + format_shortest(o.pixel_sigma_px) + "," + format_shortest(o.min_parallax_deg);
    } else {
      s += ",,";
    }
    for (const char* k : kCoverageColumns) s.append(",").append(csv_field(c.metric_text(k)));
    for (const char* k : kRunColumns) s.append(",").append(csv_field(c.metric_text(k)));
    s += "," + (c.ok ? std::string() : csv_field(c.error)) + "\n";
  }
  return s;
}

std::string format_timing_csv(const StudyConfig& study, const std::vector<CellResult>& cells) {
  std::string s = "cell,kind,rig,camera_count,status,seconds,frame_median_ms,frontend_median_ms,filter_median_ms\n";
  const auto ms = [](double v) { return v >= 0.0 ? format_significant(v, 4) : std::string(); };
  for (const CellResult& c : cells) {
    s += csv_field(c.id) + "," + cell_kind_name(c.cell.kind) + "," + csv_field(study.rigs[c.cell.rig].name) + "," +
         std::to_string(camera_count(study, c.cell)) + "," + status_of(c) + "," +
         (c.ok ? format_significant(c.timing.seconds, 4) : std::string()) + "," + ms(c.timing.frame_median_ms) + "," +
         ms(c.timing.frontend_median_ms) + "," + ms(c.timing.filter_median_ms) + "\n";
  }
  return s;
}

std::string format_summary_md(const StudyConfig& study, const std::vector<CellResult>& cells) {
  std::size_t failed = 0, missing = 0, estimators = 0;
  bool coverage = false;
  for (const CellResult& c : cells) {
    failed += (!c.ok && !c.missing) ? 1 : 0;
    missing += c.missing ? 1 : 0;
    estimators += c.cell.kind == CellKind::estimator ? 1 : 0;
    coverage = coverage || c.cell.kind == CellKind::coverage;
  }
  std::ostringstream md;
  md << "# Study " << study.name << "\n\n"
     << cells.size() << " cells, " << failed << " failed, " << missing << " missing. Study file: `"
     << study.file.string() << "`. Every figure per cell: results.csv; timings: timing.csv.\n\n";
  if (coverage) coverage_section(md, study, cells);
  if (estimators > 0) {
    estimator_section(md, study, cells);
    ratio_section(md, study, cells);
    if (study.needs_depth() || reference_variant(study)) sequence_section(md, study, cells);
  }
  for (const CellResult& c : cells) {
    if (!c.ok) md << (c.missing ? "Missing: `" : "Failed: `") << c.id << "`: " << c.error << "\n\n";
  }
  return md.str();
}

void write_study_report(const StudyConfig& study, const std::vector<CellResult>& cells, const fs::path& output_dir) {
  fs::create_directories(output_dir);
  write_text_file(output_dir / "results.csv", format_results_csv(study, cells));
  write_text_file(output_dir / "timing.csv", format_timing_csv(study, cells));
  write_text_file(output_dir / "summary.md", format_summary_md(study, cells));
  write_ate_plot(study, cells, output_dir / "ate.png");
  write_time_plot(study, cells, output_dir / "time_per_frame.png");
  write_matrix_plot(study, cells, output_dir / "matrix.png");
}

}  // namespace sb::study
