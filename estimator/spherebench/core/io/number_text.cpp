#include "spherebench/core/io/number_text.h"

#include <algorithm>
#include <cstdio>

namespace sb {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

constexpr TimeNs kNsPerS = 1000000000;

}  // namespace

namespace detail {

bool strip_plus(std::string_view& text) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return false;
  }
  return !text.empty();
}

}  // namespace detail

std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

std::optional<double> parse_double(std::string_view text) {
  if (!detail::strip_plus(text)) return std::nullopt;
  double v = 0.0;
  const auto [ptr, err] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (err != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

void append_shortest(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, r.ptr);
}

std::string format_shortest(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

void append_integer(std::string& s, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, r.ptr);
}

std::string format_significant(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*g", std::clamp(digits, 1, 17), v);
  return buf;
}

std::string format_seconds_exact(TimeNs t_ns) {
  // Split magnitude and sign so that INT64_MIN-adjacent values and negative times print right.
  const bool negative = t_ns < 0;
  const unsigned long long mag =
      negative ? 0ULL - static_cast<unsigned long long>(t_ns) : static_cast<unsigned long long>(t_ns);
  const unsigned long long ns_per_s = static_cast<unsigned long long>(kNsPerS);
  std::string frac = std::to_string(mag % ns_per_s);
  std::string s = negative ? "-" : "";
  s += std::to_string(mag / ns_per_s);
  s += '.';
  s.append(9 - frac.size(), '0');
  s += frac;
  return s;
}

}  // namespace sb
