#include "drivers/can/candump_format.hpp"

#include <gtest/gtest.h>

using namespace hil::can;

TEST(CandumpFormat, PrintsStandardExtendedRtrAndFd) {
  EXPECT_EQ(to_compact(CanFrame::classic(0x123, {0xDE, 0xAD, 0xBE, 0xEF})), "123#DEADBEEF");
  EXPECT_EQ(to_compact(CanFrame::classic(0x1F334455, {0x11, 0x22})), "1F334455#1122");
  EXPECT_EQ(to_compact(CanFrame::classic(0x5, {})), "005#");
  EXPECT_EQ(to_compact(CanFrame::classic(0x7, {}, true)), "00000007#");
  CanFrame r;
  r.id = 0x123;
  r.rtr = true;
  r.length = 3;
  EXPECT_EQ(to_compact(r), "123#R3");
  std::array<std::uint8_t, 12> d{};
  d[0] = 0xAB;
  EXPECT_EQ(to_compact(CanFrame::fd_frame(0x321, d, false, true)), "321##1AB0000000000000000000000");
}

TEST(CandumpFormat, ParseRoundTripsEveryForm) {
  for (const char* s : {"123#DEADBEEF", "1F334455#1122334455667788", "000#", "7FF#00",
                        "123#R", "123#R7", "123##0", "123##3001122334455667788990011"}) {
    EXPECT_EQ(to_compact(parse_compact(s)), s) << s;
  }
}

TEST(CandumpFormat, ParseAcceptsTheKernelsFdfFlag) {
  // Kernels from 6.x set CANFD_FDF (0x04) on FD frames; candump prints it.
  auto f = parse_compact("123##5AB");
  EXPECT_TRUE(f.fd);
  EXPECT_TRUE(f.bitrate_switch);
  EXPECT_FALSE(f.error_state_indicator);
  EXPECT_EQ(to_compact(f), "123##1AB");
  EXPECT_THROW(parse_compact("123##8AB"), CandumpParseError);
}

TEST(CandumpFormat, ParseAcceptsDotSeparators) {
  auto f = parse_compact("1F334455#11.22.33");
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.length, 3);
  EXPECT_EQ(f.data[2], 0x33);
}

TEST(CandumpFormat, ParseRejectsMalformedTextWithReason) {
  for (const char* s : {"123DEAD", "12G#00", "800#00", "123#ABC", "123#001122334455667788",
                        "123##", "123##8", "123##1001122334455667788", "123#ZZ", "#00",
                        "123456789#00"}) {
    EXPECT_THROW(parse_compact(s), CandumpParseError) << s;
  }
  try {
    parse_compact("123#ABC");
    FAIL();
  } catch (const CandumpParseError& e) {
    EXPECT_NE(std::string(e.what()).find("123#ABC"), std::string::npos);
  }
}

TEST(CandumpFormat, LogLineRoundTrip) {
  LogEntry e{1436509052.249713, "vcan0", CanFrame::classic(0x080, {})};
  EXPECT_EQ(to_log_line(e), "(1436509052.249713) vcan0 080#");
  auto p = parse_log_line("(1436509052.249713) vcan0 181#0011223344556677");
  EXPECT_NEAR(p.timestamp_s, 1436509052.249713, 1e-6);
  EXPECT_EQ(p.interface, "vcan0");
  EXPECT_EQ(p.frame.id, 0x181u);
  EXPECT_EQ(p.frame.length, 8);
  EXPECT_THROW(parse_log_line("vcan0 123#00"), CandumpParseError);
  EXPECT_THROW(parse_log_line("(abc) vcan0 123#00"), CandumpParseError);
}

TEST(CandumpFormat, ParsesPlainCandumpOutput) {
  auto e = parse_screen_line("  vcan0  123   [4]  DE AD BE EF");
  EXPECT_EQ(e.interface, "vcan0");
  EXPECT_EQ(to_compact(e.frame), "123#DEADBEEF");
  e = parse_screen_line("  vcan0  1F334455   [0]  ");
  EXPECT_EQ(to_compact(e.frame), "1F334455#");
  e = parse_screen_line("  vcan0  123  [12]  00 11 22 33 44 55 66 77 88 99 AA BB");
  EXPECT_TRUE(e.frame.fd);
  EXPECT_EQ(e.frame.length, 12);
  e = parse_screen_line("  vcan0  123   [2]  remote request");
  EXPECT_TRUE(e.frame.rtr);
  EXPECT_THROW(parse_screen_line("  vcan0  123   [4]  DE AD"), CandumpParseError);
  EXPECT_THROW(parse_screen_line("garbage"), CandumpParseError);
}

// Found by fuzz_candump (tests/fuzz/corpus/candump/crash-72d6dfcf...): a
// two-character length made an FD remote frame, which CAN does not have
// (ISO 11898-1: FD frames carry no RTR), and atoi took "[@0]" for 0.
TEST(CandumpFormat, ScreenLinesWithAnImpossibleLengthAreRefused) {
  EXPECT_THROW(parse_screen_line("  vcan0  7FF   [@0]  remote request"), CandumpParseError);
  EXPECT_THROW(parse_screen_line("  vcan0  7FF  [12]  remote request"), CandumpParseError);
  EXPECT_THROW(parse_screen_line("  vcan0  7FF   [9]  remote request"), CandumpParseError);
  EXPECT_THROW(parse_screen_line("  vcan0  123   [4x]  DE AD BE EF"), CandumpParseError);
  EXPECT_THROW(parse_screen_line("  vcan0  123   [-1]  "), CandumpParseError);
  const auto e = parse_screen_line("  vcan0  7FF   [8]  remote request");
  EXPECT_TRUE(e.frame.rtr);
  EXPECT_EQ(e.frame.length, 8);
  EXPECT_TRUE(e.frame.is_valid());
}

// Found by fuzz_candump (corpus crash-69b73b24-screen-id-above-7ff): the
// screen form took a 3-digit ID above 0x7FF as a standard ID, which CAN
// does not have (11 bits: 0x000..0x7FF).
TEST(CandumpFormat, ScreenLinesWithAStandardIdAbove7ffAreRefused) {
  EXPECT_THROW(parse_screen_line("  vcan0  832   [4]  DE AD BE EF"), CandumpParseError);
  EXPECT_THROW(parse_screen_line("  vcan0  3FFFFFFF   [0]  "), CandumpParseError);
  EXPECT_EQ(parse_screen_line("  vcan0  7FF   [0]  ").frame.id, 0x7FFu);
  EXPECT_EQ(parse_screen_line("  vcan0  00000832   [0]  ").frame.id, 0x832u);
}

TEST(CandumpFormat, ParseAnyLineDispatches) {
  EXPECT_FALSE(parse_any_line("   ").has_value());
  EXPECT_FALSE(parse_any_line("# comment").has_value());
  EXPECT_EQ(parse_any_line("(1.5) vcan1 123#01")->interface, "vcan1");
  EXPECT_EQ(parse_any_line("  vcan0  123   [1]  01")->frame.data[0], 1);
  EXPECT_EQ(parse_any_line("123#01")->frame.id, 0x123u);
}
