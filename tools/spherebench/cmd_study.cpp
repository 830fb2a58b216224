// spherebench study: rig what-if studies from a study file (scenarios/studies/).
#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/study/study_run.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Runs the cells of a study file — one per rig and computation, each its own folder under\n"
    "OUTDIR/cells/ with a record of its inputs — and writes OUTDIR/results.csv (one row per cell)\n"
    "and OUTDIR/summary.md (the rigs ranked). A rerun skips the cells that finished with the same\n"
    "inputs (--force redoes them); a failed cell is recorded with its error and the others go on.\n"
    "Shipped studies: scenarios/studies/.\n";

struct StudyCommandOptions {
  std::string study_file;
  study::StudyRunOptions run;
  bool quiet = false;
};

}  // namespace

Command add_study_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* cmd = add_command(parent, "study", "rig what-if studies: coverage of many rigs, ranked",
                              {.arguments = "STUDY.yaml -o OUTDIR [--jobs N] [--force] [--quiet]", .about = kAbout});
  cmd->add_option("STUDY.yaml", options->study_file, "the study file (see scenarios/studies/)")->required();
  cmd->add_option("-o,--output", options->run.output_dir, "output folder (created)")->type_name("OUTDIR")->required();
  cmd->add_option("--jobs", options->run.jobs, "cells run at once (default 1; the outputs do not depend on it)")
      ->type_name("N");
  cmd->add_flag("--force", options->run.force, "redo cells that finished before");
  cmd->add_flag("--quiet", options->quiet, "no progress lines");
  auto run = [=] {
    const study::StudyConfig config = study::load_study(options->study_file, find_data_dirs().rigs);
    const auto start = std::chrono::steady_clock::now();
    study::StudyProgress progress;
    if (!options->quiet) {
      progress = [&io, start](std::size_t done, std::size_t total, const study::CellResult& c) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        char line[256];
        std::snprintf(line, sizeof(line), "study: %zu/%zu cells, ETA %.1f s: %s %s\n", done, total,
                      s / static_cast<double>(done) * static_cast<double>(total - done), c.id.c_str(),
                      c.skipped ? "skipped (finished before)" : c.ok ? "done" : "FAILED");
        io.err << line << std::flush;
      };
    }
    const study::StudyResult r = study::run_study(config, options->run, progress);
    io.out << "study " << config.name << ": " << r.cells.size() << " cells, " << r.skipped << " skipped, "
           << r.failed << " failed\n";
    for (const study::CellResult& c : r.cells) {
      if (!c.ok) io.out << "study: " << c.id << " failed: " << c.error << "\n";
    }
    io.out << "study: wrote " << options->run.output_dir.string() << "/{results.csv, summary.md, cells/}\n";
    if (r.failed > 0) throw InputError(std::to_string(r.failed) + " of " + std::to_string(r.cells.size()) + " cells failed");
  };
  return {cmd, run};
}

}  // namespace sb::cli
