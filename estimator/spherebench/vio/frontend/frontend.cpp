#include "spherebench/vio/frontend/frontend.h"

namespace sb::frontend {

std::string_view to_string(Rejection r) {
  switch (r) {
    case Rejection::not_visible: return "not_visible";
    case Rejection::pole: return "pole";
    case Rejection::seam: return "seam";
    case Rejection::no_patch: return "no_patch";
    case Rejection::left_image: return "left_image";
    case Rejection::not_converged: return "not_converged";
    case Rejection::moved_too_far: return "moved_too_far";
    case Rejection::degenerate: return "degenerate";
    case Rejection::epipolar_no_match: return "epipolar_no_match";
    case Rejection::unverified: return "unverified";
    case Rejection::triangulation: return "triangulation";
    case Rejection::klt_lost: return "klt_lost";
    case Rejection::forward_backward: return "forward_backward";
    case Rejection::ransac: return "ransac";
    case Rejection::crowded: return "crowded";
    case Rejection::count: break;
  }
  return "unknown";
}

}  // namespace sb::frontend
