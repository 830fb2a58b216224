// Small helpers shared by the camera models: the focal/principal-point stage common to every model
// (u = fx·mx + cx, v = fy·my + cy) and parameter validation with messages that name the field.
//
// Models are constructed from Kalibr-ordered parameter lists; a bad list throws
// std::invalid_argument whose text names the parameter ("intrinsics[1] (fu)") and what was
// expected. The rig loader prefixes the file and camera.
#pragma once

#include <cmath>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "spherebench/core/common/types.h"

namespace sb {

// Focal lengths and principal point (px). The reciprocals are kept so that lifting a pixel costs
// two multiplications instead of two divisions (a 1-ulp difference from dividing).
class FocalCenter {
 public:
  FocalCenter() = default;
  FocalCenter(double fx, double fy, double cx, double cy)
      : fx_(fx), fy_(fy), cx_(cx), cy_(cy), inv_fx_(1.0 / fx), inv_fy_(1.0 / fy) {}

  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

  Vec2 to_pixel(const Vec2& m) const { return Vec2(fx_ * m.x() + cx_, fy_ * m.y() + cy_); }
  Vec2 to_model_plane(const Vec2& uv) const {
    return Vec2((uv.x() - cx_) * inv_fx_, (uv.y() - cy_) * inv_fy_);
  }

 private:
  double fx_ = 1.0, fy_ = 1.0, cx_ = 0.0, cy_ = 0.0, inv_fx_ = 1.0, inv_fy_ = 1.0;
};

namespace params {

inline std::string describe(std::string_view list, std::size_t index, std::string_view name) {
  std::ostringstream os;
  os << list << "[" << index << "] (" << name << ")";
  return os.str();
}

inline void expect_count(std::string_view list, std::span<const double> values, std::size_t expected,
                         std::string_view model, std::string_view names) {
  if (values.size() != expected) {
    std::ostringstream os;
    os << list << ": model '" << model << "' expects " << expected << " values [" << names
       << "], got " << values.size();
    throw std::invalid_argument(os.str());
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream os;
      os << list << "[" << i << "] must be a finite number, got " << values[i];
      throw std::invalid_argument(os.str());
    }
  }
}

inline void expect_positive(double value, std::string_view list, std::size_t index,
                            std::string_view name) {
  if (!(value > 0.0)) {
    std::ostringstream os;
    os << describe(list, index, name) << " must be > 0, got " << value;
    throw std::invalid_argument(os.str());
  }
}

inline void expect_range(double value, double lo, double hi, bool hi_open, std::string_view list,
                         std::size_t index, std::string_view name) {
  if (!(value >= lo && (hi_open ? value < hi : value <= hi))) {
    std::ostringstream os;
    os << describe(list, index, name) << " must be in [" << lo << ", " << hi << (hi_open ? ")" : "]")
       << ", got " << value;
    throw std::invalid_argument(os.str());
  }
}

// Reads [fu fv pu pv] starting at `offset` of a Kalibr intrinsics list.
inline FocalCenter focal_center(std::span<const double> intrinsics, std::size_t offset) {
  expect_positive(intrinsics[offset + 0], "intrinsics", offset + 0, "fu");
  expect_positive(intrinsics[offset + 1], "intrinsics", offset + 1, "fv");
  return FocalCenter(intrinsics[offset + 0], intrinsics[offset + 1], intrinsics[offset + 2],
                     intrinsics[offset + 3]);
}

}  // namespace params
}  // namespace sb
