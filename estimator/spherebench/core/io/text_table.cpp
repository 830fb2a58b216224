#include "spherebench/core/io/text_table.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "spherebench/core/common/error.h"

namespace sb {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

bool all_digits(std::string_view s) {
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

constexpr TimeNs kNsPerS = 1000000000;

}  // namespace

TextTableReader::TextTableReader(const std::filesystem::path& file, std::string_view expected) : file_(file) {
  report_.file = file;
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
    text_ = trim_blanks(raw_);
    if (text_.empty() || text_.front() == '#') continue;
    fields_.clear();
    separator_ = separator;
    if (separator == FieldSeparator::comma) {
      std::size_t start = 0;
      for (;;) {
        const std::size_t comma = text_.find(',', start);
        fields_.push_back(trim_blanks(text_.substr(start, comma == std::string_view::npos ? std::string_view::npos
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
  // The row itself, shortened: a row of the wrong shape is easiest to recognise as written.
  constexpr std::size_t kShown = 80;
  msg += " in '";
  msg += text_.substr(0, kShown);
  msg += text_.size() > kShown ? "...'" : "'";
  fail(msg);
}

TimeNs TextTableReader::timestamp_ns(std::size_t i) const {
  const std::string_view f = fields_[i];
  const std::optional<TimeNs> t = parse_integer<TimeNs>(f);
  if (!t || *t < 0 || f.front() == '-' || f.front() == '+') {
    fail(column(i) + "expected a non-negative integer timestamp in nanoseconds, got '" + std::string(f) + "'");
  }
  return *t;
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
      const std::optional<TimeNs> w = parse_integer<TimeNs>(whole);
      if (!w || *w > std::numeric_limits<TimeNs>::max() / kNsPerS - 1) bad();
      s = *w;
    }
    TimeNs ns = 0;
    for (std::size_t k = 0; k < 9; ++k) ns = ns * 10 + (k < frac.size() ? frac[k] - '0' : 0);
    if (frac.size() > 9 && frac[9] >= '5') ++ns;  // round half up to the nearest nanosecond
    return s * kNsPerS + ns;
  }
  const std::optional<double> v = parse_double(f);
  if (!v || !std::isfinite(*v) || *v < 0.0 || *v * 1e9 >= 9.2e18) bad();
  return std::llround(*v * 1e9);
}

double TextTableReader::number(std::size_t i) const {
  const std::string_view f = fields_[i];
  const std::optional<double> v = parse_double(f);
  if (!v) fail(column(i) + "expected a number, got '" + std::string(f) + "'");
  if (!std::isfinite(*v)) fail(column(i) + "expected a finite number, got '" + std::string(f) + "'");
  return *v;
}

double TextTableReader::number_or_nonfinite(std::size_t i) const {
  const std::string_view f = fields_[i];
  const std::optional<double> v = parse_double(f);
  if (!v) fail(column(i) + "expected a number, got '" + std::string(f) + "'");
  return *v;
}

int TextTableReader::integer(std::size_t i, std::string_view what) const {
  const std::string_view f = fields_[i];
  const std::optional<int> v = parse_integer<int>(f);
  if (!v) fail(column(i) + "expected an integer " + std::string(what) + ", got '" + std::string(f) + "'");
  return *v;
}

void TextTableReader::fail(const std::string& what) const {
  throw InputError(file_.string() + ": line " + std::to_string(line_) + ": " + what);
}

bool TextTableReader::admit(TimeNs t, RepeatedStamps repeats, std::optional<std::size_t> nonfinite_field,
                            Decreasing decreasing) {
  auto out_of_order = [&](const char* relation, TimeNs other, int other_line) {
    std::ostringstream os;
    os << "timestamp " << t << " ns " << relation << " timestamp " << other << " ns at line " << other_line
       << " (expected strictly increasing timestamps)";
    fail(os.str());
  };
  if (decreasing == Decreasing::skip && repeats == RepeatedStamps::skip && have_kept_ && t < last_kept_t_) {
    // A row logged out of order: its place in the stream has passed.
    if (report_.out_of_order_rows_skipped++ == 0) {
      report_.first_out_of_order_line = line_;
      report_.first_out_of_order_kept_line = last_kept_line_;
    }
    return false;
  }
  if (have_seen_ && t < last_seen_t_) out_of_order("is less than", last_seen_t_, last_seen_line_);
  if (repeats == RepeatedStamps::refuse && have_seen_ && t == last_seen_t_) {
    out_of_order("repeats", last_seen_t_, last_seen_line_);
  }
  if (have_kept_ && t == last_kept_t_) {
    if (report_.repeated_stamps_skipped++ == 0) {
      report_.first_repeated_line = line_;
      report_.first_repeated_kept_line = last_kept_line_;
    }
    return false;
  }
  have_seen_ = true;
  last_seen_t_ = t;
  last_seen_line_ = line_;
  if (nonfinite_field) {
    if (report_.nonfinite_rows_skipped++ == 0) {
      report_.first_nonfinite_line = line_;
      report_.first_nonfinite_field = column(*nonfinite_field) + "'" + std::string(fields_[*nonfinite_field]) + "'";
    }
    return false;
  }
  have_kept_ = true;
  last_kept_t_ = t;
  last_kept_line_ = line_;
  ++report_.rows_kept;
  return true;
}

}  // namespace sb
