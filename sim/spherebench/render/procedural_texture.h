// Deterministic procedural textures for the scenes: multi-octave value noise with sharp-edged
// blobs and strokes on top, so that surfaces give many well-localised corners (never only a
// repeated checkerboard). Integer hashing only: the same seed gives the same bytes everywhere.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace sb::sim {

// An 8-bit 3-channel (BGR) texture of size×size pixels; `tint` scales the channels.
cv::Mat make_procedural_texture(int size_px, std::uint64_t seed, const cv::Vec3f& tint);

}  // namespace sb::sim
