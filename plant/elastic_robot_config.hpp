// [robot] of robot.model = "elastic2link": the elastic-joint arm of Barasuol
// et al. (Table 1's geometry, masses, reduction and rotor inertia are fixed:
// ElasticArmParams' defaults, written once there), what the paper leaves
// open, and the start pose. Setup path; throws PlantConfigError naming
// `robot.key`.
//   stiffness_nm_per_rad             K per joint (1e5: Table 1 read as N·m/rad), > 0
//   spring_damping_nm_s_per_rad      D per joint, link side (0: none, the paper's), >= 0
//   gravity_m_s2                     g along −W y (9.81; 0: a horizontal arm), >= 0
//   viscous_friction_nm_s_per_rad, coulomb_friction_nm   motor side, per motor, >= 0
//   brake_torque_nm                  holding brake, motor side (2.0), >= 0
//   q0_link_rad | start_tool_m (+ elbow = "positive" | "negative": the sign of q12)
//                                    the links' start; default: tool at (0.25, 0.20) m, positive
//   qd0_link_rad_s                   the links' (and rotors') start rates
// The start is at rest in the springs' static equilibrium: RobotConfig.q0_rad
// holds the MOTOR angles θ = N (q1 + K⁻¹ g1(q1)) that hold the links at q1
// (what the drives report, ElasticArm::set_joint_state), qd0_rad_s = N q̇1.
#pragma once

#include <set>
#include <string>

#include "drivers/config/toml_section.hpp"
#include "plant/plant_error.hpp"
#include "plant/robot_config.hpp"

namespace hil::plant {

/// The elastic cell's default: at rest with the tool tip at (0.25, 0.20) m
/// (the controller's free-space path start, docs/elastic.md), q12 > 0.
RobotConfig elastic2link_default_config();
/// The [robot] keys of the elastic arm (besides `model`).
const std::set<std::string>& elastic2link_robot_keys();
/// Reads them from `robot` (a declared [robot] section).
RobotConfig read_elastic2link_robot(const config::TomlSection<PlantConfigError>& robot);

}  // namespace hil::plant
