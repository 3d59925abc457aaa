// The error codes a CiA 402 drive of this project reports (0x603F and the
// EMCY error code, CiA 301 Table 21 / CiA 402-2), and the reason a
// communication fault carries in the EMCY's manufacturer byte 0. Shared by
// the device side (Cia402Drive), the master side (Cia402Master, which keeps
// the byte in DriveState::fault_detail) and the tools (can-decode).
#pragma once

#include <cstdint>
#include <string_view>

namespace hil::cia402 {

/// CiA 402 / CiA 301 error codes a drive reports (0x603F and EMCY).
namespace fault_code {
inline constexpr std::uint16_t kOverCurrent = 0x2310;        ///< continuous over-current
inline constexpr std::uint16_t kEncoder = 0x7305;            ///< incremental sensor 1 fault
inline constexpr std::uint16_t kCommunication = 0x8100;      ///< SYNC loss, NMT stop while enabled
inline constexpr std::uint16_t kHeartbeat = 0x8130;          ///< life guard / heartbeat error
inline constexpr std::uint16_t kGeneric = 0x1000;
}  // namespace fault_code

/// Why a communication fault (0x8100) happened: EMCY manufacturer byte 0.
enum class CommFaultReason : std::uint8_t { kSyncLoss = 1, kNmtLeftOperational = 2 };

/// Words for a communication fault's reason and what to do about it; empty
/// when `error_code` is not 0x8100 or `detail` names no known reason.
/// Never throws.
constexpr std::string_view describe_comm_fault(std::uint16_t error_code, std::uint8_t detail) noexcept {
  if (error_code != fault_code::kCommunication) return {};
  switch (static_cast<CommFaultReason>(detail)) {
    case CommFaultReason::kSyncLoss:
      return "SYNC loss: no SYNC within the drive's 0x2000 x 0x1006 supervision (a stalled master or "
             "bus; widen pacing.drive_sync_timeout_periods if the host stalls)";
    case CommFaultReason::kNmtLeftOperational:
      return "NMT left operational while enabled (an NMT stop, pre-operational or reset communication)";
  }
  return {};
}

}  // namespace hil::cia402
