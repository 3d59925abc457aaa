#include <gtest/gtest.h>

#include "test_device.hpp"

namespace hil::canopen {
namespace {

using test::kNode;
using test::NodeFixture;

TEST(Nmt, BootSendsBootUpAndEntersPreOperational) {
  NodeFixture f;
  std::vector<std::pair<NmtState, NmtState>> changes;
  f.node.set_state_callback([&](NmtState a, NmtState b) { changes.emplace_back(a, b); });
  EXPECT_EQ(f.node.state(), NmtState::kInitialising);
  f.node.start(0);
  const auto frames = f.master_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x700u + kNode);
  ASSERT_EQ(frames[0].length, 1);
  EXPECT_EQ(frames[0].data[0], 0x00);
  EXPECT_EQ(f.node.state(), NmtState::kPreOperational);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0], std::make_pair(NmtState::kInitialising, NmtState::kPreOperational));
}

TEST(Nmt, CommandsDriveTheStateMachine) {
  NodeFixture f;
  f.node.start(0);
  NmtMaster master(*f.master_bus);
  master.send(NmtCommand::kStart, kNode);
  f.pump();
  EXPECT_EQ(f.node.state(), NmtState::kOperational);
  master.send(NmtCommand::kStop, kNode);
  f.pump();
  EXPECT_EQ(f.node.state(), NmtState::kStopped);
  master.send(NmtCommand::kEnterPreOperational, kNode);
  f.pump();
  EXPECT_EQ(f.node.state(), NmtState::kPreOperational);
  master.send(NmtCommand::kStart, 0);  // all nodes
  f.pump();
  EXPECT_EQ(f.node.state(), NmtState::kOperational);
  master.send(NmtCommand::kStop, kNode + 1);  // another node
  f.pump();
  EXPECT_EQ(f.node.state(), NmtState::kOperational);
}

TEST(Nmt, ResetCommunicationRestoresCommObjectsAndBootsAgain) {
  NodeFixture f;
  f.node.start(0);
  f.node.od().set<std::uint16_t>(0x1017, 0, 100, WriteOrigin::kSdo);
  f.node.od().set<std::int16_t>(0x6071, 0, 55, WriteOrigin::kSdo);
  std::vector<NmtReset> resets;
  f.node.set_reset_callback([&](NmtReset r) { resets.push_back(r); });
  f.send(make_nmt_frame(NmtCommand::kStart, kNode));
  f.master_frames();
  f.send(make_nmt_frame(NmtCommand::kResetCommunication, kNode));
  const auto frames = f.master_frames();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().id, 0x700u + kNode);
  EXPECT_EQ(frames.back().data[0], 0x00);  // boot-up again
  EXPECT_EQ(f.node.state(), NmtState::kPreOperational);
  EXPECT_EQ(f.node.od().get<std::uint16_t>(0x1017, 0), 0);    // comm area reset
  EXPECT_EQ(f.node.od().get<std::int16_t>(0x6071, 0), 55);    // application area kept
  f.send(make_nmt_frame(NmtCommand::kResetNode, kNode));
  EXPECT_EQ(f.node.od().get<std::int16_t>(0x6071, 0), 0);     // everything reset
  EXPECT_EQ(resets, (std::vector<NmtReset>{NmtReset::kCommunication, NmtReset::kNode}));
}

TEST(Nmt, MalformedCommandsAreIgnored) {
  NodeFixture f;
  f.node.start(0);
  f.send(can::CanFrame::classic(0x000, {0x01}));             // DLC 1
  f.send(can::CanFrame::classic(0x000, {0x01, kNode, 0}));   // DLC 3
  f.send(can::CanFrame::classic(0x000, {0x55, kNode}));      // unknown command
  EXPECT_EQ(f.node.state(), NmtState::kPreOperational);
  EXPECT_EQ(f.node.nmt().bad_frames(), 3u);
  EXPECT_THROW(make_nmt_frame(NmtCommand::kStart, 200), CanopenError);
}

TEST(HeartbeatProducer, SendsTheStateEveryPeriod) {
  NodeFixture f;
  f.node.od().set<std::uint16_t>(0x1017, 0, 100, WriteOrigin::kSdo);
  f.node.start(0);
  f.master_frames();
  auto heartbeats = [&] {
    std::vector<can::CanFrame> out;
    for (const auto& fr : f.master_frames()) if (fr.id == 0x700u + kNode) out.push_back(fr);
    return out;
  };
  f.node.process(99'000);
  EXPECT_TRUE(heartbeats().empty());
  f.node.process(100'000);
  auto frames = heartbeats();
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].length, 1);
  EXPECT_EQ(frames[0].data[0], 0x7F);  // pre-operational
  f.t_us = 150'000;
  f.send(make_nmt_frame(NmtCommand::kStart, kNode));
  frames = heartbeats();  // immediate heartbeat on the state change
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0], 0x05);
  f.node.process(249'000);
  EXPECT_TRUE(heartbeats().empty());
  f.node.process(250'000);
  frames = heartbeats();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0], 0x05);
  f.send(make_nmt_frame(NmtCommand::kStop, kNode));
  frames = heartbeats();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0], 0x04);
}

can::CanFrame heartbeat(NodeId node, std::uint8_t state) {
  return can::CanFrame::classic(cob::heartbeat(node), {&state, 1});
}

TEST(HeartbeatConsumer, TimeoutOnlyAfterTheFirstHeartbeatAndOncePerLoss) {
  HeartbeatConsumer c;
  c.monitor(0x7F, 100);
  c.process(1'000'000);  // never heard: no timeout, however long
  EXPECT_TRUE(c.take_events().empty());
  EXPECT_FALSE(c.timed_out(0x7F));

  EXPECT_TRUE(c.handle(heartbeat(0x7F, 0x05), 1'000'000));
  auto ev = c.take_events();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, HeartbeatEvent::Kind::kStarted);
  c.process(1'100'000);  // exactly the timeout: still fine
  EXPECT_TRUE(c.take_events().empty());
  c.process(1'100'001);
  ev = c.take_events();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, HeartbeatEvent::Kind::kTimeout);
  EXPECT_EQ(ev[0].node, 0x7F);
  EXPECT_TRUE(c.timed_out(0x7F));
  c.process(2'000'000);
  EXPECT_TRUE(c.take_events().empty()) << "one event per loss";
  c.handle(heartbeat(0x7F, 0x05), 2'000'000);
  ev = c.take_events();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, HeartbeatEvent::Kind::kResumed);
  EXPECT_FALSE(c.timed_out(0x7F));
}

TEST(HeartbeatConsumer, ReportsStateChangesAndBootUp) {
  HeartbeatConsumer c;
  std::vector<HeartbeatEvent::Kind> kinds;
  c.set_event_callback([&](const HeartbeatEvent& e) { kinds.push_back(e.kind); });
  c.handle(heartbeat(5, 0x7F), 0);
  c.handle(heartbeat(5, 0x05), 10);
  c.handle(heartbeat(5, 0x00), 20);
  EXPECT_EQ(kinds, (std::vector<HeartbeatEvent::Kind>{HeartbeatEvent::Kind::kStateChanged,
                                                      HeartbeatEvent::Kind::kBootUp}));
  EXPECT_EQ(c.state(5), NmtState::kInitialising);
  EXPECT_FALSE(c.state(6).has_value());
}

TEST(HeartbeatConsumer, MalformedHeartbeatsAreCountedNotTrusted) {
  HeartbeatConsumer c;
  c.monitor(0x7F, 100);
  EXPECT_TRUE(c.handle(can::CanFrame::classic(0x77F, {0x05, 0x00}), 0));  // DLC 2
  EXPECT_TRUE(c.handle(heartbeat(0x7F, 0x33), 0));                        // no such state
  EXPECT_EQ(c.bad_frames(), 2u);
  c.process(1'000'000);
  EXPECT_TRUE(c.take_events().empty()) << "monitoring did not start";
  EXPECT_FALSE(c.handle(can::CanFrame::classic(0x700, {0x05}), 0));  // node 0 is not a node
}

// 0x1016: an entry with time 0 is disabled (CiA 301), so a later disabled
// entry for node 5 leaves the earlier 100 ms entry in force.
TEST(HeartbeatConsumer, DisabledEntryDoesNotClearAnEarlierOneForTheSameNode) {
  HeartbeatConsumer c;
  const std::uint32_t entries[] = {(5u << 16) | 100u, (5u << 16) | 0u};
  c.configure(entries);
  c.handle(heartbeat(5, 0x05), 0);
  c.process(100'001);  // 100 ms after the heartbeat, plus 1 µs
  EXPECT_TRUE(c.timed_out(5));
}

TEST(LocalNodeHeartbeat, MasterTimeoutFromObject1016RaisesEmcy8130) {
  NodeFixture f;
  f.node.od().set<std::uint32_t>(0x1016, 1, (0x7Fu << 16) | 50, WriteOrigin::kSdo);
  std::vector<HeartbeatEvent> events;
  f.node.set_heartbeat_callback([&](const HeartbeatEvent& e) { events.push_back(e); });
  f.start_operational();
  f.node.process(10'000'000);
  EXPECT_TRUE(events.empty()) << "no timeout before the first heartbeat";
  f.master_frames();  // the first event-driven TPDO
  f.t_us = 10'000'000;
  f.send(heartbeat(0x7F, 0x05));
  f.node.process(10'050'000);
  ASSERT_EQ(events.size(), 1u);  // kStarted
  f.node.process(10'050'001);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, HeartbeatEvent::Kind::kTimeout);
  auto frames = f.master_frames();
  ASSERT_EQ(frames.size(), 1u);
  const auto m = decode_emcy(frames[0]);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->error_code, 0x8130);
  EXPECT_EQ(m->manufacturer[0], 0x7F);
  EXPECT_EQ(f.node.od().get<std::uint8_t>(0x1001, 0),
            error_register::kGeneric | error_register::kCommunication);
}

TEST(LocalNodeHeartbeat, DuplicateNodeIn1016IsRefused) {
  NodeFixture f;
  EXPECT_EQ(f.node.od().set<std::uint32_t>(0x1016, 1, (0x7Fu << 16) | 50, WriteOrigin::kSdo),
            SdoAbortCode::kOk);
  EXPECT_EQ(f.node.od().set<std::uint32_t>(0x1016, 2, (0x7Fu << 16) | 80, WriteOrigin::kSdo),
            SdoAbortCode::kParameterIncompatible);
}

}  // namespace
}  // namespace hil::canopen
