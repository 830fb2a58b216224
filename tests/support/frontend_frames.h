// A rendered sequence driven through a front-end frame by frame with ground-truth poses, with an
// edit applied to each frame's images first (a missing camera, black frames …): the common part
// of the HOFA and KLT fault and hazard tests.
#pragma once

#include <filesystem>
#include <functional>
#include <vector>

#include "spherebench/core/io/euroc_csv.h"
#include "spherebench/core/io/euroc_images.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/vio/frontend/frontend.h"
#include "spherebench/vio/pipeline/truth_feature_run.h"

namespace sb::test {

// The sequence's rig and the ground-truth body pose at every frame.
struct TruthFrames {
  Rig rig;
  std::vector<TimeNs> t_ns;
  std::vector<Transform> T_world_body;
};

inline TruthFrames load_truth_frames(const std::filesystem::path& sequence) {
  TruthFrames q;
  q.rig = load_kalibr_camchain(sequence / "camchain-imucam.yaml");
  const EurocFrames frames(sequence, q.rig);
  const std::vector<GroundTruthState> gt =
      read_ground_truth_csv(sequence / "mav0" / "state_groundtruth_estimate0" / "data.csv").rows;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const eskf::ImuState x = vio::truth_state_at(gt, frames.t_ns(f), "gt");
    Transform T = Transform::Identity();
    T.linear() = x.R_world_body;
    T.translation() = x.p_world;
    q.t_ns.push_back(frames.t_ns(f));
    q.T_world_body.push_back(T);
  }
  return q;
}

using FrameEdit = std::function<void(std::size_t frame, std::vector<cv::Mat>& images)>;

// Every frame through `frontend` after `edit`; the outputs per frame.
inline std::vector<frontend::FrontendOutput> run_frontend(frontend::Frontend& frontend,
                                                          const std::filesystem::path& sequence,
                                                          const TruthFrames& truth, const FrameEdit& edit) {
  EurocFrames frames(sequence, truth.rig);
  std::vector<frontend::FrontendOutput> outs;
  std::vector<cv::Mat> images;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames.load(f, images);
    edit(f, images);
    outs.emplace_back();
    frontend.process(truth.t_ns[f], images, truth.T_world_body[f], &outs.back());
  }
  return outs;
}

}  // namespace sb::test
