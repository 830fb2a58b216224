// Typed values of command-line options, converted as the library reads numbers (std::from_chars
// over the whole text: finite, and the same double as the text's correctly rounded value), and the
// CLI11 glue that reports a bad value as a parse error naming the option.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "spherebench/core/common/error.h"

namespace sb::cli {

// Each throws InputError "expected …, got '<text>'" for text that is not such a value.
double parse_positive_number(std::string_view text, std::string_view unit);      // > 0
double parse_non_negative_number(std::string_view text, std::string_view unit);  // >= 0
std::uint64_t parse_non_negative_integer(std::string_view text);
std::int64_t parse_integer(std::string_view text, std::string_view what);
// Comma-separated numbers, each > 0; an empty item is an error.
std::vector<double> parse_positive_list(std::string_view text, std::string_view unit);

// Adds option `names` ("--max-dt") to `app`, taking one value converted by `parse(text)`, which
// throws InputError for a bad one. The error becomes CLI11's ValidationError "<name>: <message>",
// so it leaves the program like every other parse error. `value_name` is the value's name in the
// help ("SECONDS").
template <typename T, typename Parse>
CLI::Option* add_parsed_option(CLI::App& app, const std::string& names, T& target, Parse parse,
                               const std::string& description, const std::string& value_name) {
  const std::string name = names.substr(names.rfind(',') + 1);
  CLI::Option* opt = app.add_option_function<std::string>(
      names,
      [&target, parse, name](const std::string& text) {
        try {
          target = parse(text);
        } catch (const InputError& e) {
          throw CLI::ValidationError(name, e.what());
        }
      },
      description);
  return opt->type_name(value_name);
}

}  // namespace sb::cli
