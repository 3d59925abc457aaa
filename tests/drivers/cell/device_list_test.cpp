// The cell's device list: the CiA 401 analogue sensor kind, its node ID in
// the collision check and the reader, and the five-bar default list.
#include "drivers/cell/device_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <toml++/toml.h>

#include "drivers/cell/device_list_reader.hpp"

namespace hil::cell {
namespace {

std::string error_of(const DeviceList& d) {
  try {
    d.validate();
  } catch (const DeviceListError& e) {
    return e.what();
  }
  return "";
}

TEST(ForceSensorKind, Cia401AnalogInputIsNamedCia401Analog) {
  EXPECT_STREQ(to_string(ForceSensorKind::kCia401AnalogInput), "cia401_analog");
  EXPECT_EQ(force_sensor_kind("cia401_analog"), ForceSensorKind::kCia401AnalogInput);
  EXPECT_EQ(force_sensor_kind("ati_netcanoem"), ForceSensorKind::kAtiNetCanOem);
  try {
    force_sensor_kind("jr3");
    FAIL();
  } catch (const DeviceListError& e) {
    EXPECT_NE(std::string(e.what()).find("\"cia401_analog\""), std::string::npos) << e.what();
  }
}

TEST(RobotDevices, FivebarHasTwoDrivesOfTable2AndTheCia401Module) {
  const DeviceList d = robot_devices("fivebar");
  ASSERT_EQ(d.drives.size(), 2u);
  EXPECT_EQ(d.drives[0].name, "motor1");
  EXPECT_EQ(d.drives[1].name, "motor2");
  EXPECT_EQ(d.drives[0].node_id, 1);
  EXPECT_EQ(d.drives[1].node_id, 2);
  EXPECT_DOUBLE_EQ(d.drives[0].rated_torque_nm, 2.0);
  EXPECT_DOUBLE_EQ(d.drives[1].rated_torque_nm, 3.9);
  EXPECT_DOUBLE_EQ(d.drives[0].counts_per_rev, 102400.0);
  EXPECT_DOUBLE_EQ(d.drives[1].counts_per_rev, 102400.0);
  EXPECT_EQ(d.sensor.kind, ForceSensorKind::kCia401AnalogInput);
  EXPECT_EQ(d.sensor.node_id, 3);
  EXPECT_NO_THROW(d.validate());
  const auto models = known_robot_models();
  EXPECT_NE(std::find(models.begin(), models.end(), "fivebar"), models.end());
  EXPECT_NE(std::find(models.begin(), models.end(), "pagilla"), models.end());
}

TEST(RobotDevices, PagillaKeepsItsAtiSensor) {
  const DeviceList d = robot_devices("pagilla");
  EXPECT_EQ(d.sensor.kind, ForceSensorKind::kAtiNetCanOem);
  EXPECT_EQ(d.sensor.base, 0x01);
  EXPECT_EQ(d.drives.at(0).name, "base");
}

TEST(DeviceList, Cia401NodeIdMustNotCollideWithADriveOrTheMaster) {
  DeviceList d = robot_devices("fivebar");
  d.sensor.node_id = 2;
  const std::string drive = error_of(d);
  EXPECT_NE(drive.find("devices.sensor_node_id: node 2 is already used by devices.drive[2].node_id"),
            std::string::npos)
      << drive;
  d.sensor.node_id = 0x7F;
  const std::string master = error_of(d);
  EXPECT_NE(master.find("devices.sensor_node_id: node 127 is already used by devices.master_node_id"),
            std::string::npos)
      << master;
  d.sensor.node_id = 0;
  EXPECT_NE(error_of(d).find("is not a CANopen node ID"), std::string::npos);
  // The ATI sensor does not use node_id: node 1 there is no collision.
  DeviceList p = robot_devices("pagilla");
  p.sensor.node_id = 1;
  EXPECT_EQ(error_of(p), "");
}

TEST(DeviceListReader, ReadsTheSensorNodeIdAndKind) {
  const toml::table root = toml::parse(
      "[devices]\nsensor_kind = \"cia401_analog\"\nsensor_node_id = 9\n");
  const DeviceList d = read_device_list(root, "test.toml", "pagilla");
  EXPECT_EQ(d.sensor.kind, ForceSensorKind::kCia401AnalogInput);
  EXPECT_EQ(d.sensor.node_id, 9);
  EXPECT_TRUE(device_list_keys().count("sensor_node_id"));

  const toml::table clash = toml::parse("[devices]\nsensor_node_id = 1\n");
  try {
    read_device_list(clash, "clash.toml", "fivebar");
    FAIL();
  } catch (const DeviceListError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("clash.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("devices.drive[1].node_id"), std::string::npos) << m;
  }
}

TEST(DeviceListReader, CanFdIsOffUnlessTheScenarioTurnsItOn) {
  for (const char* model : {"pagilla", "fivebar", "elastic2link"})
    EXPECT_FALSE(read_device_list(toml::parse(""), "none.toml", model).can_fd) << model;
  EXPECT_TRUE(read_device_list(toml::parse("[devices]\ncan_fd = true\n"), "fd.toml", "elastic2link").can_fd);
  EXPECT_TRUE(device_list_keys().count("can_fd"));
  try {
    read_device_list(toml::parse("[devices]\ncan_fd = 1\n"), "fd.toml", "elastic2link");
    FAIL() << "an integer taken for can_fd";
  } catch (const DeviceListError& e) {
    EXPECT_NE(std::string(e.what()).find("devices.can_fd"), std::string::npos) << e.what();
  }
}

TEST(Encoder, BothKindsHaveTheirNames) {
  EXPECT_STREQ(to_string(Encoder::kMotor), "motor");
  EXPECT_STREQ(to_string(Encoder::kLoad), "load");
}

TEST(RobotDevices, Elastic2linkHasTwoGearedDrivesInMotorUnits) {
  const DeviceList d = robot_devices("elastic2link");
  ASSERT_EQ(d.drives.size(), 2u);
  for (const auto& drive : d.drives) {
    EXPECT_DOUBLE_EQ(drive.gear_ratio, 100.0);  // Table 1: reduction 100
    EXPECT_DOUBLE_EQ(drive.counts_per_rev, 131072.0);
    EXPECT_DOUBLE_EQ(drive.rated_torque_nm, 1.3);
    EXPECT_DOUBLE_EQ(drive.torque_limit_nm, 3.9);
    EXPECT_TRUE(drive.holding_brake);
  }
  EXPECT_EQ(d.drives[0].node_id, 1);
  EXPECT_EQ(d.drives[1].node_id, 2);
  EXPECT_NO_THROW(d.validate());
  const auto models = known_robot_models();
  EXPECT_NE(std::find(models.begin(), models.end(), "elastic2link"), models.end());
  // The other robots are direct drives.
  EXPECT_DOUBLE_EQ(robot_devices("pagilla").drives[0].gear_ratio, 1.0);
  EXPECT_DOUBLE_EQ(robot_devices("fivebar").drives[1].gear_ratio, 1.0);
}

TEST(DeviceListReader, ReadsTheGearRatioAndRefusesANonPositiveOne) {
  const DeviceList d = read_device_list(
      toml::parse("[[devices.drive]]\nnode_id = 1\ngear_ratio = 50.0\n[[devices.drive]]\nnode_id = 2\n"), "g.toml",
      "elastic2link");
  EXPECT_DOUBLE_EQ(d.drives[0].gear_ratio, 50.0);
  EXPECT_DOUBLE_EQ(d.drives[1].gear_ratio, 100.0) << "a key not given keeps the robot's default";
  for (const char* bad : {"0.0", "-2.0"}) {
    try {
      read_device_list(toml::parse(std::string("[[devices.drive]]\ngear_ratio = ") + bad + "\n"), "g.toml", "pagilla");
      ADD_FAILURE() << "accepted gear_ratio = " << bad;
    } catch (const DeviceListError& e) {
      EXPECT_NE(std::string(e.what()).find("devices.drive[1].gear_ratio"), std::string::npos) << e.what();
    }
  }
  DriveSpec spec;
  spec.gear_ratio = std::numeric_limits<double>::quiet_NaN();
  try {
    spec.validate("devices.drive[3]");
    ADD_FAILURE() << "accepted a NaN gear ratio";
  } catch (const DeviceListError& e) {
    EXPECT_NE(std::string(e.what()).find("devices.drive[3].gear_ratio"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::cell
