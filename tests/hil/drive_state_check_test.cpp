// hil/controller/drive_state_check.hpp: the drive's statusword against the
// target torque the controller sent. Statuswords as CiA 402 (Table 30)
// writes them, not from the emulator.
#include "hil/controller/drive_state_check.hpp"

#include <gtest/gtest.h>

namespace hil::controller {
namespace {

using hil::cia402::PowerState;

hil::cia402::DriveState drive(PowerState state, std::uint16_t statusword) {
  hil::cia402::DriveState s;
  s.state = state;
  s.statusword = statusword;
  return s;
}

constexpr std::uint16_t kOperationEnabled = 0x1637;          // + remote, target reached, follows command
constexpr std::uint16_t kOperationEnabledLimited = 0x1A37;   // bit 11 instead of bit 10
constexpr std::uint16_t kSwitchOnDisabled = 0x0260;

TEST(DriveStateCheck, AnEnabledDriveFollowingTheCommandIsFine) {
  EXPECT_EQ(check_drive_state(drive(PowerState::kOperationEnabled, kOperationEnabled), 500, 1000),
            DriveStateIssue::kNone);
}

TEST(DriveStateCheck, NoStatuswordYetIsNotAnIssue) {
  EXPECT_EQ(check_drive_state(hil::cia402::DriveState{}, 0, 1000), DriveStateIssue::kNone);
}

TEST(DriveStateCheck, AClampOfATargetWithinTheLimitMeansTheDriveGotAnother) {
  // Seed 8584291564589919425: bit 13 of drive 2's target flipped (+8192 per mille).
  EXPECT_EQ(check_drive_state(drive(PowerState::kOperationEnabled, kOperationEnabledLimited), 7, 1000),
            DriveStateIssue::kLimitsUnsentTarget);
  EXPECT_EQ(check_drive_state(drive(PowerState::kOperationEnabled, kOperationEnabledLimited), -1000, 1000),
            DriveStateIssue::kLimitsUnsentTarget);
  // A target beyond 0x6072 that the controller did send is clamped, as it should.
  EXPECT_EQ(check_drive_state(drive(PowerState::kOperationEnabled, kOperationEnabledLimited), 1001, 1000),
            DriveStateIssue::kNone);
}

TEST(DriveStateCheck, ADriveThatLeftOperationEnabledIsAnIssue) {
  // Seed 12283798851392868843: bit 1 of drive 1's controlword cleared (Disable voltage).
  EXPECT_EQ(check_drive_state(drive(PowerState::kSwitchOnDisabled, kSwitchOnDisabled), 0, 1000),
            DriveStateIssue::kLeftOperationEnabled);
  EXPECT_EQ(check_drive_state(drive(PowerState::kQuickStopActive, 0x0217), 0, 1000),
            DriveStateIssue::kLeftOperationEnabled);
}

}  // namespace
}  // namespace hil::controller
