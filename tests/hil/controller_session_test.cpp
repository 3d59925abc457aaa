// run_controller_session(): the controller program's body, its failures
// before the cyclic part (the whole run is in loopback_run_test.cpp).
#include "hil/controller/controller_session.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "drivers/can/loopback_bus.hpp"

namespace hil::controller {
namespace {

const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

TEST(ControllerSession, AnUnwritableCycleLogEndsItBeforeTheBusIsTouched) {
  spdlog::set_level(spdlog::level::off);
  auto net = can::LoopbackNetwork::create("controller_session_test");
  auto bus = net->endpoint();
  auto observer = net->endpoint();
  ControllerSessionOptions options;
  options.log_path = "/nonexistent-dir/controller.csv";
  const std::atomic<bool> stop{false};
  const auto r = run_controller_session(*bus, load_controller_config(kScenario), options, stop);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.error.find("/nonexistent-dir/controller.csv"), std::string::npos) << r.error;
  EXPECT_EQ(r.loop.cycles, 0);
  EXPECT_FALSE(observer->receive(std::chrono::microseconds(0)).has_value()) << "a frame was sent";
}

// A device list changed after loading (not through the reader's check) is
// still refused before the bus is touched: no NMT, no SDO, no SYNC.
TEST(ControllerSession, ACollidingCanIdLayoutIsRefusedBeforeAnyFrame) {
  spdlog::set_level(spdlog::level::off);
  auto net = can::LoopbackNetwork::create("controller_session_test");
  auto bus = net->endpoint();
  auto observer = net->endpoint();
  auto cfg = load_controller_config(kScenario);
  cfg.devices.list.drives[1].node_id = 0x7F;  // the master's node
  const std::atomic<bool> stop{false};
  const auto r = run_controller_session(*bus, cfg, {}, stop);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.error.rfind("devices.drive[2].node_id: node 127 is already used by devices.master_node_id: ", 0), 0u)
      << r.error;
  EXPECT_NE(r.error.find("heartbeat 0x77F"), std::string::npos) << r.error;
  EXPECT_EQ(r.loop.cycles, 0);
  EXPECT_FALSE(observer->receive(std::chrono::microseconds(0)).has_value()) << "a frame was sent";
}

TEST(ControllerSession, WithoutDevicesBringUpFailsAndNoCycleRuns) {
  spdlog::set_level(spdlog::level::off);
  auto net = can::LoopbackNetwork::create("controller_session_test");
  auto bus = net->endpoint();
  const std::atomic<bool> stop{false};
  const auto r = run_controller_session(*bus, load_controller_config(kScenario), {}, stop);
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_EQ(r.error.rfind("bring-up failed: ", 0), 0u) << r.error;
  EXPECT_EQ(r.loop.cycles, 0);
}

TEST(ControllerSession, ValidatesTheLawAndGivesTheTaskDuration) {
  auto cfg = load_controller_config(kScenario);
  EXPECT_NEAR(validate_controller_law(cfg), 1.0 + 1.5 + 2.5 + 1.0, 1e-12);  // the scenario's [trajectory]
}

}  // namespace
}  // namespace hil::controller
