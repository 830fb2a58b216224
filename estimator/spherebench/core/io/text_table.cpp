#include "spherebench/core/io/text_table.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "spherebench/core/common/error.h"

namespace sb {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool all_digits(std::string_view s) {
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

constexpr TimeNs kNsPerS = 1000000000;

}  // namespace

TextTableReader::TextTableReader(const std::filesystem::path& file, std::string_view expected) : file_(file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    std::string msg = file.string();
    msg += ": file not found (expected ";
    msg += expected;
    msg += ")";
    throw InputError(msg);
  }
  in_.open(file, std::ios::binary);
  if (!in_) throw InputError(file.string() + ": cannot open file for reading");
}

bool TextTableReader::next(FieldSeparator separator) {
  while (std::getline(in_, raw_)) {
    ++line_;
    text_ = trim(raw_);
    if (text_.empty() || text_.front() == '#') continue;
    fields_.clear();
    separator_ = separator;
    if (separator == FieldSeparator::comma) {
      std::size_t start = 0;
      for (;;) {
        const std::size_t comma = text_.find(',', start);
        fields_.push_back(trim(text_.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                                   : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
    } else {
      std::size_t i = 0;
      while (i < text_.size()) {
        while (i < text_.size() && is_blank(text_[i])) ++i;
        const std::size_t start = i;
        while (i < text_.size() && !is_blank(text_[i])) ++i;
        if (i > start) fields_.push_back(text_.substr(start, i - start));
      }
    }
    return true;
  }
  if (in_.bad()) throw InputError(file_.string() + ": read error");
  return false;
}

void TextTableReader::expect_fields(std::size_t expected, std::string_view columns) const {
  if (fields_.size() == expected) return;
  std::string msg = "expected ";
  msg += std::to_string(expected);
  msg += separator_ == FieldSeparator::comma ? " comma-separated" : " space-separated";
  msg += " fields (";
  msg += columns;
  msg += "), got ";
  msg += std::to_string(fields_.size());
  fail(msg);
}

TimeNs TextTableReader::timestamp_ns(std::size_t i) const {
  const std::string_view f = fields_[i];
  TimeNs t = 0;
  const auto [ptr, err] = std::from_chars(f.data(), f.data() + f.size(), t);
  if (f.empty() || err != std::errc() || ptr != f.data() + f.size() || t < 0) {
    fail(column(i) + "expected a non-negative integer timestamp in nanoseconds, got '" + std::string(f) + "'");
  }
  return t;
}

TimeNs TextTableReader::timestamp_s(std::size_t i) const {
  const std::string_view f = fields_[i];
  auto bad = [&]() {
    fail(column(i) + "expected a non-negative timestamp in seconds, got '" + std::string(f) + "'");
  };
  const std::size_t dot = f.find('.');
  const std::string_view whole = f.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view() : f.substr(dot + 1);
  if (!f.empty() && all_digits(whole) && all_digits(frac) && !(whole.empty() && frac.empty())) {
    // Plain decimal: exact integer arithmetic.
    TimeNs s = 0;
    if (!whole.empty()) {
      const auto [ptr, err] = std::from_chars(whole.data(), whole.data() + whole.size(), s);
      if (err != std::errc() || ptr != whole.data() + whole.size() ||
          s > std::numeric_limits<TimeNs>::max() / kNsPerS - 1) {
        bad();
      }
    }
    TimeNs ns = 0;
    for (std::size_t k = 0; k < 9; ++k) ns = ns * 10 + (k < frac.size() ? frac[k] - '0' : 0);
    if (frac.size() > 9 && frac[9] >= '5') ++ns;  // round half up to the nearest nanosecond
    return s * kNsPerS + ns;
  }
  double v = 0.0;
  const auto [ptr, err] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || err != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v) || v < 0.0 ||
      v * 1e9 >= 9.2e18) {
    bad();
  }
  return std::llround(v * 1e9);
}

double TextTableReader::number(std::size_t i) const {
  const std::string_view f = fields_[i];
  double v = 0.0;
  // from_chars rejects a leading '+'; accept it as strtod does.
  const std::string_view g = (!f.empty() && f.front() == '+') ? f.substr(1) : f;
  const auto [ptr, err] = std::from_chars(g.data(), g.data() + g.size(), v);
  if (g.empty() || err != std::errc() || ptr != g.data() + g.size()) {
    fail(column(i) + "expected a number, got '" + std::string(f) + "'");
  }
  if (!std::isfinite(v)) fail(column(i) + "expected a finite number, got '" + std::string(f) + "'");
  return v;
}

void TextTableReader::fail(const std::string& what) const {
  throw InputError(file_.string() + ": line " + std::to_string(line_) + ": " + what);
}

void TextTableReader::check_increasing(TimeNs t) {
  if (have_last_ && t <= last_t_) {
    std::ostringstream os;
    os << "timestamp " << t << " ns" << (t == last_t_ ? " repeats" : " is less than") << " timestamp "
       << last_t_ << " ns at line " << last_line_ << " (expected strictly increasing timestamps)";
    fail(os.str());
  }
  have_last_ = true;
  last_t_ = t;
  last_line_ = line_;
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
