// Strict, context-carrying access to YAML documents (yaml-cpp stays behind this header and its
// source). Every failure is an InputError "<file>: <path>: <what was expected>", e.g.
// "rigs/x.yaml: cam1: intrinsics[2]: expected a number, got 'abc'".
//
// parse_yaml tolerates an OpenCV "%YAML:1.0" first line (which yaml-cpp rejects) by blanking it.
// Numbers are parsed by number_text.h (decimal, exact; no hexadecimal).
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "spherebench/core/common/error.h"
#include "spherebench/core/common/types.h"

namespace sb {

std::string read_text_file(const std::filesystem::path& file);

// A node together with where it came from, for error messages.
class YamlNode {
 public:
  YamlNode(YAML::Node node, std::string source, std::string path)
      : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

  const YAML::Node& raw() const { return node_; }
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }

  bool has(std::string_view key) const;
  YamlNode child(std::string_view key) const;  // required
  bool is_map() const { return node_.IsMap(); }
  // Keys of a map, in document order.
  std::vector<std::string> keys() const;
  // Error for keys not in `allowed`.
  void expect_only_keys(std::initializer_list<std::string_view> allowed) const;
  void expect_map() const;
  // A config section: false for a null node (an empty "section:"); otherwise a mapping whose keys
  // are all in `allowed`, none twice (yaml-cpp itself accepts duplicates), then true.
  bool open_section(std::initializer_list<std::string_view> allowed) const;

  double as_double() const;
  // A finite number > 0.
  double as_positive_double() const;
  int as_int() const;
  // An integer in [lo, hi]; fails "expected an integer in [lo, hi], got …".
  int as_int_in(int lo, int hi) const;
  std::string as_string() const;
  std::vector<double> as_double_list() const;
  std::vector<int> as_int_list() const;
  // A 4x4 matrix as 4 rows of 4 numbers (Kalibr), or an OpenCV-style map {rows, cols, data}.
  Mat4 as_matrix4() const;

  [[noreturn]] void fail(std::string_view what) const;
  // How the value looks, for messages: 'text' for a scalar, else "a list", "a mapping", "nothing".
  std::string shown() const;

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
};

// Parses YAML text; `source` (usually the file path) names it in messages.
YamlNode parse_yaml(const std::string& text, const std::string& source);
YamlNode load_yaml_file(const std::filesystem::path& file);

// Checks that the top-left 3x3 block is a rotation (‖RᵀR − I‖∞ < 1e-6, det > 0) and the last row
// is [0 0 0 1]; fails on `node` otherwise. The tolerance admits published calibrations printed
// with 9 digits (HILTI 2022: 9e-10) while rejecting real mistakes.
Transform checked_rigid_transform(const Mat4& T, const YamlNode& node);

}  // namespace sb
