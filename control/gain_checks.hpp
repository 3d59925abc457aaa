#pragma once
// Internal helpers for the validate() functions of the gain structs
// (setup path only; they throw ConfigError naming the parameter).

#include <string>

#include <Eigen/Core>

namespace hil::control::detail {

/// Throws ConfigError "<name> ... must be symmetric positive definite" unless
/// m is finite, symmetric (1e-9 relative) and positive definite.
void require_spd(const char* name, const Eigen::MatrixXd& m);

/// Throws ConfigError unless value is finite and > 0 (or >= 0 if allow_zero).
void require_positive(const char* name, double value, const char* unit, bool allow_zero = false);

}  // namespace hil::control::detail
