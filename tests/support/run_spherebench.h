// Runs the spherebench program as a user runs it, for the command-line tests.
//
// Each argument is one word of the program's argv (no shell: paths need no quoting), stdin is
// `input`, and stdout and stderr are captured through files in the running test's own temporary
// folder (temp_files.h), named with the test process's id: tests that CTest runs in parallel, or
// the same test run from two build trees at once, never share them. The program is the build's
// (SPHEREBENCH_BIN) and inherits the test's environment.
#pragma once

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "support/temp_files.h"

namespace sb::test {

struct ProgramRun {
  int exit_code = -1;  // -1: the program did not exit normally (a signal), or could not start
  std::string out, err;
};

inline ProgramRun run_spherebench(const std::vector<std::string>& args, const std::string& input = "") {
  const std::string tag = "spherebench_" + std::to_string(getpid());
  const std::filesystem::path in = temp_path(tag + ".stdin"), out = temp_path(tag + ".stdout"),
                              err = temp_path(tag + ".stderr");
  write_text(in, input);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words = {SPHEREBENCH_BIN};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, SPHEREBENCH_BIN, &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  ProgramRun run;
  if (spawned != 0) {
    ADD_FAILURE() << "cannot start " << SPHEREBENCH_BIN << ": " << std::strerror(spawned);
    return run;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      ADD_FAILURE() << "waitpid: " << std::strerror(errno);
      return run;
    }
  }
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_text(out);
  run.err = read_text(err);
  return run;
}

}  // namespace sb::test
