#include "drivers/cia402/scaling.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace hil::cia402 {
namespace {

template <class T>
T round_saturate(double x) {
  if (std::isnan(x)) return 0;
  const double r = std::round(x);
  if (r >= static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  if (r <= static_cast<double>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
  return static_cast<T>(r);
}

}  // namespace

void DriveScaling::validate() const {
  if (rated_torque_mnm == 0) {
    throw ScalingError("rated torque 0x6076 is 0 mN·m; it must be positive (it scales every torque)");
  }
  if (encoder_increments == 0 || motor_revolutions == 0) {
    throw ScalingError("encoder resolution 0x608F is " + std::to_string(encoder_increments) +
                       " increments per " + std::to_string(motor_revolutions) +
                       " revolutions; both must be positive");
  }
}

double DriveScaling::counts_per_rad() const {
  return static_cast<double>(encoder_increments) /
         (2.0 * std::numbers::pi * static_cast<double>(motor_revolutions));
}

std::int32_t DriveScaling::position_to_counts(double position_rad) const {
  return round_saturate<std::int32_t>(position_rad * counts_per_rad());
}
double DriveScaling::counts_to_position(std::int32_t counts) const {
  return static_cast<double>(counts) / counts_per_rad();
}
std::int32_t DriveScaling::velocity_to_counts(double velocity_rad_s) const {
  return round_saturate<std::int32_t>(velocity_rad_s * counts_per_rad());
}
double DriveScaling::counts_to_velocity(std::int32_t counts_per_s) const {
  return static_cast<double>(counts_per_s) / counts_per_rad();
}
std::int16_t DriveScaling::torque_to_permille(double torque_nm) const {
  return round_saturate<std::int16_t>(torque_nm * 1e6 / static_cast<double>(rated_torque_mnm));
}
double DriveScaling::permille_to_torque(double permille) const {
  return permille * static_cast<double>(rated_torque_mnm) * 1e-6;
}

}  // namespace hil::cia402
