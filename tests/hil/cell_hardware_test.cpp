// hil/controller/cell_hardware.hpp: the controller's hardware interface,
// built from a device list; read/write never throw and say why they fail.
// (The full cycle against the emulated cell: control_loop_test.cpp.)
#include "hil/controller/cell_hardware.hpp"

#include <gtest/gtest.h>

#include "drivers/can/loopback_bus.hpp"

namespace hil::controller {
namespace {

CellHardwareConfig config_for(const hil::cell::DeviceList& devices) {
  CellHardwareConfig c;
  c.devices = devices;
  for (const auto& d : devices.drives) {
    hil::cia402::DriveMasterConfig m;
    m.node_id = d.node_id;
    c.drives.push_back(m);
  }
  return c;
}

hil::cell::DeviceList three_drives() {
  hil::cell::DeviceList d = hil::cell::robot_devices("pagilla");
  d.drives.push_back(hil::cell::DriveSpec{3, "wrist", "test drive", 10.0, 10.0, 4096.0, {hil::cell::Encoder::kMotor}});
  return d;
}

TEST(CellHardware, TheDeviceListDecidesTheJoints) {
  auto net = can::LoopbackNetwork::create("cell_hardware_joints");
  auto bus = net->endpoint();
  CellHardware two(*bus, config_for(hil::cell::robot_devices("pagilla")));
  EXPECT_EQ(two.joint_count(), 2u);
  CellHardware three(*bus, config_for(three_drives()));
  EXPECT_EQ(three.joint_count(), 3u);
  EXPECT_FALSE(three.active());
}

TEST(CellHardware, AnInconsistentListIsRefusedBeforeAnythingIsSent) {
  auto net = can::LoopbackNetwork::create("cell_hardware_bad");
  auto bus = net->endpoint();
  auto spy = net->endpoint();
  auto devices = three_drives();
  devices.drives[2].node_id = 1;
  try {
    CellHardware hw(*bus, config_for(devices));
    FAIL() << "a duplicate node ID was accepted";
  } catch (const hil::cell::DeviceListError& e) {
    EXPECT_NE(std::string(e.what()).find("devices.drive[3].node_id: node 1 is already used by devices.drive[1]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(spy->receive(std::chrono::milliseconds(10)).has_value());
}

TEST(CellHardware, ReadAndWriteBeforeActivateReturnAStatusNotAThrow) {
  auto net = can::LoopbackNetwork::create("cell_hardware_inactive");
  auto bus = net->endpoint();
  CellHardware hw(*bus, config_for(hil::cell::robot_devices("pagilla")));
  hil::control::CellMeasurement m;
  const HardwareResult r = hw.read(std::chrono::steady_clock::now(), m);
  EXPECT_EQ(r.status, HardwareStatus::kError);
  EXPECT_EQ(r.fault.kind, HardwareFault::Kind::kNotActive);
  const double torque_nm[2] = {1.0, 2.0};
  EXPECT_EQ(hw.write(torque_nm).fault.kind, HardwareFault::Kind::kNotActive);
  hw.deactivate();  // idempotent, never throws
  hw.deactivate();
}

TEST(CellHardware, DescribesEachFaultWithTheDevicesOfTheList) {
  auto net = can::LoopbackNetwork::create("cell_hardware_describe");
  auto bus = net->endpoint();
  CellHardware hw(*bus, config_for(three_drives()));
  HardwareFault late{HardwareFault::Kind::kDriveFeedbackLate};
  late.missing_mask = 0b101;
  EXPECT_EQ(hw.describe(late), "no TPDO from drive(s) 1 3");
  EXPECT_EQ(hw.describe({HardwareFault::Kind::kSensorReplyLate}), "no F/T sensor reply (base 0x01)");
  HardwareFault fault{HardwareFault::Kind::kDriveFault};
  fault.node_id = 2;
  fault.statusword = 0x0218;
  fault.error_code = 0x2310;
  EXPECT_EQ(hw.describe(fault), "drive node 2 reports a fault (statusword 0x0218, error code 0x2310)");
  fault.kind = HardwareFault::Kind::kDriveHeartbeatLost;
  EXPECT_NE(hw.describe(fault).find("a lost heartbeat"), std::string::npos);
  // A communication fault names its reason (EMCY manufacturer byte 0) and
  // what to widen.
  fault.kind = HardwareFault::Kind::kDriveFault;
  fault.error_code = 0x8100;
  fault.error_detail = 1;
  EXPECT_EQ(hw.describe(fault).rfind("drive node 2 reports a fault (statusword 0x0218, error code 0x8100): SYNC loss", 0), 0u)
      << hw.describe(fault);
  EXPECT_NE(hw.describe(fault).find("pacing.drive_sync_timeout_periods"), std::string::npos);
  fault.error_detail = 2;
  EXPECT_NE(hw.describe(fault).find("NMT left operational"), std::string::npos);
  fault.error_detail = 9;  // unknown reason: nothing invented
  EXPECT_EQ(hw.describe(fault), "drive node 2 reports a fault (statusword 0x0218, error code 0x8100)");
}

}  // namespace
}  // namespace hil::controller
