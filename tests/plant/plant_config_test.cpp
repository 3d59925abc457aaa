// Scenario-file parsing: defaults, units, clear errors naming the key.
#include "plant/plant_config.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

std::string error_of(const std::string& toml) {
  try {
    parse_plant_config(toml, "s.toml");
  } catch (const PlantConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantConfig, EmptyFileGivesTheCellMdDefaults) {
  const PlantConfig c = parse_plant_config("", "s.toml");
  EXPECT_DOUBLE_EQ(c.workpiece.surface_y_m, 0.55);
  EXPECT_DOUBLE_EQ(c.workpiece.zeta_m, 0.0);
  EXPECT_DOUBLE_EQ(c.devices.drives[0].torque_limit_nm, 245.0);
  EXPECT_DOUBLE_EQ(c.devices.drives[1].torque_limit_nm, 40.0);
  EXPECT_DOUBLE_EQ(c.devices.drives[0].counts_per_rev, 156400.0);
  EXPECT_DOUBLE_EQ(c.sim.step_s, 1e-4);
  EXPECT_DOUBLE_EQ(c.sim.period_s, 0.004);
  EXPECT_DOUBLE_EQ(c.workpiece.workpiece_stiffness_n_per_m(), kNormalRigidityStiffness_n_per_m);
  // start at C = (0.20, 0.35) with q2 > 0
  const double x = 0.5 * std::cos(c.q0_rad[0]) + 0.4 * std::cos(c.q0_rad[0] + c.q0_rad[1]);
  const double y = 0.5 * std::sin(c.q0_rad[0]) + 0.4 * std::sin(c.q0_rad[0] + c.q0_rad[1]);
  EXPECT_NEAR(x, 0.20, 1e-12);
  EXPECT_NEAR(y, 0.35, 1e-12);
  EXPECT_GT(c.q0_rad[1], 0.0);
}

TEST(PlantConfig, ReadsTheSectionsItOwns) {
  const PlantConfig c = parse_plant_config(R"(
[workpiece]
zeta_m = 0.0025
rigidity = "high"
[tool]
kind = "cutter"
radius_m = 0.01
[process]
model = "grinding"
xi = 1.5
allowance_m = 0.0005
[devices]
sensor_cutoff_hz = 150
torque_time_constant_s = 0.002
[plant]
step_s = 0.0001
[pacing]
period_s = 0.001
mode = "realtime"
)",
                                           "s.toml");
  EXPECT_DOUBLE_EQ(c.workpiece.true_surface_y_m(), 0.55 - 0.0025);
  EXPECT_DOUBLE_EQ(c.workpiece.workpiece_stiffness_n_per_m(), kHighRigidityStiffness_n_per_m);
  EXPECT_EQ(c.tool.kind, ToolKind::kCutter);
  EXPECT_EQ(c.process.params.kind, ProcessKind::kGrinding);
  EXPECT_DOUBLE_EQ(c.process.params.xi, 1.5);
  EXPECT_DOUBLE_EQ(c.devices.sensor.cutoff_hz, 150.0);
  EXPECT_DOUBLE_EQ(c.devices.drives[1].torque_time_constant_s, 0.002);
  EXPECT_DOUBLE_EQ(c.sim.period_s, 0.001);
}

TEST(PlantConfig, AcceptsTheControllersKeysInSharedSections) {
  EXPECT_EQ(error_of(R"(
[robot]
link1_length_m = 0.5
link2_length_m = 0.4
[devices]
drive1_node_id = 1
drive2_node_id = 2
master_node_id = 127
sensor_base = 1
sensor_streaming = false
sensor_mount_angle_rad = 0.0
master_heartbeat_ms = 20
drive_heartbeat_ms = 50
heartbeat_consumer_ms = 200
[trajectory]
anything = 1
[controller]
law = "direct"
)"),
            "");
}

TEST(PlantConfig, UnknownKeyIsAnErrorWithASuggestion) {
  const std::string e = error_of("[workpiece]\nzeta_mm = 2.5\n");
  EXPECT_NE(e.find("workpiece.zeta_mm: unknown key; did you mean zeta_m?"), std::string::npos) << e;
  EXPECT_NE(e.find("s.toml"), std::string::npos) << e;
}

TEST(PlantConfig, WrongTypeNamesTheKeyAndTheType) {
  const std::string e = error_of("[workpiece]\nzeta_m = \"2.5 mm\"\n");
  EXPECT_NE(e.find("workpiece.zeta_m: expected a number, got a string"), std::string::npos) << e;
  EXPECT_NE(error_of("[tool]\nkind = \"drill\"\n").find("tool.kind: \"drill\" is not one of"), std::string::npos);
  EXPECT_NE(error_of("[devices]\ntorque_limit_nm = [245]\n").find("devices.torque_limit_nm: expected 2 numbers"),
            std::string::npos);
}

TEST(PlantConfig, OutOfRangeValuesAreErrors) {
  EXPECT_NE(error_of("[workpiece]\nzeta_m = 2.5\n").find("workpiece.zeta_m"), std::string::npos);
  EXPECT_NE(error_of("[pacing]\nperiod_s = 0.00415\n").find("pacing.period_s"), std::string::npos);
  EXPECT_NE(error_of("[robot]\nlink1_length_m = 0.6\n").find("robot.link1_length_m"), std::string::npos);
  EXPECT_NE(error_of("[devices]\nsensor_cutoff_hz = 1500\n").find("devices.sensor_cutoff_hz"), std::string::npos);
  EXPECT_NE(error_of("[workpiece]\nrestitution = 1.5\n").find("workpiece.restitution"), std::string::npos);
  EXPECT_NE(error_of("[robot]\nstart_tool_m = [2.0, 0.0]\n").find("outside the reach"), std::string::npos);
  EXPECT_NE(error_of("[workpiece]\nrigidity = \"custom\"\n").find("workpiece.stiffness_n_per_m"), std::string::npos);
}

TEST(PlantConfig, SyntaxErrorNamesFileLineAndColumn) {
  const std::string e = error_of("[workpiece\nzeta_m = 1\n");
  EXPECT_NE(e.find("s.toml:1:"), std::string::npos) << e;
}

TEST(PlantConfig, MissingFileIsAClearError) {
  EXPECT_THROW(load_plant_config("/nonexistent/scenario.toml"), PlantConfigError);
}

}  // namespace
}  // namespace hil::plant
