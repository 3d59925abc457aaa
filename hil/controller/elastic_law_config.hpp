// Reading the elastic-joint cell's controller configuration (Barasuol, De
// Pieri & Barreto; robot.model = "elastic2link") from a scenario into
// ElasticCellConfig:
//   [trajectory]    the smooth line (Hypothesis 2.1): from rest out of
//                   contact, the ramp to the feed, the feed along the bead;
//   [controller]    law = "ic" | "icrm", B_m, D_m, K_m (Table 5), K_D, K_P
//                   (Table 4, critically damped pairing), F_d (Table 3), the
//                   worst depth δ̄ (Eq. 40), the law's tolerances;
//   [control_model] the controller's own model of the arm (Table 1 defaults,
//                   never the plant's truth);
//   [process]       c_A, α and the motion, the same keys the plant reads
//                   (shared section: plant and controller cannot disagree).
// Setup path; throws ControllerConfigError naming `section.key`. Keys and
// defaults: docs/scenarios.md.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "hil/controller/elastic_cell_config.hpp"
#include "hil/controller/pagilla_law_config.hpp"

namespace hil::controller {

/// The cell's configuration from `root` (from `source`); its [controller]
/// keys are read through `controller`, which the caller also reads its own
/// keys from and then finishes (so unknown keys are still refused). Checks
/// the values (gains, model, process) but not the path against the arm
/// (make_law does).
ElasticCellConfig read_elastic_law_config(const toml::table& root, const std::string& source,
                                          const ConfigSection& controller);

/// The whole controller part of an elastic2link scenario without the device
/// list (for `hil gains` and `hil run`'s gain check): robot.model must be
/// "elastic2link"; [controller] is finished (unknown keys refused) and the
/// law is built once (the path against the arm). Throws ControllerConfigError.
ElasticCellConfig read_elastic_cell_config(const toml::table& root, const std::string& source);
/// The same from a file.
ElasticCellConfig load_elastic_cell_config(const std::string& path);

/// Whether `root`'s [robot] model is "elastic2link" (no other check).
bool is_elastic_scenario(const toml::table& root);

}  // namespace hil::controller
