#include "plant/robot_catalog.hpp"

#include "drivers/config/toml_section.hpp"
#include "plant/elastic_robot_config.hpp"
#include "plant/fivebar_robot_config.hpp"
#include "plant/pagilla_robot_config.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

using Section = config::TomlSection<PlantConfigError>;

[[noreturn]] void unknown_model(const std::string& model) {
  throw PlantConfigError("robot.model: \"" + model + "\" is not a robot the plant knows (known: \"pagilla\", \"fivebar\", \"elastic2link\")");
}

}  // namespace

std::unique_ptr<RobotModel> make_robot(dWorldID world, const RobotConfig& c) {
  if (c.model == "pagilla") return std::make_unique<PagillaArm>(world, c.pagilla);
  if (c.model == "fivebar") return std::make_unique<FivebarArm>(world, c.fivebar);
  if (c.model == "elastic2link") return std::make_unique<ElasticArm>(world, c.elastic);
  unknown_model(c.model);
}

std::unique_ptr<RobotKinematics> make_kinematics(const RobotConfig& c) {
  if (c.model == "pagilla") return std::make_unique<PagillaKinematics>(c.pagilla);
  if (c.model == "fivebar") return std::make_unique<FivebarKinematics>(c.fivebar);
  if (c.model == "elastic2link") return std::make_unique<ElasticKinematics>(c.elastic);
  unknown_model(c.model);
}

RobotConfig default_robot_config(const std::string& model) {
  if (model == "pagilla") return pagilla_default_config();
  if (model == "fivebar") return fivebar_default_config();
  if (model == "elastic2link") return elastic2link_default_config();
  unknown_model(model);
}

RobotConfig read_robot_config(const toml::table& root, const std::string& source) {
  std::string model = RobotConfig{}.model;
  {
    const Section probe(root, "robot", source, false);
    model = probe.text("model", model, {"pagilla", "fivebar", "elastic2link"});
  }
  std::set<std::string> keys{"model"};
  if (model == "pagilla") keys.insert(pagilla_robot_keys().begin(), pagilla_robot_keys().end());
  if (model == "fivebar") keys.insert(fivebar_robot_keys().begin(), fivebar_robot_keys().end());
  if (model == "elastic2link") keys.insert(elastic2link_robot_keys().begin(), elastic2link_robot_keys().end());
  const Section robot(root, "robot", source, keys);
  if (model == "pagilla") return read_pagilla_robot(robot);
  if (model == "fivebar") return read_fivebar_robot(robot);
  if (model == "elastic2link") return read_elastic2link_robot(robot);
  unknown_model(model);
}

}  // namespace hil::plant
