// Unit conversion at the CAN edge, against hand-computed numbers.
#include "drivers/cia402/scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hil::cia402 {
namespace {

TEST(DriveScaling, OneRevolutionIsTheEncoderResolution) {
  DriveScaling s;  // 156400 increments per revolution
  EXPECT_EQ(s.position_to_counts(2.0 * M_PI), 156400);
  EXPECT_EQ(s.position_to_counts(-M_PI), -78200);
  // 1 rad = 156400 / 2π = 24891.833... increments -> 24892
  EXPECT_EQ(s.position_to_counts(1.0), 24892);
  EXPECT_NEAR(s.counts_to_position(24892), 24892.0 * 2.0 * M_PI / 156400.0, 1e-12);
}

TEST(DriveScaling, GearRatioInSubTwoDividesTheResolution) {
  DriveScaling s;
  s.encoder_increments = 4096;
  s.motor_revolutions = 4;  // 1024 increments per revolution
  EXPECT_EQ(s.position_to_counts(2.0 * M_PI), 1024);
  EXPECT_EQ(s.velocity_to_counts(-4.0 * M_PI), -2048);
}

TEST(DriveScaling, TorqueIsPermilleOfRatedTorqueInMilliNewtonMetres) {
  DriveScaling s;
  s.rated_torque_mnm = 2'500;  // 2.5 N·m
  EXPECT_EQ(s.torque_to_permille(1.25), 500);
  EXPECT_EQ(s.torque_to_permille(-2.5), -1000);
  EXPECT_DOUBLE_EQ(s.permille_to_torque(400), 1.0);
  // 0.0013 N·m = 0.52 permille -> 1
  EXPECT_EQ(s.torque_to_permille(0.0013), 1);
}

TEST(DriveScaling, OutOfRangeValuesSaturateInsteadOfWrapping) {
  DriveScaling s;
  s.rated_torque_mnm = 1'000;  // 1 N·m: 40 N·m = 40000 permille > INT16
  EXPECT_EQ(s.torque_to_permille(40.0), 32767);
  EXPECT_EQ(s.torque_to_permille(-40.0), -32768);
  EXPECT_EQ(s.position_to_counts(1e9), 2147483647);
  EXPECT_EQ(s.torque_to_permille(std::nan("")), 0);
}

TEST(DriveScaling, ZeroParametersAreRejectedWithTheValue) {
  DriveScaling s;
  s.rated_torque_mnm = 0;
  EXPECT_THROW(s.validate(), ScalingError);
  s = DriveScaling{};
  s.motor_revolutions = 0;
  try {
    s.validate();
    FAIL() << "expected ScalingError";
  } catch (const ScalingError& e) {
    EXPECT_NE(std::string(e.what()).find("0x608F"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::cia402
