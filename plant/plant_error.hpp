// Exceptions of the plant. Setup paths (configuration, construction) throw
// these with the offending value in the message; the cyclic path
// (Cell::advance_period and what it calls) never throws.
#pragma once

#include <stdexcept>
#include <string>

namespace hil::plant {

/// Base of every exception the plant throws.
class PlantError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value is unknown, has the wrong type or is out of range.
/// The message names the key as `section.key`.
class PlantConfigError : public PlantError {
 public:
  using PlantError::PlantError;
};

}  // namespace hil::plant
