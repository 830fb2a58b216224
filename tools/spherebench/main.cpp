// spherebench: one program, git-style subcommands (camera, sim, pano, vio, eval; later study).
//
// The command line is parsed by CLI11 in full before anything runs; then the one subcommand given
// runs. Exit status: 0 on success (and for --help, --version), 2 for bad input — a parse error of
// CLI11 (unknown option, missing or bad value) or an InputError from the run, printed as one line
// "spherebench <command>: error: …" — and 1 for an internal error.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "help_format.h"
#include "spherebench/core/common/error.h"

namespace sb::cli {
namespace {

constexpr const char* kAbout = "SphereBench " SPHEREBENCH_VERSION
                               ": simulation-in-the-loop test bench for multi-camera VIO.\n";
constexpr const char* kFooter = "Run 'spherebench <command> --help' for a command's options.\n";

#ifndef SPHEREBENCH_HAVE_SIM
// Without the simulator the command exists and says why it cannot run.
Command add_missing_sim_command(CLI::App& parent) {
  CLI::App* cmd = add_command(parent, "sim", "(not in this build: SPHEREBENCH_BUILD_SIM=OFF)", {});
  cmd->allow_extras(true);
  return {cmd, [] { throw InputError("this build has no simulator (SPHEREBENCH_BUILD_SIM=OFF)"); }};
}
#endif

// The subcommand the command line selected ("camera"), for error messages; empty if none.
std::string selected_command(const CLI::App& app) {
  const std::vector<CLI::App*> selected = app.get_subcommands();
  return selected.empty() ? std::string() : selected.front()->get_name();
}

// The whole path of selected subcommands ("spherebench camera info"), for the help hint.
std::string selected_path(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    path += ' ';
    path += a->get_name();
  }
  return path;
}

int run(int argc, char** argv, Streams io) {
  CLI::App app("", "spherebench");
  set_command_help(app, {.arguments = "<command> [options]", .about = kAbout, .footer = kFooter});
  app.set_version_flag("--version", "spherebench " SPHEREBENCH_VERSION, "print the version and exit");
  app.require_subcommand(0, 1);
  // Unknown words before the command are reported below as an unknown command or option.
  app.allow_extras(true);
  CLI::App* help = app.add_subcommand("help", "")->group("");  // `spherebench help`, as --help

  std::vector<Command> commands;
  commands.push_back(add_camera_command(app, io));
#ifdef SPHEREBENCH_HAVE_SIM
  commands.push_back(add_sim_command(app, io));
#else
  commands.push_back(add_missing_sim_command(app));
#endif
  commands.push_back(add_pano_command(app, io));
  commands.push_back(add_track_command(app, io));
  commands.push_back(add_vio_command(app, io));
  commands.push_back(add_eval_command(app, io));
#ifdef SPHEREBENCH_HAVE_SIM
  commands.push_back(add_study_command(app, io));
#endif

  std::string command;
  try {
    app.parse(argc, argv);
    command = selected_command(app);
    const std::vector<std::string> rest = app.remaining();
    if (!rest.empty()) {
      const bool option = rest.front().rfind('-', 0) == 0;
      io.err << "spherebench: unknown " << (option ? "option" : "command") << " '" << rest.front() << "'\n\n"
             << app.help();
      return 2;
    }
    if (help->parsed()) {
      io.out << app.get_formatter()->make_help(&app, "spherebench", CLI::AppFormatMode::Normal);
      return 0;
    }
    for (const Command& c : commands) {
      if (c.app->parsed()) {
        c.run();
        return 0;
      }
    }
    io.err << app.help();
    return 2;
  } catch (const CLI::CallForHelp&) {
    io.out << app.help();
    return 0;
  } catch (const CLI::CallForVersion& e) {
    io.out << e.what() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    command = selected_command(app);
    io.err << "spherebench" << (command.empty() ? "" : " ") << command << ": error: " << e.what() << "\n(see '"
           << selected_path(app) << " --help')\n";
    return 2;
  } catch (const InputError& e) {
    io.err << "spherebench " << command << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    io.err << "spherebench " << command << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace
}  // namespace sb::cli

int main(int argc, char** argv) { return sb::cli::run(argc, argv, {std::cin, std::cout, std::cerr}); }
