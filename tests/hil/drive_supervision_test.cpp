// The drives' supervision bound and the plant's grace period (docs/safety.md)
// from what the controller writes to the drives (bus_setup.hpp).
#include "hil/runner/drive_supervision.hpp"

#include <gtest/gtest.h>

#include "hil/controller/bus_setup.hpp"
#include "hil/controller/controller_config.hpp"

using namespace hil::runner;

namespace {
DriveSupervision of(const std::string& toml) {
  return drive_supervision(hil::controller::hardware_config(hil::controller::parse_controller_config(toml)));
}
}  // namespace

// Realtime with 0x2000 = 250: SYNC loss after 250 × 4 ms = 1 s, the master's
// heartbeat consumed at 500 ms (the default): the bound is the later, 1 s.
TEST(DriveSupervision, RealtimeBoundIsTheLaterOfHeartbeatAndSyncLoss) {
  const auto s = of("[pacing]\nmode = \"realtime\"\nperiod_s = 0.004\ndrive_sync_timeout_periods = 250\n");
  EXPECT_NEAR(s.heartbeat_consumer_s, 0.5, 1e-12);
  EXPECT_NEAR(s.sync_loss_s, 1.0, 1e-12);
  EXPECT_NEAR(s.bound_s(), 1.0, 1e-12);
  EXPECT_NEAR(plant_grace_s(s, 0.5), 1.5, 1e-12);
  EXPECT_EQ(s.master_node_id, 0x7F);
  EXPECT_EQ(s.drive_node_ids, (std::vector<std::uint8_t>{1, 2}));
  EXPECT_NEAR(s.period_s, 0.004, 1e-12);
}

// Realtime without drive_sync_timeout_periods: the drive keeps its own
// factor 3 (12 ms), so the heartbeat consumer (250 ms here) is the bound.
TEST(DriveSupervision, TheDrivesOwnSyncFactorCountsWhenTheControllerLeavesIt) {
  const auto s = of("[pacing]\nmode = \"realtime\"\n[devices]\nheartbeat_consumer_ms = 250\n");
  EXPECT_NEAR(s.sync_loss_s, 0.012, 1e-12);
  EXPECT_NEAR(s.bound_s(), 0.25, 1e-12);
}

// Lockstep: 0x2000 is widened to ceil(0.5 s / 4 ms) + 1 = 126 periods,
// 0.504 s, just past the 0.5 s heartbeat consumer.
TEST(DriveSupervision, LockstepSyncLossOutlastsTheLockstepDeadline) {
  const auto s = of("[pacing]\nmode = \"lockstep\"\n");
  EXPECT_NEAR(s.sync_loss_s, 0.504, 1e-12);
  EXPECT_NEAR(s.bound_s(), 0.504, 1e-12);
}

// Both supervisions off: the drives never stop by themselves; the grace is the margin.
TEST(DriveSupervision, WithBothOffTheGraceIsTheMargin) {
  const auto s = of("[pacing]\nmode = \"lockstep\"\nperiod_s = 0.0005\n[devices]\nheartbeat_consumer_ms = 0\n");
  EXPECT_EQ(s.bound_s(), 0.0);
  EXPECT_NEAR(plant_grace_s(s, 0.5), 0.5, 1e-12);
}
