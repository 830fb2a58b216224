// Sub-pixel alignment of a reference patch in the current image: SVO's align2D, inverse
// compositional, extended with a photometric gain α and offset β so that a change of exposure
// between the reference (keyframe) view and the current one does not bias the position.
//
// Model: I(x_k + p) = α·T_k + β for the 8×8 patch pixels x_k, T the reference patch warped into
// the current view (patch_warp.h). Each Gauss-Newton step uses the reference patch's own
// gradients, ∂I/∂p ≈ α·∇T (inverse compositional: the sums over the patch are precomputed once,
// only the residuals are resampled), and stops when the position step is below
// `converged_step_px`. On a pyramid it aligns coarse to fine, from `coarse_levels` above the
// search level down to the search level, each level with the reference patch warped for it.
#pragma once

#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "spherebench/vio/frontend/patch.h"
#include "spherebench/vio/frontend/patch_warp.h"

namespace sb::frontend {

struct AlignOptions {
  int max_iterations = 10;          // per level (SVO: 10)
  double converged_step_px = 0.03;  // at the level aligned (SVO: 0.03)
  double max_shift_px = 16.0;       // level-0 px from the guess, else rejected (SVO: 2 × patch)
  bool estimate_gain = true;        // α free; false: α = 1, only the offset β
  int coarse_levels = 1;            // levels above the search level aligned first

  friend bool operator==(const AlignOptions&, const AlignOptions&) = default;
};

enum class AlignStatus {
  converged,
  not_converged,  // max_iterations at the search level without a step below the threshold
  left_image,     // the patch left the image (rows; columns too unless they wrap)
  moved_too_far,  // converged farther than max_shift_px from the guess
  no_patch,       // the reference patch could not be warped (singular warp, or outside its image)
  degenerate,     // the patch has no texture to align on (singular normal equations)
};
std::string_view to_string(AlignStatus s);

struct AlignResult {
  AlignStatus status = AlignStatus::not_converged;
  Vec2 uv_px = Vec2::Zero();  // level-0 pixel of the current image (the guess unless converged)
  double gain = 1.0, offset = 0.0;
  int iterations = 0;  // summed over levels
  int level = 0;       // the search level
  bool ok() const { return status == AlignStatus::converged; }
};

// One level: `uv` is the patch centre at that level's pixels, in and out; gain and offset are
// the starting values, in and out.
AlignStatus align_2d(const cv::Mat& image, const BorderPatch& ref, bool wrap_u, const AlignOptions& options,
                     Vec2* uv, double* gain, double* offset, int* iterations);

// Coarse to fine. `ref`: the reference view (its level l is sampled for level l of the current
// view); uv_ref its level-0 pixel; A_cur_ref the warp (patch_warp.h); uv_guess the level-0
// prediction in the current view, whose columns wrap with wrap_u.
AlignResult align_pyramid(const std::vector<cv::Mat>& cur_pyramid, bool wrap_u, const ReferenceView& ref,
                          const Vec2& uv_ref, const Mat2& A_cur_ref, const Vec2& uv_guess, const AlignOptions& options);

}  // namespace sb::frontend
