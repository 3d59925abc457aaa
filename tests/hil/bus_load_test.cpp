#include "hil/lib/bus_load.hpp"

#include <gtest/gtest.h>

#include <vector>

using hil::can::CanFrame;
using namespace hil::runner;

TEST(BusLoad, WorstCaseBitsMatchTheStuffingFormula) {
  // 8n + 47 + floor((34 + 8n - 1) / 4), computed by hand for n = 0, 4, 6, 8.
  EXPECT_EQ(worst_case_frame_bits(CanFrame::classic(0x080, {})), 55u);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::classic(0x201, {1, 2, 3, 4})), 95u);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::classic(0x011, {1, 2, 3, 4, 5, 6})), 115u);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::classic(0x181, {1, 2, 3, 4, 5, 6, 7, 8})), 135u);
  // Extended: 8n + 67 + floor((54 + 8n - 1) / 4): n = 0 -> 80, n = 8 -> 160.
  EXPECT_EQ(worst_case_frame_bits(CanFrame::classic(0x1000, {}, true)), 80u);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::classic(0x1000, {0, 0, 0, 0, 0, 0, 0, 0}, true)), 160u);
}

TEST(BusLoad, IssueExampleCycleGives765BitsAnd915Hz) {
  // SYNC + 2 RPDOs (4 B) + 2 TPDOs (8 B) + sensor replies (8 B + 6 B), streaming sensor.
  std::vector<CanFrame> frames;
  const std::vector<std::uint8_t> four(4), six(6), eight(8);
  for (int cycle = 0; cycle < 3; ++cycle) {
    frames.push_back(CanFrame::classic(0x080, {}));
    frames.push_back(CanFrame::classic(0x181, eight));
    frames.push_back(CanFrame::classic(0x182, eight));
    frames.push_back(CanFrame::classic(0x010, eight));
    frames.push_back(CanFrame::classic(0x011, six));
    frames.push_back(CanFrame::classic(0x201, four));
    frames.push_back(CanFrame::classic(0x202, four));
  }
  const auto load = compute_bus_load(frames, 0.004);
  EXPECT_EQ(load.cycles, 2u);  // the last cycle may be cut by the end of a recording: not counted
  EXPECT_DOUBLE_EQ(load.bits_per_cycle_worst, 765.0);
  EXPECT_DOUBLE_EQ(load.bits_per_cycle_median, 765.0);
  EXPECT_NEAR(load.max_rate_hz, 0.7e6 / 765.0, 1e-9);  // 915.0 Hz
  EXPECT_NEAR(load.utilisation_at_period, 765.0 / 4000.0, 1e-12);
}

TEST(BusLoad, BringUpBeforeTheFirstSyncIsNotCounted) {
  std::vector<CanFrame> frames = {CanFrame::classic(0x601, {0, 0, 0, 0, 0, 0, 0, 0}),
                                  CanFrame::classic(0x080, {}), CanFrame::classic(0x201, {0, 0})};
  const auto load = compute_bus_load(frames, 0.001);
  EXPECT_EQ(load.cycles, 1u);
  EXPECT_DOUBLE_EQ(load.bits_per_cycle_worst, 55.0 + 75.0);
}
