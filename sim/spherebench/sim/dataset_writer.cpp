#include "spherebench/sim/dataset_writer.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>
#include <opencv2/imgcodecs.hpp>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/core/rig/kalibr_io.h"

namespace sb::sim {
namespace {

constexpr double kUnitQuaternionTol = 1e-3;  // as the reader (estimator/io/euroc_csv.h)

// Doubles shortest round-trip (lossless, like %.17g, and several times faster: the tracks files
// hold millions of values); overloaded so that fmt_list serves both element types.
void append(std::string& s, double v) { append_shortest(s, v); }
void append(std::string& s, std::int64_t v) { append_integer(s, v); }
void append(std::string& s, int v) { append_integer(s, v); }

void append_vec3(std::string& s, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    s += ',';
    append(s, v[i]);
  }
}

// One imu0/data.csv row: "t_ns,w_x,w_y,w_z,a_x,a_y,a_z\n", into the reused buffer `line`.
void format_imu_row(std::string& line, const ImuSample& s) {
  line.clear();
  append(line, s.t_ns);
  append_vec3(line, s.gyro_radps);
  append_vec3(line, s.accel_mps2);
  line += '\n';
}

std::string fmt(double v) { return format_shortest(v); }

template <typename T>
std::string fmt_list(const std::vector<T>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += ", ";
    append(s, values[i]);
  }
  return s + "]";
}

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file.string() + ": cannot open file for writing");
  return out;
}

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out = open_out(file);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(file.string() + ": write failed");
}

void write_bytes(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out = open_out(file);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw InputError(file.string() + ": write failed");
}

void make_dirs(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string() + ": cannot create folder (" + ec.message() + ")");
  }
}

void close_checked(std::ofstream& out, const std::filesystem::path& file) {
  if (!out.is_open()) return;
  out.close();
  if (!out) throw InputError(file.string() + ": write failed");
}

void check_finite(const Vec3& v, const char* what, TimeNs t_ns) {
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string("DatasetWriter: non-finite ") + what + " at t_ns " +
                                std::to_string(t_ns));
  }
}

std::string matrix_data(const Mat4& T) {
  // EuRoC prints the 16 values row-major, one matrix row per line.
  std::string s = "[";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      append(s, T(r, c));
      if (c < 3) s += ", ";
    }
    if (r < 3) s += ",\n         ";
  }
  return s + "]";
}

std::string t_bs_block(const Mat4& T) {
  return "T_BS:\n  cols: 4\n  rows: 4\n  data: " + matrix_data(T) + "\n";
}

// T_BS for T_cam_imu = [R, t]: [Rᵀ, −R⁻¹t]. The rotation block is the transpose (as in
// RigCamera::T_imu_cam()), the translation the exact camera centre in the IMU frame. The EuRoC
// reader inverts T_BS rigidly ([Rᵀ, −Rᵀt] of its block), which then gives R back exactly and
// R·R⁻¹t = t to rounding, also for calibrations whose R is orthonormal only to ~1e-9 (EuRoC's);
// −Rᵀt would come back off by |RRᵀ − I|·|t| (2e-14 m for EuRoC). The difference from
// T_imu_cam()'s −Rᵀt is of that same size.
Mat4 euroc_t_bs(const Transform& T_cam_imu) {
  const Mat3 R = T_cam_imu.linear();
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = R.transpose();
  // + 0.0 turns −0 into 0 (the value is the same; the file reads better).
  T.topRightCorner<3, 1>() = (-R.partialPivLu().solve(T_cam_imu.translation())).array() + 0.0;
  return T;
}

std::string frame_name(TimeNs t_ns) {
  std::string s;
  append(s, t_ns);
  return s;
}

void check_same_size(const cv::Mat& m, const RigCamera& c, const char* what, int type, const char* type_name) {
  if (m.type() != type || m.cols != c.camera.width_px() || m.rows != c.camera.height_px()) {
    std::ostringstream os;
    os << "DatasetWriter: " << c.label << " " << what << " must be " << type_name << " "
       << c.camera.width_px() << "x" << c.camera.height_px() << ", got type " << m.type() << " "
       << m.cols << "x" << m.rows;
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

DatasetWriter::DatasetWriter(const std::filesystem::path& root, const Rig& rig, const ImuNoise& imu,
                             double camera_rate_hz)
    : root_(root), mav0_(root / "mav0"), rig_(rig), imu_(imu), camera_rate_hz_(camera_rate_hz) {
  if (rig_.cameras.empty()) throw std::invalid_argument("DatasetWriter: the rig has no cameras");
  if (!(camera_rate_hz > 0.0)) throw std::invalid_argument("DatasetWriter: camera rate must be > 0");
  std::error_code ec;
  if (std::filesystem::exists(root_, ec)) {
    if (!std::filesystem::is_directory(root_, ec)) {
      throw InputError(root_.string() + ": output path exists and is not a folder (expected a new or "
                                        "empty folder)");
    }
    if (!std::filesystem::is_empty(root_, ec)) {
      throw InputError(root_.string() + ": output folder is not empty (expected a new or empty folder, "
                                        "so that no stale files mix with the new dataset)");
    }
  }
  for (std::size_t k = 0; k < rig_.cameras.size(); ++k) {
    auto c = std::make_unique<CameraOut>();
    c->dir = mav0_ / ("cam" + std::to_string(k));
    make_dirs(c->dir / "data");
    c->data_csv = open_out(c->dir / "data.csv");
    c->data_csv << "#timestamp [ns],filename\n";
    c->tracks_csv = open_out(c->dir / "tracks.csv");
    c->tracks_csv << "# t_ns, id, u [px], v [px]\n";
    c->frames_truth_csv = open_out(c->dir / "frames_truth.csv");
    c->frames_truth_csv << "# t_ns, t_capture_ns, exposure_ns, line_delay_ns, gain, fault\n";
    cameras_.push_back(std::move(c));
  }
  make_dirs(mav0_ / "imu0");
  make_dirs(mav0_ / "state_groundtruth_estimate0");
  const char* imu_header =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  imu_csv_ = open_out(mav0_ / "imu0" / "data.csv");
  imu_csv_ << imu_header;
  imu_truth_csv_ = open_out(mav0_ / "imu0" / "truth.csv");
  imu_truth_csv_ << imu_header;
  gt_csv_ = open_out(mav0_ / "state_groundtruth_estimate0" / "data.csv");
  gt_csv_ << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
             "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], "
             "b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
             "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  landmarks_csv_ = open_out(root_ / "landmarks.csv");
  landmarks_csv_ << "# id, x [m], y [m], z [m]\n";
}

DatasetWriter::~DatasetWriter() = default;  // unfinished: the streams close without checks

void DatasetWriter::check_open() const {
  if (finished_) throw std::logic_error("DatasetWriter: write after finish()");
}

DatasetWriter::CameraOut& DatasetWriter::camera(int cam) {
  check_open();
  if (cam < 0 || cam >= static_cast<int>(cameras_.size())) {
    throw std::invalid_argument("DatasetWriter: camera index " + std::to_string(cam) + " out of range (rig has " +
                                std::to_string(cameras_.size()) + " cameras)");
  }
  return *cameras_[static_cast<std::size_t>(cam)];
}

void DatasetWriter::write_camera_frame(int cam, TimeNs t_ns, const cv::Mat& gray8, const cv::Mat* range_m,
                                       const cv::Mat* valid_mask, const cv::Mat* bgr8) {
  CameraOut& c = camera(cam);
  const RigCamera& rc = rig_.cameras[static_cast<std::size_t>(cam)];
  if (t_ns < 0 || (c.has_frame && t_ns <= c.last_frame_ns)) {
    throw std::invalid_argument("DatasetWriter: " + rc.label + " frame t_ns " + std::to_string(t_ns) +
                                " is negative or not after the previous frame " + std::to_string(c.last_frame_ns));
  }
  check_same_size(gray8, rc, "image", CV_8UC1, "CV_8UC1");
  if (range_m) check_same_size(*range_m, rc, "range", CV_32FC1, "CV_32FC1");
  if (valid_mask) check_same_size(*valid_mask, rc, "valid mask", CV_8UC1, "CV_8UC1");
  if (bgr8) check_same_size(*bgr8, rc, "colour image", CV_8UC3, "CV_8UC3");

  const std::string name = frame_name(t_ns);
  write_bytes(c.dir / "data" / (name + ".png"), png_.encode(gray8));
  if (range_m) {
    if (!c.depth_dir) {
      make_dirs(c.dir / "depth");
      c.depth_dir = true;
    }
    write_pfm(c.dir / "depth" / (name + ".pfm"), *range_m);
  }
  if (valid_mask) {
    if (!c.mask_dir) {
      make_dirs(c.dir / "mask");
      c.mask_dir = true;
    }
    write_bytes(c.dir / "mask" / (name + ".png"), png_.encode(*valid_mask));
  }
  if (bgr8) {
    if (!c.rgb_dir) {
      make_dirs(c.dir / "rgb");
      c.rgb_dir = true;
    }
    write_bytes(c.dir / "rgb" / (name + ".png"), png_.encode(*bgr8));
  }
  c.data_csv << name << ',' << name << ".png\n";
  c.has_frame = true;
  c.last_frame_ns = t_ns;
}

void DatasetWriter::write_camera_row_without_file(int cam, TimeNs t_ns) {
  CameraOut& c = camera(cam);
  if (t_ns < 0 || (c.has_frame && t_ns <= c.last_frame_ns)) {
    throw std::invalid_argument("DatasetWriter: cam" + std::to_string(cam) + " row t_ns " + std::to_string(t_ns) +
                                " is negative or not after the previous frame " + std::to_string(c.last_frame_ns));
  }
  const std::string name = frame_name(t_ns);
  c.data_csv << name << ',' << name << ".png\n";
  c.has_frame = true;
  c.last_frame_ns = t_ns;
}

void DatasetWriter::write_frame_truth(int cam, const FrameTruth& t) {
  CameraOut& c = camera(cam);
  line_.clear();
  append(line_, t.t_ns);
  line_ += ',';
  append(line_, t.t_capture_ns);
  line_ += ',';
  append(line_, t.exposure_ns);
  line_ += ',';
  append(line_, t.line_delay_ns);
  line_ += ',';
  append(line_, t.gain);
  line_ += ',';
  line_ += to_string(t.fault);
  line_ += '\n';
  c.frames_truth_csv << line_;
}

void DatasetWriter::write_imu_logged(const std::vector<ImuSample>& logged, const std::vector<ImuSample>& truth) {
  check_open();
  if (has_imu_) throw std::logic_error("DatasetWriter::write_imu_logged: the IMU was already written");
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const ImuSample& t = truth[i];
    if (t.t_ns < 0 || (i > 0 && t.t_ns <= truth[i - 1].t_ns)) {
      throw std::invalid_argument("DatasetWriter::write_imu_logged: true t_ns " + std::to_string(t.t_ns) +
                                  " is negative or not after the previous sample");
    }
    check_finite(t.gyro_radps, "true gyro", t.t_ns);
    check_finite(t.accel_mps2, "true accel", t.t_ns);
  }
  for (const ImuSample& s : logged) {
    format_imu_row(line_, s);
    imu_csv_ << line_;
  }
  for (const ImuSample& s : truth) {
    format_imu_row(line_, s);
    imu_truth_csv_ << line_;
  }
  has_imu_ = true;
  if (!truth.empty()) last_imu_ns_ = truth.back().t_ns;
}

void DatasetWriter::write_faults(const std::vector<FaultEvent>& events) {
  check_open();
  write_faults_csv(root_ / "faults.csv", events);
}

void DatasetWriter::write_imu(const std::vector<ImuSample>& measured, const std::vector<ImuSample>& truth) {
  check_open();
  if (measured.size() != truth.size()) {
    throw std::invalid_argument("DatasetWriter::write_imu: " + std::to_string(measured.size()) +
                                " measured vs " + std::to_string(truth.size()) + " true samples");
  }
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const ImuSample& m = measured[i];
    const ImuSample& t = truth[i];
    if (m.t_ns != t.t_ns) {
      throw std::invalid_argument("DatasetWriter::write_imu: sample " + std::to_string(i) +
                                  ": measured and true timestamps differ");
    }
    if (m.t_ns < 0 || (has_imu_ && m.t_ns <= last_imu_ns_)) {
      throw std::invalid_argument("DatasetWriter::write_imu: t_ns " + std::to_string(m.t_ns) +
                                  " is negative or not after the previous sample " + std::to_string(last_imu_ns_));
    }
    check_finite(m.gyro_radps, "measured gyro", m.t_ns);
    check_finite(m.accel_mps2, "measured accel", m.t_ns);
    check_finite(t.gyro_radps, "true gyro", t.t_ns);
    check_finite(t.accel_mps2, "true accel", t.t_ns);
    format_imu_row(line_, m);
    imu_csv_ << line_;
    format_imu_row(line_, t);
    imu_truth_csv_ << line_;
    has_imu_ = true;
    last_imu_ns_ = m.t_ns;
  }
}

void DatasetWriter::write_ground_truth(const std::vector<GroundTruthState>& states) {
  check_open();
  for (const GroundTruthState& s : states) {
    if (s.t_ns < 0 || (has_gt_ && s.t_ns <= last_gt_ns_)) {
      throw std::invalid_argument("DatasetWriter::write_ground_truth: t_ns " + std::to_string(s.t_ns) +
                                  " is negative or not after the previous state " + std::to_string(last_gt_ns_));
    }
    check_finite(s.p_world, "position", s.t_ns);
    check_finite(s.v_world, "velocity", s.t_ns);
    check_finite(s.gyro_bias, "gyro bias", s.t_ns);
    check_finite(s.accel_bias, "accel bias", s.t_ns);
    Eigen::Vector4d q(s.q_world_body.w(), s.q_world_body.x(), s.q_world_body.y(), s.q_world_body.z());
    if (!q.allFinite() || !(std::abs(q.norm() - 1.0) < kUnitQuaternionTol)) {
      throw std::invalid_argument("DatasetWriter::write_ground_truth: quaternion at t_ns " +
                                  std::to_string(s.t_ns) + " is not a unit quaternion");
    }
    if (std::signbit(q[0])) q = -q;  // EuRoC-style w >= 0 (q and −q are the same rotation)
    line_.clear();
    append(line_, s.t_ns);
    append_vec3(line_, s.p_world);
    for (int i = 0; i < 4; ++i) {
      line_ += ',';
      append(line_, q[i]);
    }
    append_vec3(line_, s.v_world);
    append_vec3(line_, s.gyro_bias);
    append_vec3(line_, s.accel_bias);
    line_ += '\n';
    gt_csv_ << line_;
    has_gt_ = true;
    last_gt_ns_ = s.t_ns;
  }
}

void DatasetWriter::write_landmarks(const std::vector<int>& ids, const std::vector<Vec3>& p_world) {
  check_open();
  if (ids.size() != p_world.size()) {
    throw std::invalid_argument("DatasetWriter::write_landmarks: " + std::to_string(ids.size()) + " ids vs " +
                                std::to_string(p_world.size()) + " positions");
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!landmark_ids_.insert(ids[i]).second) {
      throw std::invalid_argument("DatasetWriter::write_landmarks: landmark id " + std::to_string(ids[i]) +
                                  " written twice");
    }
    if (!p_world[i].allFinite()) {
      throw std::invalid_argument("DatasetWriter::write_landmarks: non-finite position of landmark " +
                                  std::to_string(ids[i]));
    }
    line_.clear();
    append(line_, ids[i]);
    append_vec3(line_, p_world[i]);
    line_ += '\n';
    landmarks_csv_ << line_;
  }
}

void DatasetWriter::write_track(int cam, TimeNs t_ns, int id, const Vec2& uv_px) {
  CameraOut& c = camera(cam);
  if (t_ns < 0 || (c.has_track && t_ns < c.last_track_ns)) {
    throw std::invalid_argument("DatasetWriter::write_track: cam" + std::to_string(cam) + " t_ns " +
                                std::to_string(t_ns) + " is negative or before the previous observation");
  }
  if (!c.has_track || t_ns != c.last_track_ns) c.track_ids.clear();
  if (!c.track_ids.insert(id).second) {
    throw std::invalid_argument("DatasetWriter::write_track: cam" + std::to_string(cam) + " landmark " +
                                std::to_string(id) + " observed twice at t_ns " + std::to_string(t_ns));
  }
  if (!uv_px.allFinite()) throw std::invalid_argument("DatasetWriter::write_track: non-finite pixel");
  line_.clear();
  append(line_, t_ns);
  line_ += ',';
  append(line_, id);
  line_ += ',';
  append(line_, uv_px.x());
  line_ += ',';
  append(line_, uv_px.y());
  line_ += '\n';
  c.tracks_csv << line_;
  c.has_track = true;
  c.last_track_ns = t_ns;
}

void DatasetWriter::write_camera_sensor_yaml(std::size_t k) const {
  const RigCamera& c = rig_.cameras[k];
  const std::string model = std::string(c.camera.kalibr_camera_model());
  std::string dist = std::string(c.camera.kalibr_distortion_model());
  const bool euroc_native = model == "pinhole" && dist == "radtan";
  if (dist == "radtan") dist = "radial-tangential";  // EuRoC's spelling
  std::ostringstream os;
  os << "%YAML:1.0\n"
     << "# General sensor definitions.\n"
     << "sensor_type: camera\n"
     << "comment: SphereBench simulated " << c.label << " (" << c.camera.model_name() << ")";
  if (!euroc_native) {
    os << "; camera_model and distortion_model are Kalibr names, intrinsics and coefficients in "
          "Kalibr order";
  }
  os << "\n\n"
     << "# Sensor extrinsics wrt. the body-frame (T_BS = T_imu_cam, the inverse of Kalibr's T_cam_imu).\n"
     << "# Kalibr timeshift_cam_imu: " << fmt(c.timeshift_cam_imu_s)
     << " s (t_imu = t_cam + shift; see camchain-imucam.yaml).\n"
     << t_bs_block(euroc_t_bs(c.T_cam_imu)) << "\n"
     << "# Camera specific definitions.\n"
     << "rate_hz: " << fmt(camera_rate_hz_) << "\n"
     << "resolution: [" << c.camera.width_px() << ", " << c.camera.height_px() << "]\n"
     << "camera_model: " << model << "\n"
     << "intrinsics: " << fmt_list(c.camera.intrinsics()) << "\n"
     << "distortion_model: " << dist << "\n"
     << "distortion_coefficients: " << fmt_list(c.camera.distortion()) << "\n";
  write_file(cameras_[k]->dir / "sensor.yaml", os.str());
}

void DatasetWriter::finish(const std::string& scenario_echo) {
  check_open();
  finished_ = true;
  for (std::size_t k = 0; k < cameras_.size(); ++k) {
    close_checked(cameras_[k]->data_csv, cameras_[k]->dir / "data.csv");
    close_checked(cameras_[k]->tracks_csv, cameras_[k]->dir / "tracks.csv");
    close_checked(cameras_[k]->frames_truth_csv, cameras_[k]->dir / "frames_truth.csv");
    write_camera_sensor_yaml(k);
  }
  close_checked(imu_csv_, mav0_ / "imu0" / "data.csv");
  close_checked(imu_truth_csv_, mav0_ / "imu0" / "truth.csv");
  close_checked(gt_csv_, mav0_ / "state_groundtruth_estimate0" / "data.csv");
  close_checked(landmarks_csv_, root_ / "landmarks.csv");

  const Mat4 I = Mat4::Identity();
  std::ostringstream imu;
  imu << "%YAML:1.0\n"
      << "# General sensor definitions.\n"
      << "sensor_type: imu\n"
      << "comment: SphereBench simulated IMU (Kalibr noise model with white noise and bias random walk)\n\n"
      << "# Sensor extrinsics wrt. the body-frame.\n"
      << t_bs_block(I)
      << "rate_hz: " << fmt(imu_.rate_hz) << "\n\n"
      << "# inertial sensor noise model parameters (static)\n"
      << "gyroscope_noise_density: " << fmt(imu_.gyro_white_radps_per_rthz) << "  # [ rad / s / sqrt(Hz) ]\n"
      << "gyroscope_random_walk: " << fmt(imu_.gyro_walk_radps2_per_rthz) << "  # [ rad / s^2 / sqrt(Hz) ]\n"
      << "accelerometer_noise_density: " << fmt(imu_.accel_white_mps2_per_rthz) << "  # [ m / s^2 / sqrt(Hz) ]\n"
      << "accelerometer_random_walk: " << fmt(imu_.accel_walk_mps3_per_rthz) << "  # [ m / s^3 / sqrt(Hz) ]\n";
  write_file(mav0_ / "imu0" / "sensor.yaml", imu.str());

  write_file(mav0_ / "state_groundtruth_estimate0" / "sensor.yaml",
             "%YAML:1.0\n# General sensor definitions.\nsensor_type: visual-inertial\n"
             "comment: SphereBench simulator truth (exact trajectory, true IMU biases)\n\n"
             "# Sensor extrinsics wrt. the body-frame.\n" + t_bs_block(I));
  write_file(mav0_ / "body.yaml", "%YAML:1.0\ncomment: SphereBench simulated rig (" +
                                      std::to_string(rig_.cameras.size()) + " cameras, body = IMU)\n");
  save_kalibr_camchain(rig_, root_ / "camchain-imucam.yaml");
  save_kalibr_imu(imu_, root_ / "imu.yaml");
  write_file(root_ / "sim.yaml", scenario_echo);
}

}  // namespace sb::sim
