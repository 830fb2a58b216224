#include "spherebench/core/io/euroc_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_set>

#include "spherebench/core/common/error.h"

namespace sb {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Line-by-line reader of one CSV file: skips comments and blank lines, splits the rest into
// trimmed fields, and parses them with messages naming file, line and column.
class CsvReader {
 public:
  CsvReader(const std::filesystem::path& file, const char* what) : file_(file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      throw InputError(file.string() + ": file not found (expected " + what + ")");
    }
    in_.open(file, std::ios::binary);
    if (!in_) throw InputError(file.string() + ": cannot open file for reading");
  }

  // Advances to the next data row, split into fields(); false at the end of the file.
  bool next(std::size_t expected_fields, const char* columns) {
    while (std::getline(in_, raw_)) {
      ++line_;
      const std::string_view text = trim(raw_);
      if (text.empty() || text.front() == '#') continue;
      fields_.clear();
      std::size_t start = 0;
      for (;;) {
        const std::size_t comma = text.find(',', start);
        fields_.push_back(trim(text.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                                  : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      if (fields_.size() != expected_fields) {
        fail("expected " + std::to_string(expected_fields) + " comma-separated fields (" + columns +
             "), got " + std::to_string(fields_.size()));
      }
      return true;
    }
    if (in_.bad()) throw InputError(file_.string() + ": read error");
    return false;
  }

  TimeNs timestamp(std::size_t i) const {
    const std::string_view f = fields_[i];
    TimeNs t = 0;
    const auto [ptr, err] = std::from_chars(f.data(), f.data() + f.size(), t);
    if (f.empty() || err != std::errc() || ptr != f.data() + f.size() || t < 0) {
      fail(column(i) + "expected a non-negative integer timestamp in nanoseconds, got '" +
           std::string(f) + "'");
    }
    return t;
  }

  int integer(std::size_t i, const char* name) const {
    const std::string_view f = fields_[i];
    int v = 0;
    const auto [ptr, err] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (f.empty() || err != std::errc() || ptr != f.data() + f.size()) {
      fail(column(i) + "expected an integer " + name + ", got '" + std::string(f) + "'");
    }
    return v;
  }

  double number(std::size_t i) const {
    const std::string_view f = fields_[i];
    double v = 0.0;
    // from_chars rejects a leading '+'; accept it as strtod does.
    const std::string_view g = (!f.empty() && f.front() == '+') ? f.substr(1) : f;
    const auto [ptr, err] = std::from_chars(g.data(), g.data() + g.size(), v);
    if (g.empty() || err != std::errc() || ptr != g.data() + g.size()) {
      fail(column(i) + "expected a number, got '" + std::string(f) + "'");
    }
    if (!std::isfinite(v)) fail(column(i) + "expected a finite number, got '" + std::string(f) + "'");
    return v;
  }

  Vec3 vec3(std::size_t first) const { return Vec3(number(first), number(first + 1), number(first + 2)); }

  int line() const { return line_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_.string() + ": line " + std::to_string(line_) + ": " + what);
  }

  // Strictly increasing timestamps across rows.
  void check_increasing(TimeNs t, bool first, TimeNs last, int last_line) const {
    if (first || t > last) return;
    std::ostringstream os;
    os << "timestamp " << t << (t == last ? " repeats" : " is less than") << " timestamp " << last
       << " at line " << last_line << " (expected strictly increasing timestamps)";
    fail(os.str());
  }

  void require_rows(std::size_t rows, const char* what) const {
    if (rows == 0) throw InputError(file_.string() + ": no data rows (expected " + what + ")");
  }

 private:
  std::string column(std::size_t i) const { return "column " + std::to_string(i + 1) + ": "; }

  std::filesystem::path file_;
  std::ifstream in_;
  std::string raw_;
  std::vector<std::string_view> fields_;
  int line_ = 0;
};

constexpr const char* kGtColumns =
    "timestamp_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z, v_x, v_y, v_z, bg_x, bg_y, bg_z, ba_x, ba_y, ba_z";
constexpr const char* kImuColumns = "timestamp_ns, w_x, w_y, w_z, a_x, a_y, a_z";
constexpr double kUnitQuaternionTol = 1e-3;

}  // namespace

std::vector<GroundTruthState> read_ground_truth_csv(const std::filesystem::path& file) {
  CsvReader csv(file, "an EuRoC state_groundtruth_estimate0/data.csv with 17 columns");
  std::vector<GroundTruthState> out;
  int last_line = 0;
  while (csv.next(17, kGtColumns)) {
    GroundTruthState s;
    s.t_ns = csv.timestamp(0);
    csv.check_increasing(s.t_ns, out.empty(), out.empty() ? 0 : out.back().t_ns, last_line);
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
    out.push_back(s);
    last_line = csv.line();
  }
  csv.require_rows(out.size(), "17-column ground-truth rows after the header");
  return out;
}

std::vector<ImuSample> read_imu_csv(const std::filesystem::path& file, long* duplicates_skipped) {
  CsvReader csv(file, "an EuRoC imu0/data.csv with 7 columns, gyro first");
  std::vector<ImuSample> out;
  int last_line = 0;
  if (duplicates_skipped) *duplicates_skipped = 0;
  while (csv.next(7, kImuColumns)) {
    ImuSample s;
    s.t_ns = csv.timestamp(0);
    if (duplicates_skipped && !out.empty() && s.t_ns == out.back().t_ns) {
      csv.vec3(1);  // still validated
      csv.vec3(4);
      ++*duplicates_skipped;
      continue;
    }
    csv.check_increasing(s.t_ns, out.empty(), out.empty() ? 0 : out.back().t_ns, last_line);
    s.gyro_radps = csv.vec3(1);
    s.accel_mps2 = csv.vec3(4);
    out.push_back(s);
    last_line = csv.line();
  }
  csv.require_rows(out.size(), "7-column IMU rows after the header");
  return out;
}

std::vector<TrackObservation> read_tracks_csv(const std::filesystem::path& file) {
  CsvReader csv(file, "a SphereBench camK/tracks.csv with 4 columns 't_ns, id, u, v'");
  std::vector<TrackObservation> out;
  std::unordered_set<int> ids_in_frame;
  int last_line = 0;
  while (csv.next(4, "t_ns, id, u, v")) {
    TrackObservation o;
    o.t_ns = csv.timestamp(0);
    if (!out.empty() && o.t_ns < out.back().t_ns) {
      std::ostringstream os;
      os << "timestamp " << o.t_ns << " is less than timestamp " << out.back().t_ns << " at line "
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
  CsvReader csv(file, "a SphereBench landmarks.csv with 4 columns 'id, x, y, z'");
  std::vector<Landmark> out;
  std::unordered_set<int> ids;
  while (csv.next(4, "id, x, y, z")) {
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
