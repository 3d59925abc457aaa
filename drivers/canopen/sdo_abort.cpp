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

class SdoAbortCategory final : public std::error_category {
 public:
  const char* name() const noexcept override { return "canopen.sdo_abort"; }
  std::string message(int value) const override {
    return to_string(static_cast<SdoAbortCode>(static_cast<std::uint32_t>(value)));
  }
  std::error_condition default_error_condition(int value) const noexcept override {
    if (static_cast<SdoAbortCode>(static_cast<std::uint32_t>(value)) == SdoAbortCode::kTimeout)
      return make_error_code(Errc::kTimeout).default_error_condition();
    return {value, *this};
  }
};

std::string abort_message(NodeId node, std::uint16_t index, std::uint8_t subindex,
                          SdoAbortCode code, const std::string& context) {
  char num[16];
  std::snprintf(num, sizeof num, "0x%08X", static_cast<unsigned>(code));
  return context + " with node " + std::to_string(node) + " at " + format_address(index, subindex) +
         " aborted: " + num + " (" + to_string(code) + ")";
}
}  // namespace

const std::error_category& sdo_abort_category() noexcept {
  static const SdoAbortCategory category;
  return category;
}

std::error_code make_error_code(SdoAbortCode code) noexcept {
  return {static_cast<int>(static_cast<std::uint32_t>(code)), sdo_abort_category()};
}

SdoAbortCode to_sdo_abort_code(std::error_code ec) noexcept {
  if (!ec) return SdoAbortCode::kOk;
  if (ec.category() == sdo_abort_category())
    return static_cast<SdoAbortCode>(static_cast<std::uint32_t>(ec.value()));
  return SdoAbortCode::kGeneralError;
}

SdoAbort::SdoAbort(NodeId node, std::uint16_t index, std::uint8_t subindex, SdoAbortCode code,
                   const std::string& context)
    : CanopenError(abort_message(node, index, subindex, code, context), make_error_code(code)),
      node_(node),
      index_(index),
      subindex_(subindex) {}

}  // namespace hil::canopen
