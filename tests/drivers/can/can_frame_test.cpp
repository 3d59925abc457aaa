#include "drivers/can/can_frame.hpp"

#include <gtest/gtest.h>

using namespace hil::can;

TEST(CanFrame, ClassicPicksIdFormat) {
  EXPECT_FALSE(CanFrame::classic(0x7FF, {}).extended);
  EXPECT_TRUE(CanFrame::classic(0x800, {}).extended);
  EXPECT_TRUE(CanFrame::classic(0x123, {}, true).extended);
}

TEST(CanFrame, RejectsIdOutOfRange) {
  EXPECT_THROW(CanFrame::classic(0x20000000, {}), CanFrameError);
  CanFrame f;
  f.id = 0x800;
  EXPECT_THROW(f.validate(), CanFrameError);
}

TEST(CanFrame, ClassicAllowsAtMostEightBytes) {
  std::array<std::uint8_t, 9> nine{};
  EXPECT_THROW(CanFrame::classic(0x1, nine), CanFrameError);
  EXPECT_EQ(CanFrame::classic(0x1, std::span<const std::uint8_t>(nine.data(), 8)).length, 8);
}

TEST(CanFrame, FdLengthsFollowTheDlcTable) {
  for (std::size_t l : {0, 1, 8, 12, 16, 20, 24, 32, 48, 64}) EXPECT_TRUE(is_valid_fd_length(l)) << l;
  for (std::size_t l : {9, 13, 33, 63, 65}) EXPECT_FALSE(is_valid_fd_length(l)) << l;
  EXPECT_EQ(fd_length_to_dlc(64), 15);
  EXPECT_EQ(fd_length_to_dlc(12), 9);
  EXPECT_EQ(dlc_to_length(15, true), 64u);
  EXPECT_EQ(dlc_to_length(15, false), 8u);
  EXPECT_EQ(round_up_fd_length(9), 12u);
  EXPECT_THROW(fd_length_to_dlc(10), CanFrameError);
  EXPECT_THROW(round_up_fd_length(65), CanFrameError);
  std::array<std::uint8_t, 10> ten{};
  EXPECT_THROW(CanFrame::fd_frame(0x1, ten), CanFrameError);
}

TEST(CanFrame, EqualityComparesPayloadOnlyUpToLength) {
  auto a = CanFrame::classic(0x10, {1, 2});
  auto b = a;
  b.data[5] = 99;
  EXPECT_EQ(a, b);
  b.data[1] = 3;
  EXPECT_FALSE(a == b);
}
