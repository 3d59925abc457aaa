// Reading the five-bar law's configuration (control::FivebarLawConfig,
// Uddin & Nasu) from a scenario: [trajectory] (the path on the wall),
// [controller] (gains, f_d, the balancer lift the controller believes,
// limits), [control_model] (the controller's own model of the arm and the
// sensor mount) and the nominal wall [workpiece] surface_point_m,
// surface_normal. Every default is the struct member's. Setup path; throws
// ControllerConfigError naming `section.key`. Keys: docs/scenarios.md.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "control/fivebar_law.hpp"
#include "hil/controller/pagilla_law_config.hpp"

namespace hil::controller {

/// The law's configuration from `root` (from `source`); its [controller]
/// keys are read through `controller`, which the caller also reads its own
/// keys from and then finishes (so unknown keys are still refused).
hil::control::FivebarLawConfig read_fivebar_law_config(const toml::table& root, const std::string& source,
                                                       const ConfigSection& controller);

}  // namespace hil::controller
