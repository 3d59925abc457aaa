// Controller-side check of what each drive says it does with the command:
// its statusword 0x6041 (TPDO2: every SYNC in lockstep pacing, on a change
// in realtime; hil/controller/bus_setup.cpp) against the target torque the
// controller sent. A node on the path that alters the RPDO (docs/safety.md,
// "Corrupted PDOs": a flipped bit in a target torque or a controlword)
// shows in the drive's answer:
//
//   left Operation enabled    the drive's state is not Operation enabled
//                             while the controller runs (a controlword it
//                             did not send: bit 1 cleared is Disable
//                             voltage, bit 2 Quick stop); a faulted drive
//                             is reported as kDriveFault before this.
//   limits an unsent target   statusword bit 11 (internal limit active: in
//                             CST the drive clamped 0x6071 to ±0x6072)
//                             while the target the controller sent is
//                             within ±0x6072: the drive got another.
//
// The target latched at SYNC k is the RPDO sent after SYNC k−1, and the
// statusword of SYNC k reports it; so check the statusword read in cycle k
// against the command written in cycle k−1. Cycle-safe (noexcept, no
// allocation).
#pragma once

#include <cstdint>

#include "drivers/cia402/cia402_master.hpp"

namespace hil::controller {

enum class DriveStateIssue : std::uint8_t {
  kNone = 0,
  kLeftOperationEnabled,  ///< the statusword's state is not Operation enabled
  kLimitsUnsentTarget,    ///< bit 11 set although |sent target| ≤ 0x6072
};

/// The issue of drive state `s` given the target torque the controller
/// last sent, `sent_target_permille` (0x6071 as on the wire), and the
/// drive's `max_torque_permille` (0x6072). kNone before the first statusword.
DriveStateIssue check_drive_state(const hil::cia402::DriveState& s, std::int32_t sent_target_permille,
                                  std::uint16_t max_torque_permille) noexcept;

const char* to_string(DriveStateIssue issue) noexcept;

}  // namespace hil::controller
