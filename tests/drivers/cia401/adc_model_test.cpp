#include "drivers/cia401/adc_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hil::cia401 {
namespace {

TEST(AdcModel, QuantisesToTheNearestCountOfFullScaleOver2048) {
  const AdcModel adc({.full_scale_v = 10.0});
  const double lsb = 10.0 / 2048.0;
  EXPECT_DOUBLE_EQ(adc.volts_per_count(), lsb);
  EXPECT_EQ(adc.code(0.0), 0);
  EXPECT_EQ(adc.code(1.0), static_cast<std::int16_t>(std::lround(1.0 / lsb)));  // 205
  EXPECT_EQ(adc.code(-2.5), -512);
  EXPECT_EQ(adc.code(0.49 * lsb), 0);
  EXPECT_EQ(adc.code(0.51 * lsb), 1);
  EXPECT_EQ(adc.code(-0.51 * lsb), -1);
}

TEST(AdcModel, ClampsAtTheRailsAndTakesAnOpenInputAsTheLowerRail) {
  const AdcModel adc({.full_scale_v = 5.0});
  EXPECT_EQ(adc.code(5.0), kAdcCodeMax);  // +FS is one count above the top code
  EXPECT_EQ(adc.code(12.0), kAdcCodeMax);
  EXPECT_EQ(adc.code(-5.0), kAdcCodeMin);
  EXPECT_EQ(adc.code(-100.0), kAdcCodeMin);
  EXPECT_EQ(adc.code(std::numeric_limits<double>::infinity()), kAdcCodeMax);
  EXPECT_EQ(adc.code(std::numeric_limits<double>::quiet_NaN()), kAdcCodeMin);
}

TEST(AdcModel, ObjectValueIsTheCodeLeftJustifiedInSixteenBits) {
  EXPECT_EQ(object_value_from_code(1), 16);
  EXPECT_EQ(object_value_from_code(-1), -16);
  EXPECT_EQ(object_value_from_code(kAdcCodeMax), 32752);
  EXPECT_EQ(object_value_from_code(kAdcCodeMin), -32768);
  EXPECT_EQ(object_value_from_code(3000), 32752);  // clamped to 12 bits first
  EXPECT_EQ(object_value_from_code(-3000), -32768);  // clamped to the lower rail
  for (int c = kAdcCodeMin; c <= kAdcCodeMax; c += 37) {
    EXPECT_EQ(code_from_object_value(object_value_from_code(static_cast<std::int16_t>(c))), c);
  }
  EXPECT_EQ(code_from_object_value(-17), -2);  // arithmetic shift: floor
}

TEST(AdcModel, RefusesANonPositiveOrNonFiniteFullScale) {
  EXPECT_THROW(AdcModel({.full_scale_v = 0.0}), canopen::CanopenError);
  EXPECT_THROW(AdcModel({.full_scale_v = -1.0}), canopen::CanopenError);
  EXPECT_THROW(AdcModel({.full_scale_v = std::nan("")}), canopen::CanopenError);
}

}  // namespace
}  // namespace hil::cia401
