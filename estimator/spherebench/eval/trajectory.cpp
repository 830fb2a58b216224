#include "spherebench/eval/trajectory.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_table.h"
#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/rig/euroc_io.h"

namespace sb::eval {
namespace {

constexpr double kUnitQuaternionTol = 1e-3;  // as estimator/io/euroc_csv.h
constexpr const char* kExpected =
    "a trajectory: EuRoC ground truth (17 comma-separated columns), TUM-VI mocap (8 comma-separated "
    "columns t_ns, p xyz, q wxyz) or TUM text (8 space-separated columns t[s] x y z qx qy qz qw)";
constexpr const char* kMocapColumns = "t_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z";
constexpr const char* kTumColumns = "t[s] x y z qx qy qz qw";

Transform make_pose(const TextTableReader& table, const Vec3& p, const Eigen::Quaterniond& q,
                    const char* columns) {
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) < kUnitQuaternionTol)) {
    std::ostringstream os;
    os << "columns " << columns << ": quaternion has norm " << norm
       << ", expected a unit quaternion (|norm - 1| < " << kUnitQuaternionTol << ")";
    table.fail(os.str());
  }
  Transform T = Transform::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

TrajectoryRead read_rows(const std::filesystem::path& file, FieldSeparator separator, RepeatedStamps repeats) {
  TextTableReader table(file, kExpected);
  std::vector<StampedPose> out;
  const bool tum = separator == FieldSeparator::whitespace;
  while (table.next(separator)) {
    table.expect_fields(8, tum ? kTumColumns : kMocapColumns);
    StampedPose pose;
    pose.t_ns = tum ? table.timestamp_s(0) : table.timestamp_ns(0);
    const Vec3 p = table.vec3(1);
    if (tum) {
      const Eigen::Quaterniond q(table.number(7), table.number(4), table.number(5), table.number(6));
      pose.T_world_body = make_pose(table, p, q, "5-8 (qx qy qz qw)");
    } else {
      const Eigen::Quaterniond q(table.number(4), table.number(5), table.number(6), table.number(7));
      pose.T_world_body = make_pose(table, p, q, "5-8 (q_w, q_x, q_y, q_z)");
    }
    // Ordered after the fields are validated, so that a skipped repeat is a well-formed row too.
    if (table.admit(pose.t_ns, repeats)) out.push_back(pose);
  }
  if (out.empty()) {
    throw InputError(file.string() + ": no poses (expected " + (tum ? kTumColumns : kMocapColumns) +
                     " rows after the comments)");
  }
  TrajectoryRead read;
  read.poses = std::move(out);
  read.format = tum ? TrajectoryFormat::tum : TrajectoryFormat::tumvi_mocap;
  read.report = table.report();
  return read;
}

std::filesystem::path resolve_trajectory_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return path;
  const std::filesystem::path mav0 = resolve_mav0(path);
  const std::filesystem::path gt = mav0 / "state_groundtruth_estimate0" / "data.csv";
  if (std::filesystem::is_regular_file(gt, ec)) return gt;
  const std::filesystem::path mocap = mav0 / "mocap0" / "data.csv";
  if (std::filesystem::is_regular_file(mocap, ec)) return mocap;
  throw InputError(path.string() + ": dataset folder without a trajectory (expected " + gt.string() + " or " +
                   mocap.string() + ")");
}

}  // namespace

std::string_view to_string(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::euroc_ground_truth: return "euroc_ground_truth";
    case TrajectoryFormat::tumvi_mocap: return "tumvi_mocap";
    case TrajectoryFormat::tum: return "tum";
  }
  return "unknown";
}

TrajectoryRead read_trajectory(const std::filesystem::path& path, RepeatedStamps repeats) {
  const std::filesystem::path file = resolve_trajectory_file(path);
  TrajectoryFormat detected = TrajectoryFormat::tum;
  {
    TextTableReader sniff(file, kExpected);
    if (!sniff.next(FieldSeparator::comma)) {
      throw InputError(file.string() + ": no poses (expected " + kExpected + ")");
    }
    if (sniff.text().find(',') != std::string_view::npos) {
      if (sniff.field_count() == 17) {
        detected = TrajectoryFormat::euroc_ground_truth;
      } else if (sniff.field_count() == 8) {
        detected = TrajectoryFormat::tumvi_mocap;
      } else {
        sniff.fail("expected 17 comma-separated fields (EuRoC ground truth) or 8 (TUM-VI mocap: " +
                   std::string(kMocapColumns) + "), got " + std::to_string(sniff.field_count()));
      }
    }
  }
  if (detected == TrajectoryFormat::euroc_ground_truth) {
    const ReadRows<GroundTruthState> gt = read_ground_truth_csv(file, repeats);
    TrajectoryRead read;
    read.format = detected;
    read.report = gt.report;
    for (const GroundTruthState& s : gt.rows) {
      StampedPose pose;
      pose.t_ns = s.t_ns;
      pose.T_world_body.linear() = s.q_world_body.normalized().toRotationMatrix();
      pose.T_world_body.translation() = s.p_world;
      read.poses.push_back(pose);
    }
    return read;
  }
  return read_rows(file, detected == TrajectoryFormat::tum ? FieldSeparator::whitespace : FieldSeparator::comma,
                   repeats);
}

void write_tum_trajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses) {
  std::string text = "# timestamp[s] tx ty tz qx qy qz qw (SphereBench; T_world_body, quaternion Hamilton body -> world)\n";
  for (const StampedPose& pose : poses) {
    Eigen::Quaterniond q(pose.T_world_body.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    text += format_seconds_exact(pose.t_ns);
    const Vec3& p = pose.T_world_body.translation();
    for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) {
      text += ' ';
      append_shortest(text, v);
    }
    text += '\n';
  }
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string() + ": cannot open for writing");
  out << text;
  if (!out) throw InputError(file.string() + ": write error");
}

}  // namespace sb::eval
