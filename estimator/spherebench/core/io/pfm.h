// PFM depth maps (Portable Float Map, one channel "Pf"): the simulator writes the rendered range
// along each pixel's ray (mav0/camK/depth/<t_ns>.pfm) and the front-end's truth checks read it.
// Rows are stored bottom first; the sign of the scale gives the byte order (negative: little-endian).
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace sb {

// Writes a CV_32FC1 image: the ASCII header "Pf\n<width> <height>\n-1\n" then width × height
// float32 values bit for bit (NaN included), little-endian; std::invalid_argument for another type or an empty
// image, InputError naming the file when it cannot be written.
void write_pfm(const std::filesystem::path& file, const cv::Mat& image);
// Reads a one-channel PFM (either byte order) into a CV_32FC1 Mat, top row first. InputError
// naming the file for a missing file, a bad header, a colour ("PF") map or a wrong data size.
cv::Mat read_pfm(const std::filesystem::path& file);

}  // namespace sb
