#include <gtest/gtest.h>

#include "test_device.hpp"

namespace hil::canopen {
namespace {

using test::kNode;
using test::NodeFixture;

TEST(SyncProducer, WithoutCounterSendsDlc0) {
  auto net = can::LoopbackNetwork::create();
  auto a = net->endpoint();
  auto b = net->endpoint();
  SyncProducer p(*a);
  ASSERT_TRUE(p.send(0));
  auto rf = b->receive_frame(std::chrono::microseconds(0));
  ASSERT_TRUE(rf);
  EXPECT_EQ(rf->frame.id, 0x080u);
  EXPECT_EQ(rf->frame.length, 0);
}

TEST(SyncProducer, CounterRunsFrom1ToOverflow) {
  auto net = can::LoopbackNetwork::create();
  auto a = net->endpoint();
  auto b = net->endpoint();
  SyncProducer p(*a, 3);
  SyncConsumer c;
  std::vector<std::uint8_t> counters;
  c.set_sync_callback([&](const SyncEvent& e) { counters.push_back(e.counter); });
  for (int i = 0; i < 7; ++i) p.send(static_cast<std::uint64_t>(i) * 1000);
  while (auto rf = b->receive_frame(std::chrono::microseconds(0))) {
    EXPECT_EQ(rf->frame.length, 1);
    c.handle(rf->frame, 0);
  }
  EXPECT_EQ(counters, (std::vector<std::uint8_t>{1, 2, 3, 1, 2, 3, 1}));
  EXPECT_EQ(c.sync_count(), 7u);
  EXPECT_THROW(SyncProducer(*a, 241), CanopenError);
}

TEST(SyncProducer, OwnPacingKeepsAnAbsoluteSchedule) {
  auto net = can::LoopbackNetwork::create();
  auto a = net->endpoint();
  SyncProducer p(*a);
  p.set_period_us(4000);
  int sent = 0;
  for (std::uint64_t t = 0; t <= 40'000; t += 500) sent += p.process(t) ? 1 : 0;
  EXPECT_EQ(sent, 11);  // t = 0, 4000, ..., 40000
}

TEST(SyncConsumer, BadLengthIsCountedAndNotActedOn) {
  SyncConsumer c;
  int n = 0;
  c.set_sync_callback([&](const SyncEvent&) { ++n; });
  EXPECT_TRUE(c.handle(can::CanFrame::classic(0x080, {1, 2}), 0));
  EXPECT_EQ(n, 0);
  EXPECT_EQ(c.bad_frames(), 1u);
  EXPECT_FALSE(c.handle(can::CanFrame::classic(0x081, {1}), 0));
}

TEST(SyncConsumer, LossIsReportedOnceAfterTheFirstSync) {
  SyncConsumer c;
  c.set_loss_timeout_us(12'000);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> losses;
  c.set_loss_callback([&](std::uint64_t now, std::uint64_t last) { losses.emplace_back(now, last); });
  c.process(1'000'000);
  EXPECT_TRUE(losses.empty()) << "never saw a SYNC";
  const auto sync = can::CanFrame::classic(0x080, std::span<const std::uint8_t>{});
  c.handle(sync, 1'000'000);
  c.process(1'012'000);
  EXPECT_TRUE(losses.empty());
  c.process(1'012'001);
  ASSERT_EQ(losses.size(), 1u);
  EXPECT_EQ(losses[0], std::make_pair(std::uint64_t{1'012'001}, std::uint64_t{1'000'000}));
  EXPECT_TRUE(c.lost());
  c.process(2'000'000);
  EXPECT_EQ(losses.size(), 1u);
  c.handle(sync, 2'000'000);
  EXPECT_FALSE(c.lost());
}

TEST(LocalNodeSync, LossAfterThreeCyclePeriodsRaisesEmcyAndTheNextSyncClearsIt) {
  NodeFixture f;  // 0x1006 = 4000 us, sync_loss_periods = 3 -> 12 ms
  int losses = 0;
  f.node.set_sync_loss_callback([&](std::uint64_t, std::uint64_t) { ++losses; });
  f.start_operational();
  const auto sync = can::CanFrame::classic(0x080, std::span<const std::uint8_t>{});
  f.t_us = 4000;
  f.send(sync);
  f.master_frames();
  f.node.process(16'000);
  EXPECT_EQ(losses, 0);
  f.node.process(16'001);
  EXPECT_EQ(losses, 1);
  auto frames = f.master_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode_emcy(frames[0])->error_code, emcy_code::kSyncLoss);
  f.t_us = 20'000;
  f.send(sync);
  bool saw_reset = false;
  for (const auto& fr : f.master_frames()) {
    if (auto m = decode_emcy(fr)) saw_reset = saw_reset || m->is_reset();
  }
  EXPECT_TRUE(saw_reset);
}

TEST(SyncConsumer, EachSyncCarriesTheTimeSinceThePreviousOne) {
  SyncConsumer c;
  std::vector<std::uint64_t> since;
  c.set_sync_callback([&](const SyncEvent& e) { since.push_back(e.since_previous_us); });
  const auto sync = can::CanFrame::classic(0x080, std::span<const std::uint8_t>{});
  c.handle(sync, 1'000);
  c.handle(sync, 5'000);
  c.handle(sync, 105'000);
  c.reset();
  c.handle(sync, 200'000);  // the stream was forgotten: no previous SYNC
  c.handle(sync, 350'000);
  EXPECT_EQ(since, (std::vector<std::uint64_t>{0, 4'000, 100'000, 0, 150'000}));
}

TEST(LocalNodeSync, WithCyclePeriodZeroTheSyncStreamIsNotSupervised) {
  NodeFixture f;  // sync_loss_periods = 3
  int losses = 0;
  f.node.set_sync_loss_callback([&](std::uint64_t, std::uint64_t) { ++losses; });
  f.start_operational();
  // A master sets 0x1006 = 0 ("not used", CiA 301): no loss at any gap.
  ASSERT_EQ(f.node.od().set<std::uint32_t>(0x1006, 0, 0, WriteOrigin::kSdo), SdoAbortCode::kOk);
  const auto sync = can::CanFrame::classic(0x080, std::span<const std::uint8_t>{});
  f.t_us = 4000;
  f.send(sync);
  f.master_frames();
  f.node.process(10'000'000);
  EXPECT_EQ(losses, 0);
  EXPECT_TRUE(f.master_frames().empty()) << "no EMCY";
  // Writing 3 ms again supervises again: a gap over 9 ms is a loss.
  ASSERT_EQ(f.node.od().set<std::uint32_t>(0x1006, 0, 3000, WriteOrigin::kSdo), SdoAbortCode::kOk);
  f.t_us = 10'000'000;
  f.send(sync);
  f.node.process(10'009'000);
  EXPECT_EQ(losses, 0);
  f.node.process(10'009'001);
  EXPECT_EQ(losses, 1);
}

TEST(LocalNodeSync, CallbackGetsTheCounterAndTheGivenTime) {
  NodeFixture f;
  f.start_operational();
  std::vector<SyncEvent> seen;
  f.node.set_sync_callback([&](const SyncEvent& e) { seen.push_back(e); });
  f.t_us = 8000;
  f.send(can::CanFrame::classic(0x080, {7}));
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].counter, 7);
  EXPECT_EQ(seen[0].time_us, 8000u);
}

TEST(LocalNodeSync, SyncWithWrongLengthRaisesEmcy8240) {
  NodeFixture f;
  f.start_operational();
  int syncs = 0;
  f.node.set_sync_callback([&](const SyncEvent&) { ++syncs; });
  f.send(can::CanFrame::classic(0x080, {1, 2, 3}));
  EXPECT_EQ(syncs, 0);
  const auto frames = f.master_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode_emcy(frames[0])->error_code, emcy_code::kUnexpectedSyncLength);
}

TEST(LocalNode, IgnoresFramesBeforeStart) {
  NodeFixture f;
  EXPECT_FALSE(f.node.handle(make_nmt_frame(NmtCommand::kStart, kNode), 0));
  EXPECT_FALSE(f.node.handle(test::sdo_request({0x40, 0, 0x10, 0, 0, 0, 0, 0}), 0));
  f.node.process(1'000'000);
  EXPECT_TRUE(f.master_frames().empty());
  EXPECT_EQ(f.node.state(), NmtState::kInitialising);
}

TEST(LocalNode, RejectsAnOdWithoutCommunicationObjects) {
  auto net = can::LoopbackNetwork::create();
  auto bus = net->endpoint();
  ObjectDictionary od;
  od.add(OdObject::variable(0x6040, "Controlword", DataType::kUnsigned16, Access::kRww));
  EXPECT_THROW(LocalNode(*bus, std::move(od), {kNode}), OdError);
  EXPECT_THROW(LocalNode(*bus, test::make_test_od(), {0}), CanopenError);
}

TEST(RealtimeDriver, FeedsFramesAndRunsTimersWithWallClockTime) {
  auto net = can::LoopbackNetwork::create();
  auto device_bus = net->endpoint();
  auto master_bus = net->endpoint();
  LocalNode node(*device_bus, test::make_test_od(), {kNode});
  WallClock clock;
  node.start(clock.now_us());
  master_bus->send(make_nmt_frame(NmtCommand::kStart, kNode));
  EXPECT_TRUE(drive_node_once(*device_bus, node, clock, std::chrono::milliseconds(500)));
  EXPECT_EQ(node.state(), NmtState::kOperational);
  EXPECT_FALSE(drive_node_once(*device_bus, node, clock, std::chrono::microseconds(0)));
}

TEST(Emcy, FrameLayoutAndDecode) {
  const can::CanFrame f = make_emcy_frame({5, 0x2310, 0x03, {1, 2, 3, 4, 5}});
  EXPECT_EQ(f.id, 0x085u);
  ASSERT_EQ(f.length, 8);
  EXPECT_EQ(f.data[0], 0x10);
  EXPECT_EQ(f.data[1], 0x23);
  EXPECT_EQ(f.data[2], 0x03);
  EXPECT_EQ(f.data[7], 5);
  const auto m = decode_emcy(f);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->node, 5);
  EXPECT_EQ(m->error_code, 0x2310);
  EXPECT_FALSE(decode_emcy(can::CanFrame::classic(0x085, {1, 2, 3})));  // DLC 3
  EXPECT_FALSE(decode_emcy(can::CanFrame::classic(0x080, {0, 0, 0, 0, 0, 0, 0, 0})));  // SYNC ID
}

TEST(Emcy, ReportSetsRegisterAndHistoryNewestFirstAndResetClears) {
  NodeFixture f;
  f.node.start(0);
  f.master_frames();
  EmcyProducer& e = f.node.emcy();
  EXPECT_TRUE(e.report(0x2310, error_register::kCurrent));
  EXPECT_FALSE(e.report(0x2310, error_register::kCurrent)) << "already active";
  EXPECT_TRUE(e.report(0x4210, error_register::kTemperature));
  ObjectDictionary& od = f.node.od();
  EXPECT_EQ(od.get<std::uint8_t>(0x1001, 0),
            error_register::kGeneric | error_register::kCurrent | error_register::kTemperature);
  EXPECT_EQ(od.get<std::uint8_t>(0x1003, 0), 2);
  EXPECT_EQ(od.get<std::uint32_t>(0x1003, 1) & 0xFFFF, 0x4210u);  // newest first
  EXPECT_EQ(od.get<std::uint32_t>(0x1003, 2) & 0xFFFF, 0x2310u);

  auto frames = f.master_frames();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(decode_emcy(frames[1])->error_register,
            error_register::kGeneric | error_register::kCurrent | error_register::kTemperature);

  EXPECT_FALSE(e.clear(0x2310)) << "another error still active: no reset message";
  EXPECT_EQ(od.get<std::uint8_t>(0x1001, 0), error_register::kGeneric | error_register::kTemperature);
  EXPECT_TRUE(e.clear(0x4210));
  frames = f.master_frames();
  ASSERT_EQ(frames.size(), 1u);
  const auto reset = decode_emcy(frames[0]);
  EXPECT_EQ(reset->error_code, 0x0000);
  EXPECT_EQ(reset->error_register, 0);
  EXPECT_EQ(od.get<std::uint8_t>(0x1001, 0), 0);
  EXPECT_EQ(od.get<std::uint8_t>(0x1003, 0), 2) << "history survives the reset";
}

TEST(Emcy, HistoryKeepsTheNewestEightAndWriting0ToSub0ClearsIt) {
  NodeFixture f;
  f.node.start(0);
  EmcyProducer& e = f.node.emcy();
  for (std::uint16_t i = 0; i < 10; ++i) {
    e.report(static_cast<std::uint16_t>(0xFF00 + i), error_register::kManufacturer);
    e.clear(static_cast<std::uint16_t>(0xFF00 + i));
  }
  ObjectDictionary& od = f.node.od();
  EXPECT_EQ(od.get<std::uint8_t>(0x1003, 0), 8);
  EXPECT_EQ(od.get<std::uint32_t>(0x1003, 1) & 0xFFFF, 0xFF09u);
  EXPECT_EQ(od.get<std::uint32_t>(0x1003, 8) & 0xFFFF, 0xFF02u);
  EXPECT_EQ(od.set<std::uint8_t>(0x1003, 0, 3, WriteOrigin::kSdo), SdoAbortCode::kValueRange);
  EXPECT_EQ(od.set<std::uint32_t>(0x1003, 1, 0, WriteOrigin::kSdo), SdoAbortCode::kReadOnly);
  EXPECT_EQ(od.set<std::uint8_t>(0x1003, 0, 0, WriteOrigin::kSdo), SdoAbortCode::kOk);
  EXPECT_EQ(od.get<std::uint8_t>(0x1003, 0), 0);
  EXPECT_EQ(od.get<std::uint32_t>(0x1003, 1), 0u);
}

TEST(Emcy, NotSentInStoppedUnlessConfigured) {
  NodeFixture f;
  f.start_operational();
  f.send(make_nmt_frame(NmtCommand::kStop, kNode));
  f.master_frames();
  EXPECT_FALSE(f.node.emcy().report(0x2310, error_register::kCurrent));
  EXPECT_TRUE(f.master_frames().empty());
  EXPECT_EQ(f.node.od().get<std::uint8_t>(0x1003, 0), 1) << "still recorded";

  NodeFixture g(LocalNodeConfig{.node_id = kNode, .emcy_in_stopped = true});
  g.start_operational();
  g.send(make_nmt_frame(NmtCommand::kStop, kNode));
  g.master_frames();
  EXPECT_TRUE(g.node.emcy().report(0x2310, error_register::kCurrent));
  EXPECT_EQ(g.master_frames().size(), 1u);
}

TEST(EmcyConsumer, DecodesAndKeepsTheLastPerNode) {
  EmcyConsumer c;
  std::vector<EmcyMessage> got;
  c.set_callback([&](const EmcyMessage& m, std::uint64_t) { got.push_back(m); });
  EXPECT_TRUE(c.handle(make_emcy_frame({2, 0x8130, 0x11, {0x7F, 0, 0, 0, 0}})));
  EXPECT_TRUE(c.handle(can::CanFrame::classic(0x082, {1, 2})));  // malformed
  EXPECT_FALSE(c.handle(can::CanFrame::classic(0x080, std::span<const std::uint8_t>{})));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].error_code, 0x8130);
  EXPECT_EQ(c.bad_frames(), 1u);
  EXPECT_EQ(c.last(2)->error_register, 0x11);
  EXPECT_FALSE(c.last(3));
}

TEST(FrameRouter, OffersFramesToAllHandlersUnlessExclusive) {
  FrameRouter r;
  int a = 0, b = 0;
  r.add([&](const can::CanFrame& f, std::uint64_t) { ++a; return f.id == 1; }, true);
  r.add([&](const can::CanFrame&, std::uint64_t) { ++b; return false; });
  EXPECT_TRUE(r.dispatch(can::CanFrame::classic(1, {1}), 0));
  EXPECT_FALSE(r.dispatch(can::CanFrame::classic(2, {1}), 0));
  EXPECT_EQ(a, 2);
  EXPECT_EQ(b, 1);
}

}  // namespace
}  // namespace hil::canopen
