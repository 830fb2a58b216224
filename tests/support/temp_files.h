// Per-test temporary files: paths unique to the running test, and whole-file text writing and
// reading.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sb::test {

// A path under ::testing::TempDir() that is unique to the running test (suite, name and parameter),
// so that tests never share files, also when run in parallel by CTest.
inline std::filesystem::path temp_path(const std::string& file_name) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string tag = std::string("sb_") + info->test_suite_name() + "_" + info->name();
  for (char& c : tag) {
    if (c == '/') c = '_';
  }
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / tag;
  std::filesystem::create_directories(dir);
  return dir / file_name;
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Two files with the same text, compared as a whole and reported by their first differing line:
// EXPECT_EQ on megabytes of text would print an edit-distance diff that takes gigabytes.
inline void expect_same_text(const std::filesystem::path& a, const std::filesystem::path& b) {
  const std::string x = read_text(a), y = read_text(b);
  const auto at = std::mismatch(x.begin(), x.end(), y.begin(), y.end());
  const long line = std::count(x.begin(), at.first, '\n') + 1;
  EXPECT_TRUE(x == y) << a << " and " << b << " differ from line " << line << " (" << x.size() << " vs " << y.size()
                      << " bytes)";
  EXPECT_FALSE(x.empty()) << a;
}

}  // namespace sb::test
