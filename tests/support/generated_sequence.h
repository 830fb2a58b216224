// A sequence rendered by the real simulator for the tests that read one, generated once and
// shared by every test process that asks for the same scenario: CTest runs each test in its own
// process (in parallel with -j), so the first one generates under an exclusive file lock and
// marks the folder complete; the others wait for the lock and reuse it, whichever test program
// they are in. The folder name carries a hash of the scenario text and of the build's spherebench
// program (path, size, modification time): it links the same simulator library as the tests, so
// a rebuilt simulator never reuses a stale sequence.
#pragma once

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "spherebench/sim/scenario.h"
#include "spherebench/sim/sequence_generator.h"
#include "support/temp_files.h"

namespace sb::test {

// The shipped scenario `file` (scenarios/) with `key: value` replacements (the first occurrence
// of each key).
inline std::string edited_scenario(const std::string& file, const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::filesystem::path root = std::filesystem::path(SPHEREBENCH_RIGS_DIR).parent_path();
  std::string text = read_text(root / "scenarios" / file);
  for (const auto& [key, value] : edits) {
    const std::size_t at = text.find(key + ":");
    if (at == std::string::npos) {
      ADD_FAILURE() << file << " has no key " << key;
      continue;
    }
    const std::size_t end = text.find_first_of("#\n", at);
    text.replace(at, end - at, key + ": " + value + " ");
  }
  return text;
}

inline std::filesystem::path generated_sequence(const std::string& name, const std::string& scenario_text) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path program = SPHEREBENCH_BIN;
  std::ostringstream key;
  key << scenario_text << "|" << program.string() << "|" << fs::file_size(program, ec) << "|"
      << fs::last_write_time(program, ec).time_since_epoch().count();
  std::ostringstream tag;
  tag << std::hex << std::hash<std::string>{}(key.str());
  const fs::path base = fs::path(::testing::TempDir()) / ("sb_sequence_" + name + "_" + tag.str());
  fs::create_directories(base);
  const int lock = ::open((base / "lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0) {
    ADD_FAILURE() << "cannot lock " << (base / "lock");
    return base / "seq";
  }
  if (!fs::exists(base / "complete")) {
    fs::remove_all(base / "seq");
    write_text(base / "scenario.yaml", scenario_text);
    const fs::path root = fs::path(SPHEREBENCH_RIGS_DIR).parent_path();
    sim::ScenarioDirs dirs{.rigs_dir = SPHEREBENCH_RIGS_DIR, .models_dir = root / "models"};
    sim::generate_sequence(sim::load_scenario(base / "scenario.yaml", dirs), base / "seq", "test");
    write_text(base / "complete", "");
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return base / "seq";
}

// 4 s of the default scenario's ellipse from its moving start (81 frames × 4 fisheyes), with
// depth maps: the front-end truth tests' shared sequence.
inline std::filesystem::path default_moving_cut() {
  static const std::filesystem::path dir = generated_sequence(
      "hofa_truth",
      edited_scenario("seeker_omni4_room.yaml", {{"static_start_s", "0.0"}, {"duration_s", "4.0"}, {"depth", "true"}}));
  return dir;
}

}  // namespace sb::test
