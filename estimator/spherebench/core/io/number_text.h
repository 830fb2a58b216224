// The text form of numbers in the files SphereBench reads and writes: the one trim, the one number
// parser and the one family of number formatters that every reader and writer uses.
//
// Parsing is std::from_chars (locale-independent, exact: a double printed shortest or with %.17g
// reads back bit for bit). The whole text must be the number: no surrounding blanks (trim first),
// no trailing characters, no hexadecimal; a leading '+' is accepted, as strtod does. parse_double
// accepts "nan" and "inf" (callers decide what a non-finite value means); an integer out of the
// type's range, or a double whose magnitude overflows or underflows, is no number.
//
// Formatting: a double as the shortest text that reads back as the same double (std::to_chars),
// a double rounded to a number of significant digits (printf's %.Ng), an integer in decimal,
// integer nanoseconds as exact decimal seconds.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "spherebench/core/common/types.h"

namespace sb {

// `s` without leading and trailing spaces, tabs, CR and LF.
std::string_view trim_blanks(std::string_view s);

std::optional<double> parse_double(std::string_view text);

namespace detail {
// Removes one leading '+' (from_chars rejects it; strtod accepts it); false when the text is empty
// or a sign follows the '+'.
bool strip_plus(std::string_view& text);
}  // namespace detail

// An integer of type T (int, std::int64_t, std::uint64_t, ...); a '-' before an unsigned type's
// digits, "-0" included, is no number.
template <typename T>
std::optional<T> parse_integer(std::string_view text) {
  static_assert(std::is_integral_v<T>);
  if (!detail::strip_plus(text)) return std::nullopt;
  if (std::is_unsigned_v<T> && text.front() == '-') return std::nullopt;
  T v{};
  const auto [ptr, err] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (err != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

// Appends the shortest text that reads back as the same double ("0.1", "1e-300", "nan", "inf").
void append_shortest(std::string& s, double v);
std::string format_shortest(double v);
// `v` rounded to `digits` significant digits, as printf's "%.<digits>g" writes it ("0.0123",
// "1.23e+04"); 17 digits read back exactly. `digits` is clamped to [1, 17].
std::string format_significant(double v, int digits);
void append_integer(std::string& s, std::int64_t v);
// Integer nanoseconds as exact decimal seconds, nine decimals: 1403636579763555584 →
// "1403636579.763555584".
std::string format_seconds_exact(TimeNs t_ns);

}  // namespace sb
