// Shared by the libFuzzer targets of tests/fuzz/: a private scratch folder for the readers that take
// a path, the exception policy, and the check used by the round-trip oracles.
//
// Exception policy: the readers document sb::InputError as their only failure for bad input
// (spherebench/core/common/error.h), so each target catches exactly that. Anything else escaping a
// reader (std::invalid_argument, std::out_of_range, a yaml-cpp exception, std::bad_alloc, ...)
// reaches std::terminate, which libFuzzer reports as a crash and saves as a reproducer.
//
// Scratch files: each fuzzing process makes one folder (mkdtemp) under $SB_FUZZ_TMPDIR, else
// /dev/shm when it is writable (tmpfs: a file write per input costs microseconds), else $TMPDIR or
// /tmp, and removes it at exit. The input is written there byte for byte before each call, so a
// crash on a saved reproducer replays exactly.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace sb::fuzz {

// The fuzz input as text (readers of text files see the bytes unchanged, NULs included).
inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

class ScratchDir {
 public:
  ScratchDir() {
    std::string base;
    if (const char* env = std::getenv("SB_FUZZ_TMPDIR"); env && *env) {
      base = env;
    } else if (::access("/dev/shm", W_OK) == 0) {
      base = "/dev/shm";
    } else if (const char* tmp = std::getenv("TMPDIR"); tmp && *tmp) {
      base = tmp;
    } else {
      base = "/tmp";
    }
    std::string pattern = base + "/sb_fuzz.XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror(("sb fuzz: mkdtemp " + pattern).c_str());
      std::abort();
    }
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The process's scratch folder (made on first use, removed when the process exits normally).
inline const std::filesystem::path& scratch() {
  static const ScratchDir dir;
  return dir.path();
}

// Writes the bytes to `file` (parents created); aborts when that fails, since a harness that cannot
// write its input would report nothing but silence.
inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "sb fuzz: cannot write %s\n", file.c_str());
    std::abort();
  }
}

inline void write_file(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
  write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
}

// A broken promise of a reader or writer (a round trip that does not reproduce its input): prints
// what differs and aborts, so libFuzzer saves the input as a crash.
[[noreturn]] inline void broken(const char* target, const std::string& what) {
  std::fprintf(stderr, "\n==sb-fuzz== %s: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

// A documented postcondition of a reader that the result must meet.
inline void check(bool ok, const char* target, const std::string& what) {
  if (!ok) broken(target, what);
}

inline void expect_same_text(const char* target, const char* what, const std::string& first,
                             const std::string& second) {
  if (first == second) return;
  std::size_t i = 0;
  while (i < first.size() && i < second.size() && first[i] == second[i]) ++i;
  const std::size_t from = i > 80 ? i - 80 : 0;
  broken(target, std::string(what) + " differs at byte " + std::to_string(i) + ":\n--- first:\n" +
                     first.substr(from, 240) + "\n--- second:\n" + second.substr(from, 240));
}

}  // namespace sb::fuzz
