// The controller configuration the closed-loop tests of tests/control were
// written for: the library defaults with docs/cells/pagilla.md's tangent t = (1, 0)
// (tangent_sign +1), the paper's pure sgn in Eq. 25 (ε = 0) and Γ used as
// the rate of Eq. 23 (Gamma_is_rate). The library defaults are the
// controller program's (tangent_sign −1, ε = 0.1 rad/s, Eq. 23 as printed);
// these tests set the three values explicitly to keep testing the same thing.
#pragma once

#include "control/surface_finishing_controller.hpp"

namespace hil::control::testing {

/// ControllerConfig{} with tangent_sign = +1, transition ε = 0 rad/s and
/// Γ as the rate of Eq. 23.
inline ControllerConfig cell_md_config() {
  ControllerConfig c;
  c.tangent_sign = 1.0;
  c.transition.sgn_boundary_rad_s = 0.0;
  c.free_motion.Gamma_is_rate = true;
  return c;
}

}  // namespace hil::control::testing
