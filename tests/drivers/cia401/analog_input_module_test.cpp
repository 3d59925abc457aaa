// The emulated CiA 401 module on a deterministic loopback bench: boot-up,
// TPDO1 on SYNC with the set inputs (left-justified codes), EMCY on over
// range and its reset, heartbeat, NMT reset.
#include "drivers/cia401/analog_input_module.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analog_bench.hpp"
#include "drivers/canopen/emcy.hpp"

namespace hil::cia401 {
namespace {

using testing::AnalogBench;
using testing::find_frame;
using testing::i16_at;

constexpr std::uint8_t kNode = 3;
constexpr std::uint8_t kNmtStart = 0x01;
constexpr std::uint8_t kNmtResetNode = 0x81;

std::int16_t expected_value(double v, double fs) {
  long code = std::lround(v / fs * 2048.0);
  code = std::clamp(code, -2048L, 2047L);
  return static_cast<std::int16_t>(code * 16);
}

TEST(AnalogInputModule, BootsIntoPreOperationalAndSendsNoPdoUntilStarted) {
  AnalogBench b;
  b.module->start(b.now_us);
  auto frames = b.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x700u + kNode);
  EXPECT_EQ(frames[0].data[0], 0x00);
  EXPECT_EQ(b.module->nmt_state(), canopen::NmtState::kPreOperational);
  EXPECT_EQ(find_frame(b.sync(), 0x180 + kNode), nullptr);
}

TEST(AnalogInputModule, SendsTheThreeInputsInTpdo1AtEverySync) {
  AnalogBench b({}, {.full_scale_v = 10.0});
  b.module->start(b.now_us);
  b.nmt(kNmtStart, kNode);
  b.pump();
  b.drain();
  const ChannelVolts volts = {1.234, -4.5, 9.0};
  b.module->set_inputs(volts);
  const auto frames = b.sync();
  const can::CanFrame* t = find_frame(frames, 0x180 + kNode);
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->length, 6);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(i16_at(*t, 2 * k), expected_value(volts[k], 10.0)) << "channel " << k + 1;
    EXPECT_EQ(i16_at(*t, 2 * k) & 0x000F, 0) << "12-bit code left-justified";
  }
  // Each SYNC carries the value of that moment.
  b.module->set_input_codes({100, -200, 300});
  const auto frames2 = b.sync();
  const can::CanFrame* t2 = find_frame(frames2, 0x180 + kNode);
  ASSERT_NE(t2, nullptr);
  EXPECT_EQ(i16_at(*t2, 0), 1600);
  EXPECT_EQ(i16_at(*t2, 2), -3200);
  EXPECT_EQ(i16_at(*t2, 4), 4800);
  EXPECT_EQ(find_frame(b.drain(), 0x180 + kNode), nullptr) << "nothing without SYNC";
}

TEST(AnalogInputModule, RaisesEmcyWhenAChannelIsAtTheRailAndResetsWhenItReturns) {
  AnalogBench b;
  b.module->start(b.now_us);
  b.drain();
  b.module->set_inputs({0.0, 0.0, 0.0});
  EXPECT_EQ(find_frame(b.drain(), 0x080 + kNode), nullptr);

  b.module->set_inputs({0.0, 11.0, 0.0});  // channel 2 saturates
  auto frames = b.drain();
  const can::CanFrame* e = find_frame(frames, 0x080 + kNode);
  ASSERT_NE(e, nullptr);
  const auto m = canopen::decode_emcy(*e);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->error_code, kEmcyInputOverRange);
  EXPECT_TRUE(m->error_register & canopen::error_register::kVoltage);
  EXPECT_EQ(m->manufacturer[0], 0x02);
  EXPECT_EQ(b.module->over_range_mask(), 0x02);

  b.module->set_inputs({-10.0, 11.0, 0.0});  // still active: not sent again
  EXPECT_EQ(find_frame(b.drain(), 0x080 + kNode), nullptr);
  EXPECT_EQ(b.module->over_range_mask(), 0x03);

  b.module->set_inputs({-9.0, 9.99, 0.0});  // 9.99 V = code 2046: inside
  const auto after = b.drain();
  const can::CanFrame* r = find_frame(after, 0x080 + kNode);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(canopen::decode_emcy(*r)->is_reset());
  EXPECT_EQ(b.module->over_range_mask(), 0);
}

TEST(AnalogInputModule, LimitsWrittenInTheDictionaryMoveTheOverRangeThreshold) {
  AnalogBench b;
  b.module->start(b.now_us);
  b.module->set_input_codes({1000, 0, 0});  // value 16000
  b.drain();
  {
    std::lock_guard lock(b.module->mutex());
    ASSERT_EQ(b.module->node().od().set<std::int32_t>(obj::kUpperLimit, 1, 16000,
                                                     canopen::WriteOrigin::kSdo),
              canopen::SdoAbortCode::kOk);
  }
  const auto frames = b.drain();
  const can::CanFrame* e = find_frame(frames, 0x080 + kNode);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(canopen::decode_emcy(*e)->error_code, kEmcyInputOverRange);
  b.module->set_input_codes({999, 0, 0});
  ASSERT_NE(find_frame(b.drain(), 0x080 + kNode), nullptr);  // the reset
  EXPECT_EQ(b.module->over_range_mask(), 0);
}

TEST(AnalogInputModule, ProducesHeartbeatAtThePeriodOf0x1017) {
  AnalogBench b({.producer_heartbeat_ms = 100});
  b.module->start(b.now_us);
  b.drain();
  b.now_us += 99'000;
  b.pump();
  EXPECT_EQ(find_frame(b.drain(), 0x700 + kNode), nullptr);
  b.now_us += 1'000;
  b.pump();
  const auto frames = b.drain();
  const can::CanFrame* hb = find_frame(frames, 0x700 + kNode);
  ASSERT_NE(hb, nullptr);
  EXPECT_EQ(hb->data[0], 0x7F);  // Pre-operational
}

TEST(AnalogInputModule, ResetNodeKeepsTheInputsAndReportsAnOverRangeAfterBootUp) {
  AnalogBench b;
  b.module->start(b.now_us);
  b.module->set_input_codes({2047, 5, 0});
  b.drain();
  b.nmt(kNmtResetNode, kNode);
  b.pump();
  const auto frames = b.drain();
  ASSERT_GE(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, 0x700u + kNode);  // boot-up first
  const can::CanFrame* e = find_frame(frames, 0x080 + kNode);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(canopen::decode_emcy(*e)->error_code, kEmcyInputOverRange);
  {
    std::lock_guard lock(b.module->mutex());
    EXPECT_EQ(b.module->node().od().get<std::int16_t>(obj::kReadAnalogInput16, 2), 80);
  }
}

}  // namespace
}  // namespace hil::cia401
