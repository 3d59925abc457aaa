// drivers/cell/cell_bus.hpp: the cell's bus opened in its device list's
// frame format, and the refusal of an FD cell on a classic interface.
#include "drivers/cell/cell_bus.hpp"

#include <gtest/gtest.h>

#include <string>

#include "drivers/can/socketcan_bus.hpp"

namespace hil::cell {
namespace {

TEST(CellBus, ALoopbackBusCarriesTheFdFramesOfAnFdCell) {
  auto a = open_cell_bus("loopback:cell-bus-test", true);
  auto b = open_cell_bus("loopback:cell-bus-test", false);
  const std::vector<std::uint8_t> sixteen(16, 0xA5);
  const auto frame = can::CanFrame::fd_frame(0x181, sixteen, false, true);
  a->send(frame);
  const auto got = b->receive_frame(std::chrono::milliseconds(100));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, frame);
}

TEST(CellBus, TheFdRefusalNamesTheKeyTheInterfaceAndTheMtuFix) {
  const std::string m =
      fd_interface_refused("vcan2", can::socketcan_messages::interface_not_fd("vcan2", 16));
  EXPECT_NE(m.find("devices.can_fd = true"), std::string::npos) << m;
  EXPECT_NE(m.find("vcan2 has MTU 16"), std::string::npos) << m;
  EXPECT_NE(m.find("ip link set vcan2 mtu 72"), std::string::npos) << m;
  EXPECT_NE(m.find("--mtu 72"), std::string::npos) << m;
  EXPECT_NE(m.find("devices.can_fd = false"), std::string::npos) << m;
}

TEST(CellBus, ABadSpecIsRefusedAsByOpenBus) {
  EXPECT_THROW(open_cell_bus("", true), can::CanBusError);
  EXPECT_THROW(open_cell_bus("vcan0,bogus", true), can::CanBusError);
}

}  // namespace
}  // namespace hil::cell
