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

// Every byte below 0x20 (NUL included), DEL, and UTF-8 text: the control bytes are escaped as \xNN
// and come back as the same bytes; UTF-8 is written as it is.
TEST(YamlWriter, QuotedStringsReadBackEveryControlByteAndUtf8) {
  std::string text;
  for (int b = 0; b < 0x20; ++b) text += static_cast<char>(b);
  text += "\x7f/kamera/b\xc3\xbcro";
  const std::string quoted = yaml_quoted(text);
  EXPECT_EQ(quoted.find('\0'), std::string::npos);
  const YamlNode doc = parse_yaml("s: " + quoted + "\n", "written.yaml");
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

// A sequence used as a mapping key is legal YAML but names no field: the reader refuses it with
// the file and the section named (it escaped as a yaml-cpp conversion error before; found by
// fuzz_scenario).
TEST(YamlReader, ASequenceUsedAsAKeyIsRefusedNamingTheFileAndSection) {
  const YamlNode doc = parse_yaml("render:\n  [0.04, 0.2]: 1\n", "scenario.yaml");
  try {
    doc.child("render").open_section({"width_px"});
    FAIL() << "accepted a sequence as a key";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenario.yaml: render: a key that is a sequence or a map"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace sb
