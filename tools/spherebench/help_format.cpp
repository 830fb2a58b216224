#include "help_format.h"

#include <algorithm>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

namespace sb::cli {
namespace {

// A label longer than this starts its description on the next line, so that one long option
// does not push every description to the right.
constexpr std::size_t kMaxLabelWidth = 24;

struct Row {
  std::string label, description;
};

// "-o, --output OUTDIR": every name of the option, then its value's name unless it is a flag.
std::string option_label(const CLI::Option* opt) {
  std::string label;
  auto add_name = [&label](const char* dashes, const std::string& name) {
    if (!label.empty()) label += ", ";
    label += dashes;
    label += name;
  };
  for (const std::string& s : opt->get_snames()) add_name("-", s);
  for (const std::string& l : opt->get_lnames()) add_name("--", l);
  if (opt->get_type_size() != 0 && !opt->get_type_name().empty()) {
    label += ' ';
    label += opt->get_type_name();
  }
  return label;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// Indents every line of `text` after the first by `indent` spaces.
std::string indent_continuations(const std::string& text, std::size_t indent) {
  std::string out;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += std::string(indent, ' ');
  }
  return out;
}

void write_section(std::ostream& out, const std::string& title, const std::vector<Row>& rows, std::size_t column) {
  if (rows.empty()) return;
  out << "\n" << title << ":\n";
  for (const Row& r : rows) {
    out << "  " << r.label;
    if (r.description.empty()) {
      out << "\n";
      continue;
    }
    if (2 + r.label.size() + 2 <= column) {
      out << std::string(column - 2 - r.label.size(), ' ');
    } else {
      out << "\n" << std::string(column, ' ');
    }
    out << indent_continuations(r.description, column) << "\n";
  }
}

}  // namespace

std::string HelpFormatter::make_help(const CLI::App* app, std::string name, CLI::AppFormatMode) const {
  std::vector<Row> arguments, commands, options;
  for (const CLI::Option* opt : app->get_options()) {
    if (opt->get_group().empty()) continue;  // hidden
    if (opt->nonpositional()) {
      options.push_back({option_label(opt), opt->get_description()});
    } else {
      arguments.push_back({opt->get_name(true), opt->get_description()});
    }
  }
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); })) {
    std::string label = sub->get_name();
    const auto* formatter = dynamic_cast<const HelpFormatter*>(sub->get_formatter().get());
    if (formatter && formatter->command_help().list_with_arguments && !formatter->command_help().arguments.empty()) {
      label += ' ';
      label += first_line(formatter->command_help().arguments);
    }
    commands.push_back({label, sub->get_description()});
  }
  std::size_t widest = 0;
  for (const auto* rows : {&arguments, &commands, &options}) {
    for (const Row& r : *rows) {
      if (r.label.size() <= kMaxLabelWidth) widest = std::max(widest, r.label.size());
    }
  }
  const std::size_t column = 2 + widest + 2;

  std::ostringstream out;
  const std::string usage = "usage: " + name + (help_.arguments.empty() ? "" : " ");
  out << usage << indent_continuations(help_.arguments, usage.size()) << "\n";
  if (!help_.about.empty()) out << "\n" << help_.about << (help_.about.back() == '\n' ? "" : "\n");
  write_section(out, "arguments", arguments, column);
  write_section(out, "commands", commands, column);
  write_section(out, "options", options, column);
  if (!help_.footer.empty()) out << "\n" << help_.footer << (help_.footer.back() == '\n' ? "" : "\n");
  return out.str();
}

void set_command_help(CLI::App& app, CommandHelp help) {
  app.formatter(std::make_shared<HelpFormatter>(std::move(help)));
  app.set_help_flag("-h,--help", "print this help and exit");
}

CLI::App* add_command(CLI::App& parent, const std::string& name, const std::string& summary, CommandHelp help) {
  CLI::App* command = parent.add_subcommand(name, summary);
  command->group("commands");
  command->allow_extras(false);
  set_command_help(*command, std::move(help));
  return command;
}

}  // namespace sb::cli
