#include "spherebench/vio/config/make_frontend.h"

#include "spherebench/vio/frontend/hofa_tracker.h"
#include "spherebench/vio/frontend/klt_tracker.h"

namespace sb {

std::unique_ptr<frontend::Frontend> make_frontend(const Rig& rig, const EstimatorConfig& config) {
  switch (config.frontend.kind) {
    case FrontendKind::klt: return std::make_unique<frontend::KltTracker>(rig, config.frontend.klt);
    case FrontendKind::hofa: break;
  }
  return std::make_unique<frontend::HofaTracker>(rig, config.panorama.to_spec(), config.hofa_options());
}

}  // namespace sb
