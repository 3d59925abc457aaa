#include "drivers/can/loopback_bus.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <thread>

using namespace hil::can;
using namespace std::chrono_literals;

TEST(LoopbackBus, EveryOtherEndpointReceivesInSendOrder) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint(), b = net->endpoint(), c = net->endpoint();
  a->send(CanFrame::classic(0x1, {1}));
  a->send(CanFrame::classic(0x2, {2}));
  for (auto* bus : {b.get(), c.get()}) {
    EXPECT_EQ(bus->receive_frame(10ms)->frame.id, 0x1u);
    EXPECT_EQ(bus->receive_frame(10ms)->frame.id, 0x2u);
  }
  EXPECT_EQ(a->pending(), 0u);  // no own frames by default
  EXPECT_EQ(net->history().size(), 2u);
}

TEST(LoopbackBus, HistoryKeepsOnlyTheNewestFrames) {
  auto net = LoopbackNetwork::create();
  net->set_history_limit(3);
  auto a = net->endpoint();
  for (std::uint32_t id = 1; id <= 5; ++id) a->send(CanFrame::classic(id, {}));
  const auto h = net->history();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h.front().id, 3u);
  EXPECT_EQ(h.back().id, 5u);
}

TEST(LoopbackBus, ReceiveOwnWhenAsked) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint(true);
  a->send(CanFrame::classic(0x5, {}));
  EXPECT_TRUE(a->receive_frame(1ms).has_value());
}

TEST(LoopbackBus, ReceiveTimesOutEmpty) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint();
  EXPECT_FALSE(a->receive(0us).has_value());
  EXPECT_FALSE(a->receive(2ms).has_value());
}

TEST(LoopbackBus, FiltersPassOnlyMatchingFrames) {
  auto net = LoopbackNetwork::create();
  auto tx = net->endpoint(), rx = net->endpoint();
  const CanFilter f[] = {{0x180, 0x780}, CanFilter::exact(0x000)};
  rx->set_filters(f);
  for (std::uint32_t id : {0x000u, 0x080u, 0x181u, 0x1FFu, 0x201u}) tx->send(CanFrame::classic(id, {}));
  EXPECT_EQ(rx->receive_frame(1ms)->frame.id, 0x000u);
  EXPECT_EQ(rx->receive_frame(1ms)->frame.id, 0x181u);
  EXPECT_EQ(rx->receive_frame(1ms)->frame.id, 0x1FFu);
  EXPECT_FALSE(rx->receive_frame(1ms).has_value());
  rx->accept_all();
  tx->send(CanFrame::classic(0x201, {}));
  EXPECT_TRUE(rx->receive_frame(1ms).has_value());
}

TEST(LoopbackBus, InvertAndFormatFilters) {
  CanFilter not_sync{0x080, 0x7FF, false, false, true};
  EXPECT_FALSE(not_sync.matches(CanFrame::classic(0x080, {})));
  EXPECT_TRUE(not_sync.matches(CanFrame::classic(0x081, {})));
  auto ext = CanFilter::exact(0x123, true);
  EXPECT_TRUE(ext.matches(CanFrame::classic(0x123, {}, true)));
  EXPECT_FALSE(ext.matches(CanFrame::classic(0x123, {})));
}

TEST(LoopbackBus, ErrorEventsAreTyped) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint();
  net->inject_error(BusErrorEvent{BusErrorKind::kBusOff, 0x40, {}, {}, "bus-off"});
  auto e = a->receive(1ms);
  ASSERT_TRUE(e.has_value());
  ASSERT_TRUE(std::holds_alternative<BusErrorEvent>(*e));
  EXPECT_EQ(std::get<BusErrorEvent>(*e).kind, BusErrorKind::kBusOff);
}

TEST(LoopbackBus, InvalidFrameIsRefused) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint();
  CanFrame f;
  f.length = 9;
  EXPECT_THROW(a->send(f), CanFrameError);
}

TEST(LoopbackBus, BlockingReceiveWakesOnSendFromAnotherThread) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint(), b = net->endpoint();
  std::thread t([&] {
    std::this_thread::sleep_for(5ms);
    a->send(CanFrame::classic(0x42, {}));
  });
  auto f = b->receive_frame(2s);
  t.join();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->frame.id, 0x42u);
}

TEST(LoopbackBus, TrySendReturnsNoErrorAndDelivers) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint(), b = net->endpoint();
  const std::error_code ec = a->try_send(CanFrame::classic(0x123, {7}));
  EXPECT_FALSE(ec) << ec.message();
  const auto rf = b->receive_frame(10ms);
  ASSERT_TRUE(rf);
  EXPECT_EQ(rf->frame.id, 0x123u);
}

TEST(LoopbackBus, TrySendOfAnInvalidFrameIsRefusedWithoutThrowing) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint(), b = net->endpoint();
  CanFrame bad;
  bad.id = 0x800;  // 12 bits on a standard frame
  EXPECT_EQ(a->try_send(bad), SendErrc::kInvalidFrame);
  bad.id = 0x100;
  bad.length = 9;  // classic frames carry at most 8 bytes
  EXPECT_EQ(a->try_send(bad), SendErrc::kInvalidFrame);
  EXPECT_EQ(b->pending(), 0u);
  EXPECT_TRUE(net->history().empty());
  EXPECT_THROW(a->send(bad), CanFrameError);  // the setup form still throws
}

TEST(LoopbackBus, FailedSendsReturnTheInjectedStatusUntilCleared) {
  auto net = LoopbackNetwork::create();
  auto a = net->endpoint(), b = net->endpoint();
  a->fail_sends(SendErrc::kQueueFull);
  EXPECT_EQ(a->try_send(CanFrame::classic(0x1, {1})), SendErrc::kQueueFull);
  EXPECT_EQ(b->pending(), 0u);
  EXPECT_FALSE(b->try_send(CanFrame::classic(0x2, {2})));  // only endpoint a fails
  a->fail_sends(SendErrc::kInterfaceDown);
  try {
    a->send(CanFrame::classic(0x3, {3}));
    FAIL() << "send() on a failing endpoint returned";
  } catch (const CanBusError& e) {
    EXPECT_EQ(e.code(), SendErrc::kInterfaceDown);
    EXPECT_NE(std::string(e.what()).find("loopback"), std::string::npos) << e.what();
  }
  a->fail_sends({});
  EXPECT_FALSE(a->try_send(CanFrame::classic(0x4, {4})));
  EXPECT_EQ(net->history().size(), 2u);  // 0x2 and 0x4
}

TEST(LoopbackBus, ABurstQueuesEachFrameAtOnceAndInOrder) {
  auto net = LoopbackNetwork::create();
  auto plant = net->endpoint(), master = net->endpoint(), recorder = net->endpoint();
  {
    SendBurst burst(plant.get());
    plant->send(CanFrame::classic(0x181, {1}));
    plant->send(CanFrame::classic(0x281, {2}));
    // Queued already (only the wake-up waits for the burst's end).
    EXPECT_EQ(master->pending(), 2u);
    EXPECT_EQ(recorder->pending(), 2u);
    plant->send(CanFrame::classic(0x182, {3}));
  }
  for (std::uint32_t id : {0x181u, 0x281u, 0x182u}) {
    const auto rf = master->receive_frame(0us);
    ASSERT_TRUE(rf);
    EXPECT_EQ(rf->frame.id, id);
  }
  EXPECT_EQ(recorder->pending(), 3u);
  EXPECT_EQ(plant->pending(), 0u) << "a burst does not send to its own endpoint";
}

TEST(LoopbackBus, AReceiverWaitingThroughABurstGetsItsFrames) {
  auto net = LoopbackNetwork::create();
  auto plant = net->endpoint(), master = net->endpoint();
  std::optional<ReceivedFrame> first, second;
  std::thread waiter([&] {
    first = master->receive_frame(5s);
    second = master->receive_frame(5s);
  });
  {
    SendBurst burst(plant.get());
    plant->send(CanFrame::classic(0x181, {1}));
    plant->send(CanFrame::classic(0x182, {2}));
  }
  waiter.join();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->frame.id, 0x181u);
  EXPECT_EQ(second->frame.id, 0x182u);
  SendBurst none(nullptr);  // another bus: nothing to do
}
