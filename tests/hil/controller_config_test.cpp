// The controller's scenario reader (hil/controller/controller_config.cpp):
// documented defaults, values from the file, and errors that name the key.
#include "hil/controller/controller_config.hpp"

#include <gtest/gtest.h>

#include "control/pagilla_law.hpp"
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace hil::controller {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string error_of(const std::string& text) {
  try {
    load_controller_config(write("ctl_bad.toml", text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerConfig, AnEmptyFileGivesTheDocumentedDefaults) {
  const auto c = load_controller_config(write("ctl_empty.toml", ""));
  EXPECT_FALSE(c.pacing.realtime);
  EXPECT_DOUBLE_EQ(c.pacing.period_s, 0.004);
  EXPECT_EQ(c.pacing.max_late_cycles, 2);
  EXPECT_EQ(c.pacing.drive_sync_timeout_periods, 0);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.constrained.f_nd_n, 45.0);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.transition.sgn_boundary_rad_s, 0.1);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.tangent_sign, -1.0);
  EXPECT_EQ(c.devices.drive_heartbeat_timeout_ms, 1000);  // lockstep
  // The controller's own model of the cell: the nominal one.
  EXPECT_EQ(c.robot_model, "pagilla");
  EXPECT_DOUBLE_EQ(c.pagilla.controller.geometry.l1_m, 0.5);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.geometry.l2_m, 0.4);
  EXPECT_DOUBLE_EQ(c.pagilla.tool_radius_m, 0.005);
  EXPECT_DOUBLE_EQ(c.pagilla.sensor_mount_angle_rad, 0.0);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.trajectory.surface_y_m, 0.55);
  // The tool centre follows the nominal surface offset by the 5 mm radius.
  EXPECT_NEAR(hil::control::PagillaLaw::centre_config(c.pagilla).trajectory.surface_y_m, 0.55 - 0.005, 1e-12);
  // The robot's devices: two drives (nodes 1, 2), the ATI board at 0x01.
  ASSERT_EQ(c.devices.list.drives.size(), 2u);
  EXPECT_EQ(c.devices.list.drives[0].node_id, 1);
  EXPECT_EQ(c.devices.list.drives[1].node_id, 2);
  EXPECT_EQ(c.devices.list.sensor.base, 0x01);
}

TEST(ControllerConfig, ValuesComeFromTheFile) {
  const auto c = load_controller_config(write("ctl_values.toml",
                                              "[pacing]\nmode = \"realtime\"\nperiod_s = 0.001\n"
                                              "drive_sync_timeout_periods = 25\n"
                                              "[controller]\nf_nd_n = 15\nlambda_p_per_s = [30, 25]\n"
                                              "[tool]\nradius_m = 0.01\n"
                                              "[control_model]\ntool_radius_m = 0.008\nsensor_mount_angle_rad = 0.1\n"));
  EXPECT_TRUE(c.pacing.realtime);
  EXPECT_DOUBLE_EQ(c.pacing.period_s, 0.001);
  EXPECT_EQ(c.pacing.drive_sync_timeout_periods, 25);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.constrained.f_nd_n, 15.0);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.constrained.Lambda_p(0, 0), 30.0);
  EXPECT_DOUBLE_EQ(c.pagilla.controller.constrained.Lambda_p(1, 1), 25.0);
  EXPECT_EQ(c.devices.drive_heartbeat_timeout_ms, 150);  // realtime default
  // The controller never reads the plant's true tool radius (tool.radius_m):
  // its model says 8 mm, so a calibration error can be simulated.
  EXPECT_DOUBLE_EQ(c.pagilla.tool_radius_m, 0.008);
  EXPECT_DOUBLE_EQ(c.pagilla.sensor_mount_angle_rad, 0.1);
  EXPECT_NEAR(hil::control::PagillaLaw::centre_config(c.pagilla).trajectory.surface_y_m, 0.55 - 0.008, 1e-12);
}

TEST(ControllerConfig, AMistypedKeyIsNamedWithTheNearestKnownKey) {
  const auto e = error_of("[controller]\nlamda_in_nm = 0.6\n");
  EXPECT_NE(e.find("controller.lamda_in_nm: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean lambda_in_nm?"), std::string::npos) << e;
}

TEST(ControllerConfig, BadValuesNameTheKeyAndTheProblem) {
  EXPECT_NE(error_of("[pacing]\nperiod_s = -0.004\n").find("pacing.period_s: must be > 0 (got -0.004)"),
            std::string::npos);
  EXPECT_NE(error_of("[pacing]\nmode = \"fast\"\n").find("pacing.mode: \"fast\" is not one of"), std::string::npos);
  EXPECT_NE(error_of("[pacing]\nmax_late_cycles = 1.5\n").find("pacing.max_late_cycles: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[controller]\nlambda_p_per_s = [1, 2, 3]\n").find("expected 2 numbers, got 3"),
            std::string::npos);
  EXPECT_NE(error_of("[[devices.drive]]\nnode_id = 2\n[[devices.drive]]\nnode_id = 2\n")
                .find("devices.drive[2].node_id: node 2 is already used by devices.drive[1].node_id"),
            std::string::npos)
      << error_of("[[devices.drive]]\nnode_id = 2\n[[devices.drive]]\nnode_id = 2\n");
  EXPECT_NE(error_of("[devices]\ndrive1_node_id = 2\n").find("[[devices.drive]]"), std::string::npos)
      << error_of("[devices]\ndrive1_node_id = 2\n");
  EXPECT_NE(error_of("[[devices.drive]]\nnode_id = 3\n").find("the pagilla law commands 2 joints"), std::string::npos)
      << error_of("[[devices.drive]]\nnode_id = 3\n");
  EXPECT_NE(error_of("[robot]\nmodel = \"scara\"\n").find("robot.model: \"scara\" is not one of \"pagilla\""),
            std::string::npos)
      << error_of("[robot]\nmodel = \"scara\"\n");
  EXPECT_NE(error_of("[pacing]\nperiod_s = \"4 ms\"\n").find("pacing.period_s: expected a number, got a string"),
            std::string::npos);
}

TEST(ControllerConfig, SharedSectionsAcceptThePlantsKeys) {
  // [workpiece] is read by both programs: the controller must not refuse
  // the plant's keys there (the plant checks the union).
  EXPECT_NO_THROW(load_controller_config(write("ctl_shared.toml", "[workpiece]\nzeta_m = 0.005\nrigidity = \"high\"\n")));
}

TEST(ControllerConfig, ASyntaxErrorNamesTheLine) {
  const auto e = error_of("[pacing]\nperiod_s = = 3\n");
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
}

}  // namespace
}  // namespace hil::controller
