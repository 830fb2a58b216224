// The downstream program of the `install_consumer` test: loads an installed rig preset through the
// installed headers and libraries, runs a filter propagation step and a triangulation, and prints
// one line the test checks.
#include <cstdio>
#include <vector>

#include "spherebench/core/common/chi2.h"
#include "spherebench/core/rig/kalibr_io.h"
#include "spherebench/core/rig/rig_presets.h"
#include "spherebench/vio/triangulation/triangulate.h"

int main() {
  const sb::Rig rig = sb::load_kalibr_camchain(
      sb::rig_preset_camchain(SPHEREBENCH_DATA_DIR_INSTALLED "/rigs", "seeker_omni4"));
  // A point 2 m ahead of the body, seen by two cameras of the rig.
  const sb::Vec3 p_body(2.0, 0.3, 0.1);
  std::vector<sb::TriangulationObservation> obs;
  for (const auto& cam : rig.cameras) {
    const sb::Vec3 p_cam = cam.T_body_cam().inverse() * p_body;
    if (p_cam.z() <= 0.0) continue;
    obs.push_back(sb::TriangulationObservation::with_angular_sigma(cam.T_body_cam(), p_cam.normalized(), 1e-3));
  }
  const sb::TriangulationResult r = sb::triangulate(obs);
  std::printf("consumer: %zu cameras, %zu observations, triangulation %s, error %.3g m, chi2(0.95, 3) %.4f\n",
              rig.cameras.size(), obs.size(), r.ok() ? "ok" : "failed",
              r.ok() ? (r.point_ref - p_body).norm() : -1.0, sb::chi2_quantile(0.95, 3));
  return r.ok() && (r.point_ref - p_body).norm() < 1e-9 ? 0 : 1;
}
