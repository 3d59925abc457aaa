// FrameDecoder against hand-written frames (compact candump text); expected
// values computed by hand from docs/cells/pagilla.md's constants (156400 counts/rev,
// rated 245 N·m and 40 N·m) and the protocols' byte layouts.
#include "tools/can-decode/frame_decoder.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "drivers/can/candump_format.hpp"

namespace {

using hil::tools::CellBus;
using hil::tools::DecodedFrame;
using hil::tools::FrameDecoder;

DecodedFrame decode(FrameDecoder& d, const std::string& compact) {
  return d.decode(hil::can::parse_compact(compact));
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(text, part) EXPECT_TRUE(contains(text, part)) << "'" << (text) << "' lacks '" << (part) << "'"

/// Big-endian hex of a float32 (independent of hil::ati's encoder).
std::string be_float(float v) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08X", std::bit_cast<std::uint32_t>(v));
  return buf;
}

TEST(FrameDecoder, NmtCommandAndTargetAreNamed) {
  FrameDecoder d{CellBus{}};
  auto f = decode(d, "000#0101");
  EXPECT_EQ(f.name, "NMT");
  EXPECT_EQ(f.text, "start remote node -> node 1");
  EXPECT_EQ(decode(d, "000#8200").text, "reset communication -> all nodes");
  EXPECT_EQ(decode(d, "000#8002").text, "enter pre-operational -> node 2");
  EXPECT_CONTAINS(decode(d, "000#0201").text, "stop remote node");
  EXPECT_CONTAINS(decode(d, "000#01").text, "malformed");
}

TEST(FrameDecoder, SyncWithAndWithoutCounter) {
  FrameDecoder d{CellBus{}};
  EXPECT_EQ(decode(d, "080#").name, "SYNC");
  EXPECT_EQ(decode(d, "080#").text, "(no counter)");
  EXPECT_EQ(decode(d, "080#05").text, "counter 5");
  EXPECT_CONTAINS(decode(d, "080#0102").text, "malformed");
}

TEST(FrameDecoder, Tpdo1PositionQuarterTurnIsHalfPi) {
  FrameDecoder d{CellBus{}};
  // 39100 counts = 156400 / 4 = π/2 rad = 1.570796 rad; 0x98BC little-endian.
  // velocity 24892 counts/s = 24892 · 2π / 156400 = 1.000007 rad/s (0x613C).
  const auto f = decode(d, "181#BC9800003C610000");
  EXPECT_EQ(f.name, "TPDO1 node 1");
  EXPECT_CONTAINS(f.text, "position 1.570796 rad (39100 counts)");
  EXPECT_CONTAINS(f.text, "velocity 1.000007 rad/s (24892 counts/s)");
  // Negative: -78200 counts = -π rad (0xFFFECE88).
  EXPECT_CONTAINS(decode(d, "182#88CEFEFF00000000").text, "position -3.141593 rad (-78200 counts)");
}

TEST(FrameDecoder, Rpdo1TorqueUsesEachNodesRatedTorque) {
  FrameDecoder d{CellBus{}};
  // 50 ‰ of 245 N·m = 12.25 N·m; controlword 0x000F = enable operation.
  auto f = decode(d, "201#0F003200");
  EXPECT_EQ(f.name, "RPDO1 node 1");
  EXPECT_CONTAINS(f.text, "controlword 0x000F (enable operation)");
  EXPECT_CONTAINS(f.text, "target torque 12.250 N·m (50 ‰)");
  // -100 ‰ of 40 N·m = -4 N·m (0xFF9C); controlword 0x0006 = shutdown.
  f = decode(d, "202#06009CFF");
  EXPECT_CONTAINS(f.text, "controlword 0x0006 (shutdown)");
  EXPECT_CONTAINS(f.text, "target torque -4.000 N·m (-100 ‰)");
  EXPECT_CONTAINS(decode(d, "201#80000000").text, "fault reset bit");
  EXPECT_CONTAINS(decode(d, "201#0F00").text, "malformed");
}

TEST(FrameDecoder, Tpdo2StatuswordStateAndTorqueActual) {
  FrameDecoder d{CellBus{}};
  // 0x1637: state bits 0x27 (+ voltage enabled 0x10) = Operation enabled,
  // bit 9 remote, bit 10 target reached, bit 12 follows; 1000 ‰ of 40 N·m = 40 N·m.
  auto f = decode(d, "282#3716E803");
  EXPECT_EQ(f.name, "TPDO2 node 2");
  EXPECT_CONTAINS(f.text, "statusword 0x1637 (Operation enabled, remote, target reached, follows target torque)");
  EXPECT_CONTAINS(f.text, "torque actual 40.000 N·m (1000 ‰)");
  EXPECT_CONTAINS(decode(d, "281#08020000").text, "(Fault, remote)");
  EXPECT_CONTAINS(decode(d, "281#40020000").text, "Switch on disabled");
  EXPECT_CONTAINS(decode(d, "281#21020000").text, "Ready to switch on");
  EXPECT_CONTAINS(decode(d, "281#27080000").text, "internal limit active");
}

TEST(FrameDecoder, PdoOfUnconfiguredNodeIsRaw) {
  FrameDecoder d{CellBus{}};
  const auto f = decode(d, "185#0102");
  EXPECT_EQ(f.name, "TPDO1 node 5");
  EXPECT_CONTAINS(f.text, "[01 02]");
  EXPECT_EQ(decode(d, "381#00").name, "TPDO3 node 1");
  EXPECT_EQ(decode(d, "501#00").name, "RPDO4 node 1");
}

TEST(FrameDecoder, EmcyCodeRegisterAndMeaning) {
  FrameDecoder d{CellBus{}};
  auto f = decode(d, "081#3081110000000000");
  EXPECT_EQ(f.name, "EMCY node 1");
  EXPECT_CONTAINS(f.text, "error 0x8130 life guard / heartbeat error");
  EXPECT_CONTAINS(f.text, "register 0x11 (generic, communication)");
  // 0x8100 with manufacturer byte 0 = 1: SYNC loss (CommFaultReason).
  EXPECT_CONTAINS(decode(d, "082#0081110100000000").text, "SYNC loss");
  EXPECT_CONTAINS(decode(d, "081#1023030000000000").text, "0x2310 continuous over-current");
  EXPECT_CONTAINS(decode(d, "081#0000000000000000").text, "error reset");
  EXPECT_CONTAINS(decode(d, "081#3081").text, "malformed");
}

TEST(FrameDecoder, SdoExpeditedWriteReadAndAbort) {
  FrameDecoder d{CellBus{}};
  auto f = decode(d, "601#2F6060000A000000");
  EXPECT_EQ(f.name, "SDO request node 1");
  EXPECT_CONTAINS(f.text, "write 0x6060:00 Modes of operation = 10");
  EXPECT_CONTAINS(f.text, "download expedited 1 byte");
  EXPECT_CONTAINS(decode(d, "581#6060600000000000").text, "write 0x6060:00 Modes of operation ok");
  EXPECT_CONTAINS(decode(d, "601#4000100000000000").text, "read 0x1000:00 Device type");
  // 0x00020192 = 131474: CiA 402 servo drive.
  EXPECT_CONTAINS(decode(d, "581#4300100092010200").text, "= 131474 (0x00020192)");
  // INTEGER16 0x6071 = -5 (0xFFFB) is shown signed.
  EXPECT_CONTAINS(decode(d, "602#2B716000FBFF0000").text, "-5 (0xFFFB)");
  f = decode(d, "581#8071600030000906");
  EXPECT_EQ(f.name, "SDO response node 1");
  EXPECT_CONTAINS(f.text, "abort 0x6071:00");
  EXPECT_CONTAINS(f.text, "0x06090030 invalid value for parameter");
  EXPECT_CONTAINS(decode(d, "581#8000200000000206").text, "0x06020000");
  // A mapping entry 0x60640020 reads as the object it maps.
  EXPECT_CONTAINS(decode(d, "601#23001A0120006460").text, "= 0x6064:00, 32 bits");
}

TEST(FrameDecoder, SdoSegmentedUploadAssemblesTheString) {
  FrameDecoder d{CellBus{}};
  // read 0x1008 device name "hil drive" (9 bytes) in two segments.
  EXPECT_CONTAINS(decode(d, "581#4108100009000000").text, "segmented, 9 bytes follow");
  decode(d, "601#6000000000000000");
  EXPECT_CONTAINS(decode(d, "581#0068696C20647269").text, "upload segment (toggle 0, 7 bytes)");
  decode(d, "601#7000000000000000");
  // n = 5 unused bytes, c = 1: 0x1B.
  const auto f = decode(d, "581#1B76650000000000");
  EXPECT_CONTAINS(f.text, "upload complete: 0x1008:00");
  EXPECT_CONTAINS(f.text, "\"hil drive\"");
}

TEST(FrameDecoder, HeartbeatStates) {
  FrameDecoder d{CellBus{}};
  auto f = decode(d, "701#05");
  EXPECT_EQ(f.name, "heartbeat node 1");
  EXPECT_EQ(f.text, "Operational");
  EXPECT_EQ(decode(d, "702#00").text, "boot-up");
  EXPECT_EQ(decode(d, "702#7F").text, "Pre-operational");
  EXPECT_EQ(decode(d, "702#04").text, "Stopped");
  f = decode(d, "77F#05");
  EXPECT_EQ(f.name, "heartbeat master node 127");
  EXPECT_CONTAINS(decode(d, "701#0505").text, "malformed");
}

TEST(FrameDecoder, SensorRequestsAndReplies) {
  FrameDecoder d{CellBus{}};
  auto f = decode(d, "010#");
  EXPECT_EQ(f.name, "F/T READ_SG request");
  f = decode(d, "010#00000078FFD80021");  // status 0, sg0 120, sg2 -40, sg4 33
  EXPECT_EQ(f.name, "F/T READ_SG reply 1/2");
  EXPECT_CONTAINS(f.text, "status 0x0000 (ok), sg0 120, sg2 -40, sg4 33");
  f = decode(d, "011#0064FF380010");  // sg1 100, sg3 -200, sg5 16
  EXPECT_CONTAINS(f.text, "gauges [120 100 -40 -200 33 16]");
  EXPECT_CONTAINS(f.text, "raw");
  // Status bits by name: 0x8840 = bits 15, 11, 6.
  f = decode(d, "010#8840000000000000");
  EXPECT_CONTAINS(f.text, "bad");
  EXPECT_CONTAINS(f.text, "temperature");
  EXPECT_CONTAINS(decode(d, "011#000000000000").text, "SENSOR FAULT");
  EXPECT_EQ(decode(d, "01F#").name, "F/T FIRMWARE request");
  EXPECT_CONTAINS(decode(d, "01F#03080001").text, "version 3.8.1");
  EXPECT_CONTAINS(decode(d, "015#4654303030303031").text, "\"FT000001\"");
  EXPECT_CONTAINS(decode(d, "018#0203").text, "force N, torque N-m");
  EXPECT_EQ(decode(d, "016#00").name, "F/T SET_ACTIVE_CAL request");
  EXPECT_EQ(decode(d, "016#00").name, "F/T SET_ACTIVE_CAL reply");
  EXPECT_CONTAINS(decode(d, "01E#01").text, "1000000 bit/s");
  EXPECT_CONTAINS(decode(d, "011#0064").text, "malformed");
}

TEST(FrameDecoder, SensorSecondReplyWithoutFirstIsOutOfOrder) {
  FrameDecoder d{CellBus{}};
  EXPECT_CONTAINS(decode(d, "011#0064FF380010").text, "out of order");
}

TEST(FrameDecoder, WrenchUsesCalibrationSeenInTheLog) {
  FrameDecoder d{CellBus{}};
  // C = diag(2, 2, 2, 0.5, 0.5, 0.5) plus C[0][1] = 1; 1000 counts/N, 100 counts/N·m.
  decode(d, "016#00");
  decode(d, "016#00");
  for (int row = 0; row < 6; ++row) {
    float c[6] = {0, 0, 0, 0, 0, 0};
    c[row] = row < 3 ? 2.0f : 0.5f;
    if (row == 0) c[1] = 1.0f;
    char req[8];
    std::snprintf(req, sizeof req, "012#%02X", row);
    decode(d, req);
    for (int part = 0; part < 3; ++part) {
      const std::string id = std::to_string(12 + part);  // 012, 013, 014
      decode(d, "0" + id + "#" + be_float(c[2 * part]) + be_float(c[2 * part + 1]));
    }
  }
  EXPECT_FALSE(d.sensor_calibrated());  // counts per unit not yet seen
  // 1000 = 0x3E8, 100 = 0x64
  EXPECT_CONTAINS(decode(d, "017#000003E800000064").text, "calibration complete");
  EXPECT_TRUE(d.sensor_calibrated());
  decode(d, "018#0203");
  decode(d, "010#00000078FFD80021");
  const auto f = decode(d, "011#0064FF380010");
  // sg = [120 100 -40 -200 33 16]:
  // Fx = (2·120 + 1·100)/1000 = 0.34, Fy = 2·100/1000 = 0.2, Fz = 2·-40/1000 = -0.08 N
  // Tx = 0.5·-200/100 = -1.0, Ty = 0.5·33/100 = 0.165, Tz = 0.5·16/100 = 0.08 N·m
  EXPECT_CONTAINS(f.text, "F = (0.340, 0.200, -0.080) N, T = (-1.0000, 0.1650, 0.0800) N·m");
  // A new SET_ACTIVE_CAL drops the calibration.
  decode(d, "016#01");
  EXPECT_FALSE(d.sensor_calibrated());
}

TEST(FrameDecoder, OtherBaseMovesTheSensorIds) {
  CellBus bus;
  bus.sensor_base = 0x02;
  FrameDecoder d{bus};
  EXPECT_EQ(decode(d, "020#").name, "F/T READ_SG request");
  EXPECT_EQ(decode(d, "010#").name, "unknown");
}

TEST(FrameDecoder, UnknownAndExtendedIdsAreRaw) {
  FrameDecoder d{CellBus{}};
  auto f = decode(d, "123#DEADBEEF");
  EXPECT_EQ(f.name, "unknown");
  EXPECT_EQ(f.text, "[DE AD BE EF]");
  f = decode(d, "1F334455#0011");
  EXPECT_CONTAINS(f.name, "unknown");
  EXPECT_CONTAINS(f.text, "[00 11]");
}

TEST(FrameDecoder, BadConfigurationIsRefusedWithTheValue) {
  CellBus bus;
  bus.drives = {{1, 245.0}, {1, 40.0}};
  EXPECT_THROW(FrameDecoder{bus}, hil::tools::DecodeConfigError);
  try {
    hil::tools::make_cell_bus("1,2", "245,40,3", 156400, 1);
    FAIL();
  } catch (const hil::tools::DecodeConfigError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "--rated-torque-nm");
  }
  EXPECT_THROW(hil::tools::make_cell_bus("1,200", "245", 156400, 1), hil::tools::DecodeConfigError);
  EXPECT_THROW(hil::tools::make_cell_bus("1", "-3", 156400, 1), hil::tools::DecodeConfigError);
  EXPECT_THROW(hil::tools::make_cell_bus("x", "245", 156400, 1), hil::tools::DecodeConfigError);
  const auto ok = hil::tools::make_cell_bus("3", "100", 4096, 2);
  EXPECT_EQ(ok.drives.size(), 1u);
  EXPECT_EQ(ok.drives[0].node_id, 3);
}

}  // namespace

namespace hil::tools {
namespace {

TEST(FrameDecoderCia401, NamesTheAnalogInputModulesFramesWhenItsNodeIsGiven) {
  CellBus bus;
  bus.cia401_node = 3;
  FrameDecoder d(bus);
  // TPDO1: codes 100, -200, 2047 left-justified (x16).
  const auto t = d.decode(can::CanFrame::classic(0x183, {0x40, 0x06, 0x80, 0xF3, 0xF0, 0x7F}));
  EXPECT_EQ(t.name, "TPDO1 analog input node 3");
  EXPECT_EQ(t.text, "input x 100 counts (0x6401 1600), input y -200 counts (0x6401 -3200), "
                    "input z 2047 counts (0x6401 32752)");
  const auto e = d.decode(can::CanFrame::classic(0x083, {0x00, 0x30, 0x05, 0x04, 0, 0, 0, 0}));
  EXPECT_EQ(e.name, "EMCY analog input node 3");
  EXPECT_NE(e.text.find("analog input over range, channel mask 0x04"), std::string::npos) << e.text;
  EXPECT_EQ(d.decode(can::CanFrame::classic(0x703, {0x05})).name, "heartbeat analog input node 3");
  EXPECT_EQ(d.name(can::CanFrame::classic(0x603, {0x40, 0x00, 0x10, 0, 0, 0, 0, 0})),
            "SDO request analog input node 3");
  // Short TPDO1: malformed, not a crash.
  EXPECT_NE(d.decode(can::CanFrame::classic(0x183, {0x40, 0x06})).text.find("shorter"), std::string::npos);
}

TEST(FrameDecoderCia401, WithoutTheNodeTheNamesStayAsBefore) {
  FrameDecoder d(CellBus{});
  EXPECT_EQ(d.name(can::CanFrame::classic(0x183, {0, 0, 0, 0, 0, 0})), "TPDO1 node 3");
}

TEST(CellBusCia401, RefusesAModuleNodeOnADriveOrTheMaster) {
  CellBus bus;
  bus.cia401_node = 2;
  EXPECT_THROW(bus.validate(), DecodeConfigError);
  bus.cia401_node = 0x7F;
  EXPECT_THROW(bus.validate(), DecodeConfigError);
  bus.cia401_node = 0;
  EXPECT_THROW(bus.validate(), DecodeConfigError);
  bus.cia401_node = 3;
  EXPECT_NO_THROW(bus.validate());
}

}  // namespace
}  // namespace hil::tools

// TPDO3 of a drive with a load-side encoder {0x60E4:01, 0x60E5:01}: with
// 2^20 counts/rev, 262144 counts (0x00040000) = a quarter turn = π/2 rad;
// -4096 counts/s (0xFFFFF000) = -4096 · 2π / 2^20 = -0.024544 rad/s.
TEST(FrameDecoder, Tpdo3IsTheLoadSideEncoder) {
  CellBus bus;
  bus.load_counts_per_rev = 1u << 20;
  FrameDecoder d{bus};
  const auto f = decode(d, "381#0000040000F0FFFF");
  EXPECT_EQ(f.name, "TPDO3 node 1");
  EXPECT_CONTAINS(f.text, "load-side position 1.570796 rad (262144 counts)");
  EXPECT_CONTAINS(f.text, "velocity -0.024544 rad/s (-4096 counts/s)");
  FrameDecoder counts_only{CellBus{}};
  EXPECT_CONTAINS(decode(counts_only, "381#0000040000F0FFFF").text, "load-side position 262144 counts");
}

// The CAN FD TPDO1 of a drive with a load-side encoder (devices.can_fd,
// docs/bus.md): {0x6064, 0x606C, 0x60E4:01, 0x60E5:01}, 16 bytes. By hand:
// 39100 counts (0x000098BC) of 156400 = π/2 rad; 24892 counts/s
// (0x0000613C) = 1.000007 rad/s; load 262144 of 2^20 = π/2 rad; -4096
// counts/s (0xFFFFF000) = -0.024544 rad/s.
TEST(FrameDecoder, FdTpdo1CarriesBothEncoders) {
  CellBus bus;
  bus.load_counts_per_rev = 1u << 20;
  FrameDecoder d{bus};
  const auto f = decode(d, "181##1BC9800003C6100000000040000F0FFFF");
  EXPECT_EQ(f.name, "TPDO1 node 1");
  EXPECT_CONTAINS(f.text, "position 1.570796 rad (39100 counts), velocity 1.000007 rad/s (24892 counts/s)");
  EXPECT_CONTAINS(f.text, "; load-side position 1.570796 rad (262144 counts), velocity -0.024544 rad/s (-4096 counts/s)");
  EXPECT_FALSE(contains(f.text, "beyond")) << f.text;
  // An 8-byte FD TPDO1 is the motor encoder alone; the FD RPDO1 as the classic one.
  const auto eight = decode(d, "181##1BC9800003C610000");
  EXPECT_CONTAINS(eight.text, "position 1.570796 rad (39100 counts)");
  EXPECT_FALSE(contains(eight.text, "load-side")) << eight.text;
  EXPECT_CONTAINS(decode(d, "201##10F003200").text, "target torque 12.250 N·m (50 ‰)");
}

// The cell's mappings (4, 8, 16 bytes) are FD lengths, so none needs
// padding: a 12-byte TPDO1 is the 8-byte layout and 4 bytes beyond it, a
// 24-byte one the 16-byte layout and 8 beyond. Other frames of the cell are
// never FD.
TEST(FrameDecoder, FdBytesPastTheLayoutAreNamedAndNonPdoFdFramesAreNotTheCells) {
  FrameDecoder d{CellBus{}};
  EXPECT_CONTAINS(decode(d, "181##1BC9800003C61000000000000").text, "(+4 bytes beyond the mapping)");
  const std::string beyond = "181##1" + std::string(48, '0');
  EXPECT_CONTAINS(decode(d, beyond).text, "load-side position 0 counts");
  EXPECT_CONTAINS(decode(d, beyond).text, "(+8 bytes beyond the mapping)");
  const auto sync = decode(d, "080##1");
  EXPECT_CONTAINS(sync.text, "not a frame of the cell (CAN FD)");
  EXPECT_CONTAINS(decode(d, "010##1" + std::string(24, '0')).text, "not a frame of the cell (CAN FD)");
}
