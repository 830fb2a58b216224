#include "spherebench/eval/pose_covariance.h"

#include <Eigen/Cholesky>
#include <fstream>
#include <string>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_table.h"

namespace sb::eval {
namespace {

constexpr const char* kHeader =
    "# t_ns, then the 21 upper-triangle entries (row-major) of the 6x6 covariance of [dtheta_body, dp_world]";
constexpr const char* kColumns = "t_ns, P00 P01 ... P05 P11 ... P55 of [dtheta_body, dp_world]";

}  // namespace

std::vector<PoseCovariance> read_pose_covariance_csv(const std::filesystem::path& file) {
  TextTableReader table(file, "a pose_covariance.csv: t_ns and the 21 upper-triangle entries of a 6x6 covariance");
  std::vector<PoseCovariance> out;
  while (table.next(FieldSeparator::comma)) {
    table.expect_fields(22, kColumns);
    PoseCovariance row;
    row.t_ns = table.timestamp_ns(0);
    // Written with the estimate, one row per pose: a repeat is a broken file.
    table.admit(row.t_ns, RepeatedStamps::refuse);
    std::size_t field = 1;
    for (int r = 0; r < 6; ++r) {
      for (int c = r; c < 6; ++c) {
        const double v = table.number(field++);
        row.P_dtheta_dp(r, c) = v;
        row.P_dtheta_dp(c, r) = v;
      }
    }
    if (Eigen::LLT<Mat6>(row.P_dtheta_dp).info() != Eigen::Success) {
      table.fail("the covariance is not positive definite (expected a symmetric positive definite 6x6 matrix)");
    }
    out.push_back(row);
  }
  if (out.empty()) throw InputError(file.string() + ": no data rows (expected 22-field covariance rows)");
  return out;
}

void write_pose_covariance_csv(const std::filesystem::path& file, const std::vector<PoseCovariance>& rows) {
  std::string text = kHeader;
  text += '\n';
  for (const PoseCovariance& row : rows) {
    text += std::to_string(row.t_ns);
    for (int r = 0; r < 6; ++r) {
      for (int c = r; c < 6; ++c) {
        text += ',';
        append_shortest(text, row.P_dtheta_dp(r, c));
      }
    }
    text += '\n';
  }
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string() + ": cannot open for writing");
  out << text;
  if (!out) throw InputError(file.string() + ": write error");
}

}  // namespace sb::eval
