#include "spherebench/study/study_slurm.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_file.h"
#include "spherebench/study/study_cell_run.h"

namespace sb::study {
namespace {

namespace fs = std::filesystem;

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CommandOutput {
  std::string text;
  int exit_code = -1;
};

// Runs a shell command line, capturing its standard output and error.
CommandOutput run_command(const std::string& command) {
  CommandOutput r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw InputError("cannot run: " + command);
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), pipe)) r.text += buf.data();
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path absolute_clean(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

}  // namespace

std::string format_batch_script(const StudyConfig& study, const StudyRunOptions& run, const SlurmOptions& slurm,
                                const fs::path& cell_list, std::size_t cells, const std::string& job_name) {
  const fs::path out = absolute_clean(run.output_dir);
  std::string s = "#!/bin/bash\n# spherebench study " + study.name +
                  ": one array task per cell listed in " + cell_list.filename().string() + "\n";
  s += "#SBATCH --job-name=" + job_name + "\n";
  s += "#SBATCH --array=0-" + std::to_string(cells - 1) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(slurm.cpus_per_task) + "\n";
  s += "#SBATCH --output=" + (out / "slurm" / "logs" / (job_name + "-%a.out")).string() + "\n";
  s += "set -euo pipefail\n";
  s += "cell=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " + shell_quoted(absolute_clean(cell_list).string()) + ")\n";
  s += "exec " + shell_quoted(absolute_clean(slurm.program).string()) + " study " +
       shell_quoted(absolute_clean(study.file).string()) + " -o " + shell_quoted(out.string()) + " --cell \"$cell\" --quiet" +
       (run.force ? " --force" : "") + "\n";
  return s;
}

SlurmSubmission submit_study_to_slurm(const StudyConfig& study, const StudyRunOptions& run, const SlurmOptions& slurm,
                                      std::ostream& log) {
  if (slurm.cpus_per_task < 1) throw InputError("--slurm-cpus: expected at least 1");
  const std::vector<StudyCell> plan = plan_cells(study);
  write_study_record(study, run.output_dir);
  const fs::path dir = run.output_dir / "slurm";
  fs::create_directories(dir / "logs");
  // Phase 1: coverage and sequences; phase 2: estimator cells.
  std::array<std::vector<std::string>, 2> phases;
  for (const StudyCell& cell : plan) {
    if (!run.force && read_cell(run.output_dir, cell).ok) continue;
    phases[cell.kind == CellKind::estimator ? 1 : 0].push_back(cell.id);
  }
  SlurmSubmission sub;
  std::string previous_job;
  for (std::size_t p = 0; p < phases.size(); ++p) {
    if (phases[p].empty()) continue;
    SlurmArray a;
    a.cells = phases[p].size();
    a.cell_list = dir / ("cells-" + std::to_string(p + 1) + ".txt");
    a.script = dir / ("study-" + std::to_string(p + 1) + ".sbatch");
    std::string list;
    for (const std::string& id : phases[p]) list += id + "\n";
    write_text_file(a.cell_list, list);
    const std::string job_name = "sb-" + study.name + (p == 0 ? "-cells" : "-vio");
    write_text_file(a.script, format_batch_script(study, run, slurm, a.cell_list, a.cells, job_name));
    const bool last = p == 1 || phases[1].empty();
    std::string command = "sbatch --parsable";
    for (const std::string& arg : slurm.sbatch_args) command.append(" ").append(shell_quoted(arg));
    if (!previous_job.empty()) command += " --dependency=afterany:" + previous_job;
    if (slurm.wait && last) command += " --wait";
    command += " " + shell_quoted(absolute_clean(a.script).string());
    log << "study: " << command << (slurm.wait && last ? "  (waits until the jobs have ended)" : "") << "\n"
        << std::flush;
    const CommandOutput r = run_command(command);
    // --parsable: "<job id>[;<cluster>]" on the first line.
    const std::string first_line = r.text.substr(0, r.text.find('\n'));
    const std::string id = first_line.substr(0, first_line.find(';'));
    const bool id_ok = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
    if (!id_ok) {
      throw InputError("sbatch " + a.script.string() + " failed (exit " + std::to_string(r.exit_code) +
                       "): " + (r.text.empty() ? std::string("no output; is Slurm (slurm-wlm) installed?") : r.text));
    }
    if (r.exit_code != 0) {
      if (!(slurm.wait && last)) throw InputError("sbatch " + a.script.string() + " failed: " + r.text);
      sub.all_succeeded = false;  // --wait: the job ran, some task exited non-zero
    }
    a.job_id = id;
    previous_job = id;
    log << "study: submitted job array " << id << " (" << a.cells << " cells, " << a.script.string() << ")\n";
    sub.arrays.push_back(a);
  }
  if (sub.arrays.empty()) log << "study: every cell finished before with the same inputs; nothing submitted\n";
  return sub;
}

}  // namespace sb::study
