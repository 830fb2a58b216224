#include "spherebench/eval/evaluation.h"

#include <algorithm>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/text_table.h"

namespace sb::eval {

EvalResult evaluate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                    const std::vector<PoseCovariance>* covariances, const EvalOptions& options) {
  EvalResult r;
  r.est_poses = est.size();
  r.gt_poses = gt.size();
  r.pairs = associate(est, gt, options.max_dt_s);
  if (r.pairs.empty()) {
    std::ostringstream os;
    os << "no estimate pose has a ground-truth pose within " << options.max_dt_s << " s (estimate "
       << (est.empty() ? std::string("empty") : format_seconds_exact(est.front().t_ns) + " … " +
                                                    format_seconds_exact(est.back().t_ns) + " s")
       << ", ground truth "
       << (gt.empty() ? std::string("empty") : format_seconds_exact(gt.front().t_ns) + " … " +
                                                   format_seconds_exact(gt.back().t_ns) + " s")
       << "; expected overlapping times in the same clock)";
    throw InputError(os.str());
  }
  r.alignment = align_trajectory(est, gt, r.pairs, options.align);
  r.est_aligned = r.alignment.apply(est);
  r.est_matched.reserve(r.pairs.size());
  r.gt_matched.reserve(r.pairs.size());
  for (const PosePair& p : r.pairs) {
    r.est_matched.push_back(r.est_aligned[p.est]);
    r.gt_matched.push_back(gt[p.gt]);
  }
  r.gt_length_m = travelled_distance(r.gt_matched).back();
  r.ate = compute_ate(r.est_matched, r.gt_matched);
  const std::vector<double> lengths =
      options.rpe_lengths_m.empty() ? default_rpe_lengths(r.gt_length_m) : options.rpe_lengths_m;
  r.rpe = compute_rpe(r.est_matched, r.gt_matched, lengths);

  if (covariances) {
    r.covariances = covariances->size();
    std::vector<const Mat6*> cov(r.pairs.size(), nullptr);
    std::size_t found = 0;
    for (std::size_t k = 0; k < r.pairs.size(); ++k) {
      const TimeNs t = est[r.pairs[k].est].t_ns;
      const auto it = std::lower_bound(covariances->begin(), covariances->end(), t,
                                       [](const PoseCovariance& c, TimeNs v) { return c.t_ns < v; });
      if (it != covariances->end() && it->t_ns == t) {
        cov[k] = &it->P_dtheta_dp;
        ++found;
      }
    }
    if (found == 0) {
      throw InputError("no covariance timestamp equals the timestamp of a matched estimate pose (expected the "
                       "covariance file written with the estimate)");
    }
    r.has_nees = true;
    r.nees = compute_nees(r.est_matched, r.gt_matched, cov, r.alignment);
  }
  return r;
}

}  // namespace sb::eval
