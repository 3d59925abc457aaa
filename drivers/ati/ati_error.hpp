// Exception family of the ATI F/T driver (setup paths only; the cyclic
// methods of FtSensorMaster/FtSensorDevice never throw).
#pragma once

#include <stdexcept>
#include <string>

namespace hil::ati {

/// Base of every exception thrown by hil::ati.
class AtiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration that cannot work: base identifier out of range, IDs that
/// collide with CANopen COB-IDs, a serial number that is not 8 ASCII
/// characters, a singular calibration matrix, a bad script file...
class AtiConfigError : public AtiError {
 public:
  using AtiError::AtiError;
};

/// Start-up with the board failed: no answer within the timeout, a wrong
/// echo, a bad calibration slot, an unknown unit code.
class AtiStartupError : public AtiError {
 public:
  using AtiError::AtiError;
};

}  // namespace hil::ati
