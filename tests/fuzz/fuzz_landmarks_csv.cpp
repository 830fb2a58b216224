// libFuzzer target: the simulator's landmark table reader, sb::read_landmarks_csv
// (core/io/euroc_csv.h), on the input written as a landmarks.csv file. ../shared ships no
// landmarks.csv, so the seeds are hand-made (tests/fuzz/seeds/landmarks_csv/).
//
// Oracles (euroc_csv.h): ids are unique and positions finite.
#include <cstddef>
#include <cstdint>
#include <set>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr const char* kTarget = "landmarks_csv";
  static const std::filesystem::path file = sb::fuzz::scratch() / "landmarks.csv";
  sb::fuzz::write_file(file, data, size);
  std::vector<sb::Landmark> rows;
  try {
    rows = sb::read_landmarks_csv(file);
  } catch (const sb::InputError&) {
    return 0;
  }
  std::set<int> ids;
  for (const sb::Landmark& l : rows) {
    sb::fuzz::check(ids.insert(l.id).second, kTarget, "landmark id repeated");
    sb::fuzz::check(l.p_world.allFinite(), kTarget, "non-finite position kept");
  }
  return 0;
}
