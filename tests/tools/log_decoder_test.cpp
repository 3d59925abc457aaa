// decode_log: the three candump text forms, timestamps kept, bad lines
// reported with their number and skipped.
#include "tools/can-decode/log_decoder.hpp"

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

using hil::tools::CellBus;
using hil::tools::FrameDecoder;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

TEST(LogDecoder, LogLinesKeepTimestampAndInterface) {
  FrameDecoder d{CellBus{}};
  std::istringstream in("(1436509052.249713) vcan0 181#BC9800003C610000\n"
                        "(1436509052.250000) vcan0 080#\n");
  std::ostringstream out, err;
  const auto s = hil::tools::decode_log(in, out, err, d);
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.malformed, 0u);
  const auto l = lines_of(out.str());
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].rfind("(1436509052.249713) vcan0 181 [8] TPDO1 node 1: position 1.570796 rad", 0), 0u) << l[0];
  EXPECT_EQ(l[1], "(1436509052.250000) vcan0 080 [0] SYNC: (no counter)");
  EXPECT_TRUE(err.str().empty());
}

TEST(LogDecoder, PlainCandumpScreenLinesAndBareFrames) {
  FrameDecoder d{CellBus{}};
  std::istringstream in("  vcan0  201   [4]  0F 00 32 00\n"
                        "  vcan0  080   [0] \n"
                        "701#05\n");
  std::ostringstream out, err;
  const auto s = hil::tools::decode_log(in, out, err, d);
  EXPECT_EQ(s.frames, 3u) << err.str();
  const auto l = lines_of(out.str());
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], "vcan0 201 [4] RPDO1 node 1: controlword 0x000F (enable operation), target torque 12.250 N·m (50 ‰)");
  EXPECT_EQ(l[1], "vcan0 080 [0] SYNC: (no counter)");
  EXPECT_EQ(l[2], "701 [1] heartbeat node 1: Operational");
}

TEST(LogDecoder, MalformedLinesAreReportedWithNumberAndSkipped) {
  FrameDecoder d{CellBus{}};
  std::istringstream in("(1.000000) vcan0 080#\n"
                        "this is not a frame\n"
                        "\n"
                        "# a comment\n"
                        "(1.000100) vcan0 181#ZZ\n"
                        "(1.000200) vcan0 701#05\n"
                        "(1.000300) vcan0 123#0102030405060708090A\n"
                        "(1.000400) vcan0 702#7F\n");
  std::ostringstream out, err;
  const auto s = hil::tools::decode_log(in, out, err, d, true);
  EXPECT_EQ(s.lines, 8u);
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.malformed, 3u);
  EXPECT_EQ(s.recorded.size(), 3u);
  const auto e = lines_of(err.str());
  ASSERT_EQ(e.size(), 3u) << err.str();
  EXPECT_EQ(e[0].rfind("line 2: skipped", 0), 0u) << e[0];
  EXPECT_EQ(e[1].rfind("line 5: skipped", 0), 0u) << e[1];
  EXPECT_EQ(e[2].rfind("line 7: skipped", 0), 0u) << e[2];
  const auto l = lines_of(out.str());
  ASSERT_EQ(l.size(), 3u);
  EXPECT_NE(l[2].find("Pre-operational"), std::string::npos);  // decoding went on after the bad lines
}

}  // namespace

// candump -l writes an FD frame as `ID##F<data>` (F: flags nibble, 1 = BRS).
TEST(LogDecoder, FdLogLinesAreMarkedAndDecoded) {
  CellBus bus;
  bus.load_counts_per_rev = 1u << 20;
  FrameDecoder d{bus};
  std::istringstream in("(1436509052.249713) vcan2 182##1BC9800003C6100000000040000F0FFFF\n"
                        "(1436509052.249800) vcan2 202##00F003200\n");
  std::ostringstream out, err;
  const auto s = hil::tools::decode_log(in, out, err, d, true);
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.malformed, 0u) << err.str();
  const auto l = lines_of(out.str());
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].rfind("(1436509052.249713) vcan2 182 [16 FD BRS] TPDO1 node 2: position 1.570796 rad", 0), 0u)
      << l[0];
  EXPECT_NE(l[0].find("load-side position 1.570796 rad (262144 counts)"), std::string::npos) << l[0];
  EXPECT_EQ(l[1].rfind("(1436509052.249800) vcan2 202 [4 FD] RPDO1 node 2: controlword 0x000F", 0), 0u) << l[1];
  ASSERT_EQ(s.recorded.size(), 2u);
  EXPECT_TRUE(s.recorded[0].fd && s.recorded[0].bitrate_switch);
  EXPECT_EQ(s.recorded[0].length, 16);
}
