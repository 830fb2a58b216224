// The front-end a configuration asks for (frontend.kind): HOFA on the panorama (its options from
// the frontend and features sections, the panorama section's USPM) or KLT per camera (the klt_
// keys). Lives in vio/config because it reads the configuration; the front-ends know nothing of it.
#pragma once

#include <memory>

#include "spherebench/core/rig/rig.h"
#include "spherebench/vio/config/estimator_config.h"
#include "spherebench/vio/frontend/frontend.h"

namespace sb {

// `rig` must outlive the front-end.
std::unique_ptr<frontend::Frontend> make_frontend(const Rig& rig, const EstimatorConfig& config);

}  // namespace sb
