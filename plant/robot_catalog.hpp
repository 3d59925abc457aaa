// The robots the plant can simulate, by robot.model: their ODE model, their
// kinematics and the reader of their [robot] keys. Adding a robot adds one
// entry in robot_catalog.cpp and the robot's own files. Setup path only.
#pragma once

#include <memory>
#include <set>
#include <string>

#include <ode/ode.h>
#include <toml++/toml.h>

#include "plant/robot_config.hpp"
#include "plant/robot_kinematics.hpp"
#include "plant/robot_model.hpp"

namespace hil::plant {

/// The ODE model of `config.model` in `world` (which must outlive it), at
/// rest at q = 0. Throws PlantConfigError for an unknown model, PlantError
/// for invalid parameters.
std::unique_ptr<RobotModel> make_robot(dWorldID world, const RobotConfig& config);
/// The kinematics of `config.model` (true parameters). Throws PlantConfigError.
std::unique_ptr<RobotKinematics> make_kinematics(const RobotConfig& config);
/// The default configuration of `model` (the start pose included). Throws
/// PlantConfigError for an unknown model.
RobotConfig default_robot_config(const std::string& model);
/// Reads [robot] of `root` (from `source`): robot.model and that robot's
/// keys. Throws PlantConfigError naming `robot.key`.
RobotConfig read_robot_config(const toml::table& root, const std::string& source);

}  // namespace hil::plant
