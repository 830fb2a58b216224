#include "spherebench/core/io/euroc_csv.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_set>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_table.h"

namespace sb {
namespace {

constexpr const char* kGtColumns =
    "timestamp_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z, v_x, v_y, v_z, bg_x, bg_y, bg_z, ba_x, ba_y, ba_z";
constexpr const char* kImuColumns = "timestamp_ns, w_x, w_y, w_z, a_x, a_y, a_z";
constexpr double kUnitQuaternionTol = 1e-3;

void require_rows(const TextTableReader& table, std::size_t rows, const char* what) {
  if (rows == 0) throw InputError(table.file().string() + ": no data rows (expected " + what + ")");
}

}  // namespace

ReadRows<GroundTruthState> read_ground_truth_csv(const std::filesystem::path& file, RepeatedStamps repeats) {
  TextTableReader csv(file, "an EuRoC state_groundtruth_estimate0/data.csv with 17 columns");
  std::vector<GroundTruthState> out;
  while (csv.next(FieldSeparator::comma)) {
    csv.expect_fields(17, kGtColumns);
    GroundTruthState s;
    s.t_ns = csv.timestamp_ns(0);
    s.p_world = csv.vec3(1);
    s.q_world_body = Eigen::Quaterniond(csv.number(4), csv.number(5), csv.number(6), csv.number(7));
    const double norm = s.q_world_body.norm();
    if (!(std::abs(norm - 1.0) < kUnitQuaternionTol)) {
      std::ostringstream os;
      os << "columns 5-8: quaternion (w, x, y, z) has norm " << norm
         << ", expected a unit quaternion (|norm - 1| < " << kUnitQuaternionTol << ")";
      csv.fail(os.str());
    }
    s.v_world = csv.vec3(8);
    s.gyro_bias = csv.vec3(11);
    s.accel_bias = csv.vec3(14);
    // Ordered after the fields are validated, so that a skipped repeat is a well-formed row too.
    if (csv.admit(s.t_ns, repeats)) out.push_back(s);
  }
  require_rows(csv, out.size(), "17-column ground-truth rows after the header");
  return {std::move(out), csv.report()};
}

ReadRows<ImuSample> read_imu_csv(const std::filesystem::path& file, RepeatedStamps repeats) {
  TextTableReader csv(file, "an EuRoC imu0/data.csv with 7 columns, gyro first");
  std::vector<ImuSample> out;
  while (csv.next(FieldSeparator::comma)) {
    csv.expect_fields(7, kImuColumns);
    ImuSample s;
    s.t_ns = csv.timestamp_ns(0);
    // A reading that is a number but not finite (a sensor glitch logged as NaN or inf) makes the
    // row a gap in the stream, skipped and counted; text that is no number stays an error.
    std::optional<std::size_t> nonfinite;
    double v[6];
    for (std::size_t k = 0; k < 6; ++k) {
      v[k] = csv.number_or_nonfinite(k + 1);
      if (!nonfinite && !std::isfinite(v[k])) nonfinite = k + 1;
    }
    s.gyro_radps = Vec3(v[0], v[1], v[2]);
    s.accel_mps2 = Vec3(v[3], v[4], v[5]);
    if (csv.admit(s.t_ns, repeats, nonfinite, Decreasing::skip)) out.push_back(s);
  }
  require_rows(csv, out.size(), "7-column IMU rows after the header");
  return {std::move(out), csv.report()};
}

std::vector<TrackObservation> read_tracks_csv(const std::filesystem::path& file) {
  TextTableReader csv(file, "a SphereBench camK/tracks.csv with 4 columns 't_ns, id, u, v'");
  std::vector<TrackObservation> out;
  std::unordered_set<int> ids_in_frame;
  int last_line = 0;
  while (csv.next(FieldSeparator::comma)) {
    csv.expect_fields(4, "t_ns, id, u, v");
    TrackObservation o;
    o.t_ns = csv.timestamp_ns(0);
    if (!out.empty() && o.t_ns < out.back().t_ns) {
      std::ostringstream os;
      os << "timestamp " << o.t_ns << " ns is less than timestamp " << out.back().t_ns << " ns at line "
         << last_line << " (expected rows grouped by frame in non-decreasing time)";
      csv.fail(os.str());
    }
    if (out.empty() || o.t_ns != out.back().t_ns) ids_in_frame.clear();
    o.id = csv.integer(1, "landmark id");
    if (!ids_in_frame.insert(o.id).second) {
      csv.fail("landmark id " + std::to_string(o.id) + " appears twice at timestamp " +
               std::to_string(o.t_ns) + " (expected one observation per landmark and frame)");
    }
    o.uv_px = Vec2(csv.number(2), csv.number(3));
    out.push_back(o);
    last_line = csv.line();
  }
  return out;
}

std::vector<Landmark> read_landmarks_csv(const std::filesystem::path& file) {
  TextTableReader csv(file, "a SphereBench landmarks.csv with 4 columns 'id, x, y, z'");
  std::vector<Landmark> out;
  std::unordered_set<int> ids;
  while (csv.next(FieldSeparator::comma)) {
    csv.expect_fields(4, "id, x, y, z");
    Landmark l;
    l.id = csv.integer(0, "landmark id");
    if (!ids.insert(l.id).second) {
      csv.fail("landmark id " + std::to_string(l.id) + " repeats (expected unique ids)");
    }
    l.p_world = csv.vec3(1);
    out.push_back(l);
  }
  return out;
}

}  // namespace sb
