// libFuzzer target: the simulator's landmark track reader, sb::read_tracks_csv
// (core/io/euroc_csv.h), on the input written as a camK/tracks.csv file. ../shared ships no
// tracks.csv, so the seeds are hand-made (tests/fuzz/seeds/tracks_csv/) in the simulator's format.
//
// Oracles (euroc_csv.h): rows come grouped by frame in non-decreasing time, a landmark id appears
// at most once per frame, every timestamp is non-negative and every pixel finite.
#include <cstddef>
#include <cstdint>
#include <set>
#include <utility>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr const char* kTarget = "tracks_csv";
  static const std::filesystem::path file = sb::fuzz::scratch() / "cam0" / "tracks.csv";
  sb::fuzz::write_file(file, data, size);
  std::vector<sb::TrackObservation> rows;
  try {
    rows = sb::read_tracks_csv(file);
  } catch (const sb::InputError&) {
    return 0;
  }
  std::set<std::pair<sb::TimeNs, int>> seen;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const sb::TrackObservation& o = rows[i];
    sb::fuzz::check(o.t_ns >= 0, kTarget, "negative timestamp kept");
    sb::fuzz::check(i == 0 || o.t_ns >= rows[i - 1].t_ns, kTarget, "timestamps decrease");
    sb::fuzz::check(o.uv_px.allFinite(), kTarget, "non-finite pixel kept");
    sb::fuzz::check(seen.insert({o.t_ns, o.id}).second, kTarget, "landmark id twice in one frame");
  }
  return 0;
}
