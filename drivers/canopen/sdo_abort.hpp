// SDO abort codes (CiA 301, Table 22) as an std::error_code category (as
// lely-core does), and the exception a master-side SDO transfer throws when
// the server aborts, the reply is malformed, or no reply arrives in time.
//
//   std::error_code ec = SdoAbortCode::kReadOnly;   // category "canopen.sdo_abort"
//   ec.value() == 0x06010002; ec.message() == "attempt to write a read only object"
#pragma once

#include <cstdint>
#include <string>
#include <system_error>

#include "drivers/canopen/common.hpp"

namespace hil::canopen {

/// The spec's abort code numbers. `kOk` (0) is not a spec code: services
/// of this library return it to mean "accepted, no abort".
enum class SdoAbortCode : std::uint32_t {
  kOk = 0x00000000,
  kToggleBit = 0x05030000,              ///< toggle bit not alternated
  kTimeout = 0x05040000,                ///< SDO protocol timed out
  kCommandSpecifier = 0x05040001,       ///< client/server command specifier not valid or unknown
  kInvalidBlockSize = 0x05040002,
  kInvalidSequence = 0x05040003,
  kCrcError = 0x05040004,
  kOutOfMemory = 0x05040005,
  kUnsupportedAccess = 0x06010000,      ///< unsupported access to an object
  kWriteOnly = 0x06010001,              ///< attempt to read a write-only object
  kReadOnly = 0x06010002,               ///< attempt to write a read-only object
  kObjectDoesNotExist = 0x06020000,     ///< object does not exist in the OD
  kNotMappable = 0x06040041,            ///< object cannot be mapped to the PDO
  kPdoLengthExceeded = 0x06040042,      ///< number and length of mapped objects exceed PDO length
  kParameterIncompatible = 0x06040043,  ///< general parameter incompatibility
  kInternalIncompatible = 0x06040047,   ///< general internal incompatibility in the device
  kHardwareError = 0x06060000,          ///< access failed due to a hardware error
  kLengthMismatch = 0x06070010,         ///< data type does not match, length of service parameter does not match
  kLengthTooHigh = 0x06070012,
  kLengthTooLow = 0x06070013,
  kSubindexDoesNotExist = 0x06090011,   ///< sub-index does not exist
  kValueRange = 0x06090030,             ///< invalid value for parameter (download only)
  kValueTooHigh = 0x06090031,
  kValueTooLow = 0x06090032,
  kMaxBelowMin = 0x06090036,
  kGeneralError = 0x08000000,
  kDataTransfer = 0x08000020,           ///< data cannot be transferred or stored to the application
  kLocalControl = 0x08000021,           ///< ... because of local control
  kDeviceState = 0x08000022,            ///< ... because of the present device state
  kNoObjectDictionary = 0x08000023,
  kNoData = 0x08000024,
};

}  // namespace hil::canopen

template <>
struct std::is_error_code_enum<hil::canopen::SdoAbortCode> : std::true_type {};

namespace hil::canopen {

/// Spec wording of a code ("sub-index does not exist"); "unknown abort code"
/// for numbers not in the enum. Never throws.
const char* to_string(SdoAbortCode code) noexcept;

/// The "canopen.sdo_abort" category: values are the CiA 301 abort code
/// numbers (all below 2^31, so they fit an int), message() the spec's text
/// (to_string). Value 0 (kOk) is "no error", as for every category. Its
/// default_error_condition() maps kTimeout to Errc::kTimeout, so
/// `ec == std::error_condition(Errc::kTimeout)` holds for an SDO timeout.
/// Never throws.
const std::error_category& sdo_abort_category() noexcept;

/// std::error_code{code, sdo_abort_category()}; found by ADL, so
/// `std::error_code ec = SdoAbortCode::kX;` works. Never throws.
std::error_code make_error_code(SdoAbortCode code) noexcept;

/// The abort code carried by `ec` if it is in sdo_abort_category(), else
/// kGeneralError (the code a server sends for a failure it cannot name);
/// kOk for a zero `ec`. Never throws; may run in the cycle.
SdoAbortCode to_sdo_abort_code(std::error_code ec) noexcept;

/// An SDO transfer failed. Thrown by SdoClient (setup path). The message
/// reads e.g. "SDO download to node 1 at 0x6071:00 aborted: 0x06090030
/// (value range of parameter exceeded)". code() is the abort code in
/// sdo_abort_category() (compare with `e.code() == SdoAbortCode::kX`);
/// abort_code() gives the enum.
class SdoAbort : public CanopenError {
 public:
  SdoAbort(NodeId node, std::uint16_t index, std::uint8_t subindex, SdoAbortCode code,
           const std::string& context = "SDO transfer");

  NodeId node() const { return node_; }
  std::uint16_t index() const { return index_; }
  std::uint8_t subindex() const { return subindex_; }
  /// The abort code as the enum (code() holds the same as an std::error_code).
  SdoAbortCode abort_code() const noexcept { return static_cast<SdoAbortCode>(code().value()); }

 private:
  NodeId node_;
  std::uint16_t index_;
  std::uint8_t subindex_;
};

}  // namespace hil::canopen

