// Human names of CANopen codes that the protocol libraries carry as numbers
// only: the SDO command byte (CiA 301, 7.2.4.3), emergency error codes
// (CiA 301 Table 21, CiA 402 drive codes, the hil::canopen emcy_code and
// hil::cia402 fault_code constants) and the error register bits 0x1001.
// Used by the decoder's text and by the DBC generator's VAL_ tables, so the
// two always agree.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace hil::tools {

/// Which side sent an SDO frame.
enum class SdoDirection : std::uint8_t {
  kRequest,   ///< client -> server, COB-ID 0x600 + node
  kResponse,  ///< server -> client, COB-ID 0x580 + node
};

/// What an SDO command byte means, e.g. "download expedited 2 bytes",
/// "upload response segmented (size indicated)", "upload segment (toggle 1,
/// 5 bytes, last)", "abort". Never throws.
std::string sdo_command_name(std::uint8_t command, SdoDirection direction);

/// Name of an EMCY error code ("heartbeat error", "error reset / no
/// error"); unknown codes get their class from the high byte ("current
/// (class 0x2xxx)"), or "unknown". Never throws.
std::string emcy_code_name(std::uint16_t code);

/// The codes emcy_code_name knows by name (for the DBC's VAL_ table).
std::span<const std::uint16_t> named_emcy_codes() noexcept;

/// The set bits of an error register (0x1001) as "generic, communication";
/// "none" for 0. Never throws.
std::string error_register_names(std::uint8_t error_register);

}  // namespace hil::tools
