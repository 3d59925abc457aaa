// hil/controller/bus_setup.hpp: the drives' and the group's settings from
// the controller's configuration.
#include "hil/controller/bus_setup.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace hil::controller {
namespace {

ControllerProgramConfig config_of(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return load_controller_config(path.string());
}

// Lockstep: the SYNC supervision (0x2000, at most 255 periods) outlasts the
// lockstep deadline; when 255 periods cannot (0.5 ms × 255 = 127 ms against
// 0.5 s) it is off, and TPDO2 comes with every SYNC (the walk repeats).
TEST(BusSetup, LockstepSyncSupervisionOutlastsTheDeadlineOrIsOff) {
  const auto slow = hardware_config(config_of("bs_4ms", "[pacing]\nmode = \"lockstep\"\nperiod_s = 0.004\n"));
  ASSERT_FALSE(slow.drives.empty());
  const double deadline_s = config_of("bs_4ms_b", "[pacing]\nmode = \"lockstep\"\n").pacing.lockstep_timeout_s;
  ASSERT_TRUE(slow.drives[0].sync_timeout_factor.has_value());
  EXPECT_GT(*slow.drives[0].sync_timeout_factor * 0.004, deadline_s);
  EXPECT_EQ(slow.drives[0].tpdo2_transmission_type, 1);
  const auto fast = hardware_config(config_of("bs_05ms", "[pacing]\nmode = \"lockstep\"\nperiod_s = 0.0005\n"));
  ASSERT_TRUE(fast.drives[0].sync_timeout_factor.has_value());
  EXPECT_EQ(*fast.drives[0].sync_timeout_factor, 0);
  // Realtime keeps the event-driven statusword of the lab's bus.
  const auto rt = hardware_config(config_of("bs_rt", "[pacing]\nmode = \"realtime\"\nperiod_s = 0.004\n"));
  EXPECT_EQ(rt.drives[0].tpdo2_transmission_type, 0xFF);
}

// devices.can_fd reaches every drive's master configuration; off by default.
TEST(BusSetup, CanFdIsPassedToEveryDrive) {
  const auto classic = hardware_config(config_of("bs_classic", "[robot]\nmodel = \"elastic2link\"\n"));
  const auto fd = hardware_config(
      config_of("bs_fd", "[robot]\nmodel = \"elastic2link\"\n[devices]\ncan_fd = true\n"));
  ASSERT_EQ(fd.drives.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_FALSE(classic.drives[j].can_fd);
    EXPECT_TRUE(fd.drives[j].can_fd);
    EXPECT_GT(fd.drives[j].load_counts_per_rev, 0u);
  }
  EXPECT_TRUE(fd.devices.can_fd);
}

}  // namespace
}  // namespace hil::controller
