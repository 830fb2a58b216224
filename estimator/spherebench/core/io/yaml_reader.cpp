#include "spherebench/core/io/yaml_reader.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "spherebench/core/io/number_text.h"

namespace sb {
namespace {
std::string scalar_text(const YAML::Node& n);
}  // namespace

std::string read_text_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw InputError(file.string() + ": file not found");
  }
  if (std::filesystem::is_directory(file, ec)) {
    throw InputError(file.string() + ": expected a file, found a directory");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file for reading");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string YamlNode::shown() const { return scalar_text(node_); }

YamlNode parse_yaml(const std::string& text, const std::string& source) {
  std::string body = text;
  if (body.rfind("%YAML:", 0) == 0) {
    // OpenCV FileStorage header; keep the line count so yaml-cpp's line numbers stay right.
    body.replace(0, body.find('\n') == std::string::npos ? body.size() : body.find('\n'), "");
  }
  try {
    YAML::Node root = YAML::Load(body);
    return YamlNode(root, source, "");
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source << ": malformed YAML at line " << e.mark.line + 1 << ", column "
       << e.mark.column + 1 << ": " << e.msg;
    throw InputError(os.str());
  }
}

YamlNode load_yaml_file(const std::filesystem::path& file) {
  return parse_yaml(read_text_file(file), file.string());
}

void YamlNode::fail(std::string_view what) const {
  std::ostringstream os;
  os << source_ << ": ";
  if (!path_.empty()) os << path_ << ": ";
  os << what;
  throw InputError(os.str());
}

void YamlNode::expect_map() const {
  if (!node_.IsMap()) fail(path_.empty() ? "expected a YAML mapping at the top level" : "expected a mapping");
}

bool YamlNode::has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined();
}

YamlNode YamlNode::child(std::string_view key) const {
  expect_map();
  const std::string k(key);
  const std::string child_path = path_.empty() ? k : path_ + "." + k;
  const YAML::Node c = node_[k];
  if (!c.IsDefined()) {
    std::ostringstream os;
    os << source_ << ": ";
    if (!path_.empty()) os << path_ << ": ";
    os << "missing required field '" << k << "'";
    throw InputError(os.str());
  }
  return YamlNode(c, source_, child_path);
}

std::vector<std::string> YamlNode::keys() const {
  expect_map();
  std::vector<std::string> out;
  for (const auto& kv : node_) {
    // A complex key (a sequence or a map used as a key, legal YAML) names no field.
    if (!kv.first.IsScalar()) fail("a key that is a sequence or a map (expected field names)");
    out.push_back(kv.first.Scalar());
  }
  return out;
}

void YamlNode::expect_only_keys(std::initializer_list<std::string_view> allowed) const {
  for (const std::string& k : keys()) {
    bool ok = false;
    for (std::string_view a : allowed) ok = ok || (a == k);
    if (!ok) {
      std::ostringstream os;
      os << "unknown field '" << k << "', expected one of:";
      for (std::string_view a : allowed) os << " " << a;
      fail(os.str());
    }
  }
}

bool YamlNode::open_section(std::initializer_list<std::string_view> allowed) const {
  if (node_.IsNull()) return false;
  expect_map();
  expect_only_keys(allowed);
  std::set<std::string> seen;
  for (const std::string& k : keys()) {
    if (!seen.insert(k).second) fail("duplicate field '" + k + "' (expected each key once)");
  }
  return true;
}

namespace {

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

double YamlNode::as_double() const {
  const std::optional<double> v = node_.IsScalar() ? parse_double(node_.Scalar()) : std::nullopt;
  if (!v) fail("expected a number, got " + scalar_text(node_));
  if (!std::isfinite(*v)) fail("expected a finite number, got " + scalar_text(node_));
  return *v;
}

double YamlNode::as_positive_double() const {
  const double v = as_double();
  if (!(v > 0.0)) fail("expected a value > 0, got " + scalar_text(node_));
  return v;
}

int YamlNode::as_int() const {
  const double v = as_double();
  if (v != std::floor(v) || std::abs(v) > 2147483647.0) {
    fail("expected an integer, got " + scalar_text(node_));
  }
  return static_cast<int>(v);
}

int YamlNode::as_int_in(int lo, int hi) const {
  const int v = as_int();
  if (v < lo || v > hi) {
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + shown());
  }
  return v;
}

std::string YamlNode::as_string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + scalar_text(node_));
  return node_.Scalar();
}

std::vector<double> YamlNode::as_double_list() const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + scalar_text(node_));
  std::vector<double> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(YamlNode(node_[i], source_, path_ + "[" + std::to_string(i) + "]").as_double());
  }
  return out;
}

std::vector<int> YamlNode::as_int_list() const {
  if (!node_.IsSequence()) fail("expected a list of integers, got " + scalar_text(node_));
  std::vector<int> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(YamlNode(node_[i], source_, path_ + "[" + std::to_string(i) + "]").as_int());
  }
  return out;
}

Mat4 YamlNode::as_matrix4() const {
  Mat4 T;
  if (node_.IsMap()) {  // OpenCV / EuRoC {rows, cols, data}
    const int rows = child("rows").as_int();
    const int cols = child("cols").as_int();
    if (rows != 4 || cols != 4) fail("expected a 4x4 matrix (rows: 4, cols: 4)");
    const std::vector<double> data = child("data").as_double_list();
    if (data.size() != 16) fail("expected 16 values in data (row-major 4x4), got " + std::to_string(data.size()));
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = data[4 * r + c];
    return T;
  }
  if (!node_.IsSequence() || node_.size() != 4) {
    fail("expected a 4x4 matrix as a list of 4 rows of 4 numbers");
  }
  for (int r = 0; r < 4; ++r) {
    const YamlNode row(node_[r], source_, path_ + "[" + std::to_string(r) + "]");
    const std::vector<double> values = row.as_double_list();
    if (values.size() != 4) row.fail("expected a row of 4 numbers, got " + std::to_string(values.size()));
    for (int c = 0; c < 4; ++c) T(r, c) = values[c];
  }
  return T;
}

Transform checked_rigid_transform(const Mat4& T, const YamlNode& node) {
  constexpr double kOrthoTol = 1e-6;
  if (T.row(3) != Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)) {
    node.fail("expected the last row to be [0, 0, 0, 1]");
  }
  const Mat3 R = T.topLeftCorner<3, 3>();
  const double err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(err < kOrthoTol)) {
    std::ostringstream os;
    os << "rotation is not orthonormal: max |RᵀR − I| = " << err << ", expected < " << kOrthoTol;
    node.fail(os.str());
  }
  if (!(R.determinant() > 0.0)) node.fail("rotation has determinant < 0 (a reflection), expected +1");
  Transform out;
  out.matrix() = T;
  return out;
}

}  // namespace sb
