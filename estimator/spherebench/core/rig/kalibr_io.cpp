#include "spherebench/core/rig/kalibr_io.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "spherebench/core/io/number_text.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/io/yaml_writer.h"

namespace sb {
namespace {

// A topic as Kalibr writes it (plain) when it is a plain ROS name, else quoted so that any text
// reads back unchanged.
std::string topic_text(const std::string& topic) {
  bool plain = !topic.empty();
  for (const char ch : topic) {
    plain = plain && ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                      ch == '/' || ch == '_' || ch == '-' || ch == '.');
  }
  return plain && topic[0] != '-' ? topic : yaml_quoted(topic);
}

std::string fmt(double v) { return format_shortest(v); }

template <typename T>
std::string fmt_list(const std::vector<T>& values) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) os << ", ";
    if constexpr (std::is_floating_point_v<T>) os << fmt(values[i]); else os << values[i];
  }
  os << "]";
  return os.str();
}

void write_matrix(std::ostream& os, const std::string& key, const Mat4& T) {
  os << "  " << key << ":\n";
  for (int r = 0; r < 4; ++r) {
    os << "  - [" << fmt(T(r, 0)) << ", " << fmt(T(r, 1)) << ", " << fmt(T(r, 2)) << ", "
       << fmt(T(r, 3)) << "]\n";
  }
}

// Runs `make` and turns the model's std::invalid_argument into an InputError on `node`.
Camera build_camera(const YamlNode& cam, const std::string& model, const std::vector<double>& intr,
                    const std::string& dist_model, const std::vector<double>& dist, int w, int h) {
  try {
    return Camera::from_kalibr(model, intr, dist_model, dist, w, h);
  } catch (const std::invalid_argument& e) {
    cam.fail(e.what());
  }
}

}  // namespace

Rig parse_kalibr_camchain(const std::string& text, const std::string& source) {
  const YamlNode root = parse_yaml(text, source);
  if (!root.raw().IsMap()) root.fail("expected a Kalibr camchain: a mapping with keys cam0, cam1, …");
  const std::vector<std::string> keys = root.keys();
  for (const std::string& k : keys) {
    bool is_cam = k.size() > 3 && k.rfind("cam", 0) == 0 &&
                  k.find_first_not_of("0123456789", 3) == std::string::npos;
    if (!is_cam) root.fail("unknown top-level key '" + k + "', expected cam0, cam1, …");
  }
  const std::size_t n = keys.size();
  if (n == 0) root.fail("no cameras: expected keys cam0, cam1, …");
  Rig rig;
  std::vector<bool> has_imu(n, false);
  std::vector<Transform> T_cn_cnm1(n, Transform::Identity());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string label = "cam" + std::to_string(i);
    if (!root.has(label)) {
      root.fail("missing '" + label + "': camera keys must be cam0 … cam" + std::to_string(n - 1) +
                " without gaps");
    }
    const YamlNode cam = root.child(label);
    cam.expect_map();
    cam.expect_only_keys({"camera_model", "intrinsics", "distortion_model", "distortion_coeffs",
                          "resolution", "T_cam_imu", "T_cn_cnm1", "timeshift_cam_imu",
                          "cam_overlaps", "rostopic", "line_delay"});
    const std::string model = cam.child("camera_model").as_string();
    const std::vector<double> intr = cam.child("intrinsics").as_double_list();
    const std::string dist_model = cam.child("distortion_model").as_string();
    const std::vector<double> dist = cam.child("distortion_coeffs").as_double_list();
    const YamlNode res = cam.child("resolution");
    const std::vector<int> wh = res.as_int_list();
    if (wh.size() != 2) res.fail("expected [width, height], got " + std::to_string(wh.size()) + " values");
    RigCamera rc{label, build_camera(cam, model, intr, dist_model, dist, wh[0], wh[1]),
                 Transform::Identity(), 0.0, {}, "/" + label + "/image_raw", std::nullopt};
    if (cam.has("T_cam_imu")) {
      const YamlNode t = cam.child("T_cam_imu");
      rc.T_cam_imu = checked_rigid_transform(t.as_matrix4(), t);
      has_imu[i] = true;
    }
    if (cam.has("T_cn_cnm1")) {
      if (i == 0) cam.fail("T_cn_cnm1 is not allowed on cam0 (it relates camera n to camera n-1)");
      const YamlNode t = cam.child("T_cn_cnm1");
      T_cn_cnm1[i] = checked_rigid_transform(t.as_matrix4(), t);
    }
    if (cam.has("timeshift_cam_imu")) rc.timeshift_cam_imu_s = cam.child("timeshift_cam_imu").as_double();
    if (cam.has("cam_overlaps")) {
      const YamlNode ov = cam.child("cam_overlaps");
      rc.overlaps = ov.as_int_list();
      for (int o : rc.overlaps) {
        if (o < 0 || o >= static_cast<int>(n) || o == static_cast<int>(i)) {
          ov.fail("camera index " + std::to_string(o) + " out of range (expected another camera, 0…" +
                  std::to_string(n - 1) + ")");
        }
      }
    }
    if (cam.has("rostopic")) rc.rostopic = cam.child("rostopic").as_string();
    if (cam.has("line_delay")) rc.line_delay_s = cam.child("line_delay").as_double();
    rig.cameras.push_back(std::move(rc));
  }
  // Either every camera has T_cam_imu (camchain-imucam) or none (camera-only camchain).
  bool any = false, all = true;
  for (bool b : has_imu) { any = any || b; all = all && b; }
  if (any && !all) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!has_imu[i]) root.child(rig.cameras[i].label).fail("missing T_cam_imu (other cameras have it)");
    }
  }
  if (any) {
    // Kalibr writes both; they must describe the same geometry. 1e-6 (rotation entries and metres)
    // admits files printed with 9 significant digits and rejects real inconsistencies.
    constexpr double kChainTol = 1e-6;
    for (std::size_t i = 1; i < n; ++i) {
      const YamlNode cam = root.child(rig.cameras[i].label);
      if (!cam.has("T_cn_cnm1")) continue;
      const Transform expected = rig.cameras[i].T_cam_imu * rig.cameras[i - 1].T_imu_cam();
      const double err = (expected.matrix() - T_cn_cnm1[i].matrix()).cwiseAbs().maxCoeff();
      if (!(err < kChainTol)) {
        std::ostringstream os;
        os << "disagrees with T_cam_imu of " << rig.cameras[i].label << " and " << rig.cameras[i - 1].label
           << " (max entry difference " << err << ", expected < " << kChainTol << ")";
        cam.child("T_cn_cnm1").fail(os.str());
      }
    }
  } else {
    for (std::size_t i = 1; i < n; ++i) {
      const YamlNode cam = root.child(rig.cameras[i].label);
      if (!cam.has("T_cn_cnm1")) cam.fail("missing T_cn_cnm1 (needed without T_cam_imu)");
      rig.cameras[i].T_cam_imu = T_cn_cnm1[i] * rig.cameras[i - 1].T_cam_imu;
    }
  }
  return rig;
}

Rig load_kalibr_camchain(const std::filesystem::path& file) {
  return parse_kalibr_camchain(read_text_file(file), file.string());
}

std::string format_kalibr_camchain(const Rig& rig) {
  std::ostringstream os;
  os << "# Kalibr camchain-imucam written by SphereBench (doubles shortest round-trip).\n";
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& c = rig.cameras[i];
    os << "cam" << i << ":\n";
    os << "  camera_model: " << c.camera.kalibr_camera_model() << "\n";
    os << "  intrinsics: " << fmt_list(c.camera.intrinsics()) << "\n";
    os << "  distortion_model: " << c.camera.kalibr_distortion_model() << "\n";
    os << "  distortion_coeffs: " << fmt_list(c.camera.distortion()) << "\n";
    os << "  resolution: [" << c.camera.width_px() << ", " << c.camera.height_px() << "]\n";
    write_matrix(os, "T_cam_imu", c.T_cam_imu.matrix());
    if (i > 0) {
      const Transform T = c.T_cam_imu * rig.cameras[i - 1].T_imu_cam();
      write_matrix(os, "T_cn_cnm1", T.matrix());
    }
    os << "  timeshift_cam_imu: " << fmt(c.timeshift_cam_imu_s) << "\n";
    os << "  cam_overlaps: " << fmt_list(c.overlaps) << "\n";
    if (c.line_delay_s) os << "  line_delay: " << fmt(*c.line_delay_s) << "\n";
    os << "  rostopic: " << (c.rostopic.empty() ? "/cam" + std::to_string(i) + "/image_raw" : topic_text(c.rostopic))
       << "\n";
  }
  return os.str();
}

void save_kalibr_camchain(const Rig& rig, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string() + ": cannot open file for writing");
  out << format_kalibr_camchain(rig);
  if (!out) throw InputError(file.string() + ": write failed");
}

ImuNoise parse_imu_noise_fields(const YamlNode& node, const char* rate_key) {
  node.expect_map();
  ImuNoise out;
  out.accel_white_mps2_per_rthz = node.child("accelerometer_noise_density").as_positive_double();
  out.accel_walk_mps3_per_rthz = node.child("accelerometer_random_walk").as_positive_double();
  out.gyro_white_radps_per_rthz = node.child("gyroscope_noise_density").as_positive_double();
  out.gyro_walk_radps2_per_rthz = node.child("gyroscope_random_walk").as_positive_double();
  out.rate_hz = node.child(rate_key).as_positive_double();
  return out;
}

ImuNoise parse_kalibr_imu(const std::string& text, const std::string& source) {
  YamlNode root = parse_yaml(text, source);
  root.expect_map();
  const YamlNode imu = root.has("imu0") ? root.child("imu0") : root;
  imu.expect_map();
  ImuNoise out = parse_imu_noise_fields(imu, "update_rate");
  if (imu.has("rostopic")) out.rostopic = imu.child("rostopic").as_string();
  return out;
}

ImuNoise load_kalibr_imu(const std::filesystem::path& file) {
  return parse_kalibr_imu(read_text_file(file), file.string());
}

std::string format_kalibr_imu(const ImuNoise& imu) {
  std::ostringstream os;
  os << "# Kalibr imu.yaml written by SphereBench (doubles shortest round-trip).\n"
     << "accelerometer_noise_density: " << fmt(imu.accel_white_mps2_per_rthz) << "  # m/s^2/sqrt(Hz)\n"
     << "accelerometer_random_walk: " << fmt(imu.accel_walk_mps3_per_rthz) << "  # m/s^3/sqrt(Hz)\n"
     << "gyroscope_noise_density: " << fmt(imu.gyro_white_radps_per_rthz) << "  # rad/s/sqrt(Hz)\n"
     << "gyroscope_random_walk: " << fmt(imu.gyro_walk_radps2_per_rthz) << "  # rad/s^2/sqrt(Hz)\n"
     << "rostopic: " << (imu.rostopic.empty() ? std::string() : topic_text(imu.rostopic)) << "\n"
     << "update_rate: " << fmt(imu.rate_hz) << "  # Hz\n";
  return os.str();
}

void save_kalibr_imu(const ImuNoise& imu, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(file.string() + ": cannot open file for writing");
  out << format_kalibr_imu(imu);
  if (!out) throw InputError(file.string() + ": write failed");
}

}  // namespace sb
