#include "drivers/can/bus_factory.hpp"

#include <gtest/gtest.h>

using namespace hil::can;
using namespace std::chrono_literals;

TEST(BusSpec, PlainNameIsSocketCanWithDefaults) {
  const auto s = parse_bus_spec("vcan0");
  EXPECT_EQ(s.kind, BusSpec::Kind::kSocketCan);
  EXPECT_EQ(s.name, "vcan0");
  EXPECT_FALSE(s.socketcan.fd);
  EXPECT_TRUE(s.socketcan.loopback);
  EXPECT_EQ(s.socketcan.transmit_wait, 50ms);
}

TEST(BusSpec, SocketCanPrefixAndOptions) {
  const auto s = parse_bus_spec("socketcan:can1,fd,own,no-loopback,no-errors,tx-wait-ms=7");
  EXPECT_EQ(s.kind, BusSpec::Kind::kSocketCan);
  EXPECT_EQ(s.name, "can1");
  EXPECT_TRUE(s.socketcan.fd);
  EXPECT_TRUE(s.socketcan.receive_own_messages);
  EXPECT_FALSE(s.socketcan.loopback);
  EXPECT_EQ(s.socketcan.error_mask, 0u);
  EXPECT_EQ(s.socketcan.transmit_wait, 7ms);
}

TEST(BusSpec, LoopbackWithOwn) {
  const auto s = parse_bus_spec("loopback:cell,own");
  EXPECT_EQ(s.kind, BusSpec::Kind::kLoopback);
  EXPECT_EQ(s.name, "cell");
  EXPECT_TRUE(s.receive_own);
}

TEST(BusSpec, BadSpecsNameTheOffendingPart) {
  auto message = [](const std::string& spec) {
    try {
      parse_bus_spec(spec);
    } catch (const CanBusError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("").find("empty"), std::string::npos);
  EXPECT_NE(message("vcan0,turbo").find("unknown option 'turbo'"), std::string::npos);
  EXPECT_NE(message("vcan0,tx-wait-ms=abc").find("'abc'"), std::string::npos);
  EXPECT_NE(message("vcan0,tx-wait-ms=-1").find("'-1'"), std::string::npos);
  EXPECT_NE(message("loopback:").find("network name"), std::string::npos);
  EXPECT_NE(message("loopback:x,fd").find("unknown option 'fd'"), std::string::npos);
  EXPECT_NE(message("socketcan:").find("empty CAN interface name"), std::string::npos);
  EXPECT_NE(message("a-very-long-interface-name").find("at most 15"), std::string::npos);
}

TEST(OpenBus, LoopbackEndpointsOfOneNameShareTheWire) {
  auto a = open_bus("loopback:factory-test");
  auto b = open_bus("loopback:factory-test");
  auto other = open_bus("loopback:factory-test-other");
  EXPECT_EQ(a->name(), "loopback:factory-test");
  a->send(CanFrame::classic(0x123, {1, 2}));
  const auto got = b->receive_frame(100ms);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x123, {1, 2}));
  EXPECT_FALSE(other->receive_frame(0us).has_value());
  EXPECT_FALSE(a->receive_frame(0us).has_value());  // no own frames unless ",own"
}

TEST(OpenBus, LoopbackNetworkLivesWhileAnEndpointDoes) {
  std::weak_ptr<LoopbackNetwork> weak = shared_loopback_network("factory-lifetime");
  EXPECT_TRUE(weak.expired());  // nobody holds it
  auto a = open_bus("loopback:factory-lifetime");
  EXPECT_EQ(shared_loopback_network("factory-lifetime")->name(), "factory-lifetime");
  auto b = open_bus("loopback:factory-lifetime,own");
  b->send(CanFrame::classic(0x1, {}));
  EXPECT_TRUE(a->receive_frame(100ms).has_value());
  EXPECT_TRUE(b->receive_frame(100ms).has_value());
}
