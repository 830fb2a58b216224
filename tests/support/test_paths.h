// Paths the tests read: the committed rigs/ and the read-only ../shared/ folder (absent outside the
// development and CI machines; tests that need it skip with a message saying so).
#pragma once

#include <filesystem>
#include <string>

namespace sb::test {

inline std::filesystem::path rigs_dir() { return SPHEREBENCH_RIGS_DIR; }
inline std::filesystem::path shared_dir() { return SPHEREBENCH_SHARED_DIR; }
inline bool shared_available() { return std::filesystem::is_directory(shared_dir() / "data"); }
inline std::string shared_missing_message() {
  return "skipped: ../shared/ not found at " + shared_dir().string() +
         " (it holds the real EuRoC/TUM-VI data these tests read)";
}

}  // namespace sb::test
