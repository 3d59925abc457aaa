// The simple load of drive-emu: one rigid inertia with viscous friction,
//   J q̈ = τ − B q̇,
// integrated exactly over one period T with τ held constant (the torque
// switched at the SYNC), so the result does not depend on a step size:
//   B > 0:  q̇(T) = τ/B + (q̇₀ − τ/B) e^(−BT/J)
//           q(T)  = q₀ + (τ/B) T + (q̇₀ − τ/B) (J/B) (1 − e^(−BT/J))
//   B = 0:  q̇(T) = q̇₀ + (τ/J) T,   q(T) = q₀ + q̇₀ T + τ T² / (2J)
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace hil::drive_emu {

struct LoadState {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
};

struct Load {
  double inertia_kgm2 = 0.01;
  double viscous_nms = 0.001;  ///< B, N·m·s/rad

  /// Throws std::invalid_argument naming the value unless J > 0 and B >= 0.
  void validate() const {
    if (!(inertia_kgm2 > 0.0) || !std::isfinite(inertia_kgm2))
      throw std::invalid_argument("inertia " + std::to_string(inertia_kgm2) +
                                  " kg·m² must be positive");
    if (!(viscous_nms >= 0.0) || !std::isfinite(viscous_nms))
      throw std::invalid_argument("viscous friction " + std::to_string(viscous_nms) +
                                  " N·m·s/rad must be >= 0");
  }

  /// The state after `period_s` with constant torque `torque_nm`. Pure.
  LoadState advance(const LoadState& s, double torque_nm, double period_s) const {
    const double J = inertia_kgm2, B = viscous_nms, T = period_s, tau = torque_nm;
    LoadState out;
    if (B * T / J < 1e-9) {
      out.velocity_rad_s = s.velocity_rad_s + tau / J * T;
      out.position_rad = s.position_rad + s.velocity_rad_s * T + tau * T * T / (2.0 * J);
    } else {
      const double v_inf = tau / B;
      const double decay = std::exp(-B * T / J);
      out.velocity_rad_s = v_inf + (s.velocity_rad_s - v_inf) * decay;
      out.position_rad = s.position_rad + v_inf * T + (s.velocity_rad_s - v_inf) * (J / B) * (1.0 - decay);
    }
    return out;
  }
};

}  // namespace hil::drive_emu
