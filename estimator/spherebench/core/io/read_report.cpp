#include "spherebench/core/io/read_report.h"

namespace sb {

std::vector<std::string> read_warnings(const ReadReport& r) {
  std::vector<std::string> out;
  if (r.repeated_stamps_skipped > 0) {
    const bool one = r.repeated_stamps_skipped == 1;
    out.push_back(r.file.string() + ": " + std::to_string(r.repeated_stamps_skipped) +
                  (one ? " row with a repeated timestamp skipped (the first at line "
                       : " rows with a repeated timestamp skipped (the first at line ") +
                  std::to_string(r.first_repeated_line) + " repeats line " +
                  std::to_string(r.first_repeated_kept_line) + "; the first row of each timestamp is kept)");
  }
  if (r.out_of_order_rows_skipped > 0) {
    const bool one = r.out_of_order_rows_skipped == 1;
    out.push_back(r.file.string() + ": " + std::to_string(r.out_of_order_rows_skipped) +
                  (one ? " row stamped before an earlier row skipped (the first at line "
                       : " rows stamped before an earlier row skipped (the first at line ") +
                  std::to_string(r.first_out_of_order_line) + ", after line " +
                  std::to_string(r.first_out_of_order_kept_line) + "; the stream has a gap there)");
  }
  if (r.nonfinite_rows_skipped > 0) {
    const bool one = r.nonfinite_rows_skipped == 1;
    out.push_back(r.file.string() + ": " + std::to_string(r.nonfinite_rows_skipped) +
                  (one ? " row with a non-finite reading skipped (the first at line "
                       : " rows with a non-finite reading skipped (the first at line ") +
                  std::to_string(r.first_nonfinite_line) + ", " + r.first_nonfinite_field +
                  "; the stream has a gap there)");
  }
  return out;
}

}  // namespace sb
