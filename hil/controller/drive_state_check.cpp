#include "hil/controller/drive_state_check.hpp"

#include <cstdlib>

#include "drivers/cia402/power_state_machine.hpp"

namespace hil::controller {

DriveStateIssue check_drive_state(const hil::cia402::DriveState& s, std::int32_t sent_target_permille,
                                  std::uint16_t max_torque_permille) noexcept {
  if (!s.state) return DriveStateIssue::kNone;
  if (*s.state != hil::cia402::PowerState::kOperationEnabled) return DriveStateIssue::kLeftOperationEnabled;
  const bool clamping = (s.statusword & hil::cia402::kSwInternalLimitActive) != 0;
  if (clamping && std::abs(sent_target_permille) <= static_cast<std::int32_t>(max_torque_permille))
    return DriveStateIssue::kLimitsUnsentTarget;
  return DriveStateIssue::kNone;
}

const char* to_string(DriveStateIssue issue) noexcept {
  switch (issue) {
    case DriveStateIssue::kNone: return "none";
    case DriveStateIssue::kLeftOperationEnabled: return "left Operation enabled";
    case DriveStateIssue::kLimitsUnsentTarget: return "limits a target torque this controller did not send";
  }
  return "unknown";
}

}  // namespace hil::controller
