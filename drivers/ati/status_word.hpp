// The 16-bit status word at the start of the first READ_SG reply (ATI manual
// 9610-05-1030 section 7, table in docs/design/ati-netcanoem.md).
// The board keeps sending data after a critical error: the host must stop.
#pragma once

#include <cstdint>
#include <string>

namespace hil::ati {

namespace status_bit {
inline constexpr std::uint16_t kWatchdogReset = 1u << 0;
inline constexpr std::uint16_t kDacAdcTooHigh = 1u << 1;       ///< critical
inline constexpr std::uint16_t kDacAdcTooLow = 1u << 2;        ///< critical
inline constexpr std::uint16_t kGroundOutOfRange = 1u << 3;    ///< critical (artificial analog ground)
inline constexpr std::uint16_t kSupplyTooHigh = 1u << 4;       ///< critical
inline constexpr std::uint16_t kSupplyTooLow = 1u << 5;        ///< critical
inline constexpr std::uint16_t kBadCalibration = 1u << 6;      ///< critical (active calibration checksum)
inline constexpr std::uint16_t kEepromFailure = 1u << 7;       ///< critical
inline constexpr std::uint16_t kConfigInvalid = 1u << 8;       ///< defaults in use
inline constexpr std::uint16_t kTemperatureTooHigh = 1u << 11; ///< critical
inline constexpr std::uint16_t kTemperatureTooLow = 1u << 12;  ///< critical
inline constexpr std::uint16_t kCanBusError = 1u << 14;
inline constexpr std::uint16_t kAnyError = 1u << 15;
}  // namespace status_bit

/// Bits the manual marks critical: 1-7, 11, 12 (= 0x18FE).
inline constexpr std::uint16_t kCriticalStatusMask =
    status_bit::kDacAdcTooHigh | status_bit::kDacAdcTooLow | status_bit::kGroundOutOfRange |
    status_bit::kSupplyTooHigh | status_bit::kSupplyTooLow | status_bit::kBadCalibration |
    status_bit::kEepromFailure | status_bit::kTemperatureTooHigh | status_bit::kTemperatureTooLow;

/// Bits 9, 10, 13: reserved.
inline constexpr std::uint16_t kReservedStatusMask = (1u << 9) | (1u << 10) | (1u << 13);

inline constexpr bool is_critical(std::uint16_t status) { return (status & kCriticalStatusMask) != 0; }

/// Name of status bit 0..15 ("watchdog reset", "reserved bit 9", ...).
/// Allocation-free; may run in the cycle.
const char* status_bit_name(int bit);

/// Every set bit as "bit 6 bad active calibration (critical)", joined by
/// ", "; "ok" for 0. Allocates: for logs and messages, not the tight loop.
std::string describe_status(std::uint16_t status);

}  // namespace hil::ati
