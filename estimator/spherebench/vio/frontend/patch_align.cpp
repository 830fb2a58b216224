#include "spherebench/vio/frontend/patch_align.h"

#include <algorithm>

#include <Eigen/Cholesky>

#include "spherebench/vio/frontend/image_pyramid.h"
#include "spherebench/vio/frontend/patch_warp.h"

namespace sb::frontend {

std::string_view to_string(AlignStatus s) {
  switch (s) {
    case AlignStatus::converged: return "converged";
    case AlignStatus::not_converged: return "not_converged";
    case AlignStatus::left_image: return "left_image";
    case AlignStatus::moved_too_far: return "moved_too_far";
    case AlignStatus::no_patch: return "no_patch";
    case AlignStatus::degenerate: return "degenerate";
  }
  return "unknown";
}

namespace {

// The template, its gradients and the sums of the normal equations that do not depend on the
// current image.
struct Template {
  Patch t{}, gx{}, gy{};
  Eigen::Matrix2d s_gg = Eigen::Matrix2d::Zero();
  Vec2 s_gt = Vec2::Zero(), s_g = Vec2::Zero();
  double s_tt = 0.0, s_t = 0.0;

  explicit Template(const BorderPatch& ref) {
    for (int i = 0; i < kPatchSize; ++i) {
      for (int j = 0; j < kPatchSize; ++j) {
        const int b = (i + 1) * kBorderPatchSize + (j + 1), k = i * kPatchSize + j;
        t[k] = ref[b];
        gx[k] = 0.5f * (ref[b + 1] - ref[b - 1]);
        gy[k] = 0.5f * (ref[b + kBorderPatchSize] - ref[b - kBorderPatchSize]);
        const Vec2 g(gx[k], gy[k]);
        s_gg += g * g.transpose();
        s_gt += g * t[k];
        s_g += g;
        s_tt += static_cast<double>(t[k]) * t[k];
        s_t += t[k];
      }
    }
  }
};

}  // namespace

AlignStatus align_2d(const cv::Mat& image, const BorderPatch& ref, bool wrap_u, const AlignOptions& options,
                     Vec2* uv, double* gain, double* offset, int* iterations) {
  const Template tpl(ref);
  const double n = kPatchArea;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!patch_inside(image, *uv, kPatchSize, wrap_u)) return AlignStatus::left_image;
    ++*iterations;
    const double a = options.estimate_gain ? *gain : 1.0;
    // Σ J_kᵀ e_k with J_k = [α∇T_k, −T_k, −1] and e_k = I(x_k + p) − αT_k − β.
    Vec2 s_ge = Vec2::Zero();
    double s_te = 0.0, s_e = 0.0;
    for (int i = 0; i < kPatchSize; ++i) {
      const double y = uv->y() + (i - kPatchHalf);
      for (int j = 0; j < kPatchSize; ++j) {
        const int k = i * kPatchSize + j;
        const double e = sample_bilinear(image, uv->x() + (j - kPatchHalf), y, wrap_u) - a * tpl.t[k] - *offset;
        s_ge += e * Vec2(tpl.gx[k], tpl.gy[k]);
        s_te += tpl.t[k] * e;
        s_e += e;
      }
    }
    Eigen::Vector4d delta = Eigen::Vector4d::Zero();
    if (options.estimate_gain) {
      Eigen::Matrix4d H;
      H.topLeftCorner<2, 2>() = a * a * tpl.s_gg;
      H.block<2, 1>(0, 2) = -a * tpl.s_gt;
      H.block<2, 1>(0, 3) = -a * tpl.s_g;
      H(2, 2) = tpl.s_tt;
      H(2, 3) = tpl.s_t;
      H(3, 3) = n;
      H.bottomLeftCorner<2, 2>() = H.topRightCorner<2, 2>().transpose();
      H(3, 2) = H(2, 3);
      const Eigen::Vector4d b(a * s_ge.x(), a * s_ge.y(), -s_te, -s_e);
      const Eigen::LDLT<Eigen::Matrix4d> ldlt(H);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || H.topLeftCorner<2, 2>().determinant() < 1e-6) {
        return AlignStatus::degenerate;
      }
      delta = -ldlt.solve(b);
    } else {
      Eigen::Matrix3d H;
      H.topLeftCorner<2, 2>() = tpl.s_gg;
      H.block<2, 1>(0, 2) = -tpl.s_g;
      H.block<1, 2>(2, 0) = -tpl.s_g.transpose();
      H(2, 2) = n;
      const Eigen::Vector3d b(s_ge.x(), s_ge.y(), -s_e);
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || tpl.s_gg.determinant() < 1e-6) {
        return AlignStatus::degenerate;
      }
      const Eigen::Vector3d d = -ldlt.solve(b);
      delta << d.x(), d.y(), 0.0, d.z();
    }
    if (!delta.allFinite()) return AlignStatus::degenerate;
    *uv += delta.head<2>();
    *gain += delta(2);
    *offset += delta(3);
    if (delta.head<2>().squaredNorm() < options.converged_step_px * options.converged_step_px) {
      return patch_inside(image, *uv, kPatchSize, wrap_u) ? AlignStatus::converged : AlignStatus::left_image;
    }
  }
  return AlignStatus::not_converged;
}

AlignResult align_pyramid(const std::vector<cv::Mat>& cur_pyramid, bool wrap_u, const ReferenceView& ref,
                          const Vec2& uv_ref, const Mat2& A_cur_ref, const Vec2& uv_guess, const AlignOptions& options) {
  AlignResult r;
  r.uv_px = uv_guess;
  const int top_level = static_cast<int>(cur_pyramid.size()) - 1;
  r.level = search_level(A_cur_ref, top_level);
  const int first = std::min(r.level + options.coarse_levels, top_level);
  Vec2 uv0 = uv_guess;
  double gain = 1.0, offset = 0.0;
  BorderPatch patch;
  for (int level = first; level >= r.level; --level) {
    if (!warp_reference(ref, uv_ref, A_cur_ref, level, &patch)) {
      if (level > r.level) continue;  // a coarse level may not fit: start finer
      r.status = AlignStatus::no_patch;
      return r;
    }
    Vec2 uv = to_level(uv0, level);
    double g = gain, o = offset;
    const AlignStatus s = align_2d(cur_pyramid[level], patch, wrap_u, options, &uv, &g, &o, &r.iterations);
    if (level > r.level) {
      // A coarse level only improves the starting point; its failure leaves it as it was.
      if (s == AlignStatus::converged || s == AlignStatus::not_converged) {
        uv0 = from_level(uv, level);
        gain = g;
        offset = o;
      }
      continue;
    }
    r.status = s;
    if (s != AlignStatus::converged) return r;
    uv0 = from_level(uv, level);
    gain = g;
    offset = o;
  }
  if (wrap_u) {
    const double w = cur_pyramid[0].cols;
    uv0.x() = uv0.x() - w * std::floor((uv0.x() + 0.5) / w);
  }
  Vec2 moved = uv0 - uv_guess;
  if (wrap_u) {
    const double w = cur_pyramid[0].cols;
    moved.x() -= w * std::round(moved.x() / w);
  }
  if (moved.norm() > options.max_shift_px) {
    r.status = AlignStatus::moved_too_far;
    return r;
  }
  r.uv_px = uv0;
  r.gain = gain;
  r.offset = offset;
  return r;
}

}  // namespace sb::frontend
