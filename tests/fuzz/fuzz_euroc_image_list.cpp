// libFuzzer target: the EuRoC/ASL camera image-list reader (core/io/euroc_images.h): the input is
// written as mav0/cam0/data.csv and mav0/cam1/data.csv of a scratch dataset, read by
// sb::EurocCameraStream and then by sb::EurocFrames (which synchronises the two cameras of the
// EuRoC stereo preset). A line "#--cam1--" splits the input: the part before it is cam0's data.csv,
// the part after it cam1's (a comment line to the reader, so a seed without it is the same list
// for both cameras). Each camera's data/ folder links to the real images of ../shared's EuRoC slice
// when it is there (so the shipped lists see their existing and missing files as users do), else
// is an empty folder. Images are not decoded: that is OpenCV's codecs, not this reader.
//
// Oracles (euroc_images.h): kept entries have strictly increasing timestamps and existing files;
// rows_listed counts them plus the missing ones; every frame's timestamp is in both cameras, the
// frames strictly increase, and find() and find_nearest() agree with the frame list.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>

#include "fuzz_support.h"
#include "spherebench/core/common/error.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/kalibr_io.h"

namespace {

constexpr const char* kTarget = "euroc_image_list";

struct Fixture {
  std::filesystem::path dataset;
  sb::Rig rig;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.dataset = sb::fuzz::scratch() / "dataset";
    const std::filesystem::path real = std::filesystem::path(SPHEREBENCH_SHARED_DIR) / "data" / "euroc_v101_micro" / "mav0";
    for (const char* cam : {"cam0", "cam1"}) {
      const std::filesystem::path dir = x.dataset / "mav0" / cam;
      std::filesystem::create_directories(dir);
      std::error_code ec;
      if (std::filesystem::is_directory(real / cam / "data", ec)) {
        std::filesystem::create_directory_symlink(real / cam / "data", dir / "data");
      } else {
        std::filesystem::create_directories(dir / "data");
      }
    }
    x.rig = sb::load_kalibr_camchain(std::filesystem::path(SPHEREBENCH_SOURCE_DIR) / "rigs" / "euroc_stereo" /
                                     "camchain-imucam.yaml");
    return x;
  }();
  return f;
}

void check_stream(const sb::EurocCameraStream& s) {
  const auto& e = s.entries();
  sb::fuzz::check(s.rows_listed() >= e.size() && s.rows_listed() > 0, kTarget, "rows_listed below the entries");
  for (std::size_t i = 0; i < e.size(); ++i) {
    sb::fuzz::check(e[i].t_ns >= 0 && (i == 0 || e[i].t_ns > e[i - 1].t_ns), kTarget,
                    "entry timestamps do not increase");
    std::error_code ec;
    sb::fuzz::check(std::filesystem::is_regular_file(e[i].file, ec), kTarget, "an entry's file does not exist");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Fixture& f = fixture();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSplit = "#--cam1--";
  std::string_view cam0 = text, cam1 = text;
  if (const std::size_t at = text.find(kSplit); at != std::string_view::npos) {
    cam0 = text.substr(0, at);
    cam1 = text.substr(at + kSplit.size());
  }
  const std::filesystem::path mav0 = f.dataset / "mav0";
  sb::fuzz::write_file(mav0 / "cam0" / "data.csv", cam0);
  sb::fuzz::write_file(mav0 / "cam1" / "data.csv", cam1);
  for (const sb::RepeatedStamps repeats : {sb::RepeatedStamps::skip, sb::RepeatedStamps::refuse}) {
    try {
      check_stream(sb::EurocCameraStream(mav0 / "cam0", repeats));
    } catch (const sb::InputError&) {
    }
  }
  try {
    const sb::EurocFrames frames(f.dataset, f.rig);
    sb::fuzz::check(frames.num_cameras() == 2 && frames.size() > 0, kTarget, "frames without cameras or frames");
    const std::vector<sb::TimeNs>& t = frames.timestamps();
    for (int cam = 0; cam < 2; ++cam) {
      check_stream(frames.stream(cam));
      const auto& e = frames.stream(cam).entries();
      for (const sb::TimeNs ti : t) {
        sb::fuzz::check(std::any_of(e.begin(), e.end(), [ti](const sb::EurocImageEntry& x) { return x.t_ns == ti; }),
                        kTarget, "a frame timestamp missing from a camera");
      }
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
      sb::fuzz::check(i == 0 || t[i] > t[i - 1], kTarget, "frame timestamps do not increase");
      sb::fuzz::check(frames.find(t[i]) == i, kTarget, "find() misses a frame");
      sb::fuzz::check(frames.find_nearest(t[i], 0) == i, kTarget, "find_nearest(t, 0) misses a frame");
    }
    // A probe between or beyond the frames: the nearest frame within 1 ms, if any, is no farther than it.
    // (With two frames or more the probe lies in [front, back]: no overflow in the harness.)
    const sb::TimeNs probe = t.size() < 2 ? t.front() : t.front() + (t.back() - t.front()) / 3 + 1;
    if (const auto k = frames.find_nearest(probe, 1'000'000)) {
      const sb::TimeNs d = t[*k] > probe ? t[*k] - probe : probe - t[*k];
      sb::fuzz::check(d <= 1'000'000, kTarget, "find_nearest outside its tolerance");
      for (const sb::TimeNs ti : t) {
        const sb::TimeNs di = ti > probe ? ti - probe : probe - ti;
        sb::fuzz::check(di >= d, kTarget, "find_nearest does not return the nearest frame");
      }
    }
  } catch (const sb::InputError&) {
  }
  return 0;
}
