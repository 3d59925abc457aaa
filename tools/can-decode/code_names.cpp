#include "tools/can-decode/code_names.hpp"

#include "drivers/canopen/emcy.hpp"
#include "drivers/cia402/cia402_drive.hpp"

namespace hil::tools {

std::string sdo_command_name(std::uint8_t b, SdoDirection direction) {
  const unsigned cs = b >> 5;
  const unsigned toggle = (b >> 4) & 1;
  const std::string t = "toggle " + std::to_string(toggle);
  if (cs == 4) return "abort";
  if (cs == 5) return direction == SdoDirection::kRequest ? "block upload (not supported)"
                                                          : "block download response (not supported)";
  if (cs == 6) return direction == SdoDirection::kRequest ? "block download (not supported)"
                                                          : "block upload response (not supported)";
  if (cs == 7) return "invalid command specifier 7";
  const bool expedited = (b & 0x02) != 0;
  const bool size_indicated = (b & 0x01) != 0;
  const unsigned n_expedited = 4 - ((b >> 2) & 3);
  const unsigned n_segment = 7 - ((b >> 1) & 7);
  const bool last = (b & 0x01) != 0;
  const auto bytes = [](unsigned n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); };
  const std::string seg = "(" + t + ", " + bytes(n_segment) + (last ? ", last)" : ")");
  if (direction == SdoDirection::kRequest) {
    switch (cs) {
      case 0: return "download segment " + seg;
      case 1:
        if (expedited) {
          return size_indicated ? "download expedited " + bytes(n_expedited)
                                : "download expedited (size not indicated)";
        }
        return size_indicated ? "initiate segmented download (size indicated)"
                              : "initiate segmented download";
      case 2: return "upload request";
      case 3: return "upload segment request (" + t + ")";
    }
  } else {
    switch (cs) {
      case 0: return "upload segment " + seg;
      case 1: return "download segment response (" + t + ")";
      case 2:
        if (expedited) {
          return size_indicated ? "upload response expedited " + bytes(n_expedited)
                                : "upload response expedited (size not indicated)";
        }
        return size_indicated ? "upload response segmented (size indicated)"
                              : "upload response segmented";
      case 3: return "download response";
    }
  }
  return "unknown";
}

std::string emcy_code_name(std::uint16_t code) {
  namespace ec = hil::canopen::emcy_code;
  namespace fc = hil::cia402::fault_code;
  switch (code) {
    case ec::kErrorReset: return "error reset / no error";
    case ec::kGeneric: return "generic error";
    case ec::kCurrent: return "current";
    case ec::kOverCurrent: return "continuous over-current";
    case ec::kVoltage: return "voltage";
    case ec::kTemperature: return "temperature";
    case ec::kPositionSensor: return "position sensor";
    case fc::kEncoder: return "incremental sensor 1 fault (encoder)";
    case ec::kCommunication: return "communication (SYNC loss or NMT left operational)";
    case ec::kCanOverrun: return "CAN overrun (objects lost)";
    case ec::kCanErrorPassive: return "CAN in error passive mode";
    case ec::kHeartbeatError: return "life guard / heartbeat error";
    case ec::kRecoveredBusOff: return "recovered from bus off";
    case ec::kPdoLength: return "PDO not processed due to length error";
    case ec::kPdoLengthExceeded: return "PDO length exceeded";
    case ec::kUnexpectedSyncLength: return "unexpected SYNC data length";
    case ec::kRpdoTimeout: return "RPDO timeout";
    case ec::kSyncLoss: return "sync controller error";
    case ec::kDeviceSpecific: return "device specific";
    default: break;
  }
  switch (code >> 12) {
    case 0x1: return "generic (class 0x1xxx)";
    case 0x2: return "current (class 0x2xxx)";
    case 0x3: return "voltage (class 0x3xxx)";
    case 0x4: return "temperature (class 0x4xxx)";
    case 0x5: return "device hardware (class 0x5xxx)";
    case 0x6: return "device software (class 0x6xxx)";
    case 0x7: return "additional modules (class 0x7xxx)";
    case 0x8: return "monitoring / communication (class 0x8xxx)";
    case 0x9: return "external error (class 0x9xxx)";
    case 0xF: return (code >> 8) == 0xFF ? "device specific (class 0xFFxx)" : "additional functions (class 0xF0xx)";
    default: return "unknown";
  }
}

std::span<const std::uint16_t> named_emcy_codes() noexcept {
  namespace ec = hil::canopen::emcy_code;
  namespace fc = hil::cia402::fault_code;
  static constexpr std::uint16_t kCodes[] = {
      ec::kErrorReset,   ec::kGeneric,         ec::kCurrent,         ec::kOverCurrent,
      ec::kVoltage,      ec::kTemperature,     ec::kPositionSensor,  fc::kEncoder,
      ec::kCommunication, ec::kCanOverrun,     ec::kCanErrorPassive, ec::kHeartbeatError,
      ec::kRecoveredBusOff, ec::kPdoLength,    ec::kPdoLengthExceeded, ec::kUnexpectedSyncLength,
      ec::kRpdoTimeout,  ec::kSyncLoss,        ec::kDeviceSpecific,
  };
  return kCodes;
}

std::string error_register_names(std::uint8_t r) {
  namespace er = hil::canopen::error_register;
  if (r == 0) return "none";
  std::string out;
  auto add = [&](std::uint8_t bit, const char* name) {
    if (!(r & bit)) return;
    if (!out.empty()) out += ", ";
    out += name;
  };
  add(er::kGeneric, "generic");
  add(er::kCurrent, "current");
  add(er::kVoltage, "voltage");
  add(er::kTemperature, "temperature");
  add(er::kCommunication, "communication");
  add(er::kDeviceProfile, "device profile");
  add(0x40, "reserved bit 6");
  add(er::kManufacturer, "manufacturer");
  return out;
}

}  // namespace hil::tools
