#include "spherebench/study/study_run.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_file.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/io/yaml_writer.h"
#include "spherebench/study/study_report.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

void tally(StudyResult& r) {
  r.failed = r.skipped = r.missing = 0;
  for (const CellResult& c : r.cells) {
    r.failed += (!c.ok && !c.missing) ? 1 : 0;
    r.missing += c.missing ? 1 : 0;
    r.skipped += c.skipped ? 1 : 0;
  }
}

}  // namespace

const CellResult& StudyResult::cell(const std::string& id) const {
  for (const CellResult& c : cells) {
    if (c.id == id) return c;
  }
  throw std::out_of_range("no cell " + id);
}

void write_study_record(const StudyConfig& study, const fs::path& output_dir) {
  fs::create_directories(output_dir);
  write_text_file(output_dir / "study.yaml",
                  "# The study this folder holds the cells of (spherebench study --collect reads it).\nstudy_file: " +
                      yaml_quoted(fs::absolute(study.file).lexically_normal().string()) + "\n");
}

fs::path recorded_study_file(const fs::path& output_dir) {
  const fs::path file = output_dir / "study.yaml";
  if (!fs::is_regular_file(file)) {
    throw InputError(file.string() + ": missing (expected a spherebench study output folder, which records its study file there)");
  }
  const YamlNode y = load_yaml_file(file);
  if (!y.raw().IsMap()) y.fail("expected a mapping with study_file");
  y.open_section({"study_file"});
  return y.child("study_file").as_string();
}

StudyResult run_study(const StudyConfig& study, const StudyRunOptions& options, const StudyProgress& progress) {
  if (options.jobs < 1) throw InputError("--jobs: expected at least 1, got " + std::to_string(options.jobs));
  const std::vector<StudyCell> plan = plan_cells(study);
  write_study_record(study, options.output_dir);
  CellRunContext ctx{&study, &plan, options.output_dir, options.program, options.force};
  StudyResult result;
  result.cells.resize(plan.size());
  // Two phases: every estimator cell needs its sequence finished.
  std::vector<std::size_t> first, second;
  for (std::size_t i = 0; i < plan.size(); ++i) (plan[i].kind == CellKind::estimator ? second : first).push_back(i);
  std::size_t done = 0;
  std::mutex report;
  const auto run_phase = [&](const std::vector<std::size_t>& cells) {
    std::atomic<std::size_t> next{0};
    const auto worker = [&] {
      for (std::size_t k = next++; k < cells.size(); k = next++) {
        CellResult c = run_cell(ctx, cells[k]);
        const std::lock_guard<std::mutex> lock(report);
        result.cells[cells[k]] = std::move(c);
        ++done;
        if (progress) progress(done, plan.size(), result.cells[cells[k]]);
      }
    };
    const int threads = std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, cells.size())));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
  };
  run_phase(first);
  run_phase(second);
  tally(result);
  write_study_report(study, result.cells, options.output_dir);
  return result;
}

CellResult run_study_cell(const StudyConfig& study, const StudyRunOptions& options, const std::string& id) {
  const std::vector<StudyCell> plan = plan_cells(study);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (plan[i].id != id) continue;
    write_study_record(study, options.output_dir);
    const CellRunContext ctx{&study, &plan, options.output_dir, options.program, options.force};
    return run_cell(ctx, i);
  }
  std::string known;
  for (std::size_t i = 0; i < plan.size() && i < 4; ++i) known += (i ? ", " : "") + plan[i].id;
  throw InputError("--cell: the study " + study.file.string() + " has no cell '" + id + "' (its cells: " + known +
                   (plan.size() > 4 ? ", ..." : "") + ")");
}

StudyResult collect_study(const StudyConfig& study, const fs::path& output_dir) {
  const std::vector<StudyCell> plan = plan_cells(study);
  StudyResult result;
  for (const StudyCell& cell : plan) result.cells.push_back(read_cell(output_dir, cell));
  tally(result);
  write_study_report(study, result.cells, output_dir);
  return result;
}

}  // namespace sb::study
