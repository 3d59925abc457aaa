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

// CAN FD with BRS, by hand (docs/bus.md, "The elastic cell at 2 kHz"):
// 8 bytes: nominal 17 + 4 + 13 = 34 bits, data 1 + 4 + 64 + 17 + 4 + 17 + 6
// = 113 bits; 16 bytes: data 1 + 4 + 128 + 33 + 4 + 17 + 6 = 193 bits;
// 32 bytes: 1 + 4 + 256 + 65 + 4 + 21 + 7 = 358 bits.
TEST(BusLoad, FdFrameTimeCountsTheDataPhaseAtTheDataRate) {
  const FdBitRates r{1e6, 5e6};
  const std::vector<std::uint8_t> p8(8), p16(16), p32(32);
  EXPECT_NEAR(worst_case_frame_time_s(CanFrame::fd_frame(0x181, p8, false, true), r), 34e-6 + 113 / 5e6, 1e-12);
  EXPECT_NEAR(worst_case_frame_time_s(CanFrame::fd_frame(0x181, p16, false, true), r), 34e-6 + 193 / 5e6, 1e-12);
  EXPECT_NEAR(worst_case_frame_time_s(CanFrame::fd_frame(0x181, p32, false, true), r), 34e-6 + 358 / 5e6, 1e-12);
  // Without BRS both phases at the nominal rate; classic frames as before.
  EXPECT_NEAR(worst_case_frame_time_s(CanFrame::fd_frame(0x181, p8), r), (34 + 113) / 1e6, 1e-12);
  EXPECT_NEAR(worst_case_frame_time_s(CanFrame::classic(0x181, {1, 2, 3, 4, 5, 6, 7, 8}), r), 135e-6, 1e-12);
}

// The elastic-joint cell's cycle (issue 12): two drives, each reporting the
// motor position and velocity and the load-side position and velocity, a
// torque command each, SYNC, and the 6-axis sensor's two streaming replies
// (classic: the sensor is an ATI NETCANOEM). Printed for docs/bus.md.
TEST(BusLoad, ElasticCellCycleClassicAndFd) {
  const std::vector<std::uint8_t> p4(4), p6(6), p8(8), p16(16);
  const FdBitRates r{1e6, 5e6};
  // Classic CAN: TPDO1 {0x6064, 0x606C} and TPDO3 {0x60E4:1, load velocity} per drive.
  std::vector<CanFrame> classic = {CanFrame::classic(0x080, {})};
  for (std::uint32_t node : {1u, 2u}) {
    classic.push_back(CanFrame::classic(0x180 + node, {0, 0, 0, 0, 0, 0, 0, 0}));
    classic.push_back(CanFrame::classic(0x380 + node, {0, 0, 0, 0, 0, 0, 0, 0}));
    classic.push_back(CanFrame::classic(0x200 + node, {0, 0, 0, 0}));
  }
  classic.push_back(CanFrame::classic(0x010, {0, 0, 0, 0, 0, 0, 0, 0}));
  classic.push_back(CanFrame::classic(0x011, {0, 0, 0, 0, 0, 0}));
  // CAN FD with BRS: one 16-byte TPDO per drive, the RPDO as FD too; SYNC and
  // the sensor stay classic.
  std::vector<CanFrame> fd = {CanFrame::classic(0x080, {})};
  for (std::uint32_t node : {1u, 2u}) {
    fd.push_back(CanFrame::fd_frame(0x180 + node, p16, false, true));
    fd.push_back(CanFrame::fd_frame(0x200 + node, p4, false, true));
  }
  fd.push_back(CanFrame::classic(0x010, {0, 0, 0, 0, 0, 0, 0, 0}));
  fd.push_back(CanFrame::classic(0x011, {0, 0, 0, 0, 0, 0}));
  // The same with the sensor's six values as one 12-byte FD frame.
  std::vector<CanFrame> all_fd(fd.begin(), fd.end() - 2);
  const std::vector<std::uint8_t> p12(12);
  all_fd.push_back(CanFrame::fd_frame(0x010, p12, false, true));
  double t_classic = 0.0, t_fd = 0.0, t_all_fd = 0.0;
  for (const auto& f : classic) t_classic += worst_case_frame_time_s(f, r);
  for (const auto& f : fd) t_fd += worst_case_frame_time_s(f, r);
  for (const auto& f : all_fd) t_all_fd += worst_case_frame_time_s(f, r);
  EXPECT_NEAR(t_classic, (55 + 4 * 135 + 2 * 95 + 135 + 115) * 1e-6, 1e-12);  // 1035 µs
  EXPECT_LT(t_fd, t_classic);
  EXPECT_LT(t_all_fd, t_fd);
  for (double period_s : {0.5e-3, 1e-3, 2e-3})
    std::printf("elastic cell, period %.1f ms: classic %.0f us (%.0f %%), FD 1/5 Mbit/s %.1f us (%.0f %%), "
                "FD with an FD sensor %.1f us (%.0f %%)\n",
                period_s * 1e3, t_classic * 1e6, 100 * t_classic / period_s, t_fd * 1e6, 100 * t_fd / period_s,
                t_all_fd * 1e6, 100 * t_all_fd / period_s);
}

// compute_bus_load counts an FD frame in nominal bit times (its data phase
// at the data rate); classic frames keep their whole bits. By hand at
// 1/5 Mbit/s: 16-byte FD TPDO 34 + 193/5 = 72.6, 4-byte FD RPDO 34 + 73/5 =
// 48.6; SYNC 55 and the sensor's classic 135 + 115: 547.4 per cycle (the
// figure of ElasticCellCycleClassicAndFd, in µs at 1 Mbit/s).
TEST(BusLoad, FdCyclesAreCountedInNominalBitTimes) {
  const std::vector<std::uint8_t> p4(4), p6(6), p8(8), p16(16);
  const FdBitRates r{1e6, 5e6};
  EXPECT_NEAR(worst_case_frame_nominal_bits(CanFrame::fd_frame(0x181, p16, false, true), r), 72.6, 1e-9);
  EXPECT_NEAR(worst_case_frame_nominal_bits(CanFrame::fd_frame(0x201, p4, false, true), r), 48.6, 1e-9);
  EXPECT_EQ(worst_case_frame_nominal_bits(CanFrame::fd_frame(0x181, p8), r), 34.0 + 113.0);  // no BRS
  EXPECT_EQ(worst_case_frame_nominal_bits(CanFrame::classic(0x181, p8), r), 135.0);
  std::vector<CanFrame> frames;
  for (int cycle = 0; cycle < 3; ++cycle) {
    frames.push_back(CanFrame::classic(0x080, {}));
    for (std::uint32_t node : {1u, 2u}) {
      frames.push_back(CanFrame::fd_frame(0x180 + node, p16, false, true));
      frames.push_back(CanFrame::fd_frame(0x200 + node, p4, false, true));
    }
    frames.push_back(CanFrame::classic(0x010, p8));
    frames.push_back(CanFrame::classic(0x011, p6));
  }
  const auto load = compute_bus_load(frames, 0.001, r);
  EXPECT_EQ(load.cycles, 2u);
  EXPECT_NEAR(load.bits_per_cycle_worst, 547.4, 1e-9);
  EXPECT_NEAR(load.bits_per_cycle_median, 547.4, 1e-9);
  EXPECT_NEAR(load.utilisation_at_period, 0.5474, 1e-12);
  // The bit-rate overload counts the data phase at 5 Mbit/s as well.
  EXPECT_NEAR(compute_bus_load(frames, 0.001, 1e6).bits_per_cycle_worst, 547.4, 1e-9);
}
