// The YAML scalars SphereBench writes read back, through the real YAML parser, as what was written.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/core/io/yaml_writer.h"

namespace sb {
namespace {

TEST(YamlWriter, QuotedStringsReadBackWithQuotesBackslashesAndControlCharacters) {
  const std::string text = "the \"gate\" rejected 30 %\tof C:\\x\nsecond line\r";
  const YamlNode doc = parse_yaml("s: " + yaml_quoted(text) + "\n", "written.yaml");
  EXPECT_EQ(doc.child("s").as_string(), text);
}

TEST(YamlWriter, NumbersReadBackExactlyAndNonFiniteAsYamlSpecialValues) {
  const double v = 0.1 + 0.2;
  const YamlNode doc = parse_yaml("a: " + yaml_number(v) + "\nb: " + yaml_number(std::nan("")) + "\nc: " +
                                      yaml_number(-std::numeric_limits<double>::infinity()) + "\n",
                                  "written.yaml");
  EXPECT_EQ(doc.child("a").as_double(), v);
  EXPECT_TRUE(std::isnan(doc.child("b").raw().as<double>()));
  EXPECT_EQ(yaml_number(-std::numeric_limits<double>::infinity()), "-.inf");
  EXPECT_EQ(doc.child("c").raw().as<double>(), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace sb
