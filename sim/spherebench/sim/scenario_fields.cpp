#include "spherebench/sim/scenario_fields.h"

#include "spherebench/core/io/number_text.h"

namespace sb::sim::fields {

bool as_bool(const YamlNode& n) {
  if (n.raw().IsScalar()) {
    const std::string& s = n.raw().Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  n.fail("expected true or false, got " + n.shown());
}

std::uint64_t as_uint64(const YamlNode& n) {
  if (n.raw().IsScalar()) {
    if (const std::optional<std::uint64_t> v = parse_integer<std::uint64_t>(n.raw().Scalar())) return *v;
  }
  n.fail("expected a non-negative integer below 2^64, got " + n.shown());
}

double positive(const YamlNode& n, const char* unit) {
  const double v = n.as_double();
  if (!(v > 0.0)) n.fail(std::string("expected a value > 0 ") + unit + ", got " + n.shown());
  return v;
}

double non_negative(const YamlNode& n, const char* unit) {
  const double v = n.as_double();
  if (!(v >= 0.0)) n.fail(std::string("expected a value >= 0 ") + unit + ", got " + n.shown());
  return v;
}

YamlNode list_item(const YamlNode& list, std::size_t i) {
  return YamlNode(list.raw()[i], list.source(), list.path() + "[" + std::to_string(i) + "]");
}

std::vector<YamlNode> map_items(const YamlNode& list, const std::string& shape,
                                std::initializer_list<std::string_view> keys) {
  if (!list.raw().IsSequence()) list.fail("expected a list of " + shape + ", got " + list.shown());
  std::vector<YamlNode> items;
  items.reserve(list.raw().size());
  for (std::size_t i = 0; i < list.raw().size(); ++i) {
    YamlNode item = list_item(list, i);
    item.expect_map();
    item.open_section(keys);
    items.push_back(std::move(item));
  }
  return items;
}

std::vector<double> increasing_times_s(const YamlNode& n) {
  if (!n.raw().IsSequence()) n.fail("expected a list of times in seconds, e.g. [1.5, 4.0], got " + n.shown());
  std::vector<double> out;
  for (std::size_t i = 0; i < n.raw().size(); ++i) {
    const YamlNode e = list_item(n, i);
    const double t = non_negative(e, "seconds");
    if (!out.empty() && !(t > out.back())) {
      e.fail("expected strictly increasing times (greater than " + format_shortest(out.back()) + "), got " +
             e.shown());
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace sb::sim::fields
