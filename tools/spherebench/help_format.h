// The help text of the spherebench program and its subcommands, laid out from their CLI11
// definitions: a usage line with the command's synopsis, the paragraphs about it, then its
// arguments, subcommands and options in aligned columns (each with its description), then a footer
// such as the list of files the command writes.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace sb::cli {

struct CommandHelp {
  // The synopsis after the command path, e.g. "SCENARIO.yaml -o OUTDIR [--quiet]"; lines after the
  // first ('\n'-separated) are aligned under the first.
  std::string arguments = {};
  std::string about = {};   // paragraphs after the usage line
  std::string footer = {};  // after the lists, e.g. the files written
  // The parent's list of commands shows "name ARGUMENTS" instead of the name alone.
  bool list_with_arguments = false;
};

class HelpFormatter : public CLI::Formatter {
 public:
  explicit HelpFormatter(CommandHelp help) : help_(std::move(help)) {}
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override;
  const CommandHelp& command_help() const { return help_; }

 private:
  CommandHelp help_;
};

// Gives `app` its help text (HelpFormatter) and the help flag -h, --help.
void set_command_help(CLI::App& app, CommandHelp help);
// Adds subcommand `name` to `parent`, with `summary` as its line in the parent's list of commands
// and `help` as its own help text. It accepts only the arguments and options defined on it.
CLI::App* add_command(CLI::App& parent, const std::string& name, const std::string& summary, CommandHelp help);

}  // namespace sb::cli
