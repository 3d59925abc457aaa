// The plant's [robot]: which robot (robot.model) with its true parameters,
// and the start state. One parameter struct per robot model; the catalog
// (robot_catalog.hpp) builds the model and its kinematics from it.
#pragma once

#include <string>
#include <vector>

#include "drivers/cell/device_list.hpp"
#include "plant/fivebar_arm.hpp"
#include "plant/pagilla_arm.hpp"

namespace hil::plant {

struct RobotConfig {
  std::string model = hil::cell::kDefaultRobotModel;  ///< robot.model: "pagilla" | "fivebar"
  PagillaArmParams pagilla;          ///< the true arm of robot.model = "pagilla"
  FivebarArmParams fivebar;          ///< the true arm of robot.model = "fivebar" (docs/fivebar.md)
  std::vector<double> q0_rad;        ///< start joint positions (one per joint; set by the robot's reader)
  std::vector<double> qd0_rad_s;     ///< start joint velocities (zeros by default)
};

}  // namespace hil::plant
