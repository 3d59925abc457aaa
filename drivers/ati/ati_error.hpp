// Exception family of the ATI F/T driver (setup paths only; the cyclic
// methods of FtSensorMaster/FtSensorDevice never throw).
#pragma once

#include <string>

#include "drivers/error/error.hpp"

namespace hil::ati {

/// Base of every exception thrown by hil::ati. Code: Errc::kProtocol unless
/// the thrower gives another.
class AtiError : public Error {
 public:
  explicit AtiError(const std::string& what, std::error_code code = Errc::kProtocol)
      : Error(code, what) {}
};

/// A configuration that cannot work: base identifier out of range, IDs that
/// collide with CANopen COB-IDs, a serial number that is not 8 ASCII
/// characters, a singular calibration matrix, a bad script file...
/// Code: Errc::kConfig.
class AtiConfigError : public AtiError {
 public:
  explicit AtiConfigError(const std::string& what, std::error_code code = Errc::kConfig)
      : AtiError(what, code) {}
};

/// Start-up with the board failed: no answer within the timeout, a wrong
/// echo, a bad calibration slot, an unknown unit code.
/// Code: Errc::kDevice (Errc::kTimeout when the board did not answer).
class AtiStartupError : public AtiError {
 public:
  explicit AtiStartupError(const std::string& what, std::error_code code = Errc::kDevice)
      : AtiError(what, code) {}
};

}  // namespace hil::ati
