// The F/T sensor's force in the world frame, for the controller's f_n, f_t.
#pragma once

#include <cmath>

#include "control/types.hpp"
#include "drivers/ati/wrench.hpp"

namespace hil::controller {

/// f_W = R(θ)·f_S with θ = q1 + q2 + mount [rad]: the sensor frame turns with
/// link 2, its x axis `mount_rad` from the link. Forces in N. Cycle-safe.
inline hil::control::Vector2 wrench_to_world(const hil::ati::Wrench& w, const hil::control::Vector2& q_rad,
                                             double mount_rad) {
  const double th = q_rad[0] + q_rad[1] + mount_rad;
  const double c = std::cos(th), s = std::sin(th);
  const auto& f = w.force_n;
  return {c * f[0] - s * f[1], s * f[0] + c * f[1]};
}

}  // namespace hil::controller
