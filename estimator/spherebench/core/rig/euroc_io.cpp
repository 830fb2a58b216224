#include "spherebench/core/rig/euroc_io.h"

#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/rig/kalibr_io.h"

namespace sb {
std::filesystem::path resolve_mav0(const std::filesystem::path& dataset_arg) {
  // "data/mav0/" has an empty filename(); drop the trailing separator first.
  std::filesystem::path dataset = dataset_arg;
  if (dataset.filename().empty() && dataset.has_parent_path()) dataset = dataset.parent_path();
  if (std::filesystem::is_directory(dataset / "mav0")) return dataset / "mav0";
  if (dataset.filename() == "mav0" && std::filesystem::is_directory(dataset)) return dataset;
  throw InputError(dataset_arg.string() + ": not an EuRoC/ASL dataset (expected a folder containing mav0/)");
}


RigCamera load_euroc_camera(const std::filesystem::path& sensor_yaml, const std::string& label) {
  const YamlNode root = load_yaml_file(sensor_yaml);
  root.expect_map();
  if (root.has("sensor_type") && root.child("sensor_type").as_string() != "camera") {
    root.child("sensor_type").fail("expected 'camera'");
  }
  const std::string model = root.child("camera_model").as_string();
  const std::vector<double> intr = root.child("intrinsics").as_double_list();
  const YamlNode dist_node = root.child("distortion_model");
  std::string dist_model = dist_node.as_string();
  // EuRoC spells Kalibr's radtan "radial-tangential"; TUM-VI's EuRoC-layout files use equidistant.
  if (dist_model == "radial-tangential") dist_model = "radtan";
  const std::vector<double> dist = root.child("distortion_coefficients").as_double_list();
  const YamlNode res = root.child("resolution");
  const std::vector<int> wh = res.as_int_list();
  if (wh.size() != 2) res.fail("expected [width, height], got " + std::to_string(wh.size()) + " values");
  const YamlNode tbs = root.child("T_BS");
  const Transform T_imu_cam = checked_rigid_transform(tbs.as_matrix4(), tbs);
  try {
    Camera cam = Camera::from_kalibr(model, intr, dist_model, dist, wh[0], wh[1]);
    return RigCamera{label, std::move(cam), T_imu_cam.inverse(Eigen::Isometry), 0.0, {},
                     "/" + label + "/image_raw", std::nullopt};
  } catch (const std::invalid_argument& e) {
    root.fail(e.what());
  }
}

Rig load_euroc_rig(const std::filesystem::path& dataset) {
  const std::filesystem::path mav0 = resolve_mav0(dataset);
  Rig rig;
  for (int k = 0;; ++k) {
    const std::string label = "cam" + std::to_string(k);
    const std::filesystem::path yaml = mav0 / label / "sensor.yaml";
    if (!std::filesystem::exists(mav0 / label)) break;
    rig.cameras.push_back(load_euroc_camera(yaml, label));
  }
  if (rig.cameras.empty()) throw InputError((mav0 / "cam0").string() + ": no camera folder found");
  // EuRoC has no cam_overlaps; a stereo pair overlaps by construction of the dataset.
  if (rig.cameras.size() == 2) {
    rig.cameras[0].overlaps = {1};
    rig.cameras[1].overlaps = {0};
  }
  return rig;
}

ImuNoise load_euroc_imu(const std::filesystem::path& dataset) {
  const std::filesystem::path file = resolve_mav0(dataset) / "imu0" / "sensor.yaml";
  const YamlNode root = load_yaml_file(file);
  ImuNoise imu = parse_imu_noise_fields(root, "rate_hz");
  return imu;
}

}  // namespace sb
