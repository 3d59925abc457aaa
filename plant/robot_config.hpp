// The plant's [robot]: which robot (robot.model) with its true parameters,
// and the start state. One parameter struct per robot model; the catalog
// (robot_catalog.hpp) builds the model and its kinematics from it.
#pragma once

#include <string>
#include <vector>

#include "drivers/cell/device_list.hpp"
#include "plant/elastic_arm.hpp"
#include "plant/fivebar_arm.hpp"
#include "plant/pagilla_arm.hpp"

namespace hil::plant {

struct RobotConfig {
  std::string model = hil::cell::kDefaultRobotModel;  ///< robot.model: "pagilla" | "fivebar" | "elastic2link"
  PagillaArmParams pagilla;          ///< the true arm of robot.model = "pagilla"
  FivebarArmParams fivebar;          ///< the true arm of robot.model = "fivebar" (docs/fivebar.md)
  ElasticArmParams elastic;          ///< the true arm of robot.model = "elastic2link" (docs/elastic.md)
  /// Start joint positions (one per joint; set by the robot's reader) in the
  /// robot's joint coordinates, what RobotModel::joint_positions() reports:
  /// the elastic arm's are its motor angles θ = N q2.
  std::vector<double> q0_rad;
  std::vector<double> qd0_rad_s;     ///< start joint velocities (zeros by default)
};

}  // namespace hil::plant
