// The spherebench subcommands. Each takes the arguments after its name and the streams to use,
// returns the process exit code, and throws InputError for bad input (main prints it, exit 2).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace sb::cli {

struct Streams {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

int run_camera(const std::vector<std::string>& args, Streams io);
int run_pano(const std::vector<std::string>& args, Streams io);
int run_sim(const std::vector<std::string>& args, Streams io);
int run_eval(const std::vector<std::string>& args, Streams io);
int run_vio(const std::vector<std::string>& args, Streams io);

}  // namespace sb::cli
