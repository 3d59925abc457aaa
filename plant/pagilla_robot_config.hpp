// [robot] of robot.model = "pagilla": the true arm (docs/cells/pagilla.md)
// and the start pose. Setup path; throws PlantConfigError naming `robot.key`.
//   link1_length_m, link2_length_m   fixed 0.5 / 0.4 m (p = (3.25, 0.12, 0.20))
//   viscous_friction_nm_s_per_rad, coulomb_friction_nm   per joint
//   q0_rad | start_tool_m (+ elbow)  the start pose; default: tool at home C (0.20, 0.35) m
//   qd0_rad_s                        start velocities
#pragma once

#include <set>
#include <string>

#include "drivers/config/toml_section.hpp"
#include "plant/plant_error.hpp"
#include "plant/robot_config.hpp"

namespace hil::plant {

/// The Pagilla cell's default: the arm at rest with the tool at the
/// controller's home C = (0.20, 0.35) m, elbow q2 > 0.
RobotConfig pagilla_default_config();
/// The [robot] keys of the Pagilla arm (besides `model`).
const std::set<std::string>& pagilla_robot_keys();
/// Reads them from `robot` (a declared [robot] section).
RobotConfig read_pagilla_robot(const config::TomlSection<PlantConfigError>& robot);

}  // namespace hil::plant
