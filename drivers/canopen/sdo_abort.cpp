#include "drivers/canopen/sdo_abort.hpp"

#include <cstdio>

namespace hil::canopen {

const char* to_string(SdoAbortCode code) noexcept {
  switch (code) {
    case SdoAbortCode::kOk: return "no abort";
    case SdoAbortCode::kToggleBit: return "toggle bit not alternated";
    case SdoAbortCode::kTimeout: return "SDO protocol timed out";
    case SdoAbortCode::kCommandSpecifier: return "client/server command specifier not valid or unknown";
    case SdoAbortCode::kInvalidBlockSize: return "invalid block size";
    case SdoAbortCode::kInvalidSequence: return "invalid sequence number";
    case SdoAbortCode::kCrcError: return "CRC error";
    case SdoAbortCode::kOutOfMemory: return "out of memory";
    case SdoAbortCode::kUnsupportedAccess: return "unsupported access to an object";
    case SdoAbortCode::kWriteOnly: return "attempt to read a write only object";
    case SdoAbortCode::kReadOnly: return "attempt to write a read only object";
    case SdoAbortCode::kObjectDoesNotExist: return "object does not exist in the object dictionary";
    case SdoAbortCode::kNotMappable: return "object cannot be mapped to the PDO";
    case SdoAbortCode::kPdoLengthExceeded: return "number and length of the objects to be mapped would exceed PDO length";
    case SdoAbortCode::kParameterIncompatible: return "general parameter incompatibility reason";
    case SdoAbortCode::kInternalIncompatible: return "general internal incompatibility in the device";
    case SdoAbortCode::kHardwareError: return "access failed due to a hardware error";
    case SdoAbortCode::kLengthMismatch: return "data type does not match, length of service parameter does not match";
    case SdoAbortCode::kLengthTooHigh: return "data type does not match, length of service parameter too high";
    case SdoAbortCode::kLengthTooLow: return "data type does not match, length of service parameter too low";
    case SdoAbortCode::kSubindexDoesNotExist: return "sub-index does not exist";
    case SdoAbortCode::kValueRange: return "invalid value for parameter (value range of parameter exceeded)";
    case SdoAbortCode::kValueTooHigh: return "value of parameter written too high";
    case SdoAbortCode::kValueTooLow: return "value of parameter written too low";
    case SdoAbortCode::kMaxBelowMin: return "maximum value is less than minimum value";
    case SdoAbortCode::kGeneralError: return "general error";
    case SdoAbortCode::kDataTransfer: return "data cannot be transferred or stored to the application";
    case SdoAbortCode::kLocalControl: return "data cannot be transferred or stored to the application because of local control";
    case SdoAbortCode::kDeviceState: return "data cannot be transferred or stored to the application because of the present device state";
    case SdoAbortCode::kNoObjectDictionary: return "object dictionary dynamic generation fails or no object dictionary is present";
    case SdoAbortCode::kNoData: return "no data available";
  }
  return "unknown abort code";
}

namespace {
std::string abort_message(NodeId node, std::uint16_t index, std::uint8_t subindex,
                          SdoAbortCode code, const std::string& context) {
  char num[16];
  std::snprintf(num, sizeof num, "0x%08X", static_cast<unsigned>(code));
  return context + " with node " + std::to_string(node) + " at " + format_address(index, subindex) +
         " aborted: " + num + " (" + to_string(code) + ")";
}
}  // namespace

SdoAbort::SdoAbort(NodeId node, std::uint16_t index, std::uint8_t subindex, SdoAbortCode code,
                   const std::string& context)
    : CanopenError(abort_message(node, index, subindex, code, context)),
      node_(node),
      index_(index),
      subindex_(subindex),
      code_(code) {}

}  // namespace hil::canopen
