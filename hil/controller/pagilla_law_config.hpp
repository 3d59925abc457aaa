// Reading the Pagilla & Yu law's configuration (control::PagillaLawConfig)
// from a scenario: [control_model] (the controller's model of the arm),
// [trajectory], [controller], and the nominal surface [workpiece]
// surface_y_m. Setup path; throws ControllerConfigError naming `section.key`.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "control/pagilla_law.hpp"
#include "drivers/config/toml_section.hpp"
#include "hil/controller/controller_config.hpp"

namespace hil::controller {

/// A strict section of the controller's configuration.
using ConfigSection = hil::config::TomlSection<ControllerConfigError>;

/// The law's configuration from `root` (from `source`); its [controller]
/// keys are read through `controller`, which the caller also reads its own
/// keys from and then finishes (so unknown keys are still refused).
hil::control::PagillaLawConfig read_pagilla_law_config(const toml::table& root, const std::string& source,
                                                       const ConfigSection& controller);

}  // namespace hil::controller
