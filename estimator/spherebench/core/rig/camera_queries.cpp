#include "spherebench/core/rig/camera_queries.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"

namespace sb {
namespace {

std::string exact(double v) { return format_significant(v, 17); }

std::string where(std::string_view source, std::size_t line_no) {
  return std::string(source) + " line " + std::to_string(line_no);
}

const RigCamera& find_camera(const Rig& rig, const std::string& token, const std::string& at) {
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
  throw InputError(at + ": unknown camera '" + token + "', expected 0…" + std::to_string(rig.cameras.size() - 1) +
                   " or cam0…");
}

// Reads "CAM v1 … vn" lines (n = `n_values`); calls fn(camera, values) for each.
template <typename Fn>
void for_each_line(const Rig& rig, std::istream& in, std::string_view source, int n_values, const char* layout,
                   Fn fn) {
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string at = where(source, line_no);
    std::istringstream ls(line);
    std::string cam;
    ls >> cam;
    std::vector<double> v;
    std::string tok;
    while (ls >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() + tok.size() || !std::isfinite(x)) {
        throw InputError(at + ": '" + tok + "' is not a finite number, expected '" + layout + "'");
      }
      v.push_back(x);
    }
    if (static_cast<int>(v.size()) != n_values) {
      throw InputError(at + ": expected '" + layout + "', got '" + line + "'");
    }
    fn(find_camera(rig, cam, at), v);
  }
}

}  // namespace

void project_point_lines(const Rig& rig, std::istream& in, std::string_view source, std::ostream& out) {
  for_each_line(rig, in, source, 3, "CAM X Y Z", [&](const RigCamera& rc, const std::vector<double>& v) {
    Vec2 uv;
    if (rc.camera.project_to_image(Vec3(v[0], v[1], v[2]), &uv)) {
      out << exact(uv.x()) << " " << exact(uv.y()) << " 1\n";
    } else {
      out << "nan nan 0\n";
    }
  });
}

void unproject_pixel_lines(const Rig& rig, std::istream& in, std::string_view source, std::ostream& out) {
  for_each_line(rig, in, source, 2, "CAM U V", [&](const RigCamera& rc, const std::vector<double>& v) {
    Vec3 b;
    if (rc.camera.unproject_from_image(Vec2(v[0], v[1]), &b)) {
      out << exact(b.x()) << " " << exact(b.y()) << " " << exact(b.z()) << " 1\n";
    } else {
      out << "nan nan nan 0\n";
    }
  });
}

}  // namespace sb
