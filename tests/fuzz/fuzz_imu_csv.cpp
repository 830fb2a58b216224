// libFuzzer target: the EuRoC IMU table reader, sb::read_imu_csv (core/io/euroc_csv.h), on the
// input written as a data.csv file, read under both RepeatedStamps policies. Seeds: the head of
// ../shared's mav0/imu0/data.csv (run_fuzz.sh copies it) and tiny hand-made tables.
//
// Oracles (euroc_csv.h, read_report.h): the kept rows have strictly increasing timestamps and
// finite readings, report.rows_kept counts them, and a file that the strict policy accepts reads
// the same under the skipping one, with nothing skipped for repeats.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_csv.h"

namespace {

constexpr const char* kTarget = "imu_csv";

std::optional<sb::ReadRows<sb::ImuSample>> read(const std::filesystem::path& file, sb::RepeatedStamps repeats) {
  try {
    return sb::read_imu_csv(file, repeats);
  } catch (const sb::InputError&) {
    return std::nullopt;
  }
}

void check_rows(const sb::ReadRows<sb::ImuSample>& r) {
  sb::fuzz::check(!r.rows.empty(), kTarget, "accepted a file without rows");
  sb::fuzz::check(r.report.rows_kept == static_cast<long>(r.rows.size()), kTarget, "report.rows_kept != rows");
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const sb::ImuSample& s = r.rows[i];
    sb::fuzz::check(s.t_ns >= 0, kTarget, "negative timestamp kept");
    sb::fuzz::check(i == 0 || s.t_ns > r.rows[i - 1].t_ns, kTarget, "kept timestamps do not increase");
    sb::fuzz::check(s.gyro_radps.allFinite() && s.accel_mps2.allFinite(), kTarget, "non-finite reading kept");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = sb::fuzz::scratch() / "imu0" / "data.csv";
  sb::fuzz::write_file(file, data, size);
  const auto skip = read(file, sb::RepeatedStamps::skip);
  const auto refuse = read(file, sb::RepeatedStamps::refuse);
  if (skip) check_rows(*skip);
  if (refuse) {
    check_rows(*refuse);
    sb::fuzz::check(skip.has_value(), kTarget, "accepted under refuse but not under skip");
    sb::fuzz::check(skip->report.repeated_stamps_skipped == 0 && refuse->report.repeated_stamps_skipped == 0,
                    kTarget, "repeats skipped in a file the strict policy accepts");
    sb::fuzz::check(skip->rows.size() == refuse->rows.size(), kTarget, "skip and refuse keep different rows");
  }
  return 0;
}
