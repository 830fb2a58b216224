#include "spherebench/study/study_run.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/io/yaml_writer.h"
#include "spherebench/vio/pipeline/coverage_outputs.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string read_or_empty(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  if (!out || !(out << text)) throw InputError(file.string() + ": cannot write");
}

std::string cameras_text(const std::vector<int>& cameras) {
  std::string s = "[";
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(cameras[i]);
  }
  return s + "]";
}

// Everything a coverage cell's result depends on.
std::string coverage_inputs(const StudyRig& rig, const CoverageOptions& o) {
  char hash[32];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(fnv1a(rig.definition)));
  std::ostringstream y;
  y << "kind: coverage\nrig: " << yaml_quoted(rig.name) << "\nrig_source: " << yaml_quoted(rig.rig)
    << "\nrig_definition_fnv1a: \"" << hash << "\"\ncameras: " << cameras_text(rig.cameras)
    << "\ndepth_m: " << yaml_number(o.depth_m) << "\npixel_sigma_px: " << yaml_number(o.pixel_sigma_px)
    << "\nmin_parallax_deg: " << yaml_number(o.min_parallax_deg) << "\ncell_deg: " << yaml_number(o.cell_deg)
    << "\nhorizon_step_deg: " << yaml_number(o.horizon_step_deg) << "\n";
  return y.str();
}

void read_coverage_metrics(const fs::path& dir, CellResult* c) {
  const YamlNode y = load_yaml_file(dir / "coverage.yaml");
  c->horizon_fraction = y.child("horizon_fraction").as_double();
  c->horizon_median_depth_sigma_m = y.child("horizon_median_depth_sigma_m").raw().as<double>();
  c->sphere_fraction = y.child("sphere_fraction").as_double();
  c->sphere_seen_fraction = y.child("sphere_seen_fraction").as_double();
}

void run_coverage_cell(const StudyConfig& study, const StudyRig& rig, const StudyRunOptions& options, CellResult* c) {
  const fs::path dir = options.output_dir / "cells" / "coverage" / rig.name;
  const std::string inputs = coverage_inputs(rig, study.coverage_options);
  const fs::path status = dir / "cell.yaml";
  if (!options.force && read_or_empty(dir / "inputs.yaml") == inputs && read_or_empty(status) == "status: ok\n") {
    try {
      read_coverage_metrics(dir, c);
      c->ok = c->skipped = true;
      return;
    } catch (const InputError&) {
      // Unreadable results: run the cell again.
    }
  }
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(dir);
  fs::remove(status);
  write_text(dir / "inputs.yaml", inputs);
  try {
    std::ostringstream summary;
    const vio::CoverageRun run = vio::run_coverage(rig.loaded, rig.name, {}, study.coverage_options, dir, summary);
    write_text(dir / "summary.txt", summary.str());
    c->horizon_fraction = run.map.horizon_fraction;
    c->horizon_median_depth_sigma_m = run.map.horizon_median_depth_sigma_m;
    c->sphere_fraction = run.map.sphere_fraction;
    c->sphere_seen_fraction = run.map.sphere_seen_fraction;
    c->ok = true;
    write_text(status, "status: ok\n");
  } catch (const std::exception& e) {
    c->error = e.what();
    write_text(status, "status: failed\nerror: " + yaml_quoted(c->error) + "\n");
  }
  c->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string pct(double fraction) { return format_significant(100.0 * fraction, 4); }

}  // namespace

StudyResult run_study(const StudyConfig& study, const StudyRunOptions& options, const StudyProgress& progress) {
  if (options.jobs < 1) throw InputError("--jobs: expected at least 1, got " + std::to_string(options.jobs));
  StudyResult result;
  for (const StudyRig& rig : study.rigs) {
    if (!study.coverage) continue;
    CellResult c;
    c.id = "coverage/" + rig.name;
    c.kind = "coverage";
    c.rig = &rig;
    result.cells.push_back(c);
  }
  fs::create_directories(options.output_dir);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex report;
  const auto worker = [&] {
    for (std::size_t i = next++; i < result.cells.size(); i = next++) {
      CellResult& c = result.cells[i];
      run_coverage_cell(study, *c.rig, options, &c);
      const std::lock_guard<std::mutex> lock(report);
      ++done;
      if (progress) progress(done, result.cells.size(), c);
    }
  };
  const int threads = std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, result.cells.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const CellResult& c : result.cells) {
    result.failed += c.ok ? 0 : 1;
    result.skipped += c.skipped ? 1 : 0;
  }
  write_text(options.output_dir / "results.csv", format_results_csv(study, result));
  write_text(options.output_dir / "summary.md", format_summary_md(study, result));
  return result;
}

std::string format_results_csv(const StudyConfig& study, const StudyResult& result) {
  std::string s =
      "cell,kind,rig,rig_source,cameras,camera_count,depth_m,pixel_sigma_px,min_parallax_deg,status,"
      "horizon_fraction,horizon_triangulated_deg,horizon_median_depth_sigma_m,sphere_fraction,"
      "sphere_seen_fraction,error\n";
  const CoverageOptions& o = study.coverage_options;
  for (const CellResult& c : result.cells) {
    std::string cams;
    for (std::size_t i = 0; i < c.rig->cameras.size(); ++i) {
      if (i) cams += ' ';
      cams += std::to_string(c.rig->cameras[i]);
    }
    s += csv_field(c.id) + "," + c.kind + "," + csv_field(c.rig->name) + "," + csv_field(c.rig->rig) + "," + cams + "," +
         std::to_string(c.rig->loaded.cameras.size()) + "," + format_shortest(o.depth_m) + "," +
         format_shortest(o.pixel_sigma_px) + "," + format_shortest(o.min_parallax_deg) + "," +
         (c.ok ? "ok" : "failed") + ",";
    if (c.ok) {
      s += format_shortest(c.horizon_fraction) + "," + format_shortest(c.horizon_fraction * 360.0) + "," +
           format_shortest(c.horizon_median_depth_sigma_m) + "," + format_shortest(c.sphere_fraction) + "," +
           format_shortest(c.sphere_seen_fraction) + ",";
    } else {
      s += ",,,,," + csv_field(c.error);
    }
    s += "\n";
  }
  return s;
}

std::string format_summary_md(const StudyConfig& study, const StudyResult& result) {
  const CoverageOptions& o = study.coverage_options;
  std::ostringstream md;
  md << "# Study " << study.name << "\n\n"
     << result.cells.size() << " cells, " << result.failed << " failed. Study file: `" << study.file.string()
     << "`.\n\n## Static triangulation coverage\n\n"
     << "A point " << format_shortest(o.depth_m) << " m from the body origin, seen by two or more cameras and "
     << "triangulated from their exact pixels (parallax >= " << format_shortest(o.min_parallax_deg)
     << " deg); depth sigma from " << format_shortest(o.pixel_sigma_px)
     << " px. Ranked by the horizon triangulated, then the sphere.\n\n"
     << "| rank | rig | cameras | horizon triangulated | horizon median depth sigma | sphere triangulated | sphere seen | map |\n"
     << "|---:|---|---:|---:|---:|---:|---:|---|\n";
  std::vector<const CellResult*> ok;
  for (const CellResult& c : result.cells) {
    if (c.ok && c.kind == "coverage") ok.push_back(&c);
  }
  std::stable_sort(ok.begin(), ok.end(), [](const CellResult* a, const CellResult* b) {
    if (a->horizon_fraction != b->horizon_fraction) return a->horizon_fraction > b->horizon_fraction;
    return a->sphere_fraction > b->sphere_fraction;
  });
  for (std::size_t i = 0; i < ok.size(); ++i) {
    const CellResult& c = *ok[i];
    md << "| " << i + 1 << " | " << c.rig->name << " | " << c.rig->loaded.cameras.size() << " | "
       << pct(c.horizon_fraction) << " % (" << format_significant(c.horizon_fraction * 360.0, 4) << " deg) | "
       << format_significant(c.horizon_median_depth_sigma_m, 3) << " m | " << pct(c.sphere_fraction) << " % | "
       << pct(c.sphere_seen_fraction) << " % | [coverage.png](cells/coverage/" << c.rig->name << "/coverage.png) |\n";
  }
  for (const CellResult& c : result.cells) {
    if (!c.ok) md << "\nFailed: `" << c.id << "`: " << c.error << "\n";
  }
  return md.str();
}

}  // namespace sb::study
