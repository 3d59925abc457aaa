// run_plant_session(): the plant program's body on an in-process bus.
#include "plant/plant_session.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "drivers/can/loopback_bus.hpp"

namespace hil::plant {
namespace {

const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_plant_session_" + name)).string();
}

TEST(PlantSession, StoppedAtOnceItHasBootedTheDrivesAndWrittenItsFiles) {
  spdlog::set_level(spdlog::level::warn);
  auto net = can::LoopbackNetwork::create("plant_session_test");
  auto plant_bus = net->endpoint();
  auto observer = net->endpoint();
  const std::atomic<bool> stop{true};
  const PlantSessionOptions options{temp_path("truth.csv"), temp_path("profile.csv"), 1, false, nullptr};
  const auto result = run_plant_session(*plant_bus, load_plant_config(kScenario), options, stop);
  EXPECT_EQ(result.exit_status, 0) << result.error;
  EXPECT_EQ(result.syncs, 0u);
  EXPECT_DOUBLE_EQ(result.sim_time_s, 0.0);
  int boot_ups = 0;
  while (auto ev = observer->receive(std::chrono::microseconds(0)))
    if (auto* rf = std::get_if<can::ReceivedFrame>(&*ev))
      boot_ups += (rf->frame.id == 0x701 || rf->frame.id == 0x702) && rf->frame.length == 1 && rf->frame.data[0] == 0;
  EXPECT_EQ(boot_ups, 2);
  std::ifstream truth(options.truth_path);
  std::string header;
  std::getline(truth, header);
  EXPECT_EQ(header.rfind("t_s,q1_rad,", 0), 0u) << header;
  EXPECT_TRUE(std::filesystem::exists(options.profile_path));
}

TEST(PlantSession, AnUnwritableTruthIsAFailureWithItsPathNotAnException) {
  spdlog::set_level(spdlog::level::off);
  auto net = can::LoopbackNetwork::create("plant_session_test");
  auto plant_bus = net->endpoint();
  const std::atomic<bool> stop{true};
  PlantSessionOptions options;
  options.truth_path = "/nonexistent-dir/truth.csv";
  const auto result = run_plant_session(*plant_bus, load_plant_config(kScenario), options, stop);
  EXPECT_EQ(result.exit_status, 1);
  EXPECT_NE(result.error.find("/nonexistent-dir/truth.csv"), std::string::npos) << result.error;
}

// A device list changed after loading (not through the reader's check) is
// still refused by the session before it serves the bus: no boot-up, no frame.
TEST(PlantSession, ACollidingCanIdLayoutIsRefusedBeforeAnyFrame) {
  spdlog::set_level(spdlog::level::off);
  auto net = can::LoopbackNetwork::create("plant_session_test");
  auto plant_bus = net->endpoint();
  auto observer = net->endpoint();
  PlantConfig config = load_plant_config(kScenario);
  config.devices.list.sensor.base = 0x20;  // the ATI factory base: 0x200..0x20F
  const std::atomic<bool> stop{true};
  const auto result = run_plant_session(*plant_bus, config, PlantSessionOptions{}, stop);
  EXPECT_NE(result.exit_status, 0);
  EXPECT_EQ(result.error.rfind("devices.sensor_base: CAN ID 0x201: READ_SG reply 2 of the ATI sensor (base 0x20", 0),
            0u)
      << result.error;
  EXPECT_NE(result.error.find("RPDO1 of drive node 1"), std::string::npos) << result.error;
  EXPECT_FALSE(observer->receive(std::chrono::microseconds(0)).has_value()) << "a frame was sent";
}

}  // namespace
}  // namespace hil::plant
