#include "spherebench/core/rig/rig_summary.h"

#include <cstdio>
#include <numbers>
#include <ostream>
#include <vector>

#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/core/io/number_text.h"

namespace sb {
namespace {

std::string exact(double v) { return format_significant(v, 17); }

std::string rounded(double v) { return format_significant(v, 10); }

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

std::string list(const std::vector<double>& v, std::string (*format)(double)) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ", ";
    s += format(v[i]);
  }
  s += "]";
  return s;
}

std::string triple(const Vec3& v) { return list({v.x(), v.y(), v.z()}, exact); }

void write_camera_yaml(const RigCamera& rc, std::ostream& out) {
  const Camera& c = rc.camera;
  const FieldOfView& f = c.fov();
  const Transform T = rc.T_imu_cam();
  const Eigen::Quaterniond q(T.rotation());
  out << "  - label: " << rc.label << "\n"
      << "    model: " << c.model_name() << "\n"
      << "    resolution: [" << c.width_px() << ", " << c.height_px() << "]\n"
      << "    intrinsics: " << list(c.intrinsics(), exact) << "\n"
      << "    distortion_coeffs: " << list(c.distortion(), exact) << "\n"
      << "    fov_max_half_angle_deg: " << exact(deg(f.max_half_angle_rad)) << "\n"
      << "    fov_min_half_angle_deg: " << exact(deg(f.min_half_angle_rad)) << "\n"
      << "    fov_horizontal_deg: " << exact(deg(f.horizontal_rad)) << "\n"
      << "    fov_vertical_deg: " << exact(deg(f.vertical_rad)) << "\n"
      << "    model_max_angle_deg: " << exact(deg(f.model_max_angle_rad)) << "\n"
      << "    p_imu_cam_m: " << triple(T.translation()) << "\n"
      << "    q_imu_cam_wxyz: [" << exact(q.w()) << ", " << exact(q.x()) << ", " << exact(q.y()) << ", "
      << exact(q.z()) << "]\n"
      << "    optical_axis_imu: " << triple(T.rotation() * Vec3::UnitZ()) << "\n"
      << "    timeshift_cam_imu_s: " << exact(rc.timeshift_cam_imu_s) << "\n";
}

void write_camera_text(const RigCamera& rc, std::ostream& out) {
  const Camera& c = rc.camera;
  const FieldOfView& f = c.fov();
  const Transform T = rc.T_imu_cam();
  const Vec3 axis = T.rotation() * Vec3::UnitZ();
  const Eigen::Quaterniond q(T.rotation());
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%s: %s %dx%d\n"
                "  field of view: rays up to %.2f deg off-axis reach the image, all rays within "
                "%.2f deg do; horizontal %.2f deg, vertical %.2f deg; model domain %.2f deg "
                "off-axis\n"
                "  position in body: (%.4f, %.4f, %.4f) m, optical axis in body: (%.4f, %.4f, %.4f)\n"
                "  q_imu_cam (w x y z): (%.6f, %.6f, %.6f, %.6f), timeshift %.6g s\n",
                rc.label.c_str(), std::string(c.model_name()).c_str(), c.width_px(), c.height_px(),
                deg(f.max_half_angle_rad), deg(f.min_half_angle_rad), deg(f.horizontal_rad),
                deg(f.vertical_rad), deg(f.model_max_angle_rad), T.translation().x(), T.translation().y(),
                T.translation().z(), axis.x(), axis.y(), axis.z(), q.w(), q.x(), q.y(), q.z(),
                rc.timeshift_cam_imu_s);
  out << buf << "  intrinsics " << list(c.intrinsics(), rounded) << ", distortion "
      << list(c.distortion(), rounded) << "\n";
}

}  // namespace

void write_rig_summary(const Rig& rig, const std::string& source, RigSummaryFormat format, std::ostream& out) {
  if (format == RigSummaryFormat::yaml) {
    out << "rig: " << source << "\ncameras:\n";
    for (const RigCamera& rc : rig.cameras) write_camera_yaml(rc, out);
  } else {
    out << "rig " << source << ": " << rig.cameras.size() << " camera(s); body frame = IMU\n";
    for (const RigCamera& rc : rig.cameras) write_camera_text(rc, out);
  }
}

void write_rig_preset_list(const std::filesystem::path& rigs_dir, std::ostream& out) {
  for (const std::string& name : rig_preset_names()) {
    out << name << "  " << rig_preset_camchain(rigs_dir, name).string() << "\n";
  }
}

}  // namespace sb
