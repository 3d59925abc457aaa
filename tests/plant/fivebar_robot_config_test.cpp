// [robot] of robot.model = "fivebar" through the catalog's reader.
#include "plant/fivebar_robot_config.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "plant/ode_runtime.hpp"
#include "plant/robot_catalog.hpp"

namespace hil::plant {
namespace {

RobotConfig read(const std::string& text) { return read_robot_config(toml::parse(text), "s.toml"); }

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const PlantConfigError& e) {
    return e.what();
  }
  return "";
}

// Eq. 1–2, written again.
std::array<double, 2> end_point(const std::vector<double>& q) {
  return {0.26 * std::cos(q[0]) - 0.38 * std::cos(q[1]), 0.26 * std::sin(q[0]) - 0.38 * std::sin(q[1])};
}

TEST(FivebarRobotConfig, DefaultsAreTheStructsAndTheExperimentsStart) {
  const RobotConfig c = read("[robot]\nmodel = \"fivebar\"\n");
  EXPECT_EQ(c.model, "fivebar");
  EXPECT_DOUBLE_EQ(c.fivebar.balancer.lift_force_n, 12.0);
  EXPECT_DOUBLE_EQ(c.fivebar.end_mass_kg, 0.35);
  ASSERT_EQ(c.q0_rad.size(), 2u);
  const auto p = end_point(c.q0_rad);
  EXPECT_NEAR(p[0], 0.28, 1e-12);
  EXPECT_NEAR(p[1], 0.22, 1e-12);
  EXPECT_GT(std::sin(c.q0_rad[1] - c.q0_rad[0]), 0.0);
  EXPECT_EQ(c.qd0_rad_s, (std::vector<double>{0.0, 0.0}));
}

TEST(FivebarRobotConfig, ReadsTheKeys) {
  const RobotConfig c = read(
      "[robot]\nmodel = \"fivebar\"\nend_mass_kg = 0.13\nlift_force_n = 0\nbalancer_spring_rate_n_per_m = 5.0\n"
      "rail_height_m = 0.9\ntrolley_rolling_friction = 0.01\ncoulomb_friction_nm = [0.1, 0.2]\n"
      "start_tool_m = [0.3, 0.0]\nassembly = \"negative\"\n");
  EXPECT_DOUBLE_EQ(c.fivebar.end_mass_kg, 0.13);
  EXPECT_FALSE(c.fivebar.balancer.enabled());
  EXPECT_DOUBLE_EQ(c.fivebar.balancer.spring_rate_n_per_m, 5.0);
  EXPECT_DOUBLE_EQ(c.fivebar.balancer.rail_height_m, 0.9);
  EXPECT_DOUBLE_EQ(c.fivebar.balancer.trolley_rolling_friction, 0.01);
  EXPECT_DOUBLE_EQ(c.fivebar.coulomb_friction_nm[1], 0.2);
  const auto p = end_point(c.q0_rad);
  EXPECT_NEAR(p[0], 0.3, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  EXPECT_LT(std::sin(c.q0_rad[1] - c.q0_rad[0]), 0.0);
}

TEST(FivebarRobotConfig, ErrorsNameTheKey) {
  EXPECT_NE(error_of("[robot]\nmodel = \"fivebar\"\nlift_force_n = -1\n").find("robot.lift_force_n"),
            std::string::npos);
  EXPECT_NE(error_of("[robot]\nmodel = \"fivebar\"\nstart_tool_m = [0.7, 0.0]\n").find("outside the five-bar's reach"),
            std::string::npos);
  EXPECT_NE(error_of("[robot]\nmodel = \"fivebar\"\nq0_rad = [1, 3]\nstart_tool_m = [0.3, 0.0]\n").find("not both"),
            std::string::npos);
  EXPECT_NE(error_of("[robot]\nmodel = \"fivebar\"\nlink1_length_m = 0.3\n").find("robot.link1_length_m"),
            std::string::npos);  // Table 1's geometry is not a key
}

TEST(FivebarRobotConfig, CatalogBuildsTheArmAtTheStartPose) {
  const RobotConfig c = default_robot_config("fivebar");
  OdeWorld ode;
  const auto robot = make_robot(ode.world(), c);
  const auto kin = make_kinematics(c);
  robot->set_joint_state(c.q0_rad, c.qd0_rad_s);
  EXPECT_EQ(robot->joint_count(), 2u);
  EXPECT_LT((robot->tool_state().p_WT_W - kin->tool_position_W(c.q0_rad)).norm(), 1e-12);
  EXPECT_NEAR(robot->tool_state().p_WT_W.x(), 0.28, 1e-12);
}

}  // namespace
}  // namespace hil::plant
