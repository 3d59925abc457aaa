#include "drivers/ati/status_word.hpp"

#include <gtest/gtest.h>

using namespace hil::ati;

TEST(AtiStatusWord, CriticalMaskIsBitsOneToSevenElevenTwelve) {
  std::uint16_t expected = 0;
  for (int bit : {1, 2, 3, 4, 5, 6, 7, 11, 12}) expected |= static_cast<std::uint16_t>(1u << bit);
  EXPECT_EQ(kCriticalStatusMask, expected);
  EXPECT_EQ(kCriticalStatusMask, 0x18FE);
  EXPECT_FALSE(is_critical(status_bit::kWatchdogReset | status_bit::kConfigInvalid |
                           status_bit::kCanBusError | status_bit::kAnyError));
  EXPECT_TRUE(is_critical(status_bit::kTemperatureTooLow));
}

TEST(AtiStatusWord, DescriptionNamesEverySetBit) {
  EXPECT_EQ(describe_status(0), "ok");
  EXPECT_EQ(describe_status(0x8040),
            "bit 6 bad active calibration (critical), bit 15 any error");
  const auto d = describe_status(0x4801);
  EXPECT_NE(d.find("bit 0 watchdog reset"), std::string::npos) << d;
  EXPECT_NE(d.find("bit 11 sensor temperature too high (critical)"), std::string::npos) << d;
  EXPECT_NE(d.find("bit 14 CAN bus error"), std::string::npos) << d;
  EXPECT_EQ(std::string(status_bit_name(4)), "power supply too high");
  EXPECT_EQ(std::string(status_bit_name(13)), "reserved bit 13");
}
