// How the process takes material off the edge ([process] removal).
//
// "geometric" (default): the stock is a height profile standing off the base
// surface and the tool removes what is above its circular envelope
// (MaterialProfile::cut); the process force acts while the depth of cut
// δ > 0.
//
// "grinding_energy": material goes at the rate the grinding power allows,
//     Q = |F_t| v_s / u   [m³/s]
// F_t the process tangential force on the tool (Pagilla & Yu Eq. 17:
// F_t = −ξ f_n along t), v_s = π d n / 60 the wheel's surface speed (d
// `wheel_diameter_m`, n `wheel_speed_rpm`) and u the specific grinding energy
// of the material (`specific_energy_j_per_m3`; default 40 J/mm³, the middle
// of the 20–60 J/mm³ Malkin, Grinding Technology, gives for steels: a
// literature value, not fitted). The wheel grinds the edge itself (a 45°
// chamfer, MaterialProfile::grind_chamfer), so the force acts whenever the
// tool is in contact with the edge; the base surface (the ODE contact) is
// not moved by the removal. docs/plant.md, docs/fivebar.md.
#pragma once

namespace hil::plant {

enum class RemovalModel { kGeometric, kGrindingEnergy };

struct GrindingEnergyParams {
  double wheel_diameter_m = 0.016;           ///< d (Uddin & Nasu: WA80 mounted point, 16 mm)
  double wheel_speed_rpm = 30000.0;          ///< n (Uddin & Nasu: the grinder's maximum)
  double specific_energy_j_per_m3 = 4.0e10;  ///< u (Malkin: 20–60 J/mm³ for steels; 40 J/mm³)

  /// v_s = π d n / 60 [m/s]. Cycle-safe.
  double surface_speed_m_s() const noexcept;
  /// Q = |F_t| v_s / u [m³/s] for the tangential process force F_t [N].
  /// Cycle-safe.
  double removal_rate_m3_per_s(double tangential_force_n) const noexcept;
  /// Throws PlantConfigError naming the key (process.wheel_diameter_m,
  /// process.wheel_speed_rpm, process.specific_energy_j_per_m3) unless each
  /// is finite and > 0.
  void validate() const;
};

}  // namespace hil::plant
