// hil/controller/drive_torque_check.hpp: a drive's torque actual against
// the span of the commands it was given. The corrupted value is a target
// torque frame's high byte with bit 0 flipped (+256 per mille of the
// Pagilla elbow's 40 N·m = +10.24 N·m), worked out by hand.
#include "hil/controller/drive_torque_check.hpp"

#include <gtest/gtest.h>

#include <array>

namespace hil::controller {
namespace {

constexpr double kElbowTolerance_nm = 0.02 * 40.0;  // 20 per mille of 0x6076

TEST(DriveTorqueCheck, ATorqueBetweenTheLastCommandsIsPlausible) {
  const std::array<double, 3> c{-12.0, -12.5, -13.0};  // k-2, k-3, k-4 (any number)
  EXPECT_TRUE(torque_actual_plausible(-12.1, c, kElbowTolerance_nm));
  EXPECT_TRUE(torque_actual_plausible(-13.7, c, kElbowTolerance_nm));   // 0.7 below the span
  EXPECT_FALSE(torque_actual_plausible(-13.9, c, kElbowTolerance_nm));  // 0.9 below
}

TEST(DriveTorqueCheck, ATargetAlteredWithinTheLimitIsCaught) {
  // Seed of the campaign: byte 3 ^ 0x01 of drive 2's RPDO1 for one SYNC.
  const double sent_nm = -17.16;
  const double applied_nm = (static_cast<int>(sent_nm / 40.0 * 1000.0) + 256) * 40.0 / 1000.0;
  EXPECT_NEAR(applied_nm, -6.92, 1e-9);  // -429 + 256 = -173 per mille
  const std::array<double, 3> c{sent_nm, sent_nm, sent_nm};
  EXPECT_FALSE(torque_actual_plausible(applied_nm, c, kElbowTolerance_nm));
}

TEST(DriveTorqueCheck, NoCommandsYetIsPlausible) {
  EXPECT_TRUE(torque_actual_plausible(1e6, {}, kElbowTolerance_nm));
}

}  // namespace
}  // namespace hil::controller
