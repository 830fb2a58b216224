#include "option_values.h"

#include <charconv>
#include <cmath>

namespace sb::cli {
namespace {

[[noreturn]] void fail(const std::string& expected, std::string_view text) {
  throw InputError("expected " + expected + ", got '" + std::string(text) + "'");
}

template <typename T>
bool parse_whole(std::string_view text, T& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, err] = std::from_chars(text.data(), end, value);
  return !text.empty() && err == std::errc() && ptr == end;
}

}  // namespace

double parse_positive_number(std::string_view text, std::string_view unit) {
  double v = 0.0;
  if (!parse_whole(text, v) || !std::isfinite(v) || !(v > 0.0)) fail("a positive number of " + std::string(unit), text);
  return v;
}

double parse_non_negative_number(std::string_view text, std::string_view unit) {
  double v = 0.0;
  if (!parse_whole(text, v) || !std::isfinite(v) || !(v >= 0.0)) fail("a number of " + std::string(unit) + " >= 0", text);
  return v;
}

std::uint64_t parse_non_negative_integer(std::string_view text) {
  std::uint64_t v = 0;
  if (!parse_whole(text, v)) fail("a non-negative integer", text);
  return v;
}

std::int64_t parse_integer(std::string_view text, std::string_view what) {
  std::int64_t v = 0;
  if (!parse_whole(text, v)) fail("an integer " + std::string(what), text);
  return v;
}

std::vector<double> parse_positive_list(std::string_view text, std::string_view unit) {
  std::vector<double> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    double v = 0.0;
    if (!parse_whole(item, v) || !std::isfinite(v) || !(v > 0.0)) {
      throw InputError("expected comma-separated positive " + std::string(unit) + ", got '" + std::string(item) +
                       "' in '" + std::string(text) + "'");
    }
    out.push_back(v);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

}  // namespace sb::cli
