// Unit conversion at the CAN edge of a CiA 402 drive, in one place.
//
// Inside the program everything is SI (rad, rad/s, N·m). On the wire:
//   position 0x6064 INTEGER32 increments,
//   velocity 0x606C INTEGER32 increments per second,
//   torques 0x6071 / 0x6072 / 0x6077 INTEGER16 / UNSIGNED16 per mille of the
//   rated torque 0x6076 (UNSIGNED32, mN·m per CiA 402),
//   encoder resolution 0x608F: sub 1 increments per sub 2 motor revolutions.
//
//   counts      = q · increments / (2π · revolutions)
//   permille    = τ / (rated_mNm / 1000) · 1000 = τ · 10⁶ / rated_mNm
//   τ           = permille · rated_mNm / 10⁶
// Values are rounded to nearest and saturated to the wire type's range.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "drivers/error/error.hpp"

namespace hil::cia402 {

/// A scaling parameter is invalid (zero rated torque or encoder resolution).
/// Code: Errc::kConfig.
class ScalingError : public Error {
 public:
  explicit ScalingError(const std::string& what, std::error_code code = Errc::kConfig)
      : Error(code, what) {}
};

struct DriveScaling {
  std::uint32_t rated_torque_mnm = 100'000;   ///< 0x6076, mN·m
  std::uint32_t encoder_increments = 156'400; ///< 0x608F:01
  std::uint32_t motor_revolutions = 1;        ///< 0x608F:02

  /// Throws ScalingError naming the value if any parameter is zero.
  void validate() const;

  double rated_torque_nm() const { return rated_torque_mnm * 1e-3; }
  /// Increments per radian.
  double counts_per_rad() const;

  /// rad → increments (rounded, saturated to INT32). Cycle-safe.
  std::int32_t position_to_counts(double position_rad) const;
  /// increments → rad. Cycle-safe.
  double counts_to_position(std::int32_t counts) const;
  /// rad/s → increments/s (rounded, saturated). Cycle-safe.
  std::int32_t velocity_to_counts(double velocity_rad_s) const;
  double counts_to_velocity(std::int32_t counts_per_s) const;
  /// N·m → per mille of rated torque (rounded, saturated to INT16). Cycle-safe.
  std::int16_t torque_to_permille(double torque_nm) const;
  /// per mille of rated torque → N·m. Cycle-safe.
  double permille_to_torque(double permille) const;
};

}  // namespace hil::cia402
