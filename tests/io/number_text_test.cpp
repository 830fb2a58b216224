// The one trim, number parser and formatter family of the readers and writers
// (spherebench/core/io/number_text.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "spherebench/core/io/number_text.h"
#include "rig/rig_test_util.h"

namespace sb {
namespace {

TEST(NumberText, TrimRemovesSpacesTabsCrAndLfAtBothEndsOnly) {
  EXPECT_EQ(trim_blanks(" \t 1.5 x\r\n"), "1.5 x");
  EXPECT_EQ(trim_blanks("\r\n\t "), "");
  EXPECT_EQ(trim_blanks("a"), "a");
}

TEST(NumberText, DoublesParseExactlyWithAnOptionalPlus) {
  EXPECT_TRUE(test::same_bits(*parse_double("0.1"), 0.1));
  EXPECT_TRUE(test::same_bits(*parse_double("-0"), -0.0));
  EXPECT_EQ(*parse_double("+2.5"), 2.5);
  EXPECT_EQ(*parse_double(".5"), 0.5);
  EXPECT_EQ(*parse_double("1e3"), 1000.0);
  EXPECT_EQ(*parse_double("4.9406564584124654e-324"), std::numeric_limits<double>::denorm_min());
}

TEST(NumberText, NonFiniteDoublesParseForTheCallerToJudge) {
  EXPECT_TRUE(std::isnan(*parse_double("nan")));
  EXPECT_TRUE(std::isnan(*parse_double("-nan")));
  EXPECT_EQ(*parse_double("inf"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(*parse_double("-inf"), -std::numeric_limits<double>::infinity());
}

TEST(NumberText, AnythingButOneWholeDecimalNumberIsNoDouble) {
  for (const char* bad : {"", "+", "+-1", "++1", "1.5x", " 1", "1 ", "0x10", "1,5", "abc", "1e400", "--1"}) {
    EXPECT_FALSE(parse_double(bad).has_value()) << "'" << bad << "'";
  }
}

TEST(NumberText, IntegersParseInRangeOnly) {
  EXPECT_EQ(*parse_integer<int>("-7"), -7);
  EXPECT_EQ(*parse_integer<int>("+7"), 7);
  EXPECT_EQ(*parse_integer<std::int64_t>("1403715273262142976"), 1403715273262142976LL);
  EXPECT_EQ(*parse_integer<std::uint64_t>("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  for (const char* bad : {"", "+", "+-1", "1.0", "1e3", "2147483648", "x1", "1 "}) {
    EXPECT_FALSE(parse_integer<int>(bad).has_value()) << "'" << bad << "'";
  }
  EXPECT_FALSE(parse_integer<std::uint64_t>("-0").has_value());
  EXPECT_FALSE(parse_integer<std::uint64_t>("-1").has_value());
  EXPECT_FALSE(parse_integer<std::uint64_t>("18446744073709551616").has_value());
}

TEST(NumberText, ShortestFormattingReadsBackBitForBit) {
  for (const double v : {0.1, 0.1 + 0.2, -0.0, 1e-300, 1.7976931348623157e308, 4.9406564584124654e-324, 1.0,
                         1403715273.262143}) {
    const std::string s = format_shortest(v);
    EXPECT_TRUE(test::same_bits(*parse_double(s), v)) << s;
  }
  EXPECT_EQ(format_shortest(0.1), "0.1");
  EXPECT_EQ(format_shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_shortest(1.0), "1");
  std::string s = "t=";
  append_integer(s, -1403715273262142976LL);
  append_shortest(s, 2.5);
  EXPECT_EQ(s, "t=-14037152732621429762.5");
}

TEST(NumberText, NanosecondsPrintAsExactSeconds) {
  EXPECT_EQ(format_seconds_exact(1403636579763555584LL), "1403636579.763555584");
  EXPECT_EQ(format_seconds_exact(5), "0.000000005");
  EXPECT_EQ(format_seconds_exact(-1500000000), "-1.500000000");
  EXPECT_EQ(format_seconds_exact(std::numeric_limits<TimeNs>::min()), "-9223372036.854775808");
}

}  // namespace
}  // namespace sb

TEST(NumberText, SignificantFormattingRoundsLikePrintf) {
  EXPECT_EQ(sb::format_significant(0.0123456, 3), "0.0123");
  EXPECT_EQ(sb::format_significant(12345.0, 3), "1.23e+04");
  EXPECT_EQ(sb::format_significant(2.5, 10), "2.5");
  // Out-of-range digit counts are clamped, never passed to printf as is.
  EXPECT_EQ(sb::format_significant(0.123, 0), "0.1");
  // Seventeen digits read back bit for bit.
  const double v = 0.1 + 0.2;
  EXPECT_EQ(*sb::parse_double(sb::format_significant(v, 40)), v);
}
