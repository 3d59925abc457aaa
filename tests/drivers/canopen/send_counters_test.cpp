// The cyclic services never throw on a failing bus: each failed send is
// counted in its service's SendCounters with the bus's status, and the
// service recovers when the bus does. The loopback endpoint's fail_sends()
// is the failing transmitter.
#include <gtest/gtest.h>

#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/heartbeat.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/sync.hpp"
#include "test_device.hpp"

namespace hil::canopen {
namespace {

using can::SendErrc;

struct FailingBus {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create("failing");
  std::unique_ptr<can::LoopbackBus> bus = net->endpoint();
  std::unique_ptr<can::LoopbackBus> peer = net->endpoint();
};

TEST(SendCountersOfServices, SyncProducerCountsFailuresAndKeepsItsCounter) {
  FailingBus f;
  SyncProducer sync(*f.bus, 4);
  ASSERT_TRUE(sync.send(0));  // counter 1
  f.bus->fail_sends(SendErrc::kQueueFull);
  EXPECT_FALSE(sync.send(1000));
  EXPECT_FALSE(sync.send(2000));
  EXPECT_EQ(sync.send_counters().sent, 1u);
  EXPECT_EQ(sync.send_counters().failed, 2u);
  EXPECT_EQ(sync.send_counters().last_error, SendErrc::kQueueFull);
  f.bus->fail_sends({});
  const auto e = sync.send(3000);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->counter, 2);  // a lost SYNC does not advance the counter
  EXPECT_EQ(sync.send_counters().sent, 2u);
}

TEST(SendCountersOfServices, HeartbeatProducerReportsAndCountsAFailedHeartbeat) {
  FailingBus f;
  HeartbeatProducer hb(*f.bus, 5, 100);
  f.bus->fail_sends(SendErrc::kInterfaceDown);
  EXPECT_FALSE(hb.send_now(0, NmtState::kOperational));
  EXPECT_FALSE(hb.process(100'000, NmtState::kOperational));  // due, but lost
  EXPECT_EQ(hb.send_counters().failed, 2u);
  EXPECT_EQ(hb.send_counters().sent, 0u);
  EXPECT_EQ(hb.send_counters().last_error, SendErrc::kInterfaceDown);
  EXPECT_EQ(f.peer->pending(), 0u);
}

TEST(SendCountersOfServices, NmtMasterTrySendCountsAndRejectsABadNode) {
  FailingBus f;
  NmtMaster nmt(*f.bus);
  EXPECT_FALSE(nmt.try_send(NmtCommand::kStart, 3));
  EXPECT_EQ(nmt.try_send(NmtCommand::kStart, 200), SendErrc::kInvalidFrame);
  f.bus->fail_sends(SendErrc::kInterfaceGone);
  EXPECT_EQ(nmt.try_send(NmtCommand::kStop, 3), SendErrc::kInterfaceGone);
  EXPECT_THROW(nmt.send(NmtCommand::kStop, 3), can::CanBusError);
  EXPECT_EQ(nmt.send_counters().sent, 1u);
  EXPECT_EQ(nmt.send_counters().failed, 3u);
  const auto frames = f.net->history();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], make_nmt_frame(NmtCommand::kStart, 3));
}

TEST(SendCountersOfServices, EmcyProducerRecordsTheErrorEvenWhenTheFrameIsLost) {
  FailingBus f;
  ObjectDictionary od = test::make_test_od();
  EmcyProducer emcy(od, *f.bus, test::kNode);
  f.bus->fail_sends(SendErrc::kQueueFull);
  EXPECT_FALSE(emcy.report(0x8130, error_register::kCommunication));
  EXPECT_TRUE(emcy.active(0x8130));  // 0x1001/0x1003 still hold it
  EXPECT_EQ(emcy.send_counters().failed, 1u);
  EXPECT_EQ(emcy.send_counters().last_error, SendErrc::kQueueFull);
}

TEST(SendCountersOfServices, LocalNodeKeepsRunningOnAFailingBusAndCountsPerService) {
  test::NodeFixture f;
  f.start_operational();
  f.device_bus->fail_sends(SendErrc::kQueueFull);
  // SYNC: TPDOs are due (transmission type 1 in the test OD) but lost.
  f.send(can::CanFrame::classic(cob::kSync, std::span<const std::uint8_t>{}));
  // An SDO upload request: the server's answer is lost.
  f.send(can::CanFrame::classic(cob::sdo_rx(test::kNode), {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  f.node.process(f.t_us += 2'000'000);  // heartbeat due (if enabled) and timers: no throw
  EXPECT_GT(f.node.pdo().statistics().tpdo_sends.failed, 0u);
  EXPECT_EQ(f.node.pdo().statistics().tpdo_sends.last_error, SendErrc::kQueueFull);
  EXPECT_EQ(f.node.sdo().send_counters().failed, 1u);
  EXPECT_TRUE(f.master_frames().empty());
  f.device_bus->fail_sends({});
  const std::uint64_t sent_before = f.node.pdo().statistics().tpdo_sends.sent;
  f.send(can::CanFrame::classic(cob::kSync, std::span<const std::uint8_t>{}));
  EXPECT_GT(f.node.pdo().statistics().tpdo_sends.sent, sent_before);
  EXPECT_FALSE(f.master_frames().empty());
}

}  // namespace
}  // namespace hil::canopen
