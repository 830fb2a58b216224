// Field readers shared by the scenario's sections (scenario.cpp, camera_effects.cpp, faults.cpp):
// each reads one YAML value strictly and fails with the node's "<file>: <path>: expected …".
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "spherebench/core/io/yaml_reader.h"

namespace sb::sim::fields {

bool as_bool(const YamlNode& n);
std::uint64_t as_uint64(const YamlNode& n);
double positive(const YamlNode& n, const char* unit);
double non_negative(const YamlNode& n, const char* unit);
// Element i of a sequence node, with "[i]" appended to its path.
YamlNode list_item(const YamlNode& list, std::size_t i);
// The items of a list of maps, each checked to be a map whose keys are among `keys`; `shape` shows
// one item in the error when `list` is not a list (e.g. "{at_s, duration_s}").
std::vector<YamlNode> map_items(const YamlNode& list, const std::string& shape,
                                std::initializer_list<std::string_view> keys);
// A list of times in seconds ≥ 0, strictly increasing ("at_s: [1.5, 4.0]").
std::vector<double> increasing_times_s(const YamlNode& n);
// A scalar (the value of every camera) or a list of one value per rig camera; `read` reads one
// element (and validates it).
template <typename Read>
auto per_camera(const YamlNode& n, std::size_t n_cameras, Read read) -> std::vector<decltype(read(n))> {
  std::vector<decltype(read(n))> out;
  if (n.raw().IsSequence()) {
    if (n.raw().size() != n_cameras) {
      n.fail("expected one value, or a list of one value per rig camera (" + std::to_string(n_cameras) +
             "), got a list of " + std::to_string(n.raw().size()));
    }
    for (std::size_t i = 0; i < n_cameras; ++i) out.push_back(read(list_item(n, i)));
  } else {
    out.assign(n_cameras, read(n));
  }
  return out;
}

}  // namespace sb::sim::fields
