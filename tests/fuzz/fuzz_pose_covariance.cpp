// libFuzzer target: the evaluation's covariance table reader, sb::eval::read_pose_covariance_csv
// (eval/pose_covariance.h), on the input written as a pose_covariance.csv file (what spherebench
// eval reads beside an estimate). ../shared ships none, so the seeds are hand-made
// (tests/fuzz/seeds/pose_covariance/) in the writer's format.
//
// Oracles (pose_covariance.h): timestamps strictly increase, every matrix is symmetric positive
// definite, and write_pose_covariance_csv then read gives the rows back bit for bit.
#include <Eigen/Cholesky>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/eval/pose_covariance.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr const char* kTarget = "pose_covariance";
  static const std::filesystem::path file = sb::fuzz::scratch() / "pose_covariance.csv";
  static const std::filesystem::path written = sb::fuzz::scratch() / "written.csv";
  sb::fuzz::write_file(file, data, size);
  std::vector<sb::eval::PoseCovariance> rows;
  try {
    rows = sb::eval::read_pose_covariance_csv(file);
  } catch (const sb::InputError&) {
    return 0;
  }
  sb::fuzz::check(!rows.empty(), kTarget, "accepted a file without rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const sb::eval::Mat6& P = rows[i].P_dtheta_dp;
    sb::fuzz::check(rows[i].t_ns >= 0 && (i == 0 || rows[i].t_ns > rows[i - 1].t_ns), kTarget,
                    "timestamps do not increase");
    sb::fuzz::check(P.allFinite() && P == P.transpose(), kTarget, "matrix not finite and symmetric");
    sb::fuzz::check(Eigen::LLT<sb::eval::Mat6>(P).info() == Eigen::Success, kTarget, "matrix not positive definite");
  }
  sb::eval::write_pose_covariance_csv(written, rows);
  std::vector<sb::eval::PoseCovariance> again;
  try {
    again = sb::eval::read_pose_covariance_csv(written);
  } catch (const sb::InputError& e) {
    sb::fuzz::broken(kTarget, std::string("the written table does not read back: ") + e.what());
  }
  sb::fuzz::check(again.size() == rows.size(), kTarget, "row count changes on write -> read");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    sb::fuzz::check(again[i].t_ns == rows[i].t_ns && again[i].P_dtheta_dp == rows[i].P_dtheta_dp, kTarget,
                    "row " + std::to_string(i) + " changes on write -> read");
  }
  return 0;
}
