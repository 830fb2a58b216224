// libFuzzer target: the EuRoC ground-truth table reader, sb::read_ground_truth_csv
// (core/io/euroc_csv.h), on the input written as a data.csv file, read under both RepeatedStamps
// policies. Seeds: the head of ../shared's mav0/state_groundtruth_estimate0/data.csv.
//
// Oracles (euroc_csv.h): kept timestamps strictly increase, every field is finite, quaternion norms
// are within 1e-3 of 1, report.rows_kept counts the rows, and a file the strict policy accepts
// reads the same under the skipping one.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_csv.h"

namespace {

constexpr const char* kTarget = "ground_truth_csv";

std::optional<sb::ReadRows<sb::GroundTruthState>> read(const std::filesystem::path& file,
                                                        sb::RepeatedStamps repeats) {
  try {
    return sb::read_ground_truth_csv(file, repeats);
  } catch (const sb::InputError&) {
    return std::nullopt;
  }
}

void check_rows(const sb::ReadRows<sb::GroundTruthState>& r) {
  sb::fuzz::check(!r.rows.empty(), kTarget, "accepted a file without rows");
  sb::fuzz::check(r.report.rows_kept == static_cast<long>(r.rows.size()), kTarget, "report.rows_kept != rows");
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const sb::GroundTruthState& s = r.rows[i];
    sb::fuzz::check(s.t_ns >= 0, kTarget, "negative timestamp kept");
    sb::fuzz::check(i == 0 || s.t_ns > r.rows[i - 1].t_ns, kTarget, "kept timestamps do not increase");
    sb::fuzz::check(s.p_world.allFinite() && s.v_world.allFinite() && s.gyro_bias.allFinite() &&
                        s.accel_bias.allFinite() && s.q_world_body.coeffs().allFinite(),
                    kTarget, "non-finite field kept");
    sb::fuzz::check(std::abs(s.q_world_body.norm() - 1.0) < 1e-3, kTarget, "non-unit quaternion kept");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = sb::fuzz::scratch() / "state_groundtruth_estimate0" / "data.csv";
  sb::fuzz::write_file(file, data, size);
  const auto skip = read(file, sb::RepeatedStamps::skip);
  const auto refuse = read(file, sb::RepeatedStamps::refuse);
  if (skip) check_rows(*skip);
  if (refuse) {
    check_rows(*refuse);
    sb::fuzz::check(skip.has_value(), kTarget, "accepted under refuse but not under skip");
    sb::fuzz::check(skip->report.repeated_stamps_skipped == 0, kTarget,
                    "repeats skipped in a file the strict policy accepts");
    sb::fuzz::check(skip->rows.size() == refuse->rows.size(), kTarget, "skip and refuse keep different rows");
  }
  return 0;
}
