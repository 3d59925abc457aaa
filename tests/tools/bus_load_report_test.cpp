// The --bus-load report on synthetic cell logs built with the protocol
// libraries' own encoders (the frames the stack sends), written as
// `candump -l` text and read back through decode_log, as can-decode does.
//
// Expected worst-case bits, computed by hand with 8n + 47 + floor((34 + 8n − 1)/4):
//   SYNC n=0: 55, RPDO1 n=4: 95, TPDO1 n=8: 135, READ_SG replies n=8: 135 and n=6: 115,
//   READ_SG request n=0: 55, heartbeat n=1: 65, TPDO2 n=4: 95.
//   streaming cycle: 55 + 2·95 + 2·135 + 135 + 115 = 765 bits -> 0.7·1e6/765 = 915.03 Hz
//   polled cycle:    765 + 55 = 820 bits                        -> 853.66 Hz
#include "tools/can-decode/bus_load_report.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/ati/protocol.hpp"
#include "drivers/can/candump_format.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"
#include "tools/can-decode/log_decoder.hpp"

namespace {

namespace cob = hil::canopen::cob;
using hil::can::CanFrame;
using hil::can::LogEntry;

struct LogOptions {
  bool polled = false;
  int cycles = 100;
  bool bring_up = false;    // NMT, SDO, state walk with TPDO2 before/at the first cycles
  bool heartbeats = false;  // master every 20 ms, drives every 50 ms (controller defaults)
  double period_s = 0.004;
};

/// A synthetic candump -l log of the cell at `period_s`.
std::string synthetic_log(const LogOptions& o) {
  std::vector<LogEntry> log;
  double t = 1700000000.0;
  auto put = [&](const CanFrame& f) {
    log.push_back({t, "vcan0", f});
    t += 20e-6;
  };
  hil::canopen::PdoPayload rpdo(hil::cia402::default_rpdo1_mapping());
  hil::canopen::PdoPayload tpdo1(hil::cia402::default_tpdo1_mapping());
  hil::canopen::PdoPayload tpdo2(hil::cia402::default_tpdo2_mapping());
  const std::uint8_t nodes[2] = {1, 2};
  if (o.bring_up) {
    for (auto n : nodes) put(CanFrame::classic(cob::heartbeat(n), {0x00}));  // boot-up
    put(hil::canopen::make_nmt_frame(hil::canopen::NmtCommand::kResetCommunication, 0));
    for (auto n : nodes) put(CanFrame::classic(cob::heartbeat(n), {0x00}));
    for (auto n : nodes) {
      put(CanFrame::classic(cob::sdo_rx(n), {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}));
      put(CanFrame::classic(cob::sdo_tx(n), {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
    }
    put(hil::canopen::make_nmt_frame(hil::canopen::NmtCommand::kStart, 0));
  }
  const std::uint16_t walk_cw[3] = {0x06, 0x07, 0x0F};
  const std::uint16_t walk_sw[3] = {0x0231, 0x0233, 0x1237};
  for (int k = 0; k < o.cycles; ++k) {
    t = 1700000001.0 + o.period_s * k;
    put(CanFrame::classic(cob::kSync, std::initializer_list<std::uint8_t>{}));
    if (o.polled) put(hil::ati::encode_request(hil::ati::kCellBase, hil::ati::Opcode::kReadSg));
    for (auto n : nodes) {
      tpdo1.set<std::int32_t>(0x6064, 0, 39100 + k);
      tpdo1.set<std::int32_t>(0x606C, 0, 250);
      put(tpdo1.frame(cob::tpdo(1, n)));
      if (o.bring_up && k >= 1 && k <= 3) {  // statusword changed at this SYNC
        tpdo2.set<std::uint16_t>(0x6041, 0, walk_sw[k - 1]);
        tpdo2.set<std::int16_t>(0x6077, 0, 0);
        put(tpdo2.frame(cob::tpdo(2, n)));
      }
    }
    for (const auto& f : hil::ati::encode_sg_reply(hil::ati::kCellBase, 0, {100, -20, 30, 40, -50, 60})) put(f);
    for (auto n : nodes) {
      rpdo.set<std::uint16_t>(0x6040, 0, o.bring_up && k < 3 ? walk_cw[k] : 0x0F);
      rpdo.set<std::int16_t>(0x6071, 0, static_cast<std::int16_t>(k % 100));
      put(rpdo.frame(cob::rpdo(1, n)));
    }
    if (o.heartbeats) {
      // A heartbeat is due in cycle k when a multiple of its period falls in [t_k, t_k+1).
      const auto due = [&](int period_ms) {
        const long long t0 = std::llround(o.period_s * 1e6 * k), t1 = std::llround(o.period_s * 1e6 * (k + 1));
        const long long p = period_ms * 1000LL;
        return (t0 + p - 1) / p < (t1 + p - 1) / p;
      };
      if (due(20)) put(CanFrame::classic(cob::heartbeat(0x7F), {0x05}));
      if (due(50))
        for (auto n : nodes) put(CanFrame::classic(cob::heartbeat(n), {0x05}));
    }
  }
  // A closing SYNC so the last cycle is complete (a cycle runs SYNC to SYNC).
  t = 1700000001.0 + o.period_s * o.cycles;
  put(CanFrame::classic(cob::kSync, std::initializer_list<std::uint8_t>{}));
  std::string text;
  for (const auto& e : log) text += hil::can::to_log_line(e) + "\n";
  return text;
}

hil::tools::BusLoadReport report_of(const std::string& log_text, double period_s) {
  hil::tools::FrameDecoder d{hil::tools::CellBus{}};
  std::istringstream in(log_text);
  std::ostringstream out, err;
  const auto summary = hil::tools::decode_log(in, out, err, d, true);
  EXPECT_EQ(summary.malformed, 0u) << err.str();
  return hil::tools::make_bus_load_report(summary.recorded, d, period_s, 1e6);
}

TEST(BusLoadReport, StreamingCellCycleIs765Bits) {
  const auto r = report_of(synthetic_log({.polled = false, .cycles = 100}), 0.004);
  EXPECT_EQ(r.load.cycles, 100u);
  EXPECT_DOUBLE_EQ(r.load.bits_per_cycle_worst, 765.0);
  EXPECT_DOUBLE_EQ(r.load.bits_per_cycle_mean, 765.0);
  EXPECT_EQ(r.typical_bits, 765u);
  EXPECT_NEAR(r.load.max_rate_hz, 915.03, 0.01);
  EXPECT_NEAR(r.load.utilisation_at_period, 765.0 / 4000.0, 1e-12);  // 19.1 % at 4 ms
  // Breakdown: one SYNC, two TPDO1, two replies, two RPDO1 per cycle.
  ASSERT_EQ(r.shares.size(), 7u);
  EXPECT_EQ(r.shares[0].name, "SYNC");
  EXPECT_EQ(r.shares[0].bits, 55u);
  EXPECT_DOUBLE_EQ(r.shares[0].per_cycle, 1.0);
  EXPECT_EQ(r.shares[1].name, "TPDO1 node 1");
  EXPECT_EQ(r.shares[1].bits, 135u);
  EXPECT_EQ(r.shares[3].name, "F/T READ_SG reply 1/2");
  EXPECT_EQ(r.shares[3].bits, 135u);
  EXPECT_EQ(r.shares[4].bits, 115u);
  EXPECT_EQ(r.shares[5].name, "RPDO1 node 1");
  EXPECT_EQ(r.shares[5].bits, 95u);
}

TEST(BusLoadReport, PolledSensorAddsTheRequest) {
  const auto r = report_of(synthetic_log({.polled = true, .cycles = 50}), 0.001);
  EXPECT_DOUBLE_EQ(r.load.bits_per_cycle_worst, 820.0);
  EXPECT_NEAR(r.load.max_rate_hz, 853.66, 0.01);
  EXPECT_NEAR(r.load.utilisation_at_period, 0.82, 1e-12);  // 82 % at 1 ms: over the 70 % budget
}

TEST(BusLoadReport, BringUpIsNotCountedAndEventFramesRaiseTheWorstCycle) {
  const auto r = report_of(synthetic_log({.polled = false, .cycles = 120, .bring_up = true, .heartbeats = true}),
                           0.004);
  EXPECT_EQ(r.load.cycles, 120u);
  EXPECT_EQ(r.typical_bits, 765u);
  // Cycle 0 (and every 100 ms) carries the master's and both drives'
  // heartbeats: 765 + 3·65 = 960. Cycles 1..3 carry two TPDO2 (2·95 = 190): 955.
  EXPECT_DOUBLE_EQ(r.load.bits_per_cycle_worst, 960.0);
  EXPECT_GT(r.load.bits_per_cycle_mean, 765.0);
}

// Writes the synthetic logs next to the test binary's working directory so
// `can-decode --bus-load` can be run on them (docs/bus.md); checks the
// written file gives the same figure.
TEST(BusLoadReport, WritesSyntheticLogsForTheDocs) {
  for (bool polled : {false, true}) {
    for (double period_s : {0.004, 0.001}) {
      // 4 s of bus time either way.
      const int cycles = static_cast<int>(std::lround(4.0 / period_s));
      const std::string text = synthetic_log(
          {.polled = polled, .cycles = cycles, .bring_up = true, .heartbeats = true, .period_s = period_s});
      const std::string name = std::string("synthetic_cell_") + (polled ? "polled_" : "streaming_") +
                               (period_s == 0.004 ? "4ms" : "1ms") + ".log";
      std::ofstream(name) << text;
      std::ifstream back(name);
      std::stringstream ss;
      ss << back.rdbuf();
      const auto r = report_of(ss.str(), period_s);
      EXPECT_EQ(r.typical_bits, polled ? 820u : 765u);
      EXPECT_DOUBLE_EQ(r.load.bits_per_cycle_worst, polled ? 1015.0 : 960.0);
      // Mean: steady cycle + heartbeats (65 bits at 50 Hz + 2·20 Hz = 5850 bit/s) + 6 TPDO2 of 95 bits (state walk) in 4 s.
      const double steady = polled ? 820.0 : 765.0;
      EXPECT_NEAR(r.load.bits_per_cycle_mean, steady + 5850.0 * period_s + 6.0 * 95.0 / cycles, 0.5);
    }
  }
}

// The elastic cell on CAN FD (docs/bus.md): per cycle SYNC 55, two 16-byte
// TPDO1 and two 4-byte RPDO1 as FD frames with BRS, the sensor's classic
// replies 135 + 115. By hand at 1/5 Mbit/s, in nominal bit times: a 16-byte
// FD frame 34 + (1 + 4 + 128 + 33 + 4 + 17 + 6)/5 = 34 + 193/5 = 72.6, a
// 4-byte one 34 + (1 + 4 + 32 + 9 + 4 + 17 + 6)/5 = 34 + 73/5 = 48.6:
// 55 + 2·72.6 + 2·48.6 + 250 = 547.4 per cycle.
TEST(BusLoadReport, FdPdosCountTheirDataPhaseAtTheDataRate) {
  std::vector<CanFrame> frames;
  const std::vector<std::uint8_t> p4(4), p6(6), p8(8), p16(16);
  for (int cycle = 0; cycle < 11; ++cycle) {
    frames.push_back(CanFrame::classic(cob::kSync, std::initializer_list<std::uint8_t>{}));
    frames.push_back(CanFrame::fd_frame(0x181, p16, false, true));
    frames.push_back(CanFrame::fd_frame(0x182, p16, false, true));
    frames.push_back(CanFrame::classic(0x010, p8));
    frames.push_back(CanFrame::classic(0x011, p6));
    frames.push_back(CanFrame::fd_frame(0x201, p4, false, true));
    frames.push_back(CanFrame::fd_frame(0x202, p4, false, true));
  }
  hil::tools::FrameDecoder d{hil::tools::CellBus{}};
  const auto r = hil::tools::make_bus_load_report(frames, d, 0.001, hil::runner::FdBitRates{1e6, 5e6});
  EXPECT_EQ(r.load.cycles, 10u);
  EXPECT_NEAR(r.load.bits_per_cycle_worst, 547.4, 1e-9);
  EXPECT_NEAR(r.typical_bits, 547.4, 1e-9);
  EXPECT_NEAR(r.load.utilisation_at_period, 0.5474, 1e-12);  // 55 % at 1 ms
  ASSERT_EQ(r.shares.size(), 7u);
  EXPECT_NEAR(r.shares[1].bits, 72.6, 1e-9);
  EXPECT_TRUE(r.shares[1].fd);
  EXPECT_NEAR(r.shares[5].bits, 48.6, 1e-9);
  EXPECT_FALSE(r.shares[0].fd);
  EXPECT_TRUE(r.has_fd);
  const std::string text = hil::tools::format_bus_load_report(r);
  EXPECT_NE(text.find("data phase at 5000000 bit/s"), std::string::npos) << text;
  EXPECT_NE(text.find("worst 547.4"), std::string::npos) << text;
  EXPECT_NE(text.find(" 72.6 bits (CAN FD)"), std::string::npos) << text;
  // A slower data phase costs more: 2 Mbit/s gives 34 + 193/2 = 130.5 per TPDO.
  const auto slow = hil::tools::make_bus_load_report(frames, d, 0.001, hil::runner::FdBitRates{1e6, 2e6});
  EXPECT_NEAR(slow.shares[1].bits, 130.5, 1e-9);
}

TEST(BusLoadReport, ClassicReportTextKeepsWholeBits) {
  const auto r = report_of(synthetic_log({.polled = false, .cycles = 10}), 0.004);
  const std::string text = hil::tools::format_bus_load_report(r);
  EXPECT_NE(text.find("mean 765.0, worst 765\n"), std::string::npos) << text;
  EXPECT_NE(text.find("most frequent cycle:   765 bits (10 of 10 cycles)"), std::string::npos) << text;
  EXPECT_NE(text.find("x 135 bits\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("CAN FD"), std::string::npos) << text;
}

TEST(BusLoadReport, BadPeriodOrBitrateIsRefused) {
  hil::tools::FrameDecoder d{hil::tools::CellBus{}};
  std::vector<CanFrame> none;
  EXPECT_THROW(hil::tools::make_bus_load_report(none, d, 0.0, 1e6), hil::tools::DecodeConfigError);
  EXPECT_THROW(hil::tools::make_bus_load_report(none, d, 0.004, -1.0), hil::tools::DecodeConfigError);
  EXPECT_THROW(hil::tools::make_bus_load_report(none, d, 0.004, hil::runner::FdBitRates{1e6, 0.0}),
               hil::tools::DecodeConfigError);
  const auto r = hil::tools::make_bus_load_report(none, d, 0.004, 1e6);
  EXPECT_EQ(r.load.cycles, 0u);
  EXPECT_NE(hil::tools::format_bus_load_report(r).find("no SYNC"), std::string::npos);
}

}  // namespace
