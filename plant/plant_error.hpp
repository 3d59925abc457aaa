// Exceptions of the plant. Setup paths (configuration, construction) throw
// these with the offending value in the message; the cyclic path
// (Cell::advance_period and what it calls) never throws.
#pragma once

#include <string>

#include "drivers/error/error.hpp"

namespace hil::plant {

/// Base of every exception the plant throws. Code: Errc::kInternal unless
/// the thrower gives another.
class PlantError : public Error {
 public:
  explicit PlantError(const std::string& what, std::error_code code = Errc::kInternal)
      : Error(code, what) {}
};

/// A configuration value is unknown, has the wrong type or is out of range.
/// The message names the key as `section.key`.
/// Code: Errc::kConfig.
class PlantConfigError : public PlantError {
 public:
  explicit PlantConfigError(const std::string& what, std::error_code code = Errc::kConfig)
      : PlantError(what, code) {}
};

}  // namespace hil::plant
