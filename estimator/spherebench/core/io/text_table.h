// Strict line-by-line reading of the numeric text tables SphereBench reads (datasets, trajectories and
// covariance files), and lossless number formatting for the tables it writes.
//
// Rules, as spherebench/core/io/euroc_csv.h: lines starting with '#' and blank lines are skipped; CRLF
// line ends and spaces around fields are tolerated; numbers are parsed by number_text.h (a value
// printed shortest or with %.17g reads back bit for bit), NaN and inf are rejected, and every
// failure is an InputError "<file>: line N: <what was expected>". Rows are split either at commas
// (CSV) or at runs of spaces and tabs (TUM text). The number formatters of the tables SphereBench
// writes are in number_text.h, included here.
//
// Timestamp order (admit): a decreasing timestamp is an error naming both lines (or, where the
// reader allows it, a row skipped and counted: Decreasing::skip); a repeated one is skipped and
// counted (the first row of each timestamp kept) or, under RepeatedStamps::refuse, an error naming
// both lines; see read_report.h.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spherebench/core/common/types.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/read_report.h"

namespace sb {

enum class FieldSeparator { comma, whitespace };
// What admit() does with a row stamped before the last kept one (under RepeatedStamps::skip).
enum class Decreasing { refuse, skip };

class TextTableReader {
 public:
  // Opens `file`; a missing file is an InputError saying what was `expected` there.
  TextTableReader(const std::filesystem::path& file, std::string_view expected);

  // Advances to the next data line (neither blank nor a comment) and splits it at `separator`;
  // false at the end of the file.
  bool next(FieldSeparator separator);
  // The current data line, trimmed.
  std::string_view text() const { return text_; }
  std::size_t field_count() const { return fields_.size(); }
  // Fails unless the current row has `expected` fields ("... (columns), got N in '<row>'").
  void expect_fields(std::size_t expected, std::string_view columns) const;

  // The current row's field i, trimmed (text fields such as an image file name).
  std::string_view field(std::size_t i) const { return fields_.at(i); }
  // Non-negative integer nanoseconds.
  TimeNs timestamp_ns(std::size_t i) const;
  // Non-negative decimal seconds, converted to integer nanoseconds exactly for plain decimals
  // ("1403636579.763555584"); digits beyond the ninth decimal round to the nearest nanosecond.
  // Exponent notation is accepted through a double (about 0.2 µs resolution at 1.4e9 s).
  TimeNs timestamp_s(std::size_t i) const;
  // A finite number.
  double number(std::size_t i) const;
  // A number, NaN and inf included (for readers that skip such rows rather than refuse them).
  double number_or_nonfinite(std::size_t i) const;
  // An int; `what` names it in the message ("expected an integer <what>").
  int integer(std::size_t i, std::string_view what) const;
  Vec3 vec3(std::size_t first) const { return Vec3(number(first), number(first + 1), number(first + 2)); }

  int line() const { return line_; }
  const std::filesystem::path& file() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const;
  // The order policy for the current row, whose timestamp is t: fails when t is less than the
  // previous row's; when t equals the last kept row's, skips the row (false; counted in report())
  // or, under `refuse`, fails — `refuse` also fails on t equal to a skipped row's. Otherwise the
  // row is kept (true) unless `nonfinite_field` names a field with a non-finite value: then the
  // row is skipped and counted as such (false).
  bool admit(TimeNs t, RepeatedStamps repeats, std::optional<std::size_t> nonfinite_field = std::nullopt,
             Decreasing decreasing = Decreasing::refuse);
  // What admit() kept and skipped so far.
  const ReadReport& report() const { return report_; }

 private:
  std::string column(std::size_t i) const { return "column " + std::to_string(i + 1) + ": "; }

  std::filesystem::path file_;
  std::ifstream in_;
  std::string raw_;
  std::string_view text_;
  std::vector<std::string_view> fields_;
  FieldSeparator separator_ = FieldSeparator::comma;
  int line_ = 0;
  ReadReport report_;
  bool have_seen_ = false, have_kept_ = false;
  TimeNs last_seen_t_ = 0, last_kept_t_ = 0;
  int last_seen_line_ = 0, last_kept_line_ = 0;
};

}  // namespace sb
