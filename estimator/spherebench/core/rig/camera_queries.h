// Line-oriented projection queries through a rig's cameras (`spherebench camera project` and
// `unproject`), for checking calibrations and for scripts.
//
//   project:    lines "CAM X Y Z" (a point in camera CAM's frame, metres) → "U V VALID"
//   unproject:  lines "CAM U V" (a pixel) → "BX BY BZ VALID" (unit bearing in the camera frame)
//
// CAM is a camera index (0, 1, …) or label (cam0, …). VALID is 1 when the model's domain holds and
// the pixel lies in the image, [0, w-1] x [0, h-1] with pixel centres at integers; when it is 0
// the numbers are nan. Numbers are printed with %.17g, so scripts get the library's exact doubles.
// Empty lines and lines starting with '#' are skipped. A malformed line, a non-finite number or an
// unknown camera is an InputError "<source> line N: <what was expected>".
#pragma once

#include <iosfwd>
#include <string_view>

#include "spherebench/core/rig/rig.h"

namespace sb {

// `source` names the input in error messages ("stdin").
void project_point_lines(const Rig& rig, std::istream& in, std::string_view source, std::ostream& out);
void unproject_pixel_lines(const Rig& rig, std::istream& in, std::string_view source, std::ostream& out);

}  // namespace sb
