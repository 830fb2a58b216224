// The spherebench subcommands. Each one defines its arguments and options on a CLI11 subcommand,
// binding them to an options struct, and returns the function that runs it: the command calls
// one library function with those options once the whole command line has been parsed. Bad input
// is an InputError (main prints it and exits with 2).
#pragma once

#include <functional>
#include <iosfwd>

#include <CLI/CLI.hpp>

namespace sb::cli {

struct Streams {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

struct Command {
  CLI::App* app = nullptr;     // the subcommand; app->parsed() tells whether it was given
  std::function<void()> run;   // runs it with the parsed options
};

Command add_camera_command(CLI::App& parent, Streams io);
Command add_sim_command(CLI::App& parent, Streams io);
Command add_pano_command(CLI::App& parent, Streams io);
Command add_track_command(CLI::App& parent, Streams io);
Command add_vio_command(CLI::App& parent, Streams io);
Command add_eval_command(CLI::App& parent, Streams io);
Command add_study_command(CLI::App& parent, Streams io);  // with the simulator

}  // namespace sb::cli
