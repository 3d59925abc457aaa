// [robot] of robot.model = "fivebar": the true five-bar arm of Uddin & Nasu
// (Table 1 geometry and masses are fixed), its friction, grinder, spring
// balancer, and the start pose. Setup path; throws PlantConfigError naming
// `robot.key`. Defaults are FivebarArmParams' and SpringBalancerParams'.
//   end_mass_kg                       grinder at the end point (0.35; 0.13 chamfering)
//   viscous_friction_nm_s_per_rad, coulomb_friction_nm, rotor_inertia_kgm2   per motor
//   lift_force_n                      F_b [N] (12; 0 disables the balancer)
//   balancer_spring_rate_n_per_m, balancer_nominal_stroke_m, balancer_max_stroke_m
//   rail_height_m, trolley_mass_kg, trolley_rolling_friction, trolley_damping_n_s_per_m
//   q0_rad | start_tool_m (+ assembly = "positive" | "negative": the sign of sin(q2 − q1))
//                                     default: E at the experiment's start (0.28, 0.22) m, positive
//   qd0_rad_s                         start velocities
#pragma once

#include <set>
#include <string>

#include "drivers/config/toml_section.hpp"
#include "plant/plant_error.hpp"
#include "plant/robot_config.hpp"

namespace hil::plant {

/// The five-bar cell's default: at rest with E at (0.28, 0.22) m (the
/// start of the paper's experiment path), sin(q2 − q1) > 0.
RobotConfig fivebar_default_config();
/// The [robot] keys of the five-bar arm (besides `model`).
const std::set<std::string>& fivebar_robot_keys();
/// Reads them from `robot` (a declared [robot] section).
RobotConfig read_fivebar_robot(const config::TomlSection<PlantConfigError>& robot);

}  // namespace hil::plant
