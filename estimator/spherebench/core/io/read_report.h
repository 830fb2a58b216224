// What a reader of a timestamped table skipped, returned beside the rows so that the caller can
// report it (the readers never print).
//
// Real files have repeated timestamps: TUM RGB-D ground truth lists some stamps twice with two
// different poses, an estimate exported in rounded float seconds repeats a stamp, the Seeker rig's
// IMU logs a sample twice. Under RepeatedStamps::skip a reader keeps the FIRST row of each
// timestamp and counts the rows repeating it; under RepeatedStamps::refuse such a row is an
// InputError naming the line (strict mode). A decreasing timestamp is always an error. The IMU
// reader also skips and counts rows with a non-finite reading (NaN, inf), as a gap in the stream,
// and (under skip) rows stamped before the last kept row (a logger that wrote two samples out of
// order: the late one is skipped, its place in the stream has passed).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sb {

enum class RepeatedStamps { skip, refuse };

struct ReadReport {
  std::filesystem::path file;
  long rows_kept = 0;
  long repeated_stamps_skipped = 0;
  int first_repeated_line = 0;       // the first skipped row (0: none)
  int first_repeated_kept_line = 0;  // the kept row whose timestamp it repeats
  long out_of_order_rows_skipped = 0;
  int first_out_of_order_line = 0;       // 0: none
  int first_out_of_order_kept_line = 0;  // the kept row it comes after
  long nonfinite_rows_skipped = 0;
  int first_nonfinite_line = 0;      // 0: none
  std::string first_nonfinite_field;  // e.g. "column 3: 'nan'"

  bool any_skipped() const {
    return repeated_stamps_skipped > 0 || out_of_order_rows_skipped > 0 || nonfinite_rows_skipped > 0;
  }
};

// The rows a reader kept, and what it skipped.
template <typename Row>
struct ReadRows {
  std::vector<Row> rows;
  ReadReport report;
};

// One line per kind of skip, none when nothing was skipped, e.g.
// "gt.txt: 1 row with a repeated timestamp skipped (the first at line 10863 repeats line 10862;
// the first row of each timestamp is kept)".
std::vector<std::string> read_warnings(const ReadReport& report);

}  // namespace sb
