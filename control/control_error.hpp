#pragma once
// Exception family of hil::control. Thrown only on setup paths (constructing
// or validating a configuration); the cyclic functions never throw.

#include <stdexcept>
#include <string>

namespace hil::control {

/// Base of every exception thrown by hil::control (setup paths only).
class ControlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value is out of range or inconsistent. The message names
/// the parameter, its offending value and what would be accepted.
class ConfigError : public ControlError {
 public:
  using ControlError::ControlError;
};

}  // namespace hil::control
