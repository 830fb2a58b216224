// spherebench study: rig what-if studies from a study file (scenarios/studies/), run here on
// --jobs threads, one cell at a time (--cell, what a Slurm array task runs), or submitted to
// Slurm (--slurm) and merged afterwards (--collect).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "commands.h"
#include "help_format.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/study/study_run.h"
#include "spherebench/study/study_slurm.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout =
    "Runs the cells of a study file — static coverage per rig; each scenario flown by each rig\n"
    "with each seed (spherebench sim); each estimator variant on those sequences (spherebench\n"
    "vio, on the images or on the truth tracks) — each in its own folder under OUTDIR/cells/ with\n"
    "a record of its inputs, and writes the report. A rerun skips the cells that finished with the\n"
    "same inputs (--force redoes them); a failed cell is recorded with its error and the others\n"
    "go on. --slurm submits the cells as Slurm job arrays instead (one task per cell; the\n"
    "estimator cells after the sequences), and --collect OUTDIR merges what finished.\n"
    "Shipped studies: scenarios/studies/.\n";

constexpr const char* kOutputs =
    "Writes to OUTDIR:\n"
    "  results.csv         one row per cell: its inputs and every metric (deterministic: the same\n"
    "                      bytes for any --jobs, and through Slurm)\n"
    "  timing.csv          per cell: wall seconds, time per frame (machine-dependent)\n"
    "  summary.md          rigs ranked per metric with the seeds' spread, the study's ATE ratios\n"
    "  ate.png, time_per_frame.png   with estimator cells\n"
    "  cells/<kind>/...    each cell: inputs.yaml, cell.yaml (status), metrics.yaml, its outputs\n"
    "  study.yaml          the study file's path (for --collect); slurm/ with --slurm\n";

struct StudyCommandOptions {
  std::string study_file;
  std::string output;
  std::string collect;
  std::string cell;
  study::StudyRunOptions run;
  study::SlurmOptions slurm;
  bool use_slurm = false;
  bool quiet = false;
};

void print_outcome(const study::StudyConfig& config, const study::StudyResult& r, const std::string& out, Streams io) {
  io.out << "study " << config.name << ": " << r.cells.size() << " cells, " << r.skipped << " skipped, " << r.failed
         << " failed" << (r.missing ? ", " + std::to_string(r.missing) + " missing" : std::string()) << "\n";
  for (const study::CellResult& c : r.cells) {
    if (!c.ok) io.out << "study: " << c.id << (c.missing ? " missing: " : " failed: ") << c.error << "\n";
  }
  io.out << "study: wrote " << out << "/{results.csv, timing.csv, summary.md, cells/}\n";
  const int bad = r.failed + r.missing;
  if (bad > 0) {
    throw InputError(std::to_string(bad) + " of " + std::to_string(r.cells.size()) + " cells failed or are missing");
  }
}

void run(const StudyCommandOptions& o, Streams io) {
  const std::filesystem::path rigs = find_data_dirs().rigs;
  if (!o.collect.empty()) {
    if (!o.study_file.empty() || !o.output.empty() || !o.cell.empty() || o.use_slurm) {
      throw InputError("--collect OUTDIR: takes no study file, -o, --cell or --slurm (it reads OUTDIR/study.yaml)");
    }
    const study::StudyConfig config = study::load_study(study::recorded_study_file(o.collect), rigs);
    print_outcome(config, study::collect_study(config, o.collect), o.collect, io);
    return;
  }
  if (o.study_file.empty() || o.output.empty()) throw InputError("expected STUDY.yaml and -o OUTDIR (or --collect OUTDIR)");
  study::StudyRunOptions run = o.run;
  run.output_dir = o.output;
  run.program = "spherebench " SPHEREBENCH_VERSION;
  const study::StudyConfig config = study::load_study(o.study_file, rigs);
  if (!o.cell.empty()) {
    if (o.use_slurm) throw InputError("--cell: not with --slurm");
    const study::CellResult c = study::run_study_cell(config, run, o.cell);
    io.out << "study: cell " << c.id << (c.skipped ? " skipped (finished before)" : c.ok ? " done" : " FAILED: " + c.error)
           << "\n";
    if (!c.ok) throw InputError("cell " + c.id + " failed");
    return;
  }
  if (o.use_slurm) {
    study::SlurmOptions slurm = o.slurm;
    slurm.program = std::filesystem::read_symlink("/proc/self/exe");
    const study::SlurmSubmission sub = study::submit_study_to_slurm(config, run, slurm, io.err);
    if (!slurm.wait) {
      io.out << "study: submitted " << sub.arrays.size() << " job arrays; when they have ended: spherebench study --collect "
             << o.output << "\n";
      return;
    }
    print_outcome(config, study::collect_study(config, o.output), o.output, io);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  study::StudyProgress progress;
  if (!o.quiet) {
    // The ETA extrapolates the cells that ran (skipped ones take no time) over those left.
    auto ran = std::make_shared<std::size_t>(0);
    progress = [&io, start, ran](std::size_t done, std::size_t total, const study::CellResult& c) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!c.skipped) ++*ran;
      const double per_cell = *ran > 0 ? s / static_cast<double>(*ran) : 0.0;
      char line[512];
      std::snprintf(line, sizeof(line), "study: %zu/%zu cells, %.0f s, ETA %.0f s: %s %s\n", done, total, s,
                    per_cell * static_cast<double>(total - done), c.id.c_str(),
                    c.skipped ? "skipped (finished before)" : c.ok ? "done" : "FAILED");
      io.err << line << std::flush;
    };
  }
  print_outcome(config, study::run_study(config, run, progress), o.output, io);
}

}  // namespace

Command add_study_command(CLI::App& parent, Streams io) {
  auto options = std::make_shared<StudyCommandOptions>();
  StudyCommandOptions& o = *options;
  CLI::App* cmd = add_command(
      parent, "study", "rig what-if studies: coverage, sequences and estimator runs of many rigs, ranked",
      {.arguments = "STUDY.yaml -o OUTDIR [--jobs N] [--force] [--quiet]\n"
                    "spherebench study STUDY.yaml -o OUTDIR --slurm [--slurm-arg ARG]... [--slurm-cpus N] [--wait]\n"
                    "spherebench study --collect OUTDIR\n"
                    "spherebench study STUDY.yaml -o OUTDIR --cell ID",
       .about = kAbout,
       .footer = kOutputs});
  cmd->add_option("STUDY.yaml", o.study_file, "the study file (see scenarios/studies/)");
  cmd->add_option("-o,--output", o.output, "output folder (created)")->type_name("OUTDIR");
  cmd->add_option("--jobs", o.run.jobs, "cells run at once (default 1; the outputs do not depend on it)")->type_name("N");
  cmd->add_flag("--force", o.run.force, "redo cells that finished before");
  cmd->add_flag("--quiet", o.quiet, "no progress lines");
  cmd->add_option("--cell", o.cell, "run this one cell only (e.g. coverage/seeker_omni4), no report")->type_name("ID");
  cmd->add_flag("--slurm", o.use_slurm, "submit the cells to Slurm as job arrays (sbatch) instead of running them");
  cmd->add_option("--slurm-arg", o.slurm.sbatch_args, "--slurm: one more sbatch option, e.g. --partition=debug; repeat")
      ->type_name("ARG")
      ->allow_extra_args(false);
  cmd->add_option("--slurm-cpus", o.slurm.cpus_per_task, "--slurm: CPUs per array task (default 1)")->type_name("N");
  cmd->add_flag("--wait", o.slurm.wait, "--slurm: wait until the jobs have ended, then collect");
  cmd->add_option("--collect", o.collect, "merge the cells that finished in OUTDIR (after --slurm) into its report")
      ->type_name("OUTDIR");
  return {cmd, [=] { run(*options, io); }};
}

}  // namespace sb::cli
