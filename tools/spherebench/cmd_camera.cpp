// spherebench camera: inspect a rig, project and unproject points (for checking calibrations and
// for scripts). Numbers are printed with %.17g so that scripts get the library's exact doubles.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/data_dirs.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"

namespace sb::cli {
namespace {

constexpr const char* kUsage =
    "usage: spherebench camera <info|project|unproject|list> [RIG] [options]\n"
    "\n"
    "RIG is a Kalibr camchain(-imucam) YAML file or a preset name (see 'camera list').\n"
    "\n"
    "  info RIG [--yaml]   each camera's model, resolution, intrinsics, field of view and pose\n"
    "                      in the body (IMU) frame; --yaml prints the same as YAML\n"
    "  project RIG         reads lines 'CAM X Y Z' (point in camera CAM's frame, metres) from\n"
    "                      stdin and prints 'U V VALID' per line\n"
    "  unproject RIG       reads lines 'CAM U V' (pixel) from stdin and prints 'BX BY BZ VALID'\n"
    "                      (unit bearing in the camera frame)\n"
    "  list                the rig presets shipped in rigs/\n"
    "\n"
    "CAM is a camera index (0, 1, …) or label (cam0, …). VALID is 1 when the model's domain holds\n"
    "and the pixel lies in the image, [0, w-1] x [0, h-1] with pixel centres at integers; when it\n"
    "is 0 the numbers are nan. Numbers are printed with %.17g. Empty lines and lines starting\n"
    "with '#' are skipped. A malformed line stops the command with an error naming its number.\n";

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

const RigCamera& find_camera(const Rig& rig, const std::string& token, std::size_t line_no) {
  for (const RigCamera& c : rig.cameras) {
    if (c.label == token) return c;
  }
  std::size_t pos = 0;
  try {
    const long idx = std::stol(token, &pos);
    if (pos == token.size() && idx >= 0 && idx < static_cast<long>(rig.cameras.size())) {
      return rig.cameras[static_cast<std::size_t>(idx)];
    }
  } catch (const std::exception&) {
  }
  throw InputError("stdin line " + std::to_string(line_no) + ": unknown camera '" + token +
                   "', expected 0…" + std::to_string(rig.cameras.size() - 1) + " or cam0…");
}

// Reads "CAM a b [c]" lines; calls fn(camera, values) for each.
template <typename Fn>
void for_each_line(std::istream& in, const Rig& rig, int n_values, const char* layout, Fn fn) {
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    std::string cam;
    ls >> cam;
    std::vector<double> v;
    std::string tok;
    while (ls >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() + tok.size() || !std::isfinite(x)) {
        throw InputError("stdin line " + std::to_string(line_no) + ": '" + tok +
                         "' is not a finite number, expected '" + layout + "'");
      }
      v.push_back(x);
    }
    if (static_cast<int>(v.size()) != n_values) {
      throw InputError("stdin line " + std::to_string(line_no) + ": expected '" + layout + "', got '" +
                       line + "'");
    }
    fn(find_camera(rig, cam, line_no), v);
  }
}

void print_info(const Rig& rig, const std::string& source, bool yaml, std::ostream& out) {
  if (yaml) out << "rig: " << source << "\ncameras:\n";
  else out << "rig " << source << ": " << rig.cameras.size() << " camera(s); body frame = IMU\n";
  for (const RigCamera& rc : rig.cameras) {
    const Camera& c = rc.camera;
    const FieldOfView& f = c.fov();
    const Transform T = rc.T_imu_cam();
    const Vec3 axis = T.rotation() * Vec3::UnitZ();
    const Eigen::Quaterniond q(T.rotation());
    const std::vector<double> intr = c.intrinsics(), dist = c.distortion();
    // YAML carries exact doubles for scripts; the text form is for people.
    auto list = [yaml](const std::vector<double>& v) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) {
        char buf[64];
        std::snprintf(buf, sizeof(buf), "%.10g", v[i]);
        s += (i ? ", " : "") + (yaml ? fmt(v[i]) : std::string(buf));
      }
      return s + "]";
    };
    if (yaml) {
      out << "  - label: " << rc.label << "\n"
          << "    model: " << c.model_name() << "\n"
          << "    resolution: [" << c.width_px() << ", " << c.height_px() << "]\n"
          << "    intrinsics: " << list(intr) << "\n"
          << "    distortion_coeffs: " << list(dist) << "\n"
          << "    fov_max_half_angle_deg: " << fmt(deg(f.max_half_angle_rad)) << "\n"
          << "    fov_min_half_angle_deg: " << fmt(deg(f.min_half_angle_rad)) << "\n"
          << "    fov_horizontal_deg: " << fmt(deg(f.horizontal_rad)) << "\n"
          << "    fov_vertical_deg: " << fmt(deg(f.vertical_rad)) << "\n"
          << "    model_max_angle_deg: " << fmt(deg(f.model_max_angle_rad)) << "\n"
          << "    p_imu_cam_m: [" << fmt(T.translation().x()) << ", " << fmt(T.translation().y())
          << ", " << fmt(T.translation().z()) << "]\n"
          << "    q_imu_cam_wxyz: [" << fmt(q.w()) << ", " << fmt(q.x()) << ", " << fmt(q.y()) << ", "
          << fmt(q.z()) << "]\n"
          << "    optical_axis_imu: [" << fmt(axis.x()) << ", " << fmt(axis.y()) << ", "
          << fmt(axis.z()) << "]\n"
          << "    timeshift_cam_imu_s: " << fmt(rc.timeshift_cam_imu_s) << "\n";
      continue;
    }
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "%s: %s %dx%d\n"
                  "  field of view: rays up to %.2f deg off-axis reach the image, all rays within "
                  "%.2f deg do; horizontal %.2f deg, vertical %.2f deg; model domain %.2f deg "
                  "off-axis\n"
                  "  position in body: (%.4f, %.4f, %.4f) m, optical axis in body: (%.4f, %.4f, %.4f)\n"
                  "  q_imu_cam (w x y z): (%.6f, %.6f, %.6f, %.6f), timeshift %.6g s\n",
                  rc.label.c_str(), std::string(c.model_name()).c_str(), c.width_px(), c.height_px(),
                  deg(f.max_half_angle_rad), deg(f.min_half_angle_rad),
                  deg(f.horizontal_rad), deg(f.vertical_rad), deg(f.model_max_angle_rad),
                  T.translation().x(), T.translation().y(), T.translation().z(), axis.x(), axis.y(),
                  axis.z(), q.w(), q.x(), q.y(), q.z(), rc.timeshift_cam_imu_s);
    out << buf << "  intrinsics " << list(intr) << ", distortion " << list(dist) << "\n";
  }
}

}  // namespace

int run_camera(const std::vector<std::string>& args, Streams io) {
  if (args.empty()) {
    io.err << kUsage;
    return 2;
  }
  const std::string& sub = args[0];
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      io.out << kUsage;
      return 0;
    }
  }
  if (sub == "list") {
    for (const std::string& name : rig_preset_names()) {
      io.out << name << "  " << rig_preset_camchain(find_data_dirs().rigs, name).string() << "\n";
    }
    return 0;
  }
  if (sub != "info" && sub != "project" && sub != "unproject") {
    throw InputError("unknown subcommand 'camera " + sub + "', expected info, project, unproject or list");
  }
  if (args.size() < 2) throw InputError("'camera " + sub + "' needs a RIG argument (a file or preset name)");
  bool yaml = false;
  for (std::size_t i = 2; i < args.size(); ++i) {
    if (sub == "info" && args[i] == "--yaml") yaml = true;
    else throw InputError("unknown option '" + args[i] + "' for 'camera " + sub + "'");
  }
  const std::filesystem::path file = resolve_rig_argument(find_data_dirs().rigs, args[1]);
  const Rig rig = load_kalibr_camchain(file);
  if (sub == "info") {
    print_info(rig, file.string(), yaml, io.out);
    return 0;
  }
  const std::string nan = "nan";
  if (sub == "project") {
    for_each_line(io.in, rig, 3, "CAM X Y Z", [&](const RigCamera& rc, const std::vector<double>& v) {
      Vec2 uv;
      if (rc.camera.project_to_image(Vec3(v[0], v[1], v[2]), &uv)) {
        io.out << fmt(uv.x()) << " " << fmt(uv.y()) << " 1\n";
      } else {
        io.out << nan << " " << nan << " 0\n";
      }
    });
  } else {
    for_each_line(io.in, rig, 2, "CAM U V", [&](const RigCamera& rc, const std::vector<double>& v) {
      Vec3 b;
      if (rc.camera.unproject_from_image(Vec2(v[0], v[1]), &b)) {
        io.out << fmt(b.x()) << " " << fmt(b.y()) << " " << fmt(b.z()) << " 1\n";
      } else {
        io.out << nan << " " << nan << " " << nan << " 0\n";
      }
    });
  }
  return 0;
}

}  // namespace sb::cli
